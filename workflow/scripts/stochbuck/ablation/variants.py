"""The ablation subset and the sample table each boundary-condition variant reruns.

Subset: every sample whose complete run has status "ok" gets a key u = U(0, 1) from its own
stream ``numpy.random.default_rng([seed, sample])``; the ``n_samples`` smallest keys are chosen,
so the choice depends only on the seed and the eligible sample ids, and a smaller subset is
contained in a larger one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

VARIANTS = ("no_yaw", "constant_angle", "no_ip_intrusion")
VARIANT_LABELS = {
    "no_yaw": "(a) without yaw",
    "constant_angle": "(b) constant pulse angle",
    "no_ip_intrusion": "(c) without IP intrusion",
}
COMPLETE = "complete"

SUBSET_COLUMNS = ["sample", "peak_chest_load_ms", "yaw_at_peak_deg", "pulse_angle_deg"]


def check_variant(variant: str) -> None:
    if variant not in VARIANTS:
        raise ValueError(f"unknown ablation variant {variant!r}; expected one of {VARIANTS}")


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
    from ..buck.kinematics import complete_motion

    return complete_motion(sample, basis, solver, t_s).yaw_deg(t_s)


def subset_table(
    samples: pd.DataFrame, peaks: pd.DataFrame, sample_ids, basis, solver: dict
) -> pd.DataFrame:
    """Design rows of the subset (sorted by sample) with, from the complete run: the time of peak
    chest load, the yaw angle then and the constant vehicle-frame pulse angle of ablation (b)."""
    from ..buck.kinematics import complete_motion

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
