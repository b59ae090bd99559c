"""Rule `mechanisms_doe`: the PDOF rows of the phase-5 DOE -> the DOE table and peaks, the
per-age layout tables (Tables 11-13 analog), delta-V at 50 % risk, the comparison with the
published 30-year-old table and the heat maps."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import numpy as np
import pandas as pd
import yaml

from stochbuck import mechanisms as mech
from stochbuck import risk
from stochbuck.mechanisms import plots

sm = snakemake
settings = sm.params.mechanisms
ages = [float(a) for a in settings["ages_years"]]
grid = mech.grid_from_config(settings)
fit = risk.read_weibull_fit(sm.input.fit)
peaks = mech.combine_rows([pd.read_parquet(p) for p in sm.input.rows], grid)
doe = mech.doe_table(peaks, ages, fit)
peaks.to_parquet(sm.output.peaks, index=False)
doe.to_csv(sm.output.doe, index=False)

# the published table is for a 30-year-old: compare at that age whether or not it is configured
reference = doe if 30.0 in ages else mech.doe_table(peaks, [30.0], fit)
comparison = mech.published_comparison(reference, 30.0)
comparison.to_csv(sm.output.comparison, index=False, float_format="%.4f")
rmse = mech.rmse_covered(comparison)
rmse_ok, n_ok_cells = mech.rmse_ok_cells(comparison)

for i, age in enumerate(ages):
    md = mech.age_tables_markdown(doe, age, comparison if age == 30.0 else None)
    with open(sm.output.markdown[i], "w") as handle:
        handle.write(md)
    for value, paths in (("p_ais3", sm.output.p_ais3), ("p_ais2", sm.output.p_ais2),
                         ("mechanism", sm.output.mechanism)):  # fmt: skip
        mech.write_layout_csv(mech.layout_table(doe, value, age), paths[i])
    plots.plot_doe_heatmap(doe, sm.output.heatmaps[i], age=age, value="p_ais3")

dv50 = mech.dv50_table(doe, ages)
dv50.to_csv(sm.output.dv50, index=False, float_format="%.2f")

counts = peaks.loc[peaks["status"] == "ok", "mechanism"].value_counts()
summary = {
    "n_runs": len(peaks),
    "n_ok": int((peaks["status"] == "ok").sum()),
    "status_counts": {str(k): int(v) for k, v in peaks["status"].value_counts().items()},
    "mechanism_counts": {label: int(counts.get(label, 0)) for label in ("I", "I+II", "II")},
    "ages_years": ages,
    "published_cells_compared": len(comparison),
    "rmse_vs_published_age30": None if not np.isfinite(rmse) else round(rmse, 4),
    "published_cells_run_ok": n_ok_cells,
    "rmse_vs_published_age30_ok_cells": None if not n_ok_cells else round(rmse_ok, 4),
}
with open(sm.output.summary, "w") as handle:
    yaml.safe_dump(summary, handle, sort_keys=False)
for key, value in summary.items():
    print(f"{key}: {value}", file=sys.stderr)
