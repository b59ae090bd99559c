"""EDR pulse processing (thesis Phase 3): half-step differentiation, completeness classes,
pulse end, unit-duration / unit-area shapes."""

from __future__ import annotations

import numpy as np
import pandas as pd

KMH_TO_MPS = 1.0 / 3.6
MS_TO_S = 1.0e-3

COMPLETE_RATIO_MAX = 0.15
NEARLY_COMPLETE_RATIO_MAX = 0.45
MIN_DELTA_V_KMH = 16.0
# Common number of resample points. The thesis does not print it; 50 points resolve a 10 ms
# EDR pulse (5-18 half-step samples) with margin, and with unit-norm eigenvectors the EV1 SD of
# the lumped-mass library then matches the published Table 8 value (see the basis .md).
DEFAULT_N_POINTS = 50


def half_step_acceleration(t_s, dv_mps) -> tuple[np.ndarray, np.ndarray]:
    """Acceleration on the half steps, a(t + dt/2) = (dV(t + dt) - dV(t)) / dt."""
    t_s = np.asarray(t_s, dtype=float)
    dv_mps = np.asarray(dv_mps, dtype=float)
    if t_s.shape != dv_mps.shape or t_s.ndim != 1 or t_s.size < 2:
        raise ValueError("t_s and dv_mps must be 1-D arrays of the same length (>= 2)")
    steps_s = np.diff(t_s)
    if np.any(steps_s <= 0.0):
        raise ValueError("t_s must be strictly increasing")
    return t_s[:-1] + 0.5 * steps_s, np.diff(dv_mps) / steps_s


def completeness_ratio(accel_mps2) -> float:
    """Last recorded acceleration over peak acceleration (thesis EDR completeness measure)."""
    accel_mps2 = np.asarray(accel_mps2, dtype=float)
    peak = accel_mps2.max()
    if peak <= 0.0:
        raise ValueError("record has no positive acceleration")
    return float(abs(accel_mps2[-1]) / peak)


def classify_completeness(ratio: float) -> str:
    """'complete' (< 0.15), 'nearly_complete' (0.15-0.45) or 'incomplete' (> 0.45)."""
    if ratio < COMPLETE_RATIO_MAX:
        return "complete"
    if ratio <= NEARLY_COMPLETE_RATIO_MAX:
        return "nearly_complete"
    return "incomplete"


def pulse_end(t_s, dv_mps, rise_tol: float = 1.0e-4) -> tuple[float, float, bool]:
    """(end time s, delta-V m/s, ended inside the record) of an EDR delta-V record.

    The pulse ends with the last interval in which dV rises by more than rise_tol of its
    maximum (smaller steps are taken as recording noise). If that is the last interval of the
    record, the record was cut and its end is used. Otherwise the end is refined inside that
    interval, assuming the deceleration falls linearly from the previous half-step value to
    zero at the end; this removes most of the 10 ms rounding of the duration.
    """
    t_s = np.asarray(t_s, dtype=float)
    dv_mps = np.asarray(dv_mps, dtype=float)
    dv_max = dv_mps.max()
    if dv_max <= 0.0:
        raise ValueError("record has no positive delta-V")
    rising = np.flatnonzero(np.diff(dv_mps) > rise_tol * dv_max)
    k_end = int(rising[-1]) + 1
    if k_end == dv_mps.size - 1:
        return float(t_s[-1]), float(dv_mps[-1]), False
    last_step_s = t_s[k_end] - t_s[k_end - 1]
    last_rise_mps = dv_mps[k_end] - dv_mps[k_end - 1]
    tau_s = last_step_s
    if k_end >= 2:
        prev_step_s = t_s[k_end - 1] - t_s[k_end - 2]
        prev_accel = (dv_mps[k_end - 1] - dv_mps[k_end - 2]) / prev_step_s
        if prev_accel > 0.0 and last_rise_mps > 0.0:
            # Linear decay through (t_prev_mid, prev_accel) to 0 at the end, with area
            # last_rise over [t_{k-1}, end]: prev_accel tau^2 = 2 rise (tau + prev_step / 2).
            root = np.sqrt(last_rise_mps**2 + prev_accel * last_rise_mps * prev_step_s)
            tau_s = min(last_step_s, (last_rise_mps + root) / prev_accel)
    return float(t_s[k_end - 1] + tau_s), float(dv_mps[k_end]), True


def normalised_shape(t_s, dv_mps, n_points: int = DEFAULT_N_POINTS) -> dict:
    """Unit-duration, unit-area acceleration shape of one EDR record on linspace(0, 1, n).

    Half-step accelerations up to the pulse end are placed at t_norm = t_mid / duration (the
    shortened last interval at its own midpoint), anchored at zero at t_norm = 0 and, when the
    pulse ended inside the record, at t_norm = 1; a cut record keeps its last level. Linear
    interpolation onto the grid, then rescaling to unit trapezoid area (removes the small
    quadrature error of the resampling).
    """
    t_s = np.asarray(t_s, dtype=float)
    dv_mps = np.asarray(dv_mps, dtype=float)
    end_s, delta_v_mps, ended = pulse_end(t_s, dv_mps)
    k_last = int(np.searchsorted(t_s, end_s - 1e-12))  # sample index closing the last interval
    t_mid_s, accel = half_step_acceleration(t_s[: k_last + 1], dv_mps[: k_last + 1])
    if ended and end_s < t_s[k_last]:
        t_mid_s[-1] = 0.5 * (t_s[k_last - 1] + end_s)
        accel[-1] = (dv_mps[k_last] - dv_mps[k_last - 1]) / (end_s - t_s[k_last - 1])
    knots_t = np.concatenate([[0.0], t_mid_s / end_s, [1.0]])
    knots_a = np.concatenate([[0.0], accel, [0.0 if ended else accel[-1]]])
    t_norm = np.linspace(0.0, 1.0, n_points)
    shape = np.interp(t_norm, knots_t, knots_a) * end_s / delta_v_mps
    area = np.trapezoid(shape, t_norm)
    if area <= 0.0:
        raise ValueError("record gives a pulse shape without positive area")
    return {
        "t_norm": t_norm,
        "shape": shape / area,
        "duration_ms": end_s / MS_TO_S,
        "delta_v_kmh": delta_v_mps / KMH_TO_MPS,
        "ended_in_record": ended,
    }


def process_edr_records(records, n_points: int = DEFAULT_N_POINTS) -> pd.DataFrame:
    """Classify and normalise EDR records; one row per record.

    records: iterable of dicts with 'edr_t_s' and 'edr_dv_mps' (extra keys are ignored).
    Columns: record, delta_v_kmh, duration_ms, completeness_ratio, completeness, kept, shape
    (array, None when dropped). Kept = not incomplete and delta-V >= 16 km/h (thesis).
    """
    rows = []
    for index, record in enumerate(records):
        for key in ("edr_t_s", "edr_dv_mps"):
            if key not in record:
                raise KeyError(f"EDR record {index} lacks '{key}'")
        t_s, dv_mps = record["edr_t_s"], record["edr_dv_mps"]
        _, accel = half_step_acceleration(t_s, dv_mps)
        ratio = completeness_ratio(accel)
        completeness = classify_completeness(ratio)
        shape = normalised_shape(t_s, dv_mps, n_points)
        kept = completeness != "incomplete" and shape["delta_v_kmh"] >= MIN_DELTA_V_KMH
        rows.append(
            {
                "record": index,
                "delta_v_kmh": shape["delta_v_kmh"],
                "duration_ms": shape["duration_ms"],
                "completeness_ratio": ratio,
                "completeness": completeness,
                "kept": kept,
                "shape": shape["shape"] if kept else None,
            }
        )
    return pd.DataFrame(rows)
