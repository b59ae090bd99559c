"""Rule `risk`: peaks.parquet -> risk.parquet at the configured ages and each sample's own age."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import risk

sm = snakemake
peaks = pd.read_parquet(sm.input.peaks)
samples = pd.read_parquet(sm.input.samples, columns=["sample", "age_years"])
fit = risk.read_weibull_fit(sm.input.fit)
table = risk.risk_table(
    peaks, sm.params.ages_years, fit, sample_ages=samples.set_index("sample")["age_years"]
)
table.to_parquet(sm.output.risk, index=False)
flagged = peaks.loc[peaks["status"] != "ok", "status"].value_counts()
print(f"risk: {len(peaks)} samples, {int(flagged.sum())} not ok carried through", file=sys.stderr)
for status, count in flagged.items():
    print(f"  {status}: {count}", file=sys.stderr)
