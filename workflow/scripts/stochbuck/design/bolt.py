"""Thesis Figure 2: why a deterministic analysis misses the mean of a non-linear response.

A bolt of diameter d ~ N(mu, sigma) carries a force F; its stress F / (pi d^2 / 4) is convex in d,
so the mean stress exceeds the stress at the mean diameter (Jensen).
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def bolt_stress_mpa(force_n: float, diameter_mm: np.ndarray) -> np.ndarray:
    area_mm2 = np.pi * np.asarray(diameter_mm, dtype=float) ** 2 / 4.0
    return force_n / area_mm2  # N/mm^2 = MPa


def bolt_monte_carlo(
    diameter_mean_mm: float, diameter_sd_mm: float, force_n: float, n_samples: int, seed: int
) -> tuple[np.ndarray, pd.DataFrame]:
    """Stress samples and a one-row summary (deterministic vs Monte Carlo statistics)."""
    rng = np.random.default_rng(seed)
    diameter_mm = rng.normal(diameter_mean_mm, diameter_sd_mm, n_samples)
    # A diameter <= 0 has no physical meaning; with the thesis values it has probability 1e-23.
    if np.any(diameter_mm <= 0):
        raise ValueError("bolt.diameter_sd_mm: too large, sampled a non-positive diameter")
    stress_mpa = bolt_stress_mpa(force_n, diameter_mm)
    summary = pd.DataFrame(
        {
            "deterministic_stress_mpa": [float(bolt_stress_mpa(force_n, diameter_mean_mm))],
            "mean_stress_mpa": [stress_mpa.mean()],
            "median_stress_mpa": [np.median(stress_mpa)],
            "sd_stress_mpa": [stress_mpa.std(ddof=1)],
            "p95_stress_mpa": [np.quantile(stress_mpa, 0.95)],
            "skewness": [float(pd.Series(stress_mpa).skew())],
            "n_samples": [n_samples],
        }
    )
    return stress_mpa, summary
