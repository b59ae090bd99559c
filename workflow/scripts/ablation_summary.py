"""Rule `ablation_summary`: expected NFR of every rerun against the complete run, Table 9 analog
(relative error per variant and PDOF band) and the Figure 28 and 30 analogs."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import ablation, risk
from stochbuck.ablation.plots import plot_error_vs_yaw, plot_rib_change

sm = snakemake
subset = pd.read_parquet(sm.input.subset)
complete = pd.read_parquet(sm.input.complete)
variants = {
    v: pd.read_parquet(p) for v, p in zip(sm.params.variants, sm.input.variants, strict=True)
}
fit = risk.read_weibull_fit(sm.input.fit)
runs, tables = ablation.ablation_runs(
    subset, complete, variants, fit, sm.params.age_years, sm.params.band_edges
)
runs.to_csv(sm.output.runs, index=False)
table = ablation.relative_error_table(
    runs, sm.params.band_edges, sm.params.n_bootstrap, sm.params.seed
)
table.to_csv(sm.output.table, index=False)
ids, summary = ablation.choose_subset(complete, sm.params.n_samples, sm.params.seed)
if sorted(ids.tolist()) != sorted(subset["sample"].tolist()):
    raise ValueError("subset.parquet is not the subset the complete runs and the seed give")
markdown = ablation.table_markdown(
    table, runs, summary, sm.params.n_bootstrap, sm.params.seed, sm.params.age_years
)
with open(sm.output.markdown, "w") as handle:
    handle.write(markdown)
ablation.rib_change_table(tables).to_csv(sm.output.rib_change, index=False)
print(plot_error_vs_yaw(runs, sm.output.fig28), file=sys.stderr)
change = ablation.rib_probability_change(tables, "no_yaw")
print(plot_rib_change(change, sm.output.fig30, "no_yaw"), file=sys.stderr)
print(markdown, file=sys.stderr)
n_same, worst = ablation.consistency_check(runs)
if worst > 0.0:
    print(
        f"WARNING: {n_same} reruns with the complete boundary condition differ from the complete "
        f"runs by up to {worst:.3g} expected fractured ribs: results/simulation/peaks.parquet is "
        "probably stale against the buck code; rerun the simulation (--forcerun simulate_batch)",
        file=sys.stderr,
    )
