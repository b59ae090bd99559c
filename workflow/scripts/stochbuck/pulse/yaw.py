"""Pulse angle and vehicle yaw: the EDR pulse angle and the yaw-rate history of a yaw factor."""

from __future__ import annotations

import numpy as np


def pulse_angle_deg(dvx_mps, dvy_mps) -> float:
    """atan(dVy / dVx) at the time of peak longitudinal delta-V (thesis EDR pulse angle), deg.

    The angle has the sign of dVy (dVx is positive when the vehicle slows): pass dVy < 0 for a
    near-side (driver-side) crash to match the project's PDOF sign, as the pulse library does.
    """
    dvx_mps = np.asarray(dvx_mps, dtype=float)
    dvy_mps = np.asarray(dvy_mps, dtype=float)
    if dvx_mps.shape != dvy_mps.shape:
        raise ValueError("dvx_mps and dvy_mps must have the same length")
    k_peak = int(np.argmax(dvx_mps))
    if dvx_mps[k_peak] <= 0.0:
        raise ValueError("record has no positive longitudinal delta-V")
    return float(np.degrees(np.arctan2(dvy_mps[k_peak], dvx_mps[k_peak])))


# The published factor reads as yaw rate in deg/ms per delta-V in m/s (parameters.yaml); its
# negative mean is taken to follow the SAE J211 vehicle frame (z down), where the nose swinging
# towards the struck driver side (left) of a near-side offset is a negative yaw. The project
# frame has z up, so the sign flips: a negative published factor gives a positive (nose-left,
# counter-clockwise from above) yaw rate.
_YAW_SCALE_TO_RAD_PER_S_PER_MPS = -np.radians(1.0) * 1.0e3


def yaw_rate_history(yaw_scale: float, dv_history_mps) -> np.ndarray:
    """Yaw rate (rad/s, project frame z up, + = nose to the left) for a delta-V history.

    yaw rate = yaw_scale [deg/ms per m/s] * dV(t): e.g. -0.0068 at 50 km/h -> 94 deg/s, which
    is held once delta-V stops rising (thesis: stable after about 125 ms).
    """
    return _YAW_SCALE_TO_RAD_PER_S_PER_MPS * yaw_scale * np.asarray(dv_history_mps, dtype=float)


def fit_yaw_scale(yaw_rate_histories, dv_histories) -> float:
    """Least-squares yaw_scale through the origin over all samples of all histories.

    yaw_rate_histories in rad/s (project frame, as returned by yaw_rate_history), dv_histories
    in m/s; pairs must have equal lengths. Returns the factor in the published units and sign.
    """
    yaw = [np.asarray(y, dtype=float) for y in yaw_rate_histories]
    dv = [np.asarray(d, dtype=float) for d in dv_histories]
    if len(yaw) != len(dv) or not yaw:
        raise ValueError("need the same, non-zero number of yaw-rate and delta-V histories")
    for i, (y, d) in enumerate(zip(yaw, dv)):
        if y.shape != d.shape:
            raise ValueError(f"history {i}: yaw rate and delta-V lengths differ")
    y_all, d_all = np.concatenate(yaw), np.concatenate(dv)
    denominator = float(d_all @ d_all)
    if denominator == 0.0:
        raise ValueError("delta-V histories are all zero; yaw scale undefined")
    return float(y_all @ d_all) / denominator / _YAW_SCALE_TO_RAD_PER_S_PER_MPS
