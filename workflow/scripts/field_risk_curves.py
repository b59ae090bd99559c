"""Rule `field_risk_curves`: survey-weighted field risk curves, with under-reporting (Fig. 34)."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import validation
from stochbuck.validation.plots import plot_under_reporting

sm = snakemake
cases = pd.read_parquet(sm.input.cases)
ages = sm.params.ages_years
settings = sm.params.validation
curves, coefficients, selections = [], [], []
for outcome in ("ais2", "ais3"):
    fit, log = validation.select_terms(cases, outcome)
    selections.append(log.assign(outcome=outcome))
    curves.append(validation.field_curves(fit, ages_years=ages))
    coefficients.append(validation.coefficient_table(fit, validation.SOURCE_FIELD))
    c, k = validation.under_reported_curves(
        fit,
        rates=settings["under_reporting_rates"],
        n_replicates=settings["n_replicates"],
        seed=sm.params.seed,
        ages_years=ages,
    )
    curves.append(c)
    coefficients.append(k)
    print(fit.summary_table().to_string(), file=sys.stderr)
curves = pd.concat(curves, ignore_index=True)
curves.to_csv(sm.output.curves, index=False)
pd.concat(coefficients, ignore_index=True).to_csv(sm.output.coefficients, index=False)
pd.concat(selections, ignore_index=True).to_csv(sm.output.selection, index=False)
print(plot_under_reporting(curves, sm.output.fig34, ages_years=ages), file=sys.stderr)
