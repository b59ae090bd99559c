"""Buck motion of one sample: inertial field, yaw and intrusion histories on the solver grid.

Choice (documented in docs/buck.md): the simulation frame translates with the H-point and does
not rotate. In it the pulse is an exact uniform d'Alembert field, applied as pybullet gravity
g - a_H(t); the yaw is a kinematic rotation of the interior about the vertical axis through the
H-point, so no Coriolis or centrifugal terms are needed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import pulse as pulse_mod
from .world import MM


@dataclass(frozen=True)
class BuckMotion:
    """Histories sampled at t_s = k * dt (k = 0 .. n_steps)."""

    t_s: np.ndarray
    decel_mps2: np.ndarray  # resultant deceleration magnitude, >= 0
    dv_mps: np.ndarray  # cumulative delta-V
    yaw_rad: np.ndarray  # + = nose to the left (counter-clockwise seen from above)
    yaw_rate_radps: np.ndarray
    crush_fraction: np.ndarray  # vehicle crush / final crush, 0 -> 1 over the pulse
    pdof_rad: float
    ip_intrusion_m: float
    floor_intrusion_m: float
    pulse_end_s: float

    @property
    def n_steps(self) -> int:
        return self.t_s.size - 1

    def accel_buck(self, k: int) -> np.ndarray:
        """H-point acceleration in buck axes (m/s^2): rearward and to the right for near side."""
        a = self.decel_mps2[k]
        return np.array([-a * np.cos(self.pdof_rad), a * np.sin(self.pdof_rad), 0.0])

    def gravity_sim(self, k: int, g_mps2: float) -> np.ndarray:
        """Apparent gravity in the simulation frame: g - R_z(yaw) a_H."""
        c, s = np.cos(self.yaw_rad[k]), np.sin(self.yaw_rad[k])
        ax, ay, _ = self.accel_buck(k)
        return np.array([-(c * ax - s * ay), -(s * ax + c * ay), -g_mps2])


def end_time_s(duration_ms: float, solver: dict) -> float:
    t_end = duration_ms * MM + float(solver["post_pulse_time_s"])
    return float(np.clip(t_end, solver["min_end_time_s"], solver["max_end_time_s"]))


def _required(sample: dict, key: str) -> float:
    if key not in sample:
        raise KeyError(f"sample lacks parameter '{key}'")
    value = float(sample[key])
    if not np.isfinite(value):
        raise ValueError(f"sample parameter '{key}' is not finite ({value})")
    return value


def buck_motion(sample: dict, basis, dt_s: float, t_end_s: float, with_pulse: bool = True):
    """Build the BuckMotion of a sample (with_pulse=False: buck at rest, for settling tests)."""
    n_steps = int(round(t_end_s / dt_s))
    t_s = np.arange(n_steps + 1) * dt_s
    decel = np.zeros_like(t_s)
    duration_ms = _required(sample, "duration_ms")
    if with_pulse:
        ev = [_required(sample, f"ev{i}") for i in (1, 2, 3)]
        t_p, a_p = pulse_mod.acceleration_pulse(
            basis, _required(sample, "delta_v_kmh"), duration_ms, ev, dt_s
        )
        n = min(a_p.size, decel.size)
        decel[:n] = a_p[:n]
    dv = pulse_mod.delta_v_history(t_s, decel)
    yaw_rate = pulse_mod.yaw_rate_history(_required(sample, "yaw_scale"), dv)
    yaw = np.concatenate([[0.0], np.cumsum(0.5 * (yaw_rate[1:] + yaw_rate[:-1]) * dt_s)])
    crush = np.concatenate([[0.0], np.cumsum(0.5 * (dv[1:] + dv[:-1]) * dt_s)])
    pulse_end = duration_ms * MM
    k_end = min(int(round(pulse_end / dt_s)), n_steps)
    crush_final = crush[k_end]
    frac = np.clip(crush / crush_final, 0.0, 1.0) if crush_final > 0.0 else np.zeros_like(crush)
    return BuckMotion(
        t_s=t_s,
        decel_mps2=decel,
        dv_mps=dv,
        yaw_rad=yaw,
        yaw_rate_radps=yaw_rate,
        crush_fraction=frac,
        pdof_rad=np.radians(_required(sample, "pdof_deg")),
        ip_intrusion_m=max(0.0, _required(sample, "ip_intrusion_mm")) * MM,
        floor_intrusion_m=max(0.0, _required(sample, "floor_intrusion_mm")) * MM,
        pulse_end_s=pulse_end,
    )


def ip_beam(profile: dict, intrusion_m: float):
    """Elastic-beam IP displacement u(y) (m, rearward) through the three intrusion points.

    A quadratic through left/mid/right is the deflected shape of a beam loaded at three points
    when only their displacements are known; returns (u(y), du/dy) callables.
    """
    ys = np.array([profile["y_left_mm"], profile["y_mid_mm"], profile["y_right_mm"]]) * MM
    fr = np.array([profile["fraction_left"], profile["fraction_mid"], profile["fraction_right"]])
    coeffs = np.polyfit(ys, fr * intrusion_m, 2)
    slope = np.polyder(coeffs)
    return (lambda y: float(np.polyval(coeffs, y))), (lambda y: float(np.polyval(slope, y)))
