"""Rule `fit_field`: NASS/CDS -> thesis cohort -> weighted fits and Figures 21-24."""

import sys
import warnings
from pathlib import Path

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")
warnings.simplefilter("always")
warnings.showwarning = lambda msg, cat, *a, **k: print(f"{cat.__name__}: {msg}", file=sys.stderr)

import numpy as np
import pandas as pd
import yaml

from stochbuck import field
from stochbuck.field import plots as field_plots

sm = snakemake


def plain(value):
    """Fit results as YAML-safe Python values (numpy scalars and short arrays converted)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


cfg = sm.params.field
root = Path(cfg["nass_dir"])
tables = []
if cfg["occupants_file"]:
    tables.append(field.read_cds_occupants(root / cfg["occupants_file"]))
for entry in cfg["yearly_tables"]:
    tables.append(field.read_cds_yearly(root, entry["year"], prefix=entry["prefix"]))
if not tables:
    raise ValueError("field_data: neither occupants_file nor yearly_tables is configured")
cases = pd.concat(tables, ignore_index=True)
years = tuple(cfg["case_years"])
selected, flow = field.select_thesis_cohort(cases, years, cfg["min_model_year"])
# clock-coded PDOF needs a wider window to identify mu and sigma (see field.fit_pdof)
wide, _ = field.select_thesis_cohort(
    cases, years, cfg["min_model_year"], pdof_window_deg=field.FRONTAL_PDOF_WINDOW_DEG
)
fits = field.fit_field_parameters(
    selected, pdof_cohort=wide, winsmash_factor=sm.params.winsmash_factor
)
description = f"NASS/CDS {years[0]}-{years[1]} from {root}"
field.write_fitted_parameters(fits, sm.output.fitted, data_description=description)
flow.to_csv(sm.output.flow, index=False)
selected.to_parquet(sm.output.cases, index=False)
with open(sm.output.fits, "w") as handle:
    yaml.safe_dump(plain(fits), handle, sort_keys=False)

field_plots.plot_delta_v_fit(selected, fits, sm.output.fig21)
field_plots.plot_pdof_fit(wide, fits, sm.output.fig22)
field_plots.plot_intrusion_fit(selected, fits, sm.output.fig23, "ip_intrusion", 23)
field_plots.plot_intrusion_fit(selected, fits, sm.output.fig24, "floor_intrusion", 24)
print(flow.to_string(index=False), file=sys.stderr)
