"""Rule `simulation_risk_curves`: simulated risk curves on true and WinSMASH delta-V (Fig. 39)."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import validation
from stochbuck.validation.plots import plot_true_vs_winsmash

sm = snakemake
risk = pd.read_parquet(sm.input.risk)
samples = pd.read_parquet(sm.input.samples)
ages = sm.params.ages_years
settings = sm.params.validation
frame = validation.simulation_frame(risk, samples, ages_years=ages)
curves, coefficients = [], []
for outcome in ("ais2", "ais3"):
    c, k, _ = validation.winsmash_curves(
        frame,
        outcome,
        n_replicates=settings["n_replicates"],
        seed=sm.params.seed,
        ages_years=ages,
        factor=settings["winsmash_factor"],
        sd_kmh=settings["winsmash_sd_kmh"],
    )
    curves.append(c)
    coefficients.append(k)
curves = pd.concat(curves, ignore_index=True)
curves.to_csv(sm.output.curves, index=False)
pd.concat(coefficients, ignore_index=True).to_csv(sm.output.coefficients, index=False)
caption = plot_true_vs_winsmash(
    curves,
    sm.output.fig39,
    ages_years=ages,
    factor=settings["winsmash_factor"],
    sd_kmh=settings["winsmash_sd_kmh"],
)
print(caption, file=sys.stderr)
