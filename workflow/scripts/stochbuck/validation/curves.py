"""Risk curves of a fitted model, and the common curve and coefficient tables.

Risk curves (`risk_curve`): p(delta-V) at a fixed age with every other term held at a
reference value (default: its weighted median in the fitted data), with a 95 % band from the
delta method on the linear predictor, eta +- q * sqrt(x' V x), mapped through the logistic
function (q from the same reference distribution as the p-values).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import special

from .common import (
    AGES_YEARS,
    BAND_CONFIDENCE,
    BAND_REPLICATES,
    COEF_COLUMNS,
    CURVE_COLUMNS,
    DELTA_V_GRID_KMH,
    SOURCE_FIELD,
)
from .survey import FieldFit


def _curve_matrix(fit: FieldFit, delta_v_kmh, age_years: float, other_terms_at) -> np.ndarray:
    grid = np.asarray(delta_v_kmh, dtype=float)
    values = dict(fit.reference_values)
    values.update({k: float(v) for k, v in (other_terms_at or {}).items() if k in fit.terms})
    values["age_years"] = float(age_years)
    cols = [grid if t == "delta_v_kmh" else np.full(grid.shape, values[t]) for t in fit.terms]
    return np.column_stack([np.ones(grid.size), *cols])


def risk_curve(
    fit: FieldFit,
    delta_v_grid_kmh=DELTA_V_GRID_KMH,
    age_years: float = 30.0,
    other_terms_at: Mapping[str, float] | None = None,
    level: float = 0.95,
) -> pd.DataFrame:
    """Risk vs delta-V at `age_years` with a delta-method band -> delta_v_kmh, p, lo, hi.

    Terms other than delta-V and age are held at `other_terms_at` (keys that are not terms of
    the fit are ignored), else at their weighted median in the fitted data.
    """
    X = _curve_matrix(fit, delta_v_grid_kmh, age_years, other_terms_at)
    eta = X @ fit.params.to_numpy()
    se = np.sqrt(np.einsum("ij,jk,ik->i", X, fit.cov.to_numpy(), X))
    q = fit.critical_value(level)
    return pd.DataFrame(
        {
            "delta_v_kmh": np.asarray(delta_v_grid_kmh, dtype=float),
            "p": special.expit(eta),
            "lo": special.expit(eta - q * se),
            "hi": special.expit(eta + q * se),
        }
    )


def curve_root_kmh(delta_v_kmh, p, risk: float = 0.5) -> float:
    """Delta-V where a rising curve first reaches `risk` (interpolated in logit space), else NaN.

    For a logistic curve the logit is linear in delta-V, so this is exact on any grid.
    """
    x = np.asarray(delta_v_kmh, dtype=float)
    logit = special.logit(np.clip(np.asarray(p, dtype=float), 1e-300, 1 - 1e-16))
    target = special.logit(risk)
    above = np.nonzero(logit >= target)[0]
    if above.size == 0 or above[0] == 0:
        return float("nan")
    i = above[0]
    return float(np.interp(target, logit[i - 1 : i + 1], x[i - 1 : i + 1]))


def field_curves(
    fit: FieldFit,
    delta_v_grid_kmh=DELTA_V_GRID_KMH,
    ages_years: Sequence[float] = AGES_YEARS,
    other_terms_at: Mapping[str, float] | None = None,
    source: str = SOURCE_FIELD,
) -> pd.DataFrame:
    """`risk_curve` at every age, in the common curve format (`CURVE_COLUMNS`)."""
    parts = []
    for age in ages_years:
        curve = risk_curve(fit, delta_v_grid_kmh, age, other_terms_at)
        parts.append(curve.assign(age_years=float(age)))
    out = pd.concat(parts, ignore_index=True).assign(
        source=source,
        outcome=fit.outcome,
        outcome_label=fit.outcome_label,
        under_reporting_rate=0.0 if source == SOURCE_FIELD else np.nan,
        band=BAND_CONFIDENCE,
    )
    return out[CURVE_COLUMNS]


def coefficient_table(fit: FieldFit, source: str) -> pd.DataFrame:
    """One fit's coefficients in the common coefficient format (`COEF_COLUMNS`)."""
    return pd.DataFrame(
        {
            "source": source,
            "outcome": fit.outcome,
            "outcome_label": fit.outcome_label,
            "term": fit.params.index,
            "estimate": fit.params.to_numpy(),
            "std_error": fit.std_error.to_numpy(),
            "p_value": fit.p_value.to_numpy(),
            "replicate_sd": np.nan,
            "n_replicates": 1,
        }
    )[COEF_COLUMNS]


def _averaged(
    curves: np.ndarray, params: np.ndarray, grid, ages, fit: FieldFit, source: str, rate: float
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Pointwise mean (and central 95 %) of replicate curves; mean and SD of coefficients."""
    parts = []
    for k, age in enumerate(ages):
        lo, hi = np.quantile(curves[:, k, :], [0.025, 0.975], axis=0)
        parts.append(
            pd.DataFrame(
                {
                    "age_years": float(age),
                    "delta_v_kmh": np.asarray(grid, dtype=float),
                    "p": curves[:, k, :].mean(axis=0),
                    "lo": lo,
                    "hi": hi,
                }
            )
        )
    label = fit.outcome_label
    out = pd.concat(parts, ignore_index=True).assign(
        source=source,
        outcome=fit.outcome,
        outcome_label=label,
        under_reporting_rate=rate,
        band=BAND_REPLICATES,
    )
    coefs = pd.DataFrame(
        {
            "source": source,
            "outcome": fit.outcome,
            "outcome_label": label,
            "term": fit.params.index,
            "estimate": params.mean(axis=0),
            "std_error": np.nan,
            "p_value": np.nan,
            "replicate_sd": params.std(axis=0, ddof=1) if len(params) > 1 else np.nan,
            "n_replicates": len(params),
        }
    )
    return out[CURVE_COLUMNS], coefs[COEF_COLUMNS]
