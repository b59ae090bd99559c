"""Buck motion of one sample: inertial field, yaw and intrusion histories on the solver grid.

Choice (documented in docs/buck.md): the simulation frame translates with the H-point and does
not rotate. In it the pulse is an exact uniform d'Alembert field, applied as pybullet gravity
g - a_H(t); the yaw is a kinematic rotation of the interior about the vertical axis through the
H-point, so no Coriolis or centrifugal terms are needed.

Pulse direction (docs/buck.md): the complete boundary condition keeps the crash force fixed in
the ground frame at the PDOF while the vehicle yaws, so in vehicle axes the pulse angle turns
with the yaw, theta(t) = PDOF + yaw(t), as an EDR's x/y accelerations do in a yawing crash. The
approximation of Iraeus & Lindquist 2014 (ablation b) holds one vehicle-frame angle instead
(sample key `pulse_angle_deg`), and `vehicle_pulse_angle_deg` gives the atan(dVy/dVx) it takes.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import pulse as pulse_mod
from .world import MM, MS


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
    # None: ground-fixed force at the PDOF (complete); a float: this vehicle-frame angle held
    # constant while the vehicle yaws (the constant-angle approximation)
    constant_angle_rad: float | None = None

    @property
    def n_steps(self) -> int:
        return self.t_s.size - 1

    def crush_rate_per_s(self) -> np.ndarray:
        """d(crush fraction)/dt at every step (1/s): the intruding parts' speed over their
        intrusion."""
        if self.t_s.size < 2:
            return np.zeros_like(self.t_s)
        return np.gradient(self.crush_fraction, self.t_s)

    def vehicle_angles_rad(self) -> np.ndarray:
        """Pulse angle in vehicle axes at every step (PDOF sign convention, - = near side)."""
        if self.constant_angle_rad is not None:
            return np.full(self.t_s.size, self.constant_angle_rad)
        return self.pdof_rad + self.yaw_rad

    def gravity_history(self, g_mps2: float) -> list[tuple[float, float, float]]:
        """Apparent gravity g - R_z(yaw) a_H in the simulation frame, one tuple per step (the
        step loop reads one per step); a_H = decel * (-cos theta, sin theta) in buck axes is
        rearward and to the right for a near-side pulse."""
        theta = self.vehicle_angles_rad()
        ax, ay = -self.decel_mps2 * np.cos(theta), self.decel_mps2 * np.sin(theta)
        c, s = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        gx, gy = -(c * ax - s * ay), -(s * ax + c * ay)
        return [(x, y, -g_mps2) for x, y in zip(gx.tolist(), gy.tolist())]

    def until(self, t_end_s: float) -> BuckMotion:
        """The same motion ending at t_end_s (no later than its own end)."""
        dt = self.t_s[1] - self.t_s[0]
        n = min(int(round(t_end_s / dt)), self.n_steps) + 1
        cut = {k: getattr(self, k)[:n] for k in ARRAY_FIELDS}
        return dataclasses.replace(self, **cut)

    def yaw_deg(self, t_s: float) -> float:
        """Yaw angle at t_s (deg, + = nose to the left), at the nearest step."""
        k = int(np.clip(round(t_s / (self.t_s[1] - self.t_s[0])), 0, self.n_steps))
        return float(np.degrees(self.yaw_rad[k]))

    def vehicle_pulse_angle_deg(self, t_s: float) -> float:
        """atan(dVy/dVx) of the vehicle-frame delta-V accumulated up to t_s, in degrees (PDOF
        sign convention): the one constant angle the approximation of ablation (b) uses."""
        dt = self.t_s[1] - self.t_s[0]
        k = int(np.clip(round(t_s / dt), 1, self.n_steps))
        theta = self.vehicle_angles_rad()[: k + 1]
        a = self.decel_mps2[: k + 1]
        fx, fy = a * np.cos(theta), a * np.sin(theta)
        dvx = 0.5 * float(np.sum(fx[1:] + fx[:-1])) * dt
        dvy = 0.5 * float(np.sum(fy[1:] + fy[:-1])) * dt
        if dvx == 0.0 and dvy == 0.0:
            return float(np.degrees(theta[0]))
        return float(np.degrees(np.arctan2(dvy, dvx)))


ARRAY_FIELDS = ("t_s", "decel_mps2", "dv_mps", "yaw_rad", "yaw_rate_radps", "crush_fraction")


def interval_means(rows, every: int) -> np.ndarray:
    """(n, 3): at step k the mean of rows max(k - every, 0) .. k - 1, at k = 0 row 0: the
    apparent gravity the rib cage steps under at step k, from the thorax's velocity change
    since its last step (buck.chest). numpy's mean of each window, all windows at once: the
    rows are summed in the same order and divided by the same count, so the bits are equal."""
    g = np.asarray(rows, float)
    out = np.empty_like(g)
    out[0] = g[0]
    for k in range(1, min(every, len(g))):
        out[k] = np.mean(g[:k], axis=0)
    if every < len(g):
        n = len(g) - every
        total = g[:n].copy()
        for j in range(1, every):
            total += g[j : j + n]
        out[every:] = total / every
    return out


def end_time_s(duration_ms: float, solver: dict) -> float:
    t_end = duration_ms * MS + float(solver["post_pulse_time_s"])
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
    pulse_end = duration_ms * MS
    k_end = min(int(round(pulse_end / dt_s)), n_steps)
    crush_final = crush[k_end]
    frac = np.clip(crush / crush_final, 0.0, 1.0) if crush_final > 0.0 else np.zeros_like(crush)
    constant = sample.get("pulse_angle_deg")
    constant = None if constant is None or not np.isfinite(float(constant)) else float(constant)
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
        constant_angle_rad=None if constant is None else np.radians(constant),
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


def complete_motion(sample: dict, basis, solver: dict, t_s: float) -> BuckMotion:
    """A sample's motion under the complete boundary condition (any `pulse_angle_deg` dropped),
    long enough to read it at t_s."""
    dt = float(solver["time_step_s"])
    t_end = end_time_s(_required(sample, "duration_ms"), solver)
    complete = {k: v for k, v in sample.items() if k != "pulse_angle_deg"}
    return buck_motion(complete, basis, dt, max(t_end, t_s + dt))


def constant_pulse_angle_deg(sample: dict, basis, solver: dict, t_s: float) -> float:
    """The vehicle-frame angle atan(dVy/dVx) of a sample's complete boundary condition at t_s
    (ablation b takes it at the time of peak chest load)."""
    return complete_motion(sample, basis, solver, t_s).vehicle_pulse_angle_deg(t_s)
