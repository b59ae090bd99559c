"""Rib-fracture risk from peak rib strains (Iraeus 2015, Phase 2; Forman et al. 2012 framework).

Chain: peak first principal strain per rib -> per-rib fracture probability from a two-parameter
Weibull failure-strain distribution scaled to the occupant's age -> exact Poisson-binomial
distribution of the number of fractured ribs (NFR) over the 24 ribs -> AIS2+ = P(NFR >= 2),
AIS3+ = P(NFR >= 3), expected NFR = sum of the per-rib probabilities.

Units: strain without a suffix is engineering strain in m/m (the SI convention of the physics
core and of `peaks.parquet`); `_pct` marks percent. Ages are in years.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize

N_RIB_LEVELS = 12
RIB_SIDES = (
    "in",
    "out",
)  # inboard = towards the vehicle centre, outboard = towards the door

# Forman et al. 2012 age model, as used in the thesis: ultimate strain falls 5.1 % per decade
# relative to age 25.
REFERENCE_AGE_YEARS = 25.0
ULTIMATE_STRAIN_LOSS_PER_YEAR = 0.0051

METHODS = ("mle", "ls")
PLOTTING_POSITIONS = ("median_rank", "published")

PCT_TO_STRAIN = 0.01  # percent -> m/m


@dataclass(frozen=True)
class FailureStrainPoints:
    """An empirical failure-strain CDF: cumulative probability and strain (%) per subject."""

    cumulative_probability: tuple[float, ...]
    strain_pct: tuple[float, ...]

    def __post_init__(self) -> None:
        prob = np.asarray(self.cumulative_probability, dtype=float)
        strain = np.asarray(self.strain_pct, dtype=float)
        if prob.shape != strain.shape or prob.ndim != 1 or prob.size < 3:
            raise ValueError(
                "FailureStrainPoints needs equally long 1-D cumulative_probability and "
                f"strain_pct with >= 3 points, got shapes {prob.shape} and {strain.shape}"
            )
        if not (np.all(np.isfinite(strain)) and np.all(strain > 0.0)):
            raise ValueError("FailureStrainPoints.strain_pct must be finite and positive")
        if np.any(np.diff(strain) < 0.0) or np.any(np.diff(prob) <= 0.0):
            raise ValueError("FailureStrainPoints must be sorted by strain with rising probability")
        if prob[0] <= 0.0 or prob[-1] > 1.0:
            raise ValueError("FailureStrainPoints.cumulative_probability must lie in (0, 1]")

    @property
    def strain(self) -> np.ndarray:
        """Failure strains in m/m."""
        return np.asarray(self.strain_pct, dtype=float) * PCT_TO_STRAIN


# Age-25 failure-strain ECDF of Forman et al. 2012 over 12 subjects (Kemper 2005/2007 coupon
# tests), as listed in the thesis: (cumulative probability, strain %).
FORMAN_AGE25_POINTS = FailureStrainPoints(
    cumulative_probability=(
        0.086, 0.169, 0.254, 0.337, 0.420, 0.501, 0.582, 0.667, 0.751, 0.836, 0.920, 1.000,
    ),
    strain_pct=(
        1.654, 2.012, 2.119, 2.227, 2.382, 2.983, 3.212, 3.293, 3.434, 3.590, 4.089, 4.102,
    ),
)  # fmt: skip


@dataclass(frozen=True)
class WeibullFit:
    """Two-parameter Weibull of the age-25 ultimate strain: F(e) = 1 - exp(-(e/scale)^shape)."""

    shape: float
    scale_strain: float  # m/m, at REFERENCE_AGE_YEARS
    method: str

    def cdf(self, strain: np.ndarray | float, age_years: np.ndarray | float = 25.0) -> np.ndarray:
        """Fracture probability at `strain` (m/m) for an occupant of `age_years`."""
        scale = self.scale_strain * age_factor(age_years)
        return -np.expm1(-((np.asarray(strain, dtype=float) / scale) ** self.shape))

    def median_strain(self, age_years: float = REFERENCE_AGE_YEARS) -> float:
        """Strain (m/m) at 50 % fracture probability for the given age."""
        return float(self.scale_strain * age_factor(age_years) * np.log(2.0) ** (1.0 / self.shape))


def median_rank(n_points: int) -> np.ndarray:
    """Bernard's median-rank plotting positions (i - 0.3) / (n + 0.4), i = 1..n."""
    rank = np.arange(1, n_points + 1, dtype=float)
    return (rank - 0.3) / (n_points + 0.4)


def _fit_mle(strain: np.ndarray) -> tuple[float, float]:
    """Weibull MLE with location 0: root of the profile score equation in the shape."""
    log_strain = np.log(strain)
    # Normalise so the powers stay well scaled for any unit of strain.
    log_rel = log_strain - log_strain.max()

    def score(shape: float) -> float:
        weight = np.exp(shape * log_rel)
        return (
            float(np.sum(weight * log_rel) / np.sum(weight)) - 1.0 / shape - float(np.mean(log_rel))
        )

    # score rises monotonically from -inf (shape -> 0); widen the bracket until it changes sign.
    upper = 1.0
    while score(upper) < 0.0:
        upper *= 2.0
        if upper > 1e6:
            raise ValueError("Weibull MLE did not converge: strains are (nearly) all equal")
    shape = optimize.brentq(score, 1e-6, upper, xtol=1e-12, rtol=1e-12)
    scale = np.exp(log_strain.max()) * np.mean(np.exp(shape * log_rel)) ** (1.0 / shape)
    return float(shape), float(scale)


def _fit_ls(strain: np.ndarray, probability: np.ndarray) -> tuple[float, float]:
    """Least squares of ln(-ln(1 - F)) on ln(strain): slope = shape, intercept = -shape ln(scale)."""
    x = np.log(strain)
    y = np.log(-np.log1p(-probability))
    slope, intercept = np.polyfit(x, y, 1)
    return float(slope), float(np.exp(-intercept / slope))


def weibull_plot_positions(
    points: FailureStrainPoints, plotting_position: str = "median_rank"
) -> tuple[np.ndarray, np.ndarray]:
    """Strains (m/m) and cumulative probabilities used by the least-squares Weibull-plot fit.

    "median_rank" (default) uses all points at Bernard's median ranks. "published" uses the listed
    probabilities and drops the points at F = 1, where ln(-ln(1 - F)) is infinite.
    """
    strain = points.strain
    if plotting_position == "median_rank":
        return strain, median_rank(strain.size)
    if plotting_position == "published":
        prob = np.asarray(points.cumulative_probability, dtype=float)
        keep = prob < 1.0
        return strain[keep], prob[keep]
    raise ValueError(
        f"unknown plotting_position {plotting_position!r}; expected one of {PLOTTING_POSITIONS}"
    )


def fit_weibull(
    points: FailureStrainPoints = FORMAN_AGE25_POINTS,
    method: str = "mle",
    plotting_position: str = "median_rank",
) -> WeibullFit:
    """Fit a two-parameter Weibull to age-25 failure strains.

    method="mle" (default): maximum likelihood on the strains alone. The points are 12 iid
    subject strains, for which MLE is the efficient, consistent estimator and needs no choice of
    plotting position.
    method="ls": least squares on the Weibull plot, ln(-ln(1 - F)) against ln(strain), which
    reproduces the ECDF shape. The published F of the largest strain is 1.000 and has no finite
    Weibull-plot ordinate, so by default all 12 points are placed at Bernard's median ranks
    (i - 0.3)/(n + 0.4), the standard unbiased-median choice that keeps the upper-tail point;
    plotting_position="published" instead uses the listed F values without the last point.
    """
    if method not in METHODS:
        raise ValueError(f"unknown Weibull fit method {method!r}; expected one of {METHODS}")
    if method == "mle":
        shape, scale = _fit_mle(points.strain)
    else:
        shape, scale = _fit_ls(*weibull_plot_positions(points, plotting_position))
    return WeibullFit(shape=shape, scale_strain=scale, method=method)


def age_factor(age_years: np.ndarray | float) -> np.ndarray:
    """Ultimate-strain scale factor relative to age 25: 1 - 0.0051 (age - 25)."""
    age = np.asarray(age_years, dtype=float)
    if not np.all(np.isfinite(age)):
        raise ValueError(f"age_years must be finite, got {age_years!r}")
    if np.any(age < 0.0):
        raise ValueError(f"age_years must be non-negative, got {age_years!r}")
    factor = 1.0 - ULTIMATE_STRAIN_LOSS_PER_YEAR * (age - REFERENCE_AGE_YEARS)
    if np.any(factor <= 0.0):
        oldest = REFERENCE_AGE_YEARS + 1.0 / ULTIMATE_STRAIN_LOSS_PER_YEAR
        raise ValueError(
            f"age_years {age_years!r} outside the age model: ultimate strain factor <= 0 "
            f"for ages >= {oldest:.1f} years"
        )
    return factor


def rib_columns(prefix: str = "rib_strain") -> list[str]:
    """Per-rib column names in the fixed order in_1..in_12, out_1..out_12."""
    return [f"{prefix}_{side}_{level}" for side in RIB_SIDES for level in range(1, 13)]


def _check_strain(strain: np.ndarray, rib_names: Sequence[str] | None) -> None:
    bad = ~np.isfinite(strain) | (strain < 0.0)
    if not bad.any():
        return
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    name = rib_names[index[-1]] if rib_names is not None else f"rib index {index[-1]}"
    where = f" in row {index[:-1]}" if len(index) > 1 else ""
    raise ValueError(
        f"strain for {name!r}{where} is {float(strain[index])!r}: "
        "peak strains must be finite and non-negative"
    )


def rib_fracture_probability(
    strain: np.ndarray,
    age_years: np.ndarray | float,
    fit: WeibullFit,
    rib_names: Sequence[str] | None = None,
) -> np.ndarray:
    """Per-rib fracture probability: Weibull CDF of peak strain (m/m) at the age-scaled scale.

    `age_years` broadcasts against `strain` (e.g. shape (n_samples, 1) for one age per sample).
    NaN, infinite or negative strain raises ValueError naming the rib (from `rib_names`, which
    labels the last axis).
    """
    strain = np.asarray(strain, dtype=float)
    _check_strain(strain, rib_names)
    return fit.cdf(strain, age_years)


def poisson_binomial_pmf(p_rib: np.ndarray) -> np.ndarray:
    """Exact pmf of the number of successes of independent Bernoulli(p) trials.

    Input (n_samples, n_ribs) or (n_ribs,); output (n_samples, n_ribs + 1) or (n_ribs + 1,).
    Dynamic programming over ribs, vectorised over samples: O(n_ribs^2) per sample and
    numerically stable (only sums of non-negative terms).
    """
    p = np.asarray(p_rib, dtype=float)
    squeeze = p.ndim == 1
    p = np.atleast_2d(p)
    if p.ndim != 2:
        raise ValueError(f"p_rib must have shape (n_samples, n_ribs), got {p.shape}")
    if not np.all(np.isfinite(p)) or np.any((p < 0.0) | (p > 1.0)):
        raise ValueError("p_rib must be finite probabilities in [0, 1]")
    n_samples, n_ribs = p.shape
    pmf = np.zeros((n_samples, n_ribs + 1))
    pmf[:, 0] = 1.0
    for j in range(n_ribs):
        pj = p[:, j : j + 1]
        # After rib j, counts 0..j+1 are reachable; update from the top to reuse the array.
        pmf[:, 1 : j + 2] = pmf[:, 1 : j + 2] * (1.0 - pj) + pmf[:, 0 : j + 1] * pj
        pmf[:, 0:1] *= 1.0 - pj
    return pmf[0] if squeeze else pmf


def nfr_risk(p_rib: np.ndarray) -> dict[str, np.ndarray]:
    """AIS2+ = P(NFR >= 2), AIS3+ = P(NFR >= 3) and expected NFR per sample."""
    p = np.atleast_2d(np.asarray(p_rib, dtype=float))
    pmf = poisson_binomial_pmf(p)
    # Complements of the short lower tails; clip the tiny negative round-off.
    p_ais2 = np.clip(1.0 - pmf[:, :2].sum(axis=1), 0.0, 1.0)
    p_ais3 = np.clip(1.0 - pmf[:, :3].sum(axis=1), 0.0, 1.0)
    return {"p_ais2": p_ais2, "p_ais3": p_ais3, "expected_nfr": p.sum(axis=1)}


def _check_columns(peaks: pd.DataFrame) -> None:
    for column in ["sample", "status", *rib_columns()]:
        if column not in peaks.columns:
            raise ValueError(f"peaks table is missing column {column!r}")


def _risk_block(
    peaks: pd.DataFrame,
    ok: np.ndarray,
    age_years: np.ndarray,
    fit: WeibullFit,
    source: str,
) -> pd.DataFrame:
    """Risk rows for every peaks row at the per-row ages `age_years`."""
    strain_cols = rib_columns()
    prob_cols = rib_columns("p_rib")
    n_rows = len(peaks)
    p_rib = np.full((n_rows, len(strain_cols)), np.nan)
    summary = {key: np.full(n_rows, np.nan) for key in ("p_ais2", "p_ais3", "expected_nfr")}
    if ok.any():
        strain = peaks.loc[ok, strain_cols].to_numpy(dtype=float)
        p_ok = fit.cdf(strain, age_years[ok, None])
        p_rib[ok] = p_ok
        for key, value in nfr_risk(p_ok).items():
            summary[key][ok] = value
    block = pd.DataFrame(
        {
            "sample": peaks["sample"].to_numpy(),
            "age_years": age_years,
            "age_source": source,
            "status": peaks["status"].to_numpy(),
            **summary,
        }
    )
    return pd.concat([block, pd.DataFrame(p_rib, columns=prob_cols)], axis=1)


def risk_table(
    peaks: pd.DataFrame,
    ages_years: Iterable[float],
    fit: WeibullFit,
    sample_ages: Mapping | pd.Series | None = None,
) -> pd.DataFrame:
    """Risk per (sample, age) from the peaks table (contract: results/risk/risk.parquet).

    Rows: every sample at every configured age (age_source "configured"), then, if
    `sample_ages` (sample -> age, e.g. the design's age_years column) is given, every sample at
    its own age (age_source "sampled"). Rows whose status is not "ok" keep their status and get
    NaN risks. An "ok" row with NaN, infinite or negative strain raises ValueError naming the
    sample and column.
    """
    _check_columns(peaks)
    peaks = peaks.reset_index(drop=True)
    strain_cols = rib_columns()
    ok = (peaks["status"] == "ok").to_numpy()
    strain_ok = peaks.loc[ok, strain_cols].to_numpy(dtype=float)
    bad = ~np.isfinite(strain_ok) | (strain_ok < 0.0)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        sample = peaks.loc[ok, "sample"].iloc[row]
        raise ValueError(
            f"sample {sample}: column {strain_cols[col]!r} has strain {strain_ok[row, col]!r} "
            "in an 'ok' row; peak strains must be finite and non-negative"
        )

    ages = [float(a) for a in ages_years]
    if not ages and sample_ages is None:
        raise ValueError("risk_table needs at least one age in ages_years or sample_ages")
    age_factor(np.asarray(ages))  # validates every configured age before any work
    blocks = [_risk_block(peaks, ok, np.full(len(peaks), age), fit, "configured") for age in ages]
    if sample_ages is not None:
        lookup = pd.Series(sample_ages)
        missing = ~peaks["sample"].isin(lookup.index)
        if missing.any():
            raise ValueError(
                f"sample_ages has no age for sample {peaks.loc[missing, 'sample'].iloc[0]}"
            )
        own_age = lookup.loc[peaks["sample"]].to_numpy(dtype=float)
        age_factor(own_age)  # validates every sampled age before use
        blocks.append(_risk_block(peaks, ok, own_age, fit, "sampled"))
    return pd.concat(blocks, ignore_index=True)


def mean_rib_probabilities(
    risk_df: pd.DataFrame, age_years: float, age_source: str = "configured"
) -> pd.DataFrame:
    """Thesis Figure 38: mean per-rib fracture probability over "ok" samples at one age.

    Returns index rib_level 1..12, columns inboard / outboard. The summed probabilities per side
    (the expected number of fractured inboard / outboard ribs) and the sample count are stored
    in `.attrs` as total_inboard, total_outboard and n_samples.
    """
    for column in ["age_years", "status", *rib_columns("p_rib")]:
        if column not in risk_df.columns:
            raise ValueError(f"risk table is missing column {column!r}")
    select = (
        np.isclose(risk_df["age_years"].to_numpy(dtype=float), age_years)
        & (risk_df["status"] == "ok").to_numpy()
    )
    if "age_source" in risk_df.columns:
        select &= (risk_df["age_source"] == age_source).to_numpy()
    if not select.any():
        raise ValueError(f"risk table has no 'ok' {age_source} rows at age_years={age_years}")
    rows = risk_df.loc[select]
    levels = range(1, N_RIB_LEVELS + 1)
    mean = pd.DataFrame(
        {
            "inboard": [rows[f"p_rib_in_{k}"].mean() for k in levels],
            "outboard": [rows[f"p_rib_out_{k}"].mean() for k in levels],
        },
        index=pd.Index(levels, name="rib_level"),
    )
    mean.attrs.update(
        total_inboard=float(mean["inboard"].sum()),
        total_outboard=float(mean["outboard"].sum()),
        n_samples=int(select.sum()),
        age_years=float(age_years),
    )
    return mean


def write_weibull_fit(
    fit: WeibullFit, all_fits: Mapping[str, WeibullFit], path, points=FORMAN_AGE25_POINTS
) -> None:
    """The chosen fit (used downstream) plus every estimator's values, as YAML."""
    import yaml

    payload = {
        "method": fit.method,
        "shape": float(fit.shape),
        "scale_strain": float(fit.scale_strain),
        "reference_age_years": REFERENCE_AGE_YEARS,
        "median_strain_age30": fit.median_strain(30.0),
        "data": "Forman et al. 2012 age-25 ultimate-strain ECDF, 12 subjects (Kemper 2005/2007)",
        "n_points": len(points.strain_pct),
        "all_methods": {
            name: {"shape": float(f.shape), "scale_strain": float(f.scale_strain)}
            for name, f in all_fits.items()
        },
    }
    with open(path, "w") as handle:
        yaml.safe_dump(payload, handle, sort_keys=False)


def read_weibull_fit(path) -> WeibullFit:
    import yaml

    with open(path) as handle:
        data = yaml.safe_load(handle)
    for key in ("shape", "scale_strain", "method"):
        if key not in data:
            raise ValueError(f"{path}: missing key {key!r}")
    return WeibullFit(
        shape=float(data["shape"]), scale_strain=float(data["scale_strain"]), method=data["method"]
    )
