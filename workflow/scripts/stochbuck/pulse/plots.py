"""Figures of the pulse phase: pulse shapes (thesis numbering: 9, 26, 27) and the yaw-factor fit.

Each function draws on a new Agg figure, saves it when `path` is given, and returns the figure.
Shapes are shown normalised (unit duration, unit area), as the basis stores them.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .basis import PulseBasis, project_shapes  # noqa: E402


def _finish(fig, path):
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=150)
    return fig


def plot_eigenvectors(basis: PulseBasis, n_eigvecs: int = 3, path=None):
    """Figure 26: mean shape and the first eigenvectors on the normalised time axis."""
    if n_eigvecs > basis.n_eigvecs:
        raise ValueError(f"basis has {basis.n_eigvecs} eigenvectors, asked for {n_eigvecs}")
    fig, (ax_mean, ax_vec) = plt.subplots(1, 2, figsize=(10, 4))
    ax_mean.plot(basis.t_norm, basis.mean_shape, "k-", label="mean shape")
    ax_mean.set_title("Mean pulse shape")
    ax_mean.set_xlabel("normalised time t / duration (-)")
    ax_mean.set_ylabel("normalised deceleration a duration / delta-V (-)")
    ax_mean.legend()
    for i in range(n_eigvecs):
        ax_vec.plot(basis.t_norm, basis.eigvecs[i], label=f"eigenvector {i + 1}")
    ax_vec.axhline(0.0, color="0.7", linewidth=0.8)
    ax_vec.set_title("Pulse-shape eigenvectors (unit norm)")
    ax_vec.set_xlabel("normalised time t / duration (-)")
    ax_vec.set_ylabel("eigenvector value (-)")
    ax_vec.legend()
    fig.suptitle(f"Figure 26 - pulse basis ({basis.source.split(';')[0]})", fontsize=9)
    return _finish(fig, path)


def _regression_shape(basis: PulseBasis, table: pd.DataFrame, delta_v_kmh: float):
    for column in ("ev", "intercept", "slope"):
        if column not in table.columns:
            raise ValueError(f"EV regression table lacks column '{column}'")
    ev = np.zeros(int(table["ev"].max()))
    for row in table.itertuples():
        ev[int(row.ev) - 1] = row.intercept + row.slope * delta_v_kmh
    return basis.shape(ev)


def plot_shape_vs_delta_v(
    basis: PulseBasis, regressions: dict, delta_v_kmh=(20.0, 40.0, 60.0, 80.0), path=None
):
    """Figure 27: expected pulse shape (mean + EV regressions) at several delta-V.

    regressions: {panel label: table with columns ev, intercept, slope}, e.g. the published
    Table 8 and the regressions of the library the basis came from.
    """
    fig, axes = plt.subplots(1, len(regressions), figsize=(5 * len(regressions), 4), squeeze=False)
    for ax, (label, table) in zip(axes[0], regressions.items()):
        for delta_v in delta_v_kmh:
            ax.plot(
                basis.t_norm,
                _regression_shape(basis, table, delta_v),
                label=f"delta-V {delta_v:.0f} km/h",
            )
        ax.set_title(f"Pulse shape vs delta-V ({label})")
        ax.set_xlabel("normalised time t / duration (-)")
        ax.set_ylabel("normalised deceleration a duration / delta-V (-)")
        ax.legend()
    fig.suptitle("Figure 27 - expected pulse shape by delta-V", fontsize=9)
    return _finish(fig, path)


def plot_reconstruction(basis: PulseBasis, shape, n_eigvecs_list=(1, 3, 5, 10), path=None):
    """Figure 9: one normalised pulse and its rebuilds from 1, 3, 5 and 10 eigenvectors."""
    shape = np.asarray(shape, dtype=float)
    eigenvalues = project_shapes(basis, shape)[0]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(basis.t_norm, shape, "k-", linewidth=2.5, label="pulse")
    for n_eigvecs in n_eigvecs_list:
        if n_eigvecs > basis.n_eigvecs:
            raise ValueError(f"basis has {basis.n_eigvecs} eigenvectors, asked for {n_eigvecs}")
        ax.plot(basis.t_norm, basis.shape(eigenvalues[:n_eigvecs]), label=f"{n_eigvecs} EV")
    ax.set_title("Figure 9 - pulse rebuilt from eigenvectors")
    ax.set_xlabel("normalised time t / duration (-)")
    ax.set_ylabel("normalised deceleration a duration / delta-V (-)")
    ax.legend()
    return _finish(fig, path)


def plot_yaw_scale_fit(histories: pd.DataFrame, factors: pd.Series, path) -> None:
    """Measured yaw rate against delta-V per test, with each test's fitted proportional line."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, (test_id, rows) in enumerate(histories.groupby("test_id", sort=True)):
        dv_mps = rows["delta_v_kmh"].to_numpy() / 3.6
        colour = f"C{k % 10}"
        ax.plot(dv_mps, rows["yaw_rate_deg_per_s"], ".", ms=3, color=colour)
        # factor is in (deg/ms)/(m/s) with the SAE sign: deg/s = -1000 * factor * dV in our frame
        line = -1000.0 * factors[test_id] * np.sort(dv_mps)
        ax.plot(np.sort(dv_mps), line, "-", lw=1, color=colour)
    ax.set_xlabel("delta-V [m/s]")
    ax.set_ylabel("yaw rate [deg/s] (+ = nose to the left)")
    ax.set_title(
        f"Yaw rate vs delta-V, {len(factors)} tests: factor {factors.mean():.4f} "
        f"+- {factors.std(ddof=1):.4f} (deg/ms)/(m/s)"
    )
    ax.plot([], [], "k.", label="measured")
    ax.plot([], [], "k-", label="per-test fit")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
