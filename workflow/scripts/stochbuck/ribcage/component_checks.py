"""Every component check of the rib cage against its PMHS data, as one table.

    python -m stochbuck.ribcage.component_checks [config/ribcage.yaml]

prints (and `component_checks(cage)` returns) one row per check: the model's value, the PMHS
range and where it comes from. docs/ribcage.md and docs/calibration.md quote this table; the
tests assert the same definitions one by one (tests/ribcage/test_ribcage.py).
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from .. import risk
from . import calibration as cal
from . import whole_rib
from .cage import RibCage

# (check, unit, PMHS low, PMHS high, source)
TARGETS = {
    "belt_50pct_risk_age30": ("% of depth", 35.0, 35.0, "Kent et al. 2003 (calibration)"),
    "belt_50pct_risk_age70": ("% of depth", 13.0, 13.0, "Kent et al. 2003"),
    "cavanaugh_hub": ("N/mm", 6.0, 10.0, "Cavanaugh et al. 1988, 25 mm of stroke"),
    "static_belt_1kN": ("N/mm", 30.0, 70.0, "Kent et al. 2004 table-top range"),
    "belt_ramp_0.8mps": ("N/mm", 30.0, 70.0, "Kent et al. 2004; male PMHS mean 56.3"),
    "hub_ramp_0.8mps": ("N/mm", 17.0, 44.0, "Kent et al. 2004 hub"),
    "belt_strain_21pct": ("%", 1.1, 2.5, "Duma et al. 2005 rib gauges at fracture"),
    "belt_strain_35pct": ("%", 1.1, 2.5, "Duma et al. 2005 rib gauges at fracture"),
    "kroell_6.7mps_force": ("kN", 3.0, 6.0, "Kroell 1971/1974 corridor"),
    "kroell_6.7mps_stroke": ("mm", 50.0, 80.0, "Kroell 1971/1974 corridor"),
    "kroell_4.9mps_force": ("kN", 3.0, 6.0, "Kroell 1971/1974 corridor"),
    "kroell_4.9mps_stroke": ("mm", 50.0, 80.0, "Kroell 1971/1974 corridor"),
    "haffner_force": ("kN", 1.53, 3.05, "Haffner et al. 1996, mean +- 2 SD"),
    "haffner_stroke": ("mm", 23.0, 95.0, "Haffner et al. 1996, mean +- 2 SD"),
    "viano_force_at_70mm": ("kN", 1.5, 3.2, "Viano et al. 1989 corridor"),
    "viano_peak_force": ("kN", 1.6, 2.8, "Viano et al. 1989 force curves"),
    "kindig_fracture_probability": ("-", 0.5, 0.5, "Kindig 2009 isolated ribs 2-10 (mean)"),
}


def _model_values(cage: RibCage) -> dict:
    fit = risk.fit_weibull()
    out = {f"belt_50pct_risk_age{a}": cal.deflection_at_risk(cage, a, fit=fit) for a in (30, 70)}
    out["cavanaugh_hub"] = cal.hub_indentation(cage, 0.025).stroke_stiffness_n_per_mm
    out["static_belt_1kN"] = cal.belt_loading(cage, 1000.0).stiffness_n_per_mm
    out["belt_ramp_0.8mps"] = cal.belt_ramp(cage, 0.8, hold_s=0.0).secant_n_per_mm
    out["hub_ramp_0.8mps"] = cal.hub_ramp_secant_n_per_mm(cage, 0.8)
    for pct in (21, 35):
        out[f"belt_strain_{pct}pct"] = 100.0 * cal.belt_at_deflection(cage, pct).rib_strain.max()
    for v in (6.7, 4.9):
        r = cal.pendulum_impact(cage, 23.0, v)
        out[f"kroell_{v}mps_force"], out[f"kroell_{v}mps_stroke"] = (
            r.peak_force_n / 1e3,
            r.peak_stroke_mm,
        )
    r = cal.haffner_impact(cage)
    out["haffner_force"], out["haffner_stroke"] = r.peak_force_n / 1e3, r.peak_stroke_mm
    r = cal.viano_impact(cage)
    out["viano_force_at_70mm"] = r.force_n[int(np.argmax(r.stroke_mm >= 70.0))] / 1e3
    out["viano_peak_force"] = r.peak_force_n / 1e3
    yielding = whole_rib.kindig_2009_check(cage)["plastic_p_fracture"]  # the model's cortex
    out["kindig_fracture_probability"] = float(yielding.mean())
    return out


def component_checks(cage: RibCage) -> pd.DataFrame:
    """One row per check: model value, PMHS low / high, unit, source, and whether it lies inside."""
    rows = []
    for name, value in _model_values(cage).items():
        if name not in TARGETS:
            raise KeyError(f"component check {name!r} has no PMHS target in TARGETS")
        unit, low, high, source = TARGETS[name]
        inside = bool(low - 1e-9 <= value <= high + 1e-9) if low < high else None
        rows.append((name, round(float(value), 3), low, high, unit, inside, source))
    cols = ["check", "model", "pmhs_low", "pmhs_high", "unit", "inside", "source"]
    return pd.DataFrame(rows, columns=cols)


if __name__ == "__main__":
    table = component_checks(RibCage.from_config(sys.argv[1] if len(sys.argv) > 1 else None))
    print(table.to_string(index=False))
