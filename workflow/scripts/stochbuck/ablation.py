"""Boundary-condition ablation (Iraeus & Lindquist 2014; study.md, Phase 5).

A random subset of the simulated population is rerun with three approximated boundary
conditions and its expected number of fractured ribs (NFR) compared with the complete one:

* ``no_yaw``          (a) the vehicle does not yaw: ``yaw_scale`` = 0;
* ``constant_angle``  (b) the vehicle yaws but the pulse keeps one vehicle-frame angle,
                      atan(dVy/dVx) of the complete boundary condition at the time of peak chest
                      load (sample key ``pulse_angle_deg``);
* ``no_ip_intrusion`` (c) the instrument panel does not intrude: ``ip_intrusion_mm`` = 0.

The complete boundary condition is the population's own run (``peaks.parquet``): the crash force
stays fixed in the ground frame at the PDOF while the vehicle yaws, so its vehicle-frame angle
turns with the yaw (stochbuck.buck.kinematics).

Choices (documented here and in the Table 9 notes):

* Subset: every sample whose complete run has status "ok" gets a key u = U(0, 1) from its own
  stream ``numpy.random.default_rng([seed, sample])``; the ``n_samples`` smallest keys are
  chosen. The choice depends only on the seed and the set of eligible sample ids (not on row
  order or batching), and a smaller subset is contained in a larger one.
* Expected NFR: the 24 per-rib Weibull fracture probabilities at the occupant's age (each
  sample's own ``age_years``, or one configured age), summed (stochbuck.risk).
* Relative error: (NFR_approx - NFR_complete) / NFR_complete per sample. It is undefined for a
  complete NFR of (nearly) zero and would be dominated by noise near it, so samples whose
  complete NFR is below ``NFR_FLOOR`` are left out of the relative error (counted as
  ``n_below_floor``) but kept in the absolute differences, which use every pair of ok runs.
* Failed reruns keep their status, get NaN NFR and are counted (``n_failed``), never dropped.
* Confidence interval: 95 % percentile bootstrap of the mean relative error, resampling samples
  with replacement, one seeded stream per (variant, PDOF band) cell.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from . import risk

VARIANTS = ("no_yaw", "constant_angle", "no_ip_intrusion")
VARIANT_LABELS = {
    "no_yaw": "(a) without yaw",
    "constant_angle": "(b) constant pulse angle",
    "no_ip_intrusion": "(c) without IP intrusion",
}
COMPLETE = "complete"
# Complete expected NFR (ribs) below which a sample's relative error is not formed: a tenth of a
# fractured rib is the level at which the AIS2+ risk (NFR >= 2) is still below 1 % for the
# Poisson-binomial of a few loaded ribs, i.e. a practically uninjured occupant whose relative
# error would only measure noise in a near-zero denominator.
NFR_FLOOR = 0.1
CONFIDENCE_LEVEL = 0.95
OVERALL_BAND = "all"
OUTSIDE_BAND = "outside bands"

SUBSET_COLUMNS = ["sample", "peak_chest_load_ms", "yaw_at_peak_deg", "pulse_angle_deg"]
RUN_COLUMNS = [
    "sample",
    "variant",
    "status",
    "expected_nfr",
    "complete_nfr",
    "relative_error",
    "yaw_at_peak_deg",
    "pulse_angle_deg",
    "nfr_difference",
    "abs_nfr_difference",
    "in_relative_error",
    "bc_changed",
    "pdof_deg",
    "pdof_band",
    "delta_v_kmh",
    "ip_intrusion_mm",
    "age_years",
]
TABLE_COLUMNS = [
    "variant",
    "pdof_band",
    "n",
    "mean_relative_error",
    "ci_low",
    "ci_high",
    "mean_abs_nfr_difference",
    "mean_nfr_difference",
    "mean_complete_nfr",
    "n_runs",
    "n_failed",
    "n_below_floor",
    "n_bc_changed",
]


def check_variant(variant: str) -> None:
    if variant not in VARIANTS:
        raise ValueError(f"unknown ablation variant {variant!r}; expected one of {VARIANTS}")


# --- subset -------------------------------------------------------------------------------


def selection_keys(sample_ids, seed: int) -> np.ndarray:
    """One U(0, 1) key per sample id from its own stream default_rng([seed, sample])."""
    ids = np.asarray(sample_ids, dtype=np.int64)
    if np.any(ids < 0):
        raise ValueError("sample ids must be non-negative integers")
    return np.array([np.random.default_rng([int(seed), int(s)]).random() for s in ids])


def choose_subset(peaks: pd.DataFrame, n_samples: int, seed: int) -> tuple[np.ndarray, dict]:
    """Sample ids (sorted) of the ablation subset, and a summary of the choice.

    Eligible: samples whose complete run has status "ok". If fewer than `n_samples` are
    eligible, all of them are used (summary["all_used"] is True; the rule logs it).
    """
    for column in ("sample", "status"):
        if column not in peaks.columns:
            raise ValueError(f"peaks table is missing column {column!r}")
    if n_samples < 1:
        raise ValueError(f"n_samples must be >= 1, got {n_samples}")
    ids = peaks["sample"].to_numpy(dtype=np.int64)
    if len(np.unique(ids)) != len(ids):
        raise ValueError("peaks table has duplicate sample ids")
    eligible = np.sort(ids[(peaks["status"] == "ok").to_numpy()])
    summary = {
        "n_population": int(len(ids)),
        "n_eligible": int(eligible.size),
        "n_requested": int(n_samples),
        "all_used": bool(eligible.size <= n_samples),
    }
    if eligible.size == 0:
        raise ValueError("no complete run has status 'ok': nothing to ablate")
    if eligible.size <= n_samples:
        chosen = eligible
    else:
        keys = selection_keys(eligible, seed)
        # stable sort on (key, sample id): ties (never seen in practice) go to the lower id
        order = np.lexsort((eligible, keys))
        chosen = np.sort(eligible[order[:n_samples]])
    summary["n_chosen"] = int(chosen.size)
    return chosen, summary


def yaw_at_time_deg(sample: dict, basis, solver: dict, t_s: float) -> float:
    """Yaw angle (deg, + = nose to the left) of a sample's complete boundary condition at t_s."""
    from .buck.kinematics import complete_motion

    return complete_motion(sample, basis, solver, t_s).yaw_deg(t_s)


def subset_table(
    samples: pd.DataFrame, peaks: pd.DataFrame, sample_ids, basis, solver: dict
) -> pd.DataFrame:
    """Design rows of the subset (sorted by sample) with, from the complete run: the time of peak
    chest load, the yaw angle then and the constant vehicle-frame pulse angle of ablation (b)."""
    from .buck.kinematics import complete_motion

    ids = np.sort(np.asarray(sample_ids, dtype=np.int64))
    design = samples.set_index("sample")
    complete = peaks.set_index("sample")
    for name, table in (("design", design), ("peaks", complete)):
        missing = sorted(set(ids) - set(table.index))
        if missing:
            raise ValueError(f"{name} table has no row for sample(s) {missing[:5]}")
    if (complete.loc[ids, "status"] != "ok").any():
        raise ValueError("the ablation subset may only hold samples whose complete run is 'ok'")
    rows = design.loc[ids].reset_index()
    if "pulse_angle_deg" in rows.columns:
        raise ValueError("design table already has a pulse_angle_deg column")
    peak_ms = complete.loc[ids, "peak_chest_load_ms"].to_numpy(dtype=float)
    if not np.all(np.isfinite(peak_ms)):
        bad = ids[~np.isfinite(peak_ms)]
        raise ValueError(f"complete run of sample(s) {bad[:5].tolist()} has no peak chest load")
    yaw, angle = [], []
    for record, t_ms in zip(rows.to_dict("records"), peak_ms):
        t_s = t_ms * 1e-3
        motion = complete_motion(record, basis, solver, t_s)  # one build for both readings
        yaw.append(motion.yaw_deg(t_s))
        angle.append(motion.vehicle_pulse_angle_deg(t_s))
    rows["peak_chest_load_ms"] = peak_ms
    rows["yaw_at_peak_deg"] = yaw
    rows["pulse_angle_deg"] = angle
    return rows


def variant_samples(subset: pd.DataFrame, variant: str, parameters: Sequence[str]) -> pd.DataFrame:
    """The sample table to rerun for one variant: the design columns `parameters` (plus
    `sample`), with the variant's override; (b) adds the sample key `pulse_angle_deg`."""
    check_variant(variant)
    columns = ["sample", *[p for p in parameters if p not in ("sample", "pulse_angle_deg")]]
    missing = [c for c in columns if c not in subset.columns]
    if missing:
        raise ValueError(f"subset table is missing column(s) {missing}")
    table = subset[columns].sort_values("sample", ignore_index=True).copy()
    if variant == "no_yaw":
        table["yaw_scale"] = 0.0
    elif variant == "no_ip_intrusion":
        table["ip_intrusion_mm"] = 0.0
    else:
        angle = subset.sort_values("sample")["pulse_angle_deg"].to_numpy(dtype=float)
        if not np.all(np.isfinite(angle)):
            # a NaN angle would silently fall back to the complete boundary condition
            raise ValueError("constant_angle variant needs a finite pulse_angle_deg per sample")
        table["pulse_angle_deg"] = angle
    return table


def batch_rows(table: pd.DataFrame, batch: int, batch_size: int) -> pd.DataFrame:
    """Rows of one rerun batch (by sample order); a batch past the end is empty."""
    ordered = table.sort_values("sample", ignore_index=True)
    return ordered.iloc[batch * batch_size : (batch + 1) * batch_size]


def gather_variant(batches: Sequence[pd.DataFrame], expected_ids) -> pd.DataFrame:
    """One peaks table from the batch tables; every expected sample exactly once."""
    frames = [b for b in batches if len(b)]
    if not frames:
        raise ValueError("no rerun rows at all")
    peaks = pd.concat(frames, ignore_index=True).sort_values("sample", ignore_index=True)
    got, want = peaks["sample"].tolist(), sorted(int(s) for s in expected_ids)
    if got != want:
        raise ValueError(
            f"rerun samples {sorted(set(want) ^ set(got))[:5]} missing or duplicated "
            f"({len(got)} rows for {len(want)} samples)"
        )
    return peaks


# --- expected NFR and errors ----------------------------------------------------------------


def nfr_table(peaks: pd.DataFrame, age_years, fit: risk.WeibullFit) -> pd.DataFrame:
    """sample, status, expected_nfr and the 24 per-rib probabilities p_rib_* (NaN if not ok).

    `age_years`: a number for every row, or an array aligned with the rows of `peaks`.
    """
    strain_cols, prob_cols = risk.rib_columns(), risk.rib_columns("p_rib")
    for column in ["sample", "status", *strain_cols]:
        if column not in peaks.columns:
            raise ValueError(f"peaks table is missing column {column!r}")
    peaks = peaks.reset_index(drop=True)
    ages = np.broadcast_to(np.asarray(age_years, dtype=float), (len(peaks),))
    ok = (peaks["status"] == "ok").to_numpy()
    p_rib = np.full((len(peaks), len(strain_cols)), np.nan)
    if ok.any():
        strain = peaks.loc[ok, strain_cols].to_numpy(dtype=float)
        p_rib[ok] = risk.rib_fracture_probability(strain, ages[ok, None], fit, strain_cols)
    out = pd.DataFrame(
        {
            "sample": peaks["sample"].to_numpy(),
            "status": peaks["status"].to_numpy(),
            "age_years": ages,
            "expected_nfr": np.where(ok, np.nansum(p_rib, axis=1), np.nan),
        }
    )
    return pd.concat([out, pd.DataFrame(p_rib, columns=prob_cols)], axis=1)


def pdof_bands(edges: Sequence[float]) -> list[str]:
    edges = [float(e) for e in edges]
    if len(edges) < 2 or np.any(np.diff(edges) <= 0.0):
        raise ValueError(f"pdof_band_edges_deg must rise strictly, got {edges}")
    labels = [f"[{a:g}, {b:g})" for a, b in zip(edges[:-2], edges[1:-1])]
    return [*labels, f"[{edges[-2]:g}, {edges[-1]:g}]"]


def pdof_band(pdof_deg, edges: Sequence[float]) -> np.ndarray:
    """Band label per PDOF: [a, b) intervals, the last one closed; else OUTSIDE_BAND."""
    labels = pdof_bands(edges)
    pdof = np.asarray(pdof_deg, dtype=float)
    index = np.searchsorted(np.asarray(edges, dtype=float), pdof, side="right") - 1
    index = np.where(pdof == float(edges[-1]), len(labels) - 1, index)
    inside = (index >= 0) & (index < len(labels))
    names = np.asarray(labels, dtype=object)[np.clip(index, 0, len(labels) - 1)]
    return np.where(inside, names, OUTSIDE_BAND)


def ablation_runs(
    subset: pd.DataFrame,
    complete: pd.DataFrame,
    variants: Mapping[str, pd.DataFrame],
    fit: risk.WeibullFit,
    age_years: float | None = None,
    band_edges: Sequence[float] = (-90, -30, -10, 10, 30, 90),
    nfr_floor: float = NFR_FLOOR,
) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """One row per (subset sample, variant) (RUN_COLUMNS), and the per-rib probability tables
    (nfr_table) of "complete" and every variant, indexed by sample.

    `complete` is the population's peaks table (only the subset's rows are used); `variants`
    maps variant name -> its rerun peaks table. age_years None = each sample's own age_years.
    """
    subset = subset.sort_values("sample", ignore_index=True)
    ids = subset["sample"].to_numpy()
    ages = subset["age_years"].to_numpy(dtype=float) if age_years is None else float(age_years)
    complete_rows = complete.set_index("sample").loc[ids].reset_index()
    tables = {COMPLETE: nfr_table(complete_rows, ages, fit).set_index("sample")}
    if (tables[COMPLETE]["status"] != "ok").any():
        raise ValueError("every subset sample needs an 'ok' complete run")
    base = subset[["sample", "pdof_deg", "delta_v_kmh", "ip_intrusion_mm", "yaw_scale"]]
    nfr_complete = tables[COMPLETE]["expected_nfr"].to_numpy()
    blocks = []
    for variant in VARIANTS:
        if variant not in variants:
            raise ValueError(f"no rerun table for variant {variant!r}")
        peaks = variants[variant]
        got = sorted(peaks["sample"].tolist())
        if got != ids.tolist():
            raise ValueError(f"variant {variant!r}: rerun samples differ from the subset")
        rows = peaks.set_index("sample").loc[ids].reset_index()
        table = nfr_table(rows, ages, fit).set_index("sample")
        tables[variant] = table
        nfr = table["expected_nfr"].to_numpy()
        ok = (table["status"] == "ok").to_numpy()
        diff = nfr - nfr_complete
        use = ok & (nfr_complete >= nfr_floor)
        rel = np.where(use, diff / np.where(use, nfr_complete, 1.0), np.nan)
        if variant == "no_yaw":
            changed = base["yaw_scale"].to_numpy(dtype=float) != 0.0
        elif variant == "no_ip_intrusion":
            changed = base["ip_intrusion_mm"].to_numpy(dtype=float) > 0.0
        else:
            # the held angle equals the complete one only without yaw and at exactly the PDOF
            changed = (base["yaw_scale"].to_numpy(dtype=float) != 0.0) | (
                subset["pulse_angle_deg"].to_numpy(dtype=float)
                != base["pdof_deg"].to_numpy(dtype=float)
            )
        blocks.append(
            pd.DataFrame(
                {
                    "sample": ids,
                    "variant": variant,
                    "status": table["status"].to_numpy(),
                    "expected_nfr": nfr,
                    "complete_nfr": nfr_complete,
                    "relative_error": rel,
                    "yaw_at_peak_deg": subset["yaw_at_peak_deg"].to_numpy(dtype=float),
                    "pulse_angle_deg": subset["pulse_angle_deg"].to_numpy(dtype=float),
                    "nfr_difference": diff,
                    "abs_nfr_difference": np.abs(diff),
                    "in_relative_error": use,
                    "bc_changed": changed,
                    "pdof_deg": base["pdof_deg"].to_numpy(dtype=float),
                    "pdof_band": pdof_band(base["pdof_deg"], band_edges),
                    "delta_v_kmh": base["delta_v_kmh"].to_numpy(dtype=float),
                    "ip_intrusion_mm": base["ip_intrusion_mm"].to_numpy(dtype=float),
                    "age_years": table["age_years"].to_numpy(dtype=float),
                }
            )
        )
    runs = pd.concat(blocks, ignore_index=True)[RUN_COLUMNS]
    return runs, tables


def bootstrap_mean_ci(
    values, n_bootstrap: int, seed, level: float = CONFIDENCE_LEVEL
) -> tuple[float, float, float]:
    """(mean, low, high): percentile bootstrap CI of the mean (NaN for no values).

    `seed` is anything numpy.random.default_rng accepts (an int or a list of ints).
    """
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return np.nan, np.nan, np.nan
    if n_bootstrap < 1:
        raise ValueError(f"n_bootstrap must be >= 1, got {n_bootstrap}")
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, x.size, size=(n_bootstrap, x.size))].mean(axis=1)
    alpha = 0.5 * (1.0 - level)
    low, high = np.quantile(means, [alpha, 1.0 - alpha])
    return float(x.mean()), float(low), float(high)


def relative_error_table(
    runs: pd.DataFrame, band_edges: Sequence[float], n_bootstrap: int, seed: int
) -> pd.DataFrame:
    """Thesis Table 9 analog: per variant and PDOF band (and over all bands) the mean relative
    error with its bootstrap CI, the mean absolute and signed NFR differences and the counts.

    n = samples in the relative error; n_runs = subset samples in the cell; n_failed = reruns
    that are not ok; n_below_floor = ok reruns left out because the complete NFR < NFR_FLOOR.
    """
    bands = [*pdof_bands(band_edges), OVERALL_BAND]
    if (runs["pdof_band"] == OUTSIDE_BAND).any():
        bands.insert(-1, OUTSIDE_BAND)
    rows = []
    for v_index, variant in enumerate(VARIANTS):
        in_variant = runs[runs["variant"] == variant]
        for b_index, band in enumerate(bands):
            cell = in_variant if band == OVERALL_BAND else in_variant[in_variant.pdof_band == band]
            ok = cell["status"] == "ok"
            used = cell.loc[cell["in_relative_error"], "relative_error"]
            mean, low, high = bootstrap_mean_ci(used, n_bootstrap, [int(seed), v_index, b_index])
            diff = cell.loc[ok, "nfr_difference"]
            rows.append(
                {
                    "variant": variant,
                    "pdof_band": band,
                    "n": int(used.notna().sum()),
                    "mean_relative_error": mean,
                    "ci_low": low,
                    "ci_high": high,
                    "mean_abs_nfr_difference": float(diff.abs().mean()) if len(diff) else np.nan,
                    "mean_nfr_difference": float(diff.mean()) if len(diff) else np.nan,
                    "mean_complete_nfr": (
                        float(cell.loc[ok, "complete_nfr"].mean()) if ok.any() else np.nan
                    ),
                    "n_runs": int(len(cell)),
                    "n_failed": int((~ok).sum()),
                    "n_below_floor": int((ok & ~cell["in_relative_error"]).sum()),
                    "n_bc_changed": int(cell["bc_changed"].sum()),
                }
            )
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


def rib_probability_change(tables: Mapping[str, pd.DataFrame], variant: str) -> pd.DataFrame:
    """Thesis Figure 30 analog: mean change p_variant - p_complete per rib level, inboard and
    outboard, over the samples whose complete and rerun are both ok (attrs: n_samples)."""
    check_variant(variant)
    complete, approx = tables[COMPLETE], tables[variant]
    approx = approx.loc[complete.index]
    ok = (complete["status"] == "ok") & (approx["status"] == "ok")
    levels = range(1, risk.N_RIB_LEVELS + 1)
    change = pd.DataFrame(
        {
            name: [
                float(
                    (
                        approx.loc[ok, f"p_rib_{side}_{k}"] - complete.loc[ok, f"p_rib_{side}_{k}"]
                    ).mean()
                )
                for k in levels
            ]
            for side, name in (("in", "inboard"), ("out", "outboard"))
        },
        index=pd.Index(levels, name="rib_level"),
    )
    change.attrs.update(n_samples=int(ok.sum()), variant=variant)
    return change


def rib_change_table(tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per-rib mean probability change of every variant, long format (variant, rib_level,
    inboard, outboard, n_samples)."""
    blocks = []
    for variant in VARIANTS:
        change = rib_probability_change(tables, variant)
        n_samples = change.attrs["n_samples"]
        change = change.reset_index()
        change.insert(0, "variant", variant)
        change["n_samples"] = n_samples
        blocks.append(change)
    return pd.concat(blocks, ignore_index=True)


# --- report -------------------------------------------------------------------------------


def consistency_check(runs: pd.DataFrame) -> tuple[int, float]:
    """(number of ok reruns whose boundary condition equals the complete one, their largest
    |NFR difference|). The buck is deterministic, so the difference is 0 unless the complete
    runs are stale against the buck code (Snakemake does not track the package's code)."""
    same = runs[(~runs["bc_changed"].astype(bool)) & (runs["status"] == "ok")]
    return len(same), float(same["abs_nfr_difference"].max()) if len(same) else 0.0


def _fmt(value, spec: str) -> str:
    return "-" if value is None or not np.isfinite(value) else format(value, spec)


def table_markdown(
    table: pd.DataFrame,
    runs: pd.DataFrame,
    subset_summary: Mapping | None = None,
    n_bootstrap: int | None = None,
    seed: int | None = None,
    age_years: float | None = None,
    nfr_floor: float = NFR_FLOOR,
) -> str:
    """The Table 9 analog as Markdown, with the choices and counts needed to read it."""
    lines = [
        "# Boundary-condition approximations: error in expected NFR (thesis Table 9 analog)",
        "",
        "Relative error = (NFR_approx - NFR_complete) / NFR_complete per sample, mean over the "
        f"samples of the cell with a {CONFIDENCE_LEVEL:.0%} percentile bootstrap CI "
        f"({n_bootstrap if n_bootstrap is not None else '?'} resamples, seed "
        f"{seed if seed is not None else '?'}). Samples whose complete expected NFR is below "
        f"{nfr_floor:g} ribs are left out of the relative error (n_below_floor) but kept in the "
        "mean absolute and signed NFR differences, which use every pair of ok runs. Failed "
        "reruns keep their status and are counted (n_failed).",
        "",
        "Age: "
        + (
            "each sample's own age_years."
            if age_years is None
            else f"{float(age_years):g} years for every sample."
        ),
        "",
        "| variant | PDOF band (deg) | n | mean rel. error | 95 % CI | mean abs. dNFR "
        "| mean dNFR | mean complete NFR | runs | failed | below floor | BC changed |",
        "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in table.itertuples():
        ci = (
            f"[{_fmt(row.ci_low, '+.3f')}, {_fmt(row.ci_high, '+.3f')}]"
            if np.isfinite(row.ci_low)
            else "-"
        )
        lines.append(
            f"| {VARIANT_LABELS[row.variant]} | {row.pdof_band} | {row.n} "
            f"| {_fmt(row.mean_relative_error, '+.3f')} | {ci} "
            f"| {_fmt(row.mean_abs_nfr_difference, '.3f')} "
            f"| {_fmt(row.mean_nfr_difference, '+.3f')} | {_fmt(row.mean_complete_nfr, '.3f')} "
            f"| {row.n_runs} | {row.n_failed} | {row.n_below_floor} | {row.n_bc_changed} |"
        )
    lines.append("")
    if subset_summary is not None:
        s = subset_summary
        note = (
            f"Subset: {s['n_chosen']} of {s['n_eligible']} samples with an ok complete run "
            f"(population {s['n_population']}, requested {s['n_requested']})."
        )
        if s.get("all_used"):
            note += " Fewer ok samples than requested: all of them were used."
        lines += [note, ""]
    failed = runs[runs["status"] != "ok"]
    if len(failed):
        lines.append("Failed reruns:")
        lines.append("")
        for (variant, status), count in failed.groupby(["variant", "status"]).size().items():
            lines.append(f"- {variant}: {status} ({count})")
        lines.append("")
    n_same, worst = consistency_check(runs)
    if n_same:
        lines += [
            f"Consistency check: {n_same} reruns had boundary conditions identical to the "
            f"complete run (e.g. no IP intrusion to remove); their largest |dNFR| is {worst:.3g} "
            "(0 unless the complete runs are stale against the buck code or the buck is not "
            "deterministic).",
            "",
        ]
    return "\n".join(lines)
