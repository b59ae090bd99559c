"""Rule `pulse_analysis`: pulse library -> SVD basis, Table 8 regressions, Figures 9, 26, 27."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import numpy as np
import pandas as pd
import yaml

from stochbuck import pulse
from stochbuck.pulse import crash_model
from stochbuck.pulse import plots as pulse_plots

sm = snakemake
n_cases, seed = sm.params.library_cases, sm.params.library_seed
records = crash_model.pulse_library(n_cases, seed)
source = (
    f"stochbuck.pulse.crash_model.pulse_library(n_cases={n_cases}, seed={seed}); "
    f"{pulse.DEFAULT_N_POINTS} points, unit-norm eigenvectors, signs by shape effect "
    "(pulse.orient_by_shape); see pulse_basis_lumped_mass.md"
)
basis, eigenvalues, table = pulse.basis_from_records(
    records, n_eigvecs=sm.params.n_eigvecs, source=source
)
pulse.save_pulse_basis(basis, sm.output.basis)

kept = table[table["kept"]]
library = pulse.ev_regressions(eigenvalues, kept["delta_v_kmh"], n_evs=3)
with open(sm.input.parameters) as handle:
    published = pulse.ev_regressions_from_parameters(yaml.safe_load(handle)["parameters"])
regressions = pd.concat(
    [library.assign(source="lumped-mass library"), published.assign(source="published Table 8")]
)
regressions.to_csv(sm.output.regressions, index=False)

shapes = list(kept["shape"])
pulse.reconstruction_error(basis, shapes).to_csv(sm.output.reconstruction, index=False)
table.drop(columns=["shape"]).to_csv(sm.output.records, index=False)

pulse_plots.plot_eigenvectors(basis, 3, sm.output.fig26)
pulse_plots.plot_shape_vs_delta_v(
    basis, {"published Table 8": published, "library regressions": library}, path=sm.output.fig27
)
# the kept pulse closest to the median delta-V, as the example of Figure 9
example = int(np.argmin(np.abs(kept["delta_v_kmh"].to_numpy() - kept["delta_v_kmh"].median())))
pulse_plots.plot_reconstruction(basis, shapes[example], path=sm.output.fig09)
print(table["completeness"].value_counts().to_string(), file=sys.stderr)
print(f"kept {len(kept)} of {len(table)} records", file=sys.stderr)
