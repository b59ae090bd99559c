"""The simulation side of the validation: simulated risk curves on true and on WinSMASH
delta-V (thesis Figures 33 and 39).

`simulation_frame` stacks the risks at the configured ages (30, 70) of every ok sample, so the
fitted age coefficient is comparable with the field's. `winsmash_curves` adds the WinSMASH
error to the true delta-V: factor * dV + N(0, sd) with the factor and sd of the config
(`validation.winsmash_factor`, `validation.winsmash_sd_kmh`; 0.81 and 8.6 km/h, Funk et al.
2008), one draw per sample shared by its ages, clipped below at 1 km/h (NASS codes delta-V in
whole km/h; the clip touches only the lowest crashes, whose risk is near 0). The model is the
field model fitted as a fractional response: binomial GLM with the simulated probability as
the response (quasi-likelihood, Papke & Wooldridge 1996), which uses the probabilities directly
instead of adding Bernoulli noise; SEs are a sandwich clustered by sample (both ages of a
sample are the same crash). 100 replicates with fresh error; curves averaged pointwise.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import special

from .common import (
    AGES_YEARS,
    DEFAULT_TERMS,
    DELTA_V_GRID_KMH,
    N_REPLICATES,
    SOURCE_SIM_TRUE,
    SOURCE_SIM_WINSMASH,
    _as_float,
    _level,
    _require,
)
from .curves import _averaged, _curve_matrix, coefficient_table, field_curves
from .survey import FieldFit, _fit_frame, _logit_params

WINSMASH_FLOOR_KMH = 1.0  # smallest delta-V NASS can code (whole km/h)


def simulation_frame(
    risk_df: pd.DataFrame,
    samples: pd.DataFrame,
    ages_years: Sequence[float] = AGES_YEARS,
    terms: Sequence[str] = DEFAULT_TERMS,
) -> pd.DataFrame:
    """Ok risk rows at the configured ages joined to the design -> sample, terms, p_ais2/3."""
    _require(risk_df, ["sample", "age_years", "status", "p_ais2", "p_ais3"], "risk table")
    other = [t for t in terms if t != "age_years"]
    _require(samples, ["sample", *other], "design table")
    rows = risk_df["status"].eq("ok") & risk_df["age_years"].isin([float(a) for a in ages_years])
    if "age_source" in risk_df.columns:
        rows &= risk_df["age_source"].eq("configured")
    picked = risk_df.loc[rows, ["sample", "age_years", "p_ais2", "p_ais3"]]
    missing_ages = set(map(float, ages_years)) - set(picked["age_years"].astype(float))
    if missing_ages:
        raise ValueError(f"risk table: no ok configured rows at age_years {sorted(missing_ages)}")
    if samples["sample"].duplicated().any():
        raise ValueError("design table: column 'sample' has duplicates")
    frame = picked.merge(samples[["sample", *other]], on="sample", how="left", validate="m:1")
    for column in [*other, "p_ais2", "p_ais3"]:
        values = _as_float(frame, column, "simulation frame")
        if np.any(np.isnan(values)):
            raise ValueError(f"simulation frame: column {column!r} has missing values")
        frame[column] = values
    for column in ("p_ais2", "p_ais3"):
        if frame[column].lt(0).any() or frame[column].gt(1).any():
            raise ValueError(f"risk table: column {column!r} outside [0, 1]")
    return frame.sort_values(["age_years", "sample"], kind="stable").reset_index(drop=True)


def add_winsmash_error(
    delta_v_true_kmh,
    rng: np.random.Generator,
    factor: float,
    sd_kmh: float,
    floor_kmh: float = WINSMASH_FLOOR_KMH,
) -> np.ndarray:
    """WinSMASH-like delta-V: factor * true + N(0, sd_kmh), clipped below at floor_kmh.

    factor and sd_kmh are the config's `validation.winsmash_factor` / `winsmash_sd_kmh`.
    """
    dv = np.asarray(delta_v_true_kmh, dtype=float)
    return np.maximum(factor * dv + rng.normal(0.0, sd_kmh, dv.shape), floor_kmh)


def fit_simulated_risk(
    frame: pd.DataFrame, outcome: str, terms: Sequence[str] = DEFAULT_TERMS
) -> FieldFit:
    """The field model fitted to simulated probabilities (fractional logit, cluster = sample)."""
    level = _level(outcome)
    _require(frame, ["sample", f"p_{outcome}", *terms], "simulation frame")
    model = pd.DataFrame({"y": _as_float(frame, f"p_{outcome}", "simulation frame")})
    model["weight"] = 1.0
    model["psu"] = frame["sample"].to_numpy()
    model["stratum"] = 0
    for term in terms:
        model[term] = _as_float(frame, term, "simulation frame")
    label = f"simulated rib AIS{level}+"
    se_type = "quasi-likelihood sandwich clustered by sample"
    return _fit_frame(model, outcome, label, list(terms), 0, se_type)


def winsmash_curves(
    frame: pd.DataFrame,
    outcome: str,
    terms: Sequence[str] = DEFAULT_TERMS,
    n_replicates: int = N_REPLICATES,
    seed: int = 0,
    delta_v_grid_kmh=DELTA_V_GRID_KMH,
    ages_years: Sequence[float] = AGES_YEARS,
    other_terms_at: Mapping[str, float] | None = None,
    *,
    factor: float,
    sd_kmh: float,
    floor_kmh: float = WINSMASH_FLOOR_KMH,
) -> tuple[pd.DataFrame, pd.DataFrame, FieldFit]:
    """Simulation curves on true and on WinSMASH delta-V (thesis Figures 33 and 39).

    -> (curves of both sources, coefficients of both, the true-delta-V fit). Replicate r draws
    its error from SeedSequence(seed).spawn()[r], one draw per sample, so AIS2+ and AIS3+ see
    the same WinSMASH estimates. factor and sd_kmh: the WinSMASH error model
    (`add_winsmash_error`), from the config.
    """
    if n_replicates < 1:
        raise ValueError("n_replicates: must be >= 1")
    if "delta_v_kmh" not in terms:
        raise ValueError("terms: the WinSMASH comparison needs 'delta_v_kmh'")
    true_fit = fit_simulated_risk(frame, outcome, terms)
    curves = [field_curves(true_fit, delta_v_grid_kmh, ages_years, other_terms_at, SOURCE_SIM_TRUE)]
    coefs = [coefficient_table(true_fit, SOURCE_SIM_TRUE)]
    samples, sample_index = np.unique(frame["sample"].to_numpy(), return_inverse=True)
    dv_true = true_fit.data["delta_v_kmh"].to_numpy()
    X = true_fit.design_matrix(true_fit.data)
    dv_col = 1 + list(terms).index("delta_v_kmh")
    y = true_fit.data["y"].to_numpy()
    X_curves = [_curve_matrix(true_fit, delta_v_grid_kmh, a, other_terms_at) for a in ages_years]
    params = np.empty((n_replicates, X.shape[1]))
    reps = np.empty((n_replicates, len(ages_years), X_curves[0].shape[0]))
    dv_per_sample = np.empty(samples.size)
    dv_per_sample[sample_index] = dv_true  # a sample's rows (its ages) share one crash
    for r, child in enumerate(np.random.SeedSequence(seed).spawn(n_replicates)):
        rng = np.random.default_rng(child)
        winsmash = add_winsmash_error(dv_per_sample, rng, factor, sd_kmh, floor_kmh)
        X[:, dv_col] = winsmash[sample_index]
        params[r] = _logit_params(y, X, np.ones(y.size))
        reps[r] = special.expit(np.stack([Xc @ params[r] for Xc in X_curves]))
    c, k = _averaged(
        reps, params, delta_v_grid_kmh, ages_years, true_fit, SOURCE_SIM_WINSMASH, np.nan
    )
    return (
        pd.concat([*curves, c], ignore_index=True),
        pd.concat([*coefs, k], ignore_index=True),
        true_fit,
    )
