"""Tables of the phase-5 DOE: layout tables, the published comparison and RMSE, delta-V at 50 %
risk, and their Markdown and CSV forms (thesis Tables 11-13 analog)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from .attribution import MECHANISM_AGE_YEARS
from .published import PUBLISHED_AIS3_AGE30, PUBLISHED_DV50_KMH

FAILED_LABEL = "failed"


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


def rmse_covered(comparison: pd.DataFrame) -> float:
    """RMSE over the compared cells (published_comparison); NaN without cells or if any model
    value is not finite (a failed run must not shrink the error by leaving the comparison)."""
    diff = comparison["difference"].to_numpy(float)
    if not diff.size or not np.all(np.isfinite(diff)):
        return float("nan")
    return float(np.sqrt(np.mean(np.square(diff))))


def rmse_ok_cells(comparison: pd.DataFrame) -> tuple[float, int]:
    """(RMSE, number of cells) over the compared cells whose run succeeded: a labelled
    supplement to rmse_covered when a run failed, never a replacement for it."""
    diff = comparison["difference"].to_numpy(float)
    diff = diff[np.isfinite(diff)]
    if not diff.size:
        return float("nan"), 0
    return float(np.sqrt(np.mean(np.square(diff)))), int(diff.size)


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


def mark_failed(table: pd.DataFrame, doe: pd.DataFrame, age: float) -> pd.DataFrame:
    """A layout table with the cells whose run failed (in the grid, NaN risk) set to "failed",
    so they do not read as cells not run."""
    sub = doe[np.isclose(doe["age_years"], age) & doe["p_ais3"].isna()]
    out = table.astype(object)
    for row in sub.itertuples(index=False):
        out.loc[row.pdof_deg, row.delta_v_kmh] = FAILED_LABEL
    return out


def difference_table(comparison: pd.DataFrame) -> pd.DataFrame:
    """Model minus published in the layout (published_comparison), failed runs "failed"."""
    diff = comparison.pivot(index="pdof_deg", columns="delta_v_kmh", values="difference")
    diff = diff.sort_index(ascending=False).sort_index(axis=1).astype(object)
    for row in comparison[comparison["difference"].isna()].itertuples(index=False):
        diff.loc[row.pdof_deg, row.delta_v_kmh] = FAILED_LABEL
    return diff


def rmse_text(comparison: pd.DataFrame) -> str:
    """The RMSE sentence of a comparison: over the cells the grid covers, or n/a with the RMSE
    over the cells whose run finished when a compared run failed."""
    if not len(comparison):
        return "The grid covers none of the published cells: no RMSE.\n"
    rmse = rmse_covered(comparison)
    n = len(comparison)
    text = f"RMSE over the {n} of {len(PUBLISHED_AIS3_AGE30)} published cells this grid covers: "
    if np.isfinite(rmse):
        return text + f"{rmse:.3f}\n"
    ok_rmse, n_ok = rmse_ok_cells(comparison)
    ok_text = f"{ok_rmse:.3f}" if n_ok else "n/a"
    return text + (f"n/a ({n - n_ok} compared run(s) failed); over the {n_ok} cells whose run "
                   f"finished: {ok_text}\n")  # fmt: skip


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
            out += ["\n## Model minus published\n\n", markdown_table(difference_table(comparison))]
        out.append("\n" + rmse_text(comparison))
    return "".join(out)
