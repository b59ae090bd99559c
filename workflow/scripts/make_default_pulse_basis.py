"""Regenerate resources/pulse_basis_lumped_mass.csv from the lumped-mass pulse library.

Deterministic: the library seed and size are fixed below. Usage (from the repo root):

    PYTHONPATH=workflow/scripts python workflow/scripts/make_default_pulse_basis.py

Prints the EV statistics and Table 8 regressions the library gives, which
resources/pulse_basis_lumped_mass.md quotes.
"""

from __future__ import annotations

import sys
from pathlib import Path

from stochbuck import crash_model, pulse

LIBRARY_SEED = 2015
# Same number of EDR cases as the thesis before selection (805 -> 649 kept).
LIBRARY_SIZE = 805
N_EIGVECS = 10
OUTPUT = Path(__file__).resolve().parents[2] / "resources" / "pulse_basis_lumped_mass.csv"


def main(output: Path = OUTPUT) -> None:
    records = crash_model.pulse_library(LIBRARY_SIZE, LIBRARY_SEED)
    source = (
        f"stochbuck.crash_model.pulse_library(n_cases={LIBRARY_SIZE}, seed={LIBRARY_SEED}); "
        f"{pulse.DEFAULT_N_POINTS} points, unit-norm eigenvectors, signs by shape effect "
        "(pulse.orient_by_shape); see pulse_basis_lumped_mass.md"
    )
    basis, eigenvalues, table = pulse.basis_from_records(
        records, n_eigvecs=N_EIGVECS, source=source
    )
    pulse.save_pulse_basis(basis, output)
    kept = table[table["kept"]]
    print(f"wrote {output}")
    print(table["completeness"].value_counts().to_string())
    print(f"kept {len(kept)} of {len(table)} records")
    print(kept[["delta_v_kmh", "duration_ms"]].describe().to_string())
    print(pulse.ev_regressions(eigenvalues, kept["delta_v_kmh"], n_evs=5).to_string())
    shapes = [s for s in kept["shape"]]
    print(pulse.reconstruction_error(basis, shapes).to_string())


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else OUTPUT)
