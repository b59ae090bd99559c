"""Rule `rib_probability_figure`: thesis Figure 38 and its table."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import risk
from stochbuck.risk.plots import plot_rib_probabilities

sm = snakemake
table = pd.read_parquet(sm.input.risk)
mean = risk.mean_rib_probabilities(table, sm.params.age_years)
out = mean.copy()
out.loc["sum"] = [mean.attrs["total_inboard"], mean.attrs["total_outboard"]]
out.to_csv(sm.output.table)
print(plot_rib_probabilities(mean, sm.params.age_years, sm.output.figure), file=sys.stderr)
