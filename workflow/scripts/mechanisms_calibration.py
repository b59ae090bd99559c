"""Rule `calibration_report`: the phase-5 DOE outputs and the buck / rib-cage configs -> the
calibration report (model vs published table, RMSE, mechanisms, dV50, calibrated parameters)."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

from stochbuck.mechanisms.calibration import calibration_markdown

sm = snakemake
inputs = ("doe", "peaks", "dv50", "summary", "buck", "ribcage", "ranges")
paths = {key: str(sm.input[key]) for key in inputs}
configs = {}
for key in ("buck", "ribcage"):
    with open(sm.input[key]) as handle:
        configs[key] = yaml.safe_load(handle)
with open(sm.input.summary) as handle:
    summary = yaml.safe_load(handle)
with open(sm.input.ranges) as handle:
    ranges = yaml.safe_load(handle)["parameters"]
markdown = calibration_markdown(
    pd.read_csv(sm.input.doe),
    pd.read_parquet(sm.input.peaks),
    pd.read_csv(sm.input.dv50),
    summary,
    configs,
    ranges,
    paths,
)
with open(sm.output.report, "w") as handle:
    handle.write(markdown)
print(f"wrote {sm.output.report}", file=sys.stderr)
