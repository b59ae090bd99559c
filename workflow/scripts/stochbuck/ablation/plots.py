"""Figures of the boundary-condition ablation (thesis Figures 28 and 30 analogs).

Each function saves one PNG at `path` and returns a one-line caption for the log.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless workflow: never open a display

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from stochbuck.risk.plots import rib_pair_bars

from .errors import NFR_FLOOR
from .variants import VARIANT_LABELS, VARIANTS


def plot_error_vs_yaw(runs: pd.DataFrame, path: str | Path, nfr_floor: float = NFR_FLOOR) -> str:
    """Figure 28 analog: relative NFR error of each approximation against the yaw angle at peak
    chest load of the complete run, one panel per variant, coloured by PDOF."""
    for column in ("variant", "relative_error", "yaw_at_peak_deg", "pdof_deg", "in_relative_error"):
        if column not in runs.columns:
            raise ValueError(f"ablation runs table is missing column {column!r}")
    fig, axes = plt.subplots(1, len(VARIANTS), figsize=(12.0, 4.4), sharex=True, sharey=True)
    pdof = runs["pdof_deg"].to_numpy(dtype=float)
    vmin, vmax = (float(np.nanmin(pdof)), float(np.nanmax(pdof))) if len(runs) else (-45.0, 0.0)
    if vmin == vmax:
        vmin, vmax = vmin - 1.0, vmax + 1.0
    scatter = None
    for ax, variant in zip(axes, VARIANTS):
        rows = runs[runs["variant"] == variant]
        used = rows[rows["in_relative_error"]]
        scatter = ax.scatter(
            used["yaw_at_peak_deg"],
            100.0 * used["relative_error"],
            c=used["pdof_deg"],
            cmap="viridis",
            vmin=vmin,
            vmax=vmax,
            s=18,
            edgecolors="none",
        )
        ax.axhline(0.0, color="black", linewidth=0.8)
        n_failed = int((rows["status"] != "ok").sum())
        n_floor = int(((rows["status"] == "ok") & ~rows["in_relative_error"]).sum())
        mean = 100.0 * used["relative_error"].mean() if len(used) else np.nan
        ax.set_title(
            f"{VARIANT_LABELS[variant]}\nn = {len(used)}, mean {mean:+.1f} %\n"
            f"{n_floor} below NFR floor, {n_failed} failed",
            fontsize="medium",
        )
        ax.set_xlabel("yaw angle at peak chest load (deg)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("relative error in expected NFR (%)")
    if scatter is not None:
        fig.colorbar(scatter, ax=list(axes), label="PDOF (deg)", shrink=0.9)
    fig.suptitle("Error of the approximated boundary conditions vs yaw at peak chest load", y=1.08)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    n_samples = runs["sample"].nunique() if "sample" in runs.columns else len(runs)
    return (
        f"Relative error in expected NFR of the three approximations against the yaw angle at "
        f"peak chest load, {n_samples} samples (complete NFR >= {nfr_floor:g})."
    )


def plot_rib_change(change: pd.DataFrame, path: str | Path, variant: str = "no_yaw") -> str:
    """Figure 30 analog: mean change in fracture probability per rib level (approximation minus
    complete), inboard and outboard."""
    for column in ("inboard", "outboard"):
        if column not in change.columns:
            raise ValueError(f"rib-change table is missing column {column!r}")
    values = change[["inboard", "outboard"]].to_numpy(dtype=float)
    top = float(np.nanmax(np.abs(values), initial=0.0))
    top = top if top > 0.0 else 0.01
    total_in, total_out = float(np.nansum(values[:, 0])), float(np.nansum(values[:, 1]))
    rib_pair_bars(
        change,
        path,
        ylabel="mean change in fracture probability (-)",
        title=f"Per-rib change in fracture probability, {VARIANT_LABELS[variant]}",
        ylim=(-1.4 * top, 1.4 * top),
        totals_text=f"sum inboard: {total_in:+.3f}\nsum outboard: {total_out:+.3f}",
        totals_at_top=False,
        zero_line=True,
    )
    n_samples = change.attrs.get("n_samples")
    over = f" over {n_samples} samples" if n_samples is not None else ""
    return (
        f"Mean per-rib change in fracture probability{over}, {VARIANT_LABELS[variant]} minus "
        f"complete; summed {total_in:+.3f} inboard and {total_out:+.3f} outboard."
    )
