"""Rule `mechanisms_doe_row`: one PDOF row of the phase-5 DOE through the buck and the rib cage
-> that row's peaks (with frontal-only strains, side-structure share and mechanism)."""

import sys

sys.path.insert(0, snakemake.scriptdir)  # this workflow's own package, not an installed copy
sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from stochbuck import mechanisms as mech
from stochbuck import risk
from stochbuck.buck.world import load_buck_config
from stochbuck.config.catalogue import load_parameter_catalogue
from stochbuck.pulse import load_pulse_basis
from stochbuck.ribcage import RibCage

sm = snakemake
pdof = float(sm.params.pdof_deg)
grid = pd.DataFrame({"delta_v_kmh": [float(v) for v in sm.params.delta_v_kmh], "pdof_deg": pdof})
catalogue = load_parameter_catalogue(sm.input.parameters, list(sm.input.fitted))
config = load_buck_config(sm.input.buck)
basis = load_pulse_basis(sm.input.basis)
fit = risk.read_weibull_fit(sm.input.fit)


def progress(row):
    print(
        f"delta-V {row['delta_v_kmh']:g} km/h, PDOF {row['pdof_deg']:g} deg: {row['status']} "
        f"({row['runtime_s']:.2f} s) mechanism {row['mechanism'] or '-'}",
        file=sys.stderr,
    )


peaks, _ = mech.run_doe(
    grid,
    catalogue,
    config,
    basis,
    RibCage.from_config(sm.input.ribcage),
    ages=[mech.MECHANISM_AGE_YEARS],
    fit=fit,
    progress=progress,
)
peaks.to_parquet(sm.output.peaks, index=False)
