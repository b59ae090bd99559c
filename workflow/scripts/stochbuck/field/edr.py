"""EDR-matched regressions: WinSMASH vs EDR delta-V (thesis Table 6) and NASS PDOF vs the EDR
pulse angle (thesis Figure 25)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import statsmodels.api as sm

EDR_COLUMNS = (
    "edr_dvx_kmh",
    "winsmash_dvx_kmh",
    "small_overlap",
    "winsmash_2008",
    "examiner_comment",
)
EDR_TERMS = (
    "edr_dvx",
    "edr_dvx_x_small_overlap",
    "edr_dvx_x_winsmash_2008",
    "edr_dvx_x_examiner_comment",
)


def _require(table: pd.DataFrame, columns, source: str) -> dict[str, np.ndarray]:
    out = {}
    for col in columns:
        if col not in table.columns:
            raise ValueError(f"{source}: column {col!r} is missing")
        values = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        if np.any(~np.isfinite(values)):
            raise ValueError(f"{source}: column {col!r}: missing or non-numeric values")
        out[col] = values
    return out


def fit_winsmash_vs_edr(table: pd.DataFrame, source: str = "EDR table") -> dict:
    """Thesis Table 6: no-intercept OLS of WinSMASH dVx on EDR dVx and its interactions.

    WinSMASH dVx = b1 EDRdVx + b2 EDRdVx*SO + b3 EDRdVx*Ver + b4 EDRdVx*Com, with SO small
    overlap (0/1), Ver WinSMASH 2008+ (0/1), Com examiner comment (-1/0/+1).
    """
    c = _require(table, EDR_COLUMNS, source)
    for col, allowed in (
        ("small_overlap", (0, 1)),
        ("winsmash_2008", (0, 1)),
        ("examiner_comment", (-1, 0, 1)),
    ):
        if not np.isin(c[col], allowed).all():
            raise ValueError(f"{source}: column {col!r}: values must be in {allowed}")
    edr = c["edr_dvx_kmh"]
    design = np.column_stack(
        [edr, edr * c["small_overlap"], edr * c["winsmash_2008"], edr * c["examiner_comment"]]
    )
    res = sm.OLS(c["winsmash_dvx_kmh"], design).fit()
    return {
        "coefficients": dict(zip(EDR_TERMS, map(float, res.params))),
        "standard_errors": dict(zip(EDR_TERMS, map(float, res.bse))),
        "residual_sd_kmh": float(np.sqrt(res.scale)),
        "r_squared_uncentred": float(res.rsquared),
        "n": int(edr.size),
    }


def fit_pdof_vs_pulse_angle(table: pd.DataFrame, source: str = "EDR table") -> dict:
    """Thesis Figure 25: slope of NASS PDOF on the EDR pulse angle, through the origin."""
    c = _require(table, ("edr_pulse_angle_deg", "pdof_deg"), source)
    res = sm.OLS(c["pdof_deg"], c["edr_pulse_angle_deg"][:, None]).fit()
    return {
        "slope": float(res.params[0]),
        "slope_se": float(res.bse[0]),
        "residual_sd_deg": float(np.sqrt(res.scale)),
        "n": int(c["pdof_deg"].size),
    }
