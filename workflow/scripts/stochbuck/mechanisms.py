"""Phase 5: injury mechanisms in near-side oblique crashes (Iraeus 2015, study.md Phase 5).

A design of experiments over delta-V x PDOF with nominal restraint parameters, run through the
buck, the rib cage and the strain-based risk chain, and a per-run classification of the injury
mechanism:

* (I)   belt and airbag loading: the restraint bends the ribs it crosses (inboard ribs 3-6,
        outboard ribs 1-4 in the thesis);
* (II)  the chest striking the side structure (door waist line or arm rest; arm-rest impacts bend
        the lower outboard ribs 9-11);
* (I+II) both contribute significantly.

Attribution (why not just "was there door contact"): the thorax load history records each
source separately, so the rib cage is replayed a second time with the frontal restraint loads
only (belt, airbag, steering rim). Per rib, the fracture probability the side loads add is
max(0, p_all - p_frontal); its sum over the 24 ribs divided by the expected number of fractured
ribs with all loads is the side-structure share of the injury. Contact alone is not enough:
at -45 deg the torso often touches the arm rest lightly after the belt has done the damage.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd

from . import risk
from .buck.run import run_sample
from .parameters import nominal_sample

DELTA_V_KMH = (30.0, 40.0, 50.0, 60.0, 70.0, 80.0)
PDOF_DEG = (-15.0, -25.0, -35.0, -45.0)
# (pdof_deg, delta_v_kmh) cells the thesis did not run (outside the field range): the blank
# cells of the study.md Phase 5 table
EXCLUDED_CELLS = ((-15.0, 30.0), (-35.0, 80.0), (-45.0, 70.0), (-45.0, 80.0))
# study.md Phase 5: published AIS3+ risk, 30-year-old, keyed (pdof_deg, delta_v_kmh)
PUBLISHED_AIS3_AGE30 = {
    (-15.0, 40.0): 0.00, (-15.0, 50.0): 0.08, (-15.0, 60.0): 0.28, (-15.0, 70.0): 0.68,
    (-15.0, 80.0): 0.90,
    (-25.0, 30.0): 0.00, (-25.0, 40.0): 0.00, (-25.0, 50.0): 0.15, (-25.0, 60.0): 0.42,
    (-25.0, 70.0): 0.95, (-25.0, 80.0): 0.99,
    (-35.0, 30.0): 0.00, (-35.0, 40.0): 0.59, (-35.0, 50.0): 0.84, (-35.0, 60.0): 0.95,
    (-35.0, 70.0): 0.99,
    (-45.0, 30.0): 0.01, (-45.0, 40.0): 0.70, (-45.0, 50.0): 0.93, (-45.0, 60.0): 1.00,
}  # fmt: skip
# study.md: delta-V at 50 % AIS3+ risk (30-year-old), km/h, as (low, high) per PDOF
PUBLISHED_DV50_KMH = {-15.0: (62.0, 65.0), -25.0: (62.0, 65.0), -35.0: (37.0, 38.0),
                      -45.0: (37.0, 38.0)}  # fmt: skip

DOE_COLUMNS = ["delta_v_kmh", "pdof_deg", "age_years", "p_ais2", "p_ais3", "expected_nfr",
               "mechanism"]  # fmt: skip
FRONTAL_SOURCES = ("belt", "airbag", "steering_rim")
# Mechanism II needs a torso-to-side-structure force of at least 1 kN: below that the contact is
# a graze (a pad force of 1 kN over the ~100 cm^2 a door or arm rest presses on the flank is
# ~0.1 MPa, the order of the flesh's own contact pressure under a belt at 2-3 kN), and the
# buck's compliant contacts report a few hundred newtons whenever the arm brushes the trunk
# against the trim.
SIDE_FORCE_THRESHOLD_KN = 1.0
# A source "contributes significantly" when it carries at least a quarter of the expected number
# of fractured ribs; the split I / I+II / II is at 25 % and 75 % side-structure share.
SHARE_SIGNIFICANT = 0.25
# Attribution is made on the per-rib fracture probabilities of a 30-year-old (the published
# table's age), so a run's mechanism does not depend on the age row it is reported in.
MECHANISM_AGE_YEARS = 30.0
# Below this expected NFR (all loads) the probabilities are too small to attribute; the share is
# then taken on the peak strains (the same max(0, all - frontal) sum over ribs, in strain).
NFR_FLOOR = 0.05


def doe_grid(
    delta_v_kmh: Sequence[float] = DELTA_V_KMH,
    pdof_deg: Sequence[float] = PDOF_DEG,
    excluded_cells: Iterable[tuple[float, float]] = EXCLUDED_CELLS,
) -> pd.DataFrame:
    """Cells (delta_v_kmh, pdof_deg), PDOF-major, without the excluded (pdof, delta-V) cells."""
    excluded = {(float(p), float(v)) for p, v in excluded_cells}
    rows = [
        (float(v), float(p))
        for p in pdof_deg
        for v in delta_v_kmh
        if (float(p), float(v)) not in excluded
    ]
    return pd.DataFrame(rows, columns=["delta_v_kmh", "pdof_deg"])


def side_structure_share(
    strain_all: np.ndarray, strain_frontal: np.ndarray, fit: risk.WeibullFit
) -> float:
    """Share of the injury that the side-structure loads add (see the module docstring)."""
    e_all = np.asarray(strain_all, float)
    e_front = np.asarray(strain_frontal, float)
    p_all = fit.cdf(e_all, MECHANISM_AGE_YEARS)
    p_front = fit.cdf(e_front, MECHANISM_AGE_YEARS)
    if p_all.sum() >= NFR_FLOOR:
        return float(np.clip(np.maximum(p_all - p_front, 0.0).sum() / p_all.sum(), 0.0, 1.0))
    if e_all.sum() <= 0.0:
        return 0.0
    return float(np.clip(np.maximum(e_all - e_front, 0.0).sum() / e_all.sum(), 0.0, 1.0))


def classify_mechanism(side_force_kn: float, share_ii: float) -> str:
    """I, II or I+II from the side-structure force and the side-structure share of injury."""
    if not (np.isfinite(side_force_kn) and side_force_kn >= SIDE_FORCE_THRESHOLD_KN):
        return "I"
    if share_ii < SHARE_SIGNIFICANT:
        return "I"
    if share_ii > 1.0 - SHARE_SIGNIFICANT:
        return "II"
    return "I+II"


def thorax_yaw_deg(history, t_ms: float) -> float:
    """Heading of the thorax's forward axis in the buck frame at t_ms (deg, + = towards the
    door), NaN without a time. Which face of the chest meets the side structure depends on it."""
    if history is None or not np.isfinite(t_ms) or not len(history.t_s):
        return float("nan")
    from .ribcage.replay import matrix_from_quat_xyzw

    k = int(np.argmin(np.abs(np.asarray(history.t_s) - t_ms * 1e-3)))
    forward = matrix_from_quat_xyzw(history.quat_xyzw[k])[:, 0]
    return float(np.degrees(np.arctan2(forward[1], forward[0])))


def run_doe(
    grid: pd.DataFrame,
    catalogue: dict,
    buck_config: dict,
    basis,
    rib_cage,
    ages: Sequence[float] = (30.0, 70.0),
    fit: risk.WeibullFit | None = None,
    client=None,
    progress=None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run every cell with nominal parameters; (peaks with delta_v_kmh/pdof_deg, doe table).

    The peaks table adds the frontal-only strains (frontal_rib_strain_*), side_share_ii and
    mechanism per run; the doe table has one row per cell and age (DOE_COLUMNS). A run that
    fails keeps its status and gets NaN risks and an empty mechanism.
    """
    from .ribcage.replay import replay_history

    fit = fit or risk.fit_weibull()
    strain_cols = risk.rib_columns()
    rows = []
    for i, cell in enumerate(grid.itertuples(index=False)):
        dv, pdof = float(cell.delta_v_kmh), float(cell.pdof_deg)
        sample = cell_sample(catalogue, dv, pdof, sample_id=i)
        result = run_sample(sample, buck_config, basis, client=client, rib_cage=rib_cage)
        row = dict(result.peaks)
        row.update(delta_v_kmh=dv, pdof_deg=pdof, side_share_ii=np.nan, mechanism="",
                   thorax_yaw_at_side_contact_deg=np.nan)  # fmt: skip
        if result.status == "ok":
            frontal = replay_history(rib_cage, result.thorax, sources=FRONTAL_SOURCES)
            e_front = np.array([frontal.peak_rib_strains[c] for c in strain_cols])
            e_all = np.array([row[c] for c in strain_cols], float)
            share = side_structure_share(e_all, e_front, fit)
            row.update({f"frontal_{c}": v for c, v in zip(strain_cols, e_front)})
            row["side_share_ii"] = share
            row["mechanism"] = classify_mechanism(row["side_structure_force_kn"], share)
            row["thorax_yaw_at_side_contact_deg"] = thorax_yaw_deg(
                result.thorax, row["side_structure_contact_ms"]
            )
        rows.append(row)
        if progress is not None:
            progress(row)
    peaks = pd.DataFrame(rows)
    peaks["side_structure_contact"] = peaks["side_structure_contact"].astype(bool)
    return peaks, doe_table(peaks, ages, fit)


def cell_sample(catalogue: dict, delta_v_kmh: float, pdof_deg: float, sample_id: int = 0) -> dict:
    """The sample a DOE cell runs: every parameter nominal except delta-V and PDOF."""
    sample = nominal_sample(
        catalogue, {"delta_v_kmh": float(delta_v_kmh), "pdof_deg": float(pdof_deg)}
    )
    sample["sample"] = int(sample_id)
    return sample


def doe_table(peaks: pd.DataFrame, ages: Sequence[float], fit: risk.WeibullFit) -> pd.DataFrame:
    """The doe table (DOE_COLUMNS, one row per cell and age) from a DOE peaks table.

    Rows sorted by age, PDOF (-15 first) and delta-V; failed runs keep NaN risks.
    """
    table = risk.risk_table(peaks, ages, fit)
    cells = peaks[["sample", "delta_v_kmh", "pdof_deg", "mechanism"]]
    doe = table.merge(cells, on="sample", how="left")[DOE_COLUMNS]
    doe = doe.sort_values(["age_years", "pdof_deg", "delta_v_kmh"], ascending=[True, False, True])
    return doe.reset_index(drop=True)


def dv50_by_pdof(doe: pd.DataFrame, age: float, column: str = "p_ais3") -> pd.Series:
    """Delta-V at 50 % risk per PDOF: linear interpolation at the first upward crossing of 0.5.

    NaN where the row never crosses 0.5 inside the grid (always below, or already at or above
    0.5 at its lowest delta-V).
    """
    sub = doe[np.isclose(doe["age_years"], age)]
    out = {}
    for pdof, row in sub.groupby("pdof_deg", sort=False):
        row = row.dropna(subset=[column]).sort_values("delta_v_kmh")
        v, p = row["delta_v_kmh"].to_numpy(float), row[column].to_numpy(float)
        value = np.nan
        if len(p) and p[0] < 0.5:
            above = np.flatnonzero(p >= 0.5)
            if above.size:
                j = above[0]
                value = v[j - 1] + (0.5 - p[j - 1]) * (v[j] - v[j - 1]) / (p[j] - p[j - 1])
        out[float(pdof)] = float(value)
    series = pd.Series(out, name=f"dv50_{column}_kmh")
    series.index.name = "pdof_deg"
    return series.sort_index(ascending=False)


def layout_table(doe: pd.DataFrame, value: str = "p_ais3", age: float = 30.0) -> pd.DataFrame:
    """Published layout: PDOF rows (-15 first) x delta-V columns; cells not run are absent."""
    sub = doe[np.isclose(doe["age_years"], age)]
    table = sub.pivot(index="pdof_deg", columns="delta_v_kmh", values=value)
    return table.sort_index(ascending=False).sort_index(axis=1)


def published_table() -> pd.DataFrame:
    """The published 30-year-old AIS3+ table in the same layout."""
    rows = [
        {"pdof_deg": p, "delta_v_kmh": v, "age_years": 30.0, "p_ais3": r}
        for (p, v), r in PUBLISHED_AIS3_AGE30.items()
    ]
    return layout_table(pd.DataFrame(rows), "p_ais3", 30.0)


def rmse_vs_published(doe: pd.DataFrame) -> float:
    """RMSE of the model's age-30 AIS3+ risk over the published cells.

    NaN if any published cell has no finite model value (a failed run must not shrink the
    error by leaving the comparison); a published cell missing from the table raises KeyError.
    """
    comparison = published_comparison(doe, 30.0)
    if len(comparison) < len(PUBLISHED_AIS3_AGE30):
        covered = set(zip(comparison["pdof_deg"], comparison["delta_v_kmh"]))
        missing = sorted(set(PUBLISHED_AIS3_AGE30) - covered)
        raise KeyError(f"DOE table has no age-30 row for published cell(s) {missing[:5]}")
    return rmse_covered(comparison)


def _fmt(value, digits: int) -> str:
    if isinstance(value, str):
        return value
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return ""
    return f"{value:.{digits}f}"


def markdown_table(table: pd.DataFrame, digits: int = 2, corner: str = "PDOF \\ dV") -> str:
    """A layout table as GitHub markdown (blank = cell not run)."""
    cols = [f"{c:g}" for c in table.columns]
    lines = [f"| {corner} | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for pdof, row in table.iterrows():
        cells = [_fmt(row[c], digits) for c in table.columns]
        lines.append(f"| {pdof:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_layout_csv(table: pd.DataFrame, path) -> None:
    """A layout table as CSV: first column pdof_deg, then one column per delta-V (km/h)."""
    out = table.copy()
    out.columns = [f"dv_{c:g}_kmh" for c in out.columns]
    out.index.name = "pdof_deg"
    out.to_csv(path, float_format="%.4f")


def plot_heatmap(doe: pd.DataFrame, path, age: float = 30.0, value: str = "p_ais3"):
    """Heat map of risk (PDOF rows x delta-V columns) with each cell's mechanism label."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = layout_table(doe, value, age)
    mech = layout_table(doe, "mechanism", age)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    data = table.to_numpy(float)
    image = ax.imshow(np.ma.masked_invalid(data), cmap="viridis", vmin=0.0, vmax=1.0)
    ax.set_xticks(range(table.shape[1]), [f"{c:g}" for c in table.columns])
    ax.set_yticks(range(table.shape[0]), [f"{p:g}" for p in table.index])
    ax.set_xlabel("delta-V (km/h)")
    ax.set_ylabel("PDOF (deg)")
    for i in range(table.shape[0]):
        for j in range(table.shape[1]):
            if np.isfinite(data[i, j]):
                colour = "black" if data[i, j] > 0.6 else "white"
                ax.text(j, i, f"{data[i, j]:.2f}\n{mech.iloc[i, j]}", ha="center",
                        va="center", fontsize=8, color=colour)  # fmt: skip
    fig.colorbar(image, ax=ax, label=f"{value} (age {age:g})")
    ax.set_title(f"{value} by cell, mechanism I / II / I+II")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


# ---- the `mechanisms` workflow target (rules/mechanisms.smk) --------------------------------


def grid_from_config(settings: dict) -> pd.DataFrame:
    """The DOE grid of config["mechanisms"] (delta_v_kmh, pdof_deg, excluded_cells)."""
    excluded = [(float(p), float(v)) for p, v in settings.get("excluded_cells") or []]
    return doe_grid(
        [float(v) for v in settings["delta_v_kmh"]],
        [float(p) for p in settings["pdof_deg"]],
        excluded,
    )


def combine_rows(parts: Iterable[pd.DataFrame], grid: pd.DataFrame) -> pd.DataFrame:
    """Per-PDOF-row DOE peaks -> one peaks table in grid order, `sample` renumbered 0..n-1.

    Every run starts from the same settled state in its own world, so a cell's peaks do not
    depend on which job (or which position in it) ran it; only the sample number does, and
    that is reassigned here from the grid. The parts must hold each grid cell exactly once.
    """
    peaks = pd.concat(list(parts), ignore_index=True)
    key = list(zip(peaks["pdof_deg"].astype(float), peaks["delta_v_kmh"].astype(float)))
    wanted = list(zip(grid["pdof_deg"].astype(float), grid["delta_v_kmh"].astype(float)))
    if len(set(key)) != len(key):
        raise ValueError("DOE rows hold a cell more than once")
    if set(key) != set(wanted):
        missing = sorted(set(wanted) - set(key))
        extra = sorted(set(key) - set(wanted))
        raise ValueError(f"DOE rows do not match the grid: missing {missing}, extra {extra}")
    position = {cell: i for i, cell in enumerate(wanted)}
    peaks = peaks.iloc[np.argsort([position[c] for c in key], kind="stable")]
    peaks = peaks.reset_index(drop=True)
    peaks["sample"] = np.arange(len(peaks))
    peaks["side_structure_contact"] = peaks["side_structure_contact"].astype(bool)
    return peaks


def published_comparison(doe: pd.DataFrame, age: float = 30.0) -> pd.DataFrame:
    """The published cells the grid covers: pdof_deg, delta_v_kmh, model_p_ais3,
    published_p_ais3, difference (model - published), PDOF-major as published."""
    model = doe[np.isclose(doe["age_years"], age)].set_index(["pdof_deg", "delta_v_kmh"])
    rows = []
    for (pdof, dv), published in PUBLISHED_AIS3_AGE30.items():
        if (pdof, dv) in model.index:
            value = float(model.loc[(pdof, dv), "p_ais3"])
            rows.append({"pdof_deg": pdof, "delta_v_kmh": dv, "model_p_ais3": value,
                         "published_p_ais3": published, "difference": value - published})  # fmt: skip
    columns = ["pdof_deg", "delta_v_kmh", "model_p_ais3", "published_p_ais3", "difference"]
    return pd.DataFrame(rows, columns=columns)


# Where mechanism II "starts" is read over the cells with an injury to attribute: at least one
# fractured rib expected (age 30, all loads). Below that the side share is a share of strain that
# breaks nothing (e.g. a 0.01 AIS3+ risk cell whose few hundredths of a rib come from the door).
ONSET_MIN_EXPECTED_NFR = 1.0
# study.md Phase 5: mechanism II starts between -25 and -35 deg
PUBLISHED_ONSET_PDOF_DEG = (-25.0, -35.0)


def mechanism_onset(
    doe: pd.DataFrame, min_expected_nfr: float = ONSET_MIN_EXPECTED_NFR
) -> pd.Series:
    """Per delta-V (age-30 rows): the smallest |PDOF| whose cell is II or I+II and has at least
    min_expected_nfr expected fractured ribs; NaN where no such cell was run."""
    sub = doe[np.isclose(doe["age_years"], MECHANISM_AGE_YEARS)]
    out = {}
    for dv, rows in sub.groupby("delta_v_kmh"):
        hit = rows[
            rows["mechanism"].isin(["II", "I+II"]) & (rows["expected_nfr"] >= min_expected_nfr)
        ]
        out[float(dv)] = float(hit["pdof_deg"].max()) if len(hit) else np.nan
    return pd.Series(out, name="mechanism_ii_from_pdof_deg")


def onset_matches_published(onset: pd.Series) -> bool:
    """True if the onset (mechanism_onset) lies between -25 and -35 deg at every delta-V where
    mechanism II occurs, moves to smaller |PDOF| as delta-V rises (never back) and does so at
    least once: "starts between -25 and -35 deg, earlier (smaller angle) at higher delta-V"."""
    angles = onset.dropna().sort_index().abs().to_numpy(float)
    low, high = sorted(abs(a) for a in PUBLISHED_ONSET_PDOF_DEG)
    if angles.size < 2 or np.any(angles < low) or np.any(angles > high):
        return False
    return bool(np.all(np.diff(angles) <= 0.0) and angles[-1] < angles[0])


def rmse_covered(comparison: pd.DataFrame) -> float:
    """RMSE over the compared cells (published_comparison); NaN without cells or if any model
    value is not finite (a failed run must not shrink the error by leaving the comparison)."""
    diff = comparison["difference"].to_numpy(float)
    if not diff.size or not np.all(np.isfinite(diff)):
        return float("nan")
    return float(np.sqrt(np.mean(np.square(diff))))


def dv50_table(doe: pd.DataFrame, ages: Sequence[float]) -> pd.DataFrame:
    """Delta-V at 50 % AIS3+ risk per PDOF and age (dv50_by_pdof), with a note where the row
    does not cross 0.5 inside the grid and, at age 30, the published range beside it."""
    rows = []
    for age in ages:
        dv50 = dv50_by_pdof(doe, float(age))
        layout = layout_table(doe, "p_ais3", float(age))
        for pdof, value in dv50.items():
            row = layout.loc[pdof].dropna()
            if np.isfinite(value):
                note = ""
            elif len(row) and row.iloc[0] >= 0.5:
                note = f"at or above 0.5 already at {row.index[0]:g} km/h"
            else:
                note = "below 0.5 over the grid"
            low, high = PUBLISHED_DV50_KMH.get(float(pdof), (np.nan, np.nan))
            if not np.isclose(float(age), 30.0):
                low = high = np.nan
            rows.append({"pdof_deg": float(pdof), "age_years": float(age), "dv50_kmh": value,
                         "note": note, "published_dv50_low_kmh": low,
                         "published_dv50_high_kmh": high})  # fmt: skip
    return pd.DataFrame(rows)


def expected_nfr_at(peaks: pd.DataFrame, fit: risk.WeibullFit, age: float) -> pd.Series:
    """Expected number of fractured ribs per run at one age (NaN for failed runs)."""
    table = risk.risk_table(peaks, [age], fit)
    return pd.Series(table["expected_nfr"].to_numpy(float), index=peaks.index)


def pick_cases(peaks: pd.DataFrame, fit: risk.WeibullFit) -> dict[str, pd.Series | None]:
    """The illustrative run of mechanism I and of mechanism II: among the "ok" runs of each
    class, the one with the highest expected NFR at MECHANISM_AGE_YEARS (the first in grid
    order on a tie); None where the grid has no run of that class."""
    nfr = expected_nfr_at(peaks, fit, MECHANISM_AGE_YEARS)
    cases: dict[str, pd.Series | None] = {}
    for label in ("I", "II"):
        mask = (peaks["status"] == "ok") & (peaks["mechanism"] == label) & nfr.notna()
        if not mask.any():
            cases[label] = None
            continue
        index = nfr[mask].idxmax()
        case = peaks.loc[index].copy()
        case["expected_nfr_age30"] = float(nfr[index])
        cases[label] = case
    return cases


def rmse_ok_cells(comparison: pd.DataFrame) -> tuple[float, int]:
    """(RMSE, number of cells) over the compared cells whose run succeeded: a labelled
    supplement to rmse_covered when a run failed, never a replacement for it."""
    diff = comparison["difference"].to_numpy(float)
    diff = diff[np.isfinite(diff)]
    if not diff.size:
        return float("nan"), 0
    return float(np.sqrt(np.mean(np.square(diff)))), int(diff.size)


FAILED_LABEL = "failed"


def mark_failed(table: pd.DataFrame, doe: pd.DataFrame, age: float) -> pd.DataFrame:
    """A layout table with the cells whose run failed (in the grid, NaN risk) set to "failed",
    so they do not read as cells not run."""
    sub = doe[np.isclose(doe["age_years"], age) & doe["p_ais3"].isna()]
    out = table.astype(object)
    for row in sub.itertuples(index=False):
        out.loc[row.pdof_deg, row.delta_v_kmh] = FAILED_LABEL
    return out


def age_tables_markdown(
    doe: pd.DataFrame, age: float, comparison: pd.DataFrame | None = None
) -> str:
    """Tables 11-13 analog for one age as markdown: AIS3+, AIS2+, expected NFR and mechanism per
    cell; with `comparison` (published_comparison) also the published 30-year-old table, the
    model minus published and the RMSE over the cells compared. Cells whose run failed read
    "failed"; blank cells were not run."""

    def table(value: str) -> str:
        return markdown_table(mark_failed(layout_table(doe, value, age), doe, age))

    out = [f"# Phase 5 DOE: near-side oblique crashes, {age:g}-year-old occupant\n\n",
           "Nominal parameters in every cell; PDOF rows x delta-V (km/h) columns, blank = cell "
           f"not run, {FAILED_LABEL} = the run did not finish (status in doe_peaks.parquet). "
           "Mechanism: I = belt and airbag, II = side structure, I+II = both (attributed at age "
           f"{MECHANISM_AGE_YEARS:g}, so the same at every age).\n\n",
           "## AIS3+ risk\n\n", table("p_ais3"), "\n## AIS2+ risk\n\n", table("p_ais2"),
           "\n## Expected number of fractured ribs\n\n", table("expected_nfr"),
           "\n## Mechanism\n\n", table("mechanism")]  # fmt: skip
    if comparison is not None:
        out += ["\n## Published AIS3+ risk, 30-year-old (Iraeus 2015)\n\n",
                markdown_table(published_table())]  # fmt: skip
        if len(comparison):
            diff = comparison.pivot(index="pdof_deg", columns="delta_v_kmh", values="difference")
            diff = diff.sort_index(ascending=False).sort_index(axis=1).astype(object)
            for row in comparison[comparison["difference"].isna()].itertuples(index=False):
                diff.loc[row.pdof_deg, row.delta_v_kmh] = FAILED_LABEL
            rmse = rmse_covered(comparison)
            n = len(comparison)
            out += ["\n## Model minus published\n\n", markdown_table(diff),
                    f"\nRMSE over the {n} of {len(PUBLISHED_AIS3_AGE30)} published cells this "
                    "grid covers: "]  # fmt: skip
            if np.isfinite(rmse):
                out.append(f"{rmse:.3f}\n")
            else:
                ok_rmse, n_ok = rmse_ok_cells(comparison)
                ok_text = f"{ok_rmse:.3f}" if n_ok else "n/a"
                out.append(f"n/a ({n - n_ok} compared run(s) failed); over the {n_ok} cells "
                           f"whose run finished: {ok_text}\n")  # fmt: skip
        else:
            out.append("\nThe grid covers none of the published cells: no RMSE.\n")
    return "".join(out)


def snapshot_case(case, catalogue: dict, buck_config: dict, basis, path) -> float | None:
    """Render a DOE run at its peak chest load (as `stochbuck run-case --image`): rerun the
    cell's nominal sample up to peak_chest_load_ms and save the TinyRenderer PNG at `path`.
    Returns the time rendered (s), None when the run had no peak time (rendered at its end)."""
    t_peak = float(case["peak_chest_load_ms"])
    stop = t_peak * 1e-3 if np.isfinite(t_peak) else None
    sample = cell_sample(catalogue, case["delta_v_kmh"], case["pdof_deg"], int(case["sample"]))
    run_sample(sample, buck_config, basis, stop_at_s=stop, image_path=str(path))
    return stop
