"""Rule `ablation_subset`: the seeded ablation subset and the sample table of every variant."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import ablation
from stochbuck.buck.world import load_buck_config
from stochbuck.pulse import load_pulse_basis

sm = snakemake
peaks = pd.read_parquet(sm.input.peaks)
samples = pd.read_parquet(sm.input.samples)
ids, summary = ablation.choose_subset(peaks, sm.params.n_samples, sm.params.seed)
print(
    f"ablation subset: {summary['n_chosen']} of {summary['n_eligible']} samples with an ok "
    f"complete run (population {summary['n_population']}, requested {summary['n_requested']})",
    file=sys.stderr,
)
if summary["all_used"]:
    print(
        f"WARNING: only {summary['n_eligible']} ok complete runs for {summary['n_requested']} "
        "requested ablation samples: all of them are used",
        file=sys.stderr,
    )
solver = load_buck_config(sm.input.buck)["solver"]
subset = ablation.subset_table(samples, peaks, ids, load_pulse_basis(sm.input.basis), solver)
subset.to_parquet(sm.output.subset, index=False)
parameters = [c for c in samples.columns if c != "sample"]
for variant, path in zip(sm.params.variants, sm.output.samples, strict=True):
    ablation.variant_samples(subset, variant, parameters).to_parquet(path, index=False)
print(
    subset[ablation.SUBSET_COLUMNS + ["pdof_deg"]].to_string(index=False, float_format="%.2f"),
    file=sys.stderr,
)
