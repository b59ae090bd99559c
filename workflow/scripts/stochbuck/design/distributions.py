"""Parameter families: exact (truncated) marginals mapped from uniforms by their inverse CDF."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import special, stats

from ..config.schema import ConfigError

# A truncation that keeps less probability than this is almost surely a typo.
MIN_TRUNCATED_MASS = 1e-9


@dataclass(frozen=True)
class Marginal:
    """One sampled quantity. ``ppf`` maps ``n_uniforms`` uniform columns to values."""

    name: str
    family: str
    spec: dict = field(repr=False)

    @property
    def covariate(self) -> str | None:
        return self.spec.get("covariate")

    @property
    def n_uniforms(self) -> int:
        # hurdle: one column decides "intruded?", another the magnitude
        return 2 if self.family == "hurdle_exponential" else 1

    @property
    def bounds(self) -> tuple[float, float]:
        """Support after truncation."""
        if self.family == "uniform":
            return float(self.spec["min"]), float(self.spec["max"])
        if self.family in ("lognormal", "hurdle_exponential"):
            lo, hi = 0.0, np.inf
        else:
            lo, hi = -np.inf, np.inf
        trunc = self.spec.get("truncation", {})
        return max(lo, trunc.get("lower", -np.inf)), min(hi, trunc.get("upper", np.inf))

    def _normal_parts(self, covariate_values=None):
        """(loc, scale, a, b) of the standardised truncated normal behind this family."""
        s = self.spec
        if self.family == "normal":
            loc, scale = s["mu"], s["sigma"]
        elif self.family == "conditional_normal":
            if covariate_values is None:
                raise ValueError(f"{self.name}: needs values of covariate {self.covariate}")
            loc = s["intercept"] + s["slope"] * np.asarray(covariate_values, dtype=float)
            scale = s["sigma"]
        elif self.family == "lognormal":
            loc, scale = s["meanlog"], s["sdlog"]
        else:
            raise AssertionError(self.family)
        lo, hi = self.bounds
        if self.family == "lognormal":
            lo = np.log(lo) if lo > 0 else -np.inf
            hi = np.log(hi)
        return loc, scale, (lo - loc) / scale, (hi - loc) / scale

    def intrusion_probability(self, covariate_values) -> np.ndarray:
        s = self.spec
        x = np.asarray(covariate_values, dtype=float)
        return special.expit(s["logit_intercept"] + s["logit_slope"] * x)

    def ppf(self, u: np.ndarray, covariate_values=None) -> np.ndarray:
        """Values for uniforms ``u`` of shape (n,) or (n, 2) for the hurdle family."""
        u = np.asarray(u, dtype=float)
        if self.family == "uniform":
            lo, hi = self.bounds
            return lo + u * (hi - lo)
        if self.family == "hurdle_exponential":
            if covariate_values is None:
                raise ValueError(f"{self.name}: needs values of covariate {self.covariate}")
            intruded = u[:, 0] < self.intrusion_probability(covariate_values)
            magnitude = stats.expon.ppf(u[:, 1], scale=1.0 / self.spec["rate_per_mm"])
            return np.where(intruded, magnitude, 0.0)
        loc, scale, a, b = self._normal_parts(covariate_values)
        z = stats.truncnorm.ppf(u, a, b) if np.isfinite([a, b]).any() else stats.norm.ppf(u)
        x = loc + scale * z
        return np.exp(x) if self.family == "lognormal" else x

    def cdf(self, x, covariate_values=None) -> np.ndarray:
        """CDF of a continuous family (the hurdle family has none: it has an atom at 0)."""
        x = np.asarray(x, dtype=float)
        if self.family == "uniform":
            lo, hi = self.bounds
            return np.clip((x - lo) / (hi - lo), 0.0, 1.0)
        if self.family == "hurdle_exponential":
            raise ValueError(f"{self.name}: the hurdle family has an atom at 0; no continuous CDF")
        loc, scale, a, b = self._normal_parts(covariate_values)
        if self.family == "lognormal":
            x = np.log(np.where(x > 0, x, np.nan))
            z = np.nan_to_num((x - loc) / scale, nan=-np.inf)
        else:
            z = (x - loc) / scale
        return stats.truncnorm.cdf(z, a, b)

    def median(self, covariate_value=None) -> float:
        if self.family == "hurdle_exponential":
            p = float(self.intrusion_probability(covariate_value))
            if p <= 0.5:
                return 0.0
            # mixture quantile: the atom at 0 takes the first 1 - p of the probability
            return float(stats.expon.ppf((p - 0.5) / p, scale=1.0 / self.spec["rate_per_mm"]))
        u = np.array([0.5, 0.5]) if self.n_uniforms == 2 else np.array([0.5])
        cov = None if covariate_value is None else np.array([covariate_value])
        return float(self.ppf(u, cov)[0])


def check_support(marginal: Marginal, key_path: str) -> None:
    """Reject min >= max and truncations that leave (almost) no probability."""
    spec, family = marginal.spec, marginal.family
    if family == "uniform" and spec["min"] >= spec["max"]:
        raise ConfigError(
            f"{key_path}.min: {spec['min']} must be < max ({spec['max']}) for a uniform"
        )
    trunc = spec.get("truncation")
    if not trunc:
        return
    lo, hi = trunc.get("lower", -np.inf), trunc.get("upper", np.inf)
    if lo >= hi:
        raise ConfigError(f"{key_path}.truncation: lower {lo} must be < upper {hi}")
    if family == "lognormal" and hi <= 0:
        raise ConfigError(
            f"{key_path}.truncation: upper {hi} excludes the whole support (0, inf) of a lognormal"
        )
    if family == "conditional_normal":
        return  # mass depends on the covariate; checked when sampling
    _, _, a, b = marginal._normal_parts()
    mass = stats.norm.cdf(b) - stats.norm.cdf(a)
    if not mass > MIN_TRUNCATED_MASS:
        raise ConfigError(
            f"{key_path}.truncation: [{lo}, {hi}] excludes (almost) the whole support of the "
            f"{family} distribution (kept probability {mass:.3g})"
        )
