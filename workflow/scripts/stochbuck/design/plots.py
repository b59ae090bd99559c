"""Figures of the design phase: sampled marginals and thesis Figure 2 (bolt Monte Carlo)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from .distributions import Marginal  # noqa: E402


def _target_density(marginal: Marginal, x: np.ndarray, design: pd.DataFrame) -> np.ndarray:
    """Target marginal density; conditional families averaged over the design's covariate."""
    if marginal.covariate is None:
        dx = np.gradient(x)
        return np.gradient(marginal.cdf(x)) / dx
    cov = design[marginal.covariate].to_numpy()
    if marginal.family == "conditional_normal":
        s = marginal.spec
        loc = s["intercept"] + s["slope"] * cov
        return stats.norm.pdf(x[:, None], loc[None, :], s["sigma"]).mean(axis=1)
    raise AssertionError(marginal.family)


def plot_design_marginals(design: pd.DataFrame, catalogue: dict[str, Marginal], path) -> None:
    """Histogram of every sampled column against its target distribution."""
    names = list(catalogue)
    ncols = 5
    nrows = math.ceil(len(names) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.2 * ncols, 2.5 * nrows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        marginal = catalogue[name]
        values = design[name].to_numpy()
        unit = marginal.spec.get("unit", "")
        if marginal.family == "hurdle_exponential":
            p_target = marginal.intrusion_probability(design[marginal.covariate]).mean()
            positive = values[values > 0]
            ax.hist(positive, bins=30, density=True, alpha=0.6, label="sampled (> 0)")
            x = np.linspace(0, max(positive.max(initial=1.0), 1.0), 200)
            rate = marginal.spec["rate_per_mm"]
            ax.plot(x, stats.expon.pdf(x, scale=1 / rate), "k-", label="target exponential")
            ax.set_title(
                f"{name}\nintruded {np.mean(values > 0):.3f} vs target {p_target:.3f}", fontsize=8
            )
        else:
            ax.hist(values, bins=40, density=True, alpha=0.6, label="sampled")
            lo, hi = np.quantile(values, [0.0, 1.0])
            x = np.linspace(lo, hi, 400)
            ax.plot(x, _target_density(marginal, x, design), "k-", label="target")
            ax.set_title(f"{name} ({marginal.family})", fontsize=8)
        ax.set_xlabel(f"{name} [{unit}]", fontsize=7)
        ax.set_ylabel("density", fontsize=7)
        ax.tick_params(labelsize=6)
    for ax in list(axes.flat)[len(names) :]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6)
    fig.suptitle(f"Design marginals vs target distributions (N = {len(design)})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_bolt_monte_carlo(stress_mpa: np.ndarray, summary: pd.DataFrame, path) -> None:
    """Thesis Figure 2: histogram of the bolt stress with deterministic and mean values."""
    row = summary.iloc[0]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.hist(stress_mpa, bins=120, range=(0.3, 2.5), density=True, alpha=0.7, label="Monte Carlo")
    ax.axvline(row.deterministic_stress_mpa, color="k", ls="--", label="deterministic")
    ax.axvline(row.mean_stress_mpa, color="C3", label=f"mean {row.mean_stress_mpa:.3f} MPa")
    ax.set_xlabel("stress [MPa]")
    ax.set_ylabel("probability density [1/MPa]")
    ax.set_title(
        f"Bolt stress, d ~ N(10, 1) mm, {int(row.n_samples):,} samples "
        f"(skewness {row.skewness:.2f})"
    )
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
