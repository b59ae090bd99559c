"""Rule `ablation_gather`: one variant's batch tables -> its peaks table, every sample once."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import ablation

sm = snakemake
expected = pd.read_parquet(sm.input.samples, columns=["sample"])["sample"]
peaks = ablation.gather_variant([pd.read_parquet(p) for p in sm.input.batches], expected)
peaks.to_parquet(sm.output.peaks, index=False)
# failed reruns are kept with their status; say how many so nobody misses them
counts = peaks["status"].value_counts()
print(f"{sm.wildcards.variant}: {len(peaks)} reruns", file=sys.stderr)
for status, count in counts.items():
    print(f"  {status}: {count}", file=sys.stderr)
