"""Population-based validation (thesis Phase 4): field vs simulated rib-fracture risk curves.

Field reference (`fit_field_risk`, `select_terms`)
    Weighted (survey) logistic regression of the outcome on delta-V, PDOF, IP and floor
    intrusion and age. The outcome is rib AIS2+/AIS3+ (`rib_ais_max >= 2/3`) when the field
    table carries rib codes, otherwise MAIS2+/MAIS3+; every label says which.

    Point estimate: the weighted (pseudo-) maximum-likelihood estimate, i.e. the root of
    sum_i w_i x_i (y_i - p_i) = 0 with w_i = RATWGT, computed by statsmodels GLM Binomial with
    var_weights = w / mean(w). These are the same estimating equations that R's
    survey::svyglm solves (svyglm also rescales the weights to mean 1), so the coefficients are
    identical to svyglm's; an integer weight acts exactly like replicating the row.

    Standard errors: the design-based linearisation (sandwich) estimator
    V = A^-1 B A^-1, A = sum_i w_i p_i (1 - p_i) x_i x_i', B = sum_h n_h / (n_h - 1)
    sum_j (z_hj - zbar_h)(z_hj - zbar_h)', where z_hj is the sum of the scores
    w_i x_i (y_i - p_i) over PSU j of stratum h and n_h the number of PSUs in stratum h (PSUs
    nested in strata). This is what svyglm computes for
    svydesign(ids = ~psu, strata = ~stratum, weights = ~weight, nest = TRUE) without an fpc
    (svy.varcoef -> svyrecvar), and p-values use a t reference with svyglm's design degrees
    of freedom: (#PSUs - #strata) + 1 - #coefficients (`summary.svyglm`). What differs:
    no finite-population correction (NASS PSUs are treated as drawn with replacement, which
    is also svyglm's behaviour when no fpc is given); a stratum with a single PSU is centred
    on the mean over all PSUs with factor 1 (svyglm's `survey.lonely.psu = "adjust"`; its
    default "fail" stops instead); no post-stratification or calibration. Without strata
    (the 2000-2014 extract has none) B is the PSU-cluster sandwich with the G/(G-1) factor
    only; statsmodels' `cov_type="cluster"` differs from it by one more factor
    (N-1)/(N-K), which is why this module computes the sandwich itself. The model-based
    ("naive") covariance with weights rescaled to mean 1 is kept for comparison (it is
    svyglm's `naive.cov`).

    Term selection (`select_terms`): backward elimination as in the thesis. Start from every
    candidate term with data (all-NA or constant columns are set aside and logged); refit,
    drop the non-forced term with the largest design-based p-value while that p-value is
    >= alpha (0.05); delta-V is always kept. All steps use the same complete-case rows, so
    the p-values are comparable between steps.

Risk curves (`risk_curve`): p(delta-V) at a fixed age with every other term held at a
reference value (default: its weighted median in the fitted data), with a 95 % band from the
delta method on the linear predictor, eta +- q * sqrt(x' V x), mapped through the logistic
function (q from the same reference distribution as the p-values).

Under-reporting (`recode_under_reporting`, `under_reported_curves`): if a fraction `rate` of
true injuries is missed, the observed injured weight is (1 - rate) of the true one, so
injured weight observed * rate / (1 - rate) is added by recoding non-injured cases. Cases are
drawn one after another without replacement with probability proportional to their fitted
risk (Efraimidis-Spirakis keys log(u) / p), and each drawn case contributes its whole weight,
so in expectation the added weight of a case is proportional to (its weight) x (its risk),
the number of missed injuries it stands for. The last case needed is split into an injured
and a non-injured row so that the weighted total is reached exactly. Each replicate refits the
model (same terms) and the curves are averaged pointwise.

Simulation side (`simulation_frame`, `winsmash_curves`): the risks at the configured ages
(30, 70) of every ok sample, stacked, so the fitted age coefficient is comparable with the
field's. WinSMASH error on the true delta-V: 0.81 * dV + N(0, 8.6 km/h) (Funk et al. 2008),
one draw per sample shared by its ages, clipped below at 1 km/h (NASS codes delta-V in whole
km/h; the clip touches only the lowest crashes, whose risk is near 0). The model is the field
model fitted as a fractional response: binomial GLM with the simulated probability as the
response (quasi-likelihood, Papke & Wooldridge 1996), which uses the probabilities directly
instead of adding Bernoulli noise; SEs are a sandwich clustered by sample (both ages of a
sample are the same crash). 100 replicates with fresh error; curves averaged pointwise.

Full regression (`full_regression`, thesis Table 16 and Figure 40): fractional logistic
regression of the AIS3+ probability on every sampled parameter, robust (HC0) SEs; practical
significance = |estimate| x (97.5 % - 2.5 % quantile of the parameter's sampled values),
normalised to the largest.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import special, stats
from statsmodels.tools.sm_exceptions import (
    ConvergenceWarning,
    PerfectSeparationError,
    PerfectSeparationWarning,
)

OUTCOMES = {"ais2": 2, "ais3": 3}
FIELD_TERMS = ("delta_v_kmh", "pdof_deg", "ip_intrusion_mm", "floor_intrusion_mm", "age_years")
FORCED_TERMS = ("delta_v_kmh",)
# The thesis' final field model (only delta-V and age were significant): used on the
# simulation side when no field fit chose the terms.
DEFAULT_TERMS = ("delta_v_kmh", "age_years")
ALPHA = 0.05
AGES_YEARS = (30.0, 70.0)
UNDER_REPORTING_RATES = (0.5, 0.7)
N_REPLICATES = 100
DELTA_V_GRID_KMH = np.arange(0.0, 120.5, 0.5)

WINSMASH_FACTOR = 0.81  # Funk et al. 2008: NASS delta-V about 19 % below EDR
WINSMASH_SD_KMH = 8.6  # Funk et al. 2008: scatter of NASS vs EDR delta-V
WINSMASH_FLOOR_KMH = 1.0  # smallest delta-V NASS can code (whole km/h)
COLLINEARITY_TOL = 1e-8  # residual variance share below which a column counts as collinear

SOURCE_FIELD = "field"
SOURCE_SIM_WINSMASH = "simulation, WinSMASH delta-V"
SOURCE_SIM_TRUE = "simulation, true delta-V"
BAND_CONFIDENCE = "95 % confidence (delta method)"
BAND_REPLICATES = "central 95 % of replicates"
CURVE_COLUMNS = [
    "source",
    "outcome",
    "outcome_label",
    "under_reporting_rate",
    "age_years",
    "delta_v_kmh",
    "p",
    "lo",
    "hi",
    "band",
]
COEF_COLUMNS = [
    "source",
    "outcome",
    "outcome_label",
    "term",
    "estimate",
    "std_error",
    "p_value",
    "replicate_sd",
    "n_replicates",
]
REGRESSION_COLUMNS = ["term", "estimate", "std_error", "p_value", "practical_significance"]


def under_reported_source(rate: float) -> str:
    """Curve source name of the field fit after recoding `rate` under-reporting."""
    return f"field, {100 * rate:g} % under-reported"


# ---- input checks -------------------------------------------------------------------------------


def _level(outcome: str) -> int:
    if outcome not in OUTCOMES:
        raise ValueError(f"outcome: {outcome!r} is not one of {sorted(OUTCOMES)}")
    return OUTCOMES[outcome]


def _require(frame: pd.DataFrame, columns: Sequence[str], what: str) -> None:
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise ValueError(f"{what}: column(s) {missing} missing")


def _as_float(frame: pd.DataFrame, column: str, what: str) -> np.ndarray:
    """Column as float with NA -> NaN; a non-numeric value is an error naming the column."""
    try:
        values = pd.to_numeric(frame[column], errors="raise")
    except (ValueError, TypeError) as err:
        raise ValueError(f"{what}: column {column!r} is not numeric ({err})") from None
    return values.astype("Float64").to_numpy(dtype=float, na_value=np.nan)


# ---- the outcome --------------------------------------------------------------------------------


def field_outcome(
    cases: pd.DataFrame, outcome: str, source: str = "auto"
) -> tuple[np.ndarray, str]:
    """0/1 outcome per case (NaN where unknown) and its label.

    source "rib": rib_ais_max >= level; "mais": mais >= level; "auto": rib when the table has
    a rib_ais_max column with at least one value, else MAIS.
    """
    level = _level(outcome)
    if source == "auto":
        has_rib = "rib_ais_max" in cases.columns and cases["rib_ais_max"].notna().any()
        source = "rib" if has_rib else "mais"
    if source not in ("rib", "mais"):
        raise ValueError(f"outcome source: {source!r} is not 'auto', 'rib' or 'mais'")
    column = "rib_ais_max" if source == "rib" else "mais"
    _require(cases, [column], "field table")
    severity = _as_float(cases, column, "field table")
    y = np.where(np.isnan(severity), np.nan, (severity >= level).astype(float))
    label = f"rib AIS{level}+" if source == "rib" else f"MAIS{level}+"
    return y, label


# ---- the estimator ------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class FieldFit:
    """A fitted logistic risk model of the field form (the simulation side fits the same)."""

    outcome: str
    outcome_label: str
    terms: tuple[str, ...]
    params: pd.Series
    cov: pd.DataFrame  # design-based (sandwich) covariance
    cov_naive: pd.DataFrame  # model-based, weights rescaled to mean 1
    df_resid: float | None  # t reference degrees of freedom; None = normal
    se_type: str
    n_cases: int
    n_dropped: int
    n_psu: int
    n_strata: int
    weighted_n: float
    reference_values: dict[str, float]
    data: pd.DataFrame = field(repr=False)  # model frame: y, weight, psu, stratum, terms

    @property
    def std_error(self) -> pd.Series:
        return pd.Series(np.sqrt(np.diag(self.cov)), index=self.params.index)

    @property
    def std_error_naive(self) -> pd.Series:
        return pd.Series(np.sqrt(np.diag(self.cov_naive)), index=self.params.index)

    @property
    def p_value(self) -> pd.Series:
        z = np.abs(self.params / self.std_error)
        tail = stats.norm.sf(z) if self.df_resid is None else stats.t.sf(z, self.df_resid)
        return pd.Series(2 * tail, index=self.params.index)

    def critical_value(self, level: float = 0.95) -> float:
        q = 0.5 + level / 2
        return float(stats.norm.ppf(q) if self.df_resid is None else stats.t.ppf(q, self.df_resid))

    def design_matrix(self, frame: pd.DataFrame) -> np.ndarray:
        _require(frame, self.terms, "design matrix")
        cols = [_as_float(frame, t, "design matrix") for t in self.terms]
        return np.column_stack([np.ones(len(frame)), *cols])

    def predict(self, frame: pd.DataFrame) -> np.ndarray:
        return special.expit(self.design_matrix(frame) @ self.params.to_numpy())

    def summary_table(self) -> pd.DataFrame:
        return pd.DataFrame(
            {
                "term": self.params.index,
                "estimate": self.params.to_numpy(),
                "std_error": self.std_error.to_numpy(),
                "std_error_naive": self.std_error_naive.to_numpy(),
                "p_value": self.p_value.to_numpy(),
            }
        )


def _glm_logit(y: np.ndarray, X: np.ndarray, w: np.ndarray, **fit_kwargs):
    """Weighted (quasi-) ML logistic GLM; y may be 0/1 or a probability.

    statsmodels flags "perfect separation" whenever a fitted probability is within 1e-10 of 0
    or 1; for a fractional (probability) response that is expected, not a failure, so the
    warning is silenced there and kept for 0/1 data.
    """
    model = sm.GLM(y, X, family=sm.families.Binomial(), var_weights=w / w.mean())
    fractional = bool(np.any((y > 0) & (y < 1)))
    with warnings.catch_warnings():
        if fractional:
            warnings.simplefilter("ignore", category=PerfectSeparationWarning)
        return model.fit(**fit_kwargs)


def _logit_params(y: np.ndarray, X: np.ndarray, w: np.ndarray) -> np.ndarray:
    return np.asarray(_glm_logit(y, X, w).params)


def survey_covariance(
    X: np.ndarray, y: np.ndarray, p: np.ndarray, weights: np.ndarray, psu, stratum=None
) -> tuple[np.ndarray, int, int]:
    """Design-based covariance of logistic coefficients (module docstring) -> (V, #PSU, #strata).

    PSUs are nested in strata: the same PSU label in two strata counts as two PSUs.
    """
    w = np.asarray(weights, dtype=float) / np.mean(weights)
    bread = np.linalg.inv((X * (w * p * (1 - p))[:, None]).T @ X)
    scores = X * (w * (y - p))[:, None]
    stratum = np.zeros(len(y), dtype=int) if stratum is None else np.asarray(stratum)
    keys = pd.MultiIndex.from_arrays([pd.Index(stratum), pd.Index(np.asarray(psu))])
    psu_code, psu_keys = pd.factorize(keys)
    totals = np.zeros((len(psu_keys), X.shape[1]))
    np.add.at(totals, psu_code, scores)
    psu_stratum = pd.factorize(psu_keys.get_level_values(0))[0]
    grand_mean = totals.mean(axis=0)
    meat = np.zeros((X.shape[1], X.shape[1]))
    for h in np.unique(psu_stratum):
        z = totals[psu_stratum == h]
        if len(z) > 1:
            d = z - z.mean(axis=0)
            meat += len(z) / (len(z) - 1) * d.T @ d
        else:  # lonely PSU: survey.lonely.psu = "adjust"
            d = z - grand_mean
            meat += d.T @ d
    return bread @ meat @ bread, len(psu_keys), int(psu_stratum.max()) + 1


def _model_frame(
    cases: pd.DataFrame,
    outcome: str,
    terms: Sequence[str],
    outcome_source: str,
    weight_col: str,
    psu_col: str,
    stratum_col: str,
) -> tuple[pd.DataFrame, str, int]:
    """Complete-case frame (y, weight, psu, stratum, terms), outcome label, rows dropped."""
    _require(cases, [weight_col, psu_col, *terms], "field table")
    y, label = field_outcome(cases, outcome, outcome_source)
    frame = pd.DataFrame({"y": y})
    weight = _as_float(cases, weight_col, "field table")
    if np.any(~np.isfinite(weight)) or np.any(weight < 0):
        raise ValueError(f"field table: column {weight_col!r} must be finite and >= 0")
    frame["weight"] = weight
    psu = cases[psu_col].to_numpy()
    if pd.isna(psu).any():
        raise ValueError(f"field table: column {psu_col!r} has missing PSUs")
    frame["psu"] = psu
    frame["stratum"] = 0
    if stratum_col in cases.columns and cases[stratum_col].notna().any():
        if cases[stratum_col].isna().any():
            raise ValueError(f"field table: column {stratum_col!r} is missing for some cases")
        frame["stratum"] = cases[stratum_col].to_numpy()
    for term in terms:
        frame[term] = _as_float(cases, term, "field table")
    keep = frame[["y", *terms]].notna().all(axis=1).to_numpy()
    frame = frame[keep].reset_index(drop=True)
    if frame.empty or frame["weight"].sum() <= 0:
        raise ValueError(f"field table: no cases with {label}, weight and {list(terms)}")
    return frame, label, int((~keep).sum())


def _weighted_median(x: np.ndarray, w: np.ndarray) -> float:
    order = np.argsort(x)
    cum = np.cumsum(w[order])
    return float(x[order][np.searchsorted(cum, 0.5 * cum[-1])])


def _fit_frame(frame: pd.DataFrame, outcome: str, label: str, terms, n_dropped: int, se_type):
    """Fit on a prepared model frame (weights, PSUs and strata in the frame)."""
    for term in terms:
        if np.ptp(frame[term].to_numpy()) == 0:
            raise ValueError(f"term {term!r}: constant in the fitted cases, cannot be estimated")
    names = ["Intercept", *terms]
    X = np.column_stack([np.ones(len(frame)), *(frame[t].to_numpy() for t in terms)])
    y = frame["y"].to_numpy(dtype=float)
    w = frame["weight"].to_numpy(dtype=float)
    res = _glm_logit(y, X, w)
    params = np.asarray(res.params)
    p = special.expit(X @ params)
    cov, n_psu, n_strata = survey_covariance(X, y, p, w, frame["psu"], frame["stratum"])
    df = n_psu - n_strata + 1 - len(names)
    positive = w > 0
    return FieldFit(
        outcome=outcome,
        outcome_label=label,
        terms=tuple(terms),
        params=pd.Series(params, index=names),
        cov=pd.DataFrame(cov, index=names, columns=names),
        cov_naive=pd.DataFrame(np.asarray(res.cov_params()), index=names, columns=names),
        df_resid=float(df) if df > 0 else None,
        se_type=se_type if df > 0 else se_type + "; design df <= 0: normal reference",
        n_cases=int(len(frame)),
        n_dropped=n_dropped,
        n_psu=n_psu,
        n_strata=n_strata,
        weighted_n=float(w.sum()),
        reference_values={
            t: _weighted_median(frame[t].to_numpy()[positive], w[positive]) for t in terms
        },
        data=frame,
    )


def fit_field_risk(
    cases: pd.DataFrame,
    outcome: str,
    terms: Sequence[str] = FIELD_TERMS,
    *,
    outcome_source: str = "auto",
    weight_col: str = "weight",
    psu_col: str = "psu",
    stratum_col: str = "stratum",
) -> FieldFit:
    """Survey-weighted logistic regression of the field outcome on `terms` (module docstring).

    Cases with an unknown outcome or term value are dropped (`n_dropped`).
    """
    if "delta_v_kmh" not in terms:
        raise ValueError("terms: the field model needs 'delta_v_kmh'")
    frame, label, n_dropped = _model_frame(
        cases, outcome, terms, outcome_source, weight_col, psu_col, stratum_col
    )
    se_type = "survey linearisation (PSU" + (", strata)" if frame["stratum"].nunique() > 1 else ")")
    return _fit_frame(frame, outcome, label, list(terms), n_dropped, se_type)


def select_terms(
    cases: pd.DataFrame,
    outcome: str,
    candidates: Sequence[str] = FIELD_TERMS,
    forced: Sequence[str] = FORCED_TERMS,
    alpha: float = ALPHA,
    **fit_kwargs,
) -> tuple[FieldFit, pd.DataFrame]:
    """Backward elimination at p < alpha (module docstring) -> (final fit, elimination log)."""
    log = []
    usable = []
    for term in candidates:
        _require(cases, [term], "field table")
        values = _as_float(cases, term, "field table")
        if np.all(np.isnan(values)):
            log.append(
                {"term": term, "action": "set aside", "reason": "no data", "p_value": np.nan}
            )
        elif np.nanmax(values) == np.nanmin(values):
            log.append(
                {"term": term, "action": "set aside", "reason": "constant", "p_value": np.nan}
            )
        else:
            usable.append(term)
    if cases.empty:
        raise ValueError("field table: no cases")
    unusable = [t for t in forced if t not in usable]
    if unusable:
        raise ValueError(f"field table: forced term column(s) {unusable} have no usable values")
    # one complete-case set for every step, so the p-values are comparable
    complete = cases[cases[usable].notna().all(axis=1)]
    terms = list(usable)
    while True:
        fit = fit_field_risk(complete, outcome, terms, **fit_kwargs)
        pvals = fit.p_value.drop(["Intercept", *[t for t in forced if t in terms]])
        if pvals.empty or pvals.max() < alpha:
            break
        worst = str(pvals.idxmax())
        reason = f"p = {pvals[worst]:.3g} >= {alpha:g}"
        log.append({"term": worst, "action": "removed", "reason": reason, "p_value": pvals[worst]})
        terms.remove(worst)
    for term in terms:
        log.append(
            {"term": term, "action": "kept", "reason": "", "p_value": float(fit.p_value[term])}
        )
    fit = replace(fit, n_dropped=fit.n_dropped + len(cases) - len(complete))
    return fit, pd.DataFrame(log, columns=["term", "action", "reason", "p_value"])


# ---- risk curves ---------------------------------------------------------------------------------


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


# ---- under-reporting ----------------------------------------------------------------------------


def recode_under_reporting(
    frame: pd.DataFrame,
    rate: float,
    risk,
    rng: np.random.Generator,
    outcome_col: str = "y",
    weight_col: str = "weight",
) -> pd.DataFrame:
    """Recode non-injured cases to injured so that `rate` of the true injuries were missed.

    Adds injured weight observed * rate / (1 - rate) exactly: cases drawn without replacement
    with probability proportional to `risk`, the last one split into an injured row carrying
    the remainder and a non-injured row with the rest of its weight (appended at the end).
    """
    if not 0.0 <= rate < 1.0:
        raise ValueError(f"rate: {rate!r} must lie in [0, 1)")
    _require(frame, [outcome_col, weight_col], "under-reporting frame")
    y = _as_float(frame, outcome_col, "under-reporting frame")
    w = _as_float(frame, weight_col, "under-reporting frame")
    if not np.isin(y, (0.0, 1.0)).all():
        raise ValueError(f"under-reporting frame: column {outcome_col!r} must be 0/1")
    risk = np.asarray(risk, dtype=float)
    if risk.shape != y.shape or np.any(~np.isfinite(risk)) or np.any(risk < 0):
        raise ValueError("risk: need one finite non-negative risk per case")
    out = frame.copy()
    added = w[y == 1].sum() * rate / (1.0 - rate)
    if added == 0:
        return out
    candidates = np.nonzero((y == 0) & (w > 0) & (risk > 0))[0]
    if w[candidates].sum() < added:
        raise ValueError(
            f"under-reporting rate {rate:g}: non-injured cases with risk > 0 hold less weight "
            f"({w[candidates].sum():.6g}) than must be recoded ({added:.6g})"
        )
    keys = np.log(rng.random(candidates.size)) / risk[candidates]
    order = candidates[np.argsort(-keys, kind="stable")]
    cum = np.cumsum(w[order])
    last = min(int(np.searchsorted(cum, added)), order.size - 1)
    full = order[:last]
    remainder = added - (cum[last - 1] if last > 0 else 0.0)
    y_col = out.columns.get_loc(outcome_col)
    w_col = out.columns.get_loc(weight_col)
    out.iloc[full, y_col] = 1
    split = out.iloc[[order[last]]].copy()
    split.iloc[0, y_col] = 1
    split.iloc[0, w_col] = remainder
    out.iloc[order[last], w_col] = w[order[last]] - remainder
    return pd.concat([out, split], ignore_index=True)


def under_reported_curves(
    fit: FieldFit,
    rates: Sequence[float] = UNDER_REPORTING_RATES,
    n_replicates: int = N_REPLICATES,
    seed: int = 0,
    delta_v_grid_kmh=DELTA_V_GRID_KMH,
    ages_years: Sequence[float] = AGES_YEARS,
    other_terms_at: Mapping[str, float] | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Average field curves after recoding each under-reporting rate (thesis Figure 34).

    Replicate r of a rate uses SeedSequence([seed, AIS level, rate in per mille]).spawn()[r],
    so it does not depend on n_replicates or on the other rates.
    """
    if n_replicates < 1:
        raise ValueError("n_replicates: must be >= 1")
    risk = fit.predict(fit.data)
    X_curves = [_curve_matrix(fit, delta_v_grid_kmh, a, other_terms_at) for a in ages_years]
    curve_parts, coef_parts = [], []
    for rate in rates:
        ss = np.random.SeedSequence([seed, OUTCOMES[fit.outcome], int(round(1000 * rate))])
        params = np.empty((n_replicates, len(fit.params)))
        curves = np.empty((n_replicates, len(ages_years), X_curves[0].shape[0]))
        for r, child in enumerate(ss.spawn(n_replicates)):
            recoded = recode_under_reporting(fit.data, rate, risk, np.random.default_rng(child))
            X = fit.design_matrix(recoded)
            params[r] = _logit_params(recoded["y"].to_numpy(float), X, recoded["weight"].to_numpy())
            curves[r] = special.expit(np.stack([Xc @ params[r] for Xc in X_curves]))
        source = under_reported_source(rate)
        c, k = _averaged(curves, params, delta_v_grid_kmh, ages_years, fit, source, rate)
        curve_parts.append(c)
        coef_parts.append(k)
    return pd.concat(curve_parts, ignore_index=True), pd.concat(coef_parts, ignore_index=True)


# ---- simulation side ----------------------------------------------------------------------------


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
    factor: float = WINSMASH_FACTOR,
    sd_kmh: float = WINSMASH_SD_KMH,
    floor_kmh: float = WINSMASH_FLOOR_KMH,
) -> np.ndarray:
    """WinSMASH-like delta-V: factor * true + N(0, sd), clipped below at floor_kmh."""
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
    factor: float = WINSMASH_FACTOR,
    sd_kmh: float = WINSMASH_SD_KMH,
    floor_kmh: float = WINSMASH_FLOOR_KMH,
) -> tuple[pd.DataFrame, pd.DataFrame, FieldFit]:
    """Simulation curves on true and on WinSMASH delta-V (thesis Figures 33 and 39).

    -> (curves of both sources, coefficients of both, the true-delta-V fit). Replicate r draws
    its error from SeedSequence(seed).spawn()[r], one draw per sample, so AIS2+ and AIS3+ see
    the same WinSMASH estimates.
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


# ---- full regression (thesis Table 16, Figure 40) -----------------------------------------------


@dataclass(frozen=True, eq=False)
class FullRegression:
    """Regression of a simulated risk on every sampled parameter."""

    table: pd.DataFrame  # exactly REGRESSION_COLUMNS
    term_status: pd.Series  # per term: ok | constant | collinear | not estimated
    status: str  # ok | reduced: ... | failed: ...
    outcome_label: str
    rows: str  # which risk rows were used
    n_samples: int

    def ranking(self) -> pd.DataFrame:
        """Estimated parameters by practical significance, largest first."""
        ok = self.table["term"].map(self.term_status).eq("ok") & self.table["term"].ne("Intercept")
        ranked = self.table[ok].sort_values("practical_significance", ascending=False)
        return ranked.reset_index(drop=True)


def _screen_columns(X: np.ndarray, names: Sequence[str], tol: float) -> dict[str, str]:
    """Status per column: constant, collinear (residual variance share < tol after projecting
    on the columns already kept) or ok."""
    status, kept = {}, []
    for j, name in enumerate(names):
        x = X[:, j] - X[:, j].mean()
        scale = np.sqrt(np.mean(x**2))
        if scale == 0 or scale <= 1e-12 * max(1.0, float(np.abs(X[:, j]).max())):
            status[name] = "constant"
            continue
        z = x / scale
        if kept:
            basis = np.column_stack(kept)
            resid = z - basis @ np.linalg.lstsq(basis, z, rcond=None)[0]
            if np.mean(resid**2) < tol:
                status[name] = "collinear"
                continue
        status[name] = "ok"
        kept.append(z)
    return status


def full_regression(
    risk_df: pd.DataFrame,
    samples: pd.DataFrame,
    outcome: str = "ais3",
    age_source: str = "sampled",
    age_years: float | None = None,
    collinearity_tol: float = COLLINEARITY_TOL,
) -> FullRegression:
    """Fractional logit of p_<outcome> on every design column (module docstring).

    age_source "sampled": each sample at its own age (age_years is then a parameter);
    "configured": the rows at `age_years` (age is then not a parameter).
    """
    level = _level(outcome)
    p_col = f"p_{outcome}"
    _require(risk_df, ["sample", "age_years", "status", p_col], "risk table")
    _require(samples, ["sample"], "design table")
    rows = risk_df["status"].eq("ok")
    if age_source == "sampled":
        _require(risk_df, ["age_source"], "risk table")
        rows &= risk_df["age_source"].eq("sampled")
        described = "each sample at its own sampled age"
    elif age_source == "configured":
        if age_years is None:
            raise ValueError("age_years: needed with age_source='configured'")
        rows &= risk_df["age_years"].eq(float(age_years))
        if "age_source" in risk_df.columns:
            rows &= risk_df["age_source"].eq("configured")
        described = f"every sample at age {age_years:g} years"
    else:
        raise ValueError(f"age_source: {age_source!r} is not 'sampled' or 'configured'")
    picked = risk_df.loc[rows, ["sample", "age_years", p_col]]
    if picked.empty:
        raise ValueError(f"risk table: no ok rows for {described}")
    params = [c for c in samples.columns if c != "sample"]
    if age_source == "configured":
        params = [c for c in params if c != "age_years"]
        design = samples[["sample", *params]]
    else:
        design = samples[["sample", *[c for c in params if c != "age_years"]]]
        params = [*[c for c in params if c != "age_years"], "age_years"]
    frame = picked.merge(design, on="sample", how="left", validate="1:1")
    X = np.column_stack([_as_float(frame, c, "full regression") for c in params])
    y = _as_float(frame, p_col, "risk table")
    for j, name in enumerate(params):
        if np.any(np.isnan(X[:, j])):
            raise ValueError(f"design table: column {name!r} missing for some samples")
    if np.any(np.isnan(y)) or np.any((y < 0) | (y > 1)):
        raise ValueError(f"risk table: column {p_col!r} must lie in [0, 1]")

    term_status = _screen_columns(X, params, collinearity_tol)
    used = [j for j, name in enumerate(params) if term_status[name] == "ok"]
    names = ["Intercept", *params]
    estimate = np.full(len(names), np.nan)
    std_error = np.full(len(names), np.nan)
    status = "ok"
    if y.max() == 0 or y.min() == 1:
        status = f"failed: {p_col} is {y.max():g} in every sample"
    elif len(frame) <= len(used) + 1:
        status = f"failed: {len(frame)} samples for {len(used) + 1} coefficients"
    else:
        design_x = np.column_stack([np.ones(len(frame)), X[:, used]])
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", category=ConvergenceWarning)
                res = _glm_logit(y, design_x, np.ones(y.size), cov_type="HC0")
            idx = [0, *(1 + j for j in used)]
            estimate[idx] = res.params
            std_error[idx] = res.bse
        except (np.linalg.LinAlgError, ValueError, ConvergenceWarning, PerfectSeparationError) as e:
            status = f"failed: {type(e).__name__}: {e}"
    if status.startswith("failed"):
        term_status = {n: (s if s != "ok" else "not estimated") for n, s in term_status.items()}
    elif len(used) < len(params):
        dropped = [n for n in params if term_status[n] != "ok"]
        status = f"reduced: not estimated (constant or collinear): {', '.join(dropped)}"
    width = np.concatenate(
        [[np.nan], np.quantile(X, 0.975, axis=0) - np.quantile(X, 0.025, axis=0)]
    )
    practical = np.abs(estimate) * width
    finite = practical[np.isfinite(practical)]
    if finite.size and finite.max() > 0:
        practical = practical / finite.max()
    p_value = 2 * stats.norm.sf(np.abs(estimate / std_error))
    table = pd.DataFrame(
        {
            "term": names,
            "estimate": estimate,
            "std_error": std_error,
            "p_value": p_value,
            "practical_significance": practical,
        }
    )
    term_status = {"Intercept": "ok" if np.isfinite(estimate[0]) else "not estimated"} | dict(
        term_status
    )
    return FullRegression(
        table=table[REGRESSION_COLUMNS],
        term_status=pd.Series(term_status),
        status=status,
        outcome_label=f"simulated rib AIS{level}+",
        rows=described,
        n_samples=int(len(frame)),
    )


# ---- headline numbers and summary ---------------------------------------------------------------


def headline_table(
    curves: pd.DataFrame, coefficients: pd.DataFrame, risk: float = 0.5
) -> pd.DataFrame:
    """Per source, outcome and age: delta-V at `risk`, delta-V slope and odds ratios."""
    _require(curves, CURVE_COLUMNS, "curve table")
    _require(coefficients, COEF_COLUMNS, "coefficient table")
    coef = coefficients.set_index(["source", "outcome", "term"])["estimate"]
    rows = []
    keys = ["source", "outcome", "outcome_label", "age_years"]
    for (source, outcome, label, age), curve in curves.groupby(keys, sort=False):
        slope = coef.get((source, outcome, "delta_v_kmh"), np.nan)
        age_coef = coef.get((source, outcome, "age_years"), np.nan)
        rows.append(
            {
                "source": source,
                "outcome": outcome,
                "outcome_label": label,
                "age_years": age,
                "delta_v50_kmh": curve_root_kmh(curve["delta_v_kmh"], curve["p"], risk),
                "delta_v_coef_per_kmh": slope,
                "odds_ratio_per_10kmh": float(np.exp(10 * slope)),
                "age_coef_per_year": age_coef,
                "odds_ratio_per_10years": float(np.exp(10 * age_coef)),
            }
        )
    return pd.DataFrame(rows)


def status_kind(status: str) -> str:
    """A status with its numbers replaced by '#', so runs that failed the same way group together
    ('rib cage unstable: node displacement # mm > # mm at t = # ms')."""
    return re.sub(r"-?\d+(\.\d+)?(e[-+]?\d+)?", "#", str(status))


def flagged_runs(risk_df: pd.DataFrame) -> pd.DataFrame:
    """Samples whose run status is not ok, counted per kind of status (numbers stripped) with
    their sample ids; each sample's full status stays in peaks.parquet / risk.parquet."""
    _require(risk_df, ["sample", "status"], "risk table")
    per_sample = risk_df.drop_duplicates("sample")
    bad = per_sample[per_sample["status"].ne("ok")].assign(
        status=lambda d: d["status"].map(status_kind)
    )
    grouped = bad.groupby("status", sort=True)["sample"]
    counts = pd.DataFrame(
        {
            "n_samples": grouped.size(),
            "samples": grouped.agg(lambda ids: " ".join(str(int(i)) for i in sorted(ids))),
        }
    ).reset_index()
    return counts.sort_values("n_samples", ascending=False, kind="stable").reset_index(drop=True)


def _markdown_table(frame: pd.DataFrame, digits: int = 3) -> str:
    def cell(value) -> str:
        if isinstance(value, float | np.floating):
            return "–" if np.isnan(value) else f"{value:.{digits}g}"
        return str(value)

    lines = ["| " + " | ".join(map(str, frame.columns)) + " |"]
    lines.append("|" + "---|" * len(frame.columns))
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in frame.itertuples(False)]
    return "\n".join(lines)


def summary_markdown(
    headline: pd.DataFrame,
    regression: FullRegression | None = None,
    flagged: pd.DataFrame | None = None,
    field_description: str | None = None,
    n_samples: int | None = None,
) -> str:
    """Text of results/validation/summary.md. field_description None = no field data given."""
    out = ["# Population-based validation (thesis Phase 4)", "", "## Field data", ""]
    if field_description is None:
        out += [
            "**No field data were given**, so there is no field reference, no under-reporting "
            "analysis and no field-vs-simulation comparison; only the simulation side below.",
            "To supply them, set `field_data.nass_dir` in `config/config.yaml` to a folder "
            'holding the NASS/CDS files (README, section "Field data") and rerun '
            "`snakemake -c2 validate`.",
        ]
    else:
        out.append(field_description)
    out += ["", "## Headline numbers", ""]
    if n_samples is not None:
        out.append(f"Simulation: {n_samples} samples (ok runs at the configured ages).")
    if headline.empty:
        out.append("No risk curves were computed.")
    else:
        out += [
            "delta_v50_kmh: delta-V at 50 % risk (NaN when the curve does not reach it on the "
            "grid); simulation rows on WinSMASH delta-V average the replicate curves and "
            "coefficients.",
            "",
            _markdown_table(headline),
        ]
        ratio = _age_effect_ratio(headline)
        if ratio is not None:
            out += ["", ratio]
    out += ["", "## Full regression ranking (thesis Table 16, Figure 40)", ""]
    if regression is None:
        out.append("Not computed.")
    else:
        out.append(
            f"{regression.outcome_label}, {regression.rows}, n = {regression.n_samples}; "
            f"status: {regression.status}."
        )
        ranking = regression.ranking()
        if not ranking.empty:
            out += ["", _markdown_table(ranking)]
    out += ["", "## Flagged runs", ""]
    if flagged is None:
        out.append("Not counted.")
    elif flagged.empty:
        out.append("No run has a non-ok status.")
    else:
        total = int(flagged["n_samples"].sum())
        noun = "sample has" if total == 1 else "samples have"
        out += [f"{total} {noun} a non-ok status:", "", _markdown_table(flagged)]
    return "\n".join(out) + "\n"


def _age_effect_ratio(headline: pd.DataFrame) -> str | None:
    """Field vs simulation age coefficient, per outcome (thesis: field about 3x stronger)."""
    lines = []
    for outcome, rows in headline.groupby("outcome", sort=False):
        per_source = rows.groupby("source")["age_coef_per_year"].first()
        if SOURCE_FIELD in per_source and SOURCE_SIM_WINSMASH in per_source:
            field_coef = per_source[SOURCE_FIELD]
            sim_coef = per_source[SOURCE_SIM_WINSMASH]
            if np.isfinite(field_coef) and np.isfinite(sim_coef) and sim_coef != 0:
                lines.append(
                    f"{outcome}: field / simulation age coefficient = {field_coef / sim_coef:.2f}"
                )
    return "Age effect: " + "; ".join(lines) + "." if lines else None
