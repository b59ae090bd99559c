"""Rule `gather_peaks`: batch tables -> peaks.parquet, with the count of every run status."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

sm = snakemake
peaks = pd.concat([pd.read_parquet(path) for path in sm.input], ignore_index=True)
peaks = peaks.sort_values("sample", ignore_index=True)
peaks.to_parquet(sm.output.peaks, index=False)
counts = peaks["status"].value_counts().rename_axis("status").reset_index(name="n_samples")
counts.to_csv(sm.output.status, index=False)
# failed runs are kept with their status; say how many so nobody misses them
print(f"{len(peaks)} samples, {int((peaks['status'] != 'ok').sum())} flagged", file=sys.stderr)
print(counts.to_string(index=False), file=sys.stderr)
