"""Figures of the phase-5 mechanism cases (thesis Figures 35-36 analog).

Each function saves one PNG at `path` and returns the path. A case is one row of the DOE peaks
table (results/mechanisms/doe_peaks.parquet): its peak rib strains with all loads
(rib_strain_*) and with the frontal restraint loads only (frontal_rib_strain_*). Where a grid
has no run of a class the figure says so instead of plotting (the workflow must not fail on a
grid without mechanism II).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless workflow: never open a display

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import risk  # noqa: E402
from .attribution import FRONTAL_SOURCES, MECHANISM_AGE_YEARS  # noqa: E402
from .tables import FAILED_LABEL, layout_table  # noqa: E402

RIB_LEVELS = np.arange(1, risk.N_RIB_LEVELS + 1)
SIDE_NAMES = {"in": "inboard", "out": "outboard"}
MECHANISM_NAMES = {
    "I": "mechanism I (belt and airbag)",
    "II": "mechanism II (side structure)",
    "I+II": "mechanisms I+II",
}


def _save(fig, path) -> Path:
    fig.savefig(Path(path), dpi=120)
    plt.close(fig)
    return Path(path)


def missing_case_message(label: str) -> str:
    return f"no mechanism-{label} run in this grid"


def plot_message(path, message: str, title: str = "") -> Path:
    """A PNG that only states `message` (a figure or snapshot with nothing to show)."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.set_axis_off()
    ax.text(0.5, 0.5, message, ha="center", va="center", fontsize=14, transform=ax.transAxes)
    if title:
        ax.set_title(title)
    return _save(fig, path)


def case_title(case, label: str) -> str:
    return (
        f"{MECHANISM_NAMES.get(label, label)}: delta-V {case['delta_v_kmh']:g} km/h, "
        f"PDOF {case['pdof_deg']:g} deg"
    )


def case_rib_strains(case) -> dict[str, dict[str, np.ndarray]]:
    """{side: {"all": strains, "frontal": strains}} in percent, ribs 1-12, side in / out."""
    out = {}
    for side in SIDE_NAMES:
        out[side] = {
            "all": np.array([case[f"rib_strain_{side}_{k}"] for k in RIB_LEVELS], float) * 100,
            "frontal": np.array([case[f"frontal_rib_strain_{side}_{k}"] for k in RIB_LEVELS], float)
            * 100,
        }
    return out


def plot_case_rib_strains(case, label: str, path, fit: risk.WeibullFit | None = None) -> Path:
    """Peak first principal strain per rib, inboard and outboard ribs 1-12, with all loads and
    with the frontal restraint loads only (belt, airbag, steering rim); the dashed line is the
    age-30 median failure strain of `fit`. `case` None draws the "no run" message."""
    if case is None:
        return plot_message(path, missing_case_message(label), MECHANISM_NAMES.get(label, label))
    strains = case_rib_strains(case)
    top = max(max(np.nanmax(s["all"]), np.nanmax(s["frontal"])) for s in strains.values())
    median = 100 * fit.median_strain(MECHANISM_AGE_YEARS) if fit is not None else np.nan
    top = max(top, median if np.isfinite(median) else 0.0) * 1.15 or 1.0
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 4.0), sharey=True)
    width = 0.4
    frontal = " + ".join(s.replace("_", " ") for s in FRONTAL_SOURCES)
    for ax, (side, values) in zip(axes, strains.items()):
        ax.bar(RIB_LEVELS - width / 2, values["all"], width, color="tab:red", label="all loads")
        ax.bar(
            RIB_LEVELS + width / 2,
            values["frontal"],
            width,
            color="tab:blue",
            label=f"frontal loads only ({frontal})",
        )
        if np.isfinite(median):
            ax.axhline(
                median,
                color="0.3",
                ls="--",
                lw=1,
                label=f"median failure strain, age {MECHANISM_AGE_YEARS:g}",
            )
        ax.set_xticks(RIB_LEVELS)
        ax.set_xlabel(f"{SIDE_NAMES[side]} rib")
        ax.set_ylim(0.0, top)
        ax.set_title(SIDE_NAMES[side])
    axes[0].set_ylabel("peak first principal strain (%)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    nfr = case.get("expected_nfr_age30", np.nan)
    sub = (
        f"side-structure share {case['side_share_ii']:.2f}, "
        f"side force {case['side_structure_force_kn']:.1f} kN, "
        f"expected NFR (age {MECHANISM_AGE_YEARS:g}) {nfr:.2f}"
    )
    fig.suptitle(f"{case_title(case, label)}\n{sub}", fontsize=10)
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    return _save(fig, path)


def plot_doe_heatmap(doe, path, age: float = 30.0, value: str = "p_ais3") -> Path:
    """Heat map of risk (PDOF rows x delta-V columns) with each cell's mechanism label; cells
    whose run failed are grey and say so (blank = cell not run)."""
    table = layout_table(doe, value, age)
    mech = layout_table(doe, "mechanism", age)
    sub = doe[np.isclose(doe["age_years"], age)]
    failed = {(r.pdof_deg, r.delta_v_kmh) for r in sub.itertuples() if not np.isfinite(r.p_ais3)}
    data = table.to_numpy(float)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    image = ax.imshow(np.ma.masked_invalid(data), cmap="viridis", vmin=0.0, vmax=1.0)
    for i, pdof in enumerate(table.index):
        for j, dv in enumerate(table.columns):
            if (pdof, dv) in failed:
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, color="0.75", hatch="//"))
                ax.text(j, i, FAILED_LABEL, ha="center", va="center", fontsize=8)
            elif np.isfinite(data[i, j]):
                colour = "black" if data[i, j] > 0.6 else "white"
                ax.text(j, i, f"{data[i, j]:.2f}\n{mech.iloc[i, j]}", ha="center",
                        va="center", fontsize=8, color=colour)  # fmt: skip
    ax.set_xticks(range(table.shape[1]), [f"{c:g}" for c in table.columns])
    ax.set_yticks(range(table.shape[0]), [f"{p:g}" for p in table.index])
    ax.set_xlabel("delta-V (km/h)")
    ax.set_ylabel("PDOF (deg)")
    label = {"p_ais3": "AIS3+ risk", "p_ais2": "AIS2+ risk"}.get(value, value)
    fig.colorbar(image, ax=ax, label=f"{label} (age {age:g})")
    ax.set_title(f"{label}, {age:g}-year-old, with mechanism I / II / I+II", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def label_snapshot(path, case, label: str, t_s: float | None) -> Path:
    """Add a title strip (case, class and rendered time) above a TinyRenderer snapshot."""
    image = plt.imread(Path(path))
    height, width = image.shape[:2]
    fig = plt.figure(figsize=(width / 100, height / 100 + 0.5), dpi=100)
    ax = fig.add_axes([0.0, 0.0, 1.0, height / (height + 50)])
    ax.imshow(image)
    ax.set_axis_off()
    when = f"peak chest load, {t_s * 1e3:.1f} ms" if t_s is not None else "end of run"
    fig.text(0.5, 1.0 - 25 / (height + 50), f"{case_title(case, label)} - {when}", ha="center",
             va="center", fontsize=11)  # fmt: skip
    fig.savefig(Path(path), dpi=100)
    plt.close(fig)
    return Path(path)
