"""Buck configuration loading, unit conversion, pybullet client setup and frame helpers.

Frames: the buck (vehicle) frame has x forward, y left, z up, origin at the H-point. The
simulation frame translates with the H-point but does not rotate (see kinematics.py), so a
buck-fixed point p appears at R_z(yaw) p in the simulation frame.
"""

from __future__ import annotations

import contextlib
import os
import sys
from pathlib import Path

import numpy as np
import yaml


@contextlib.contextmanager
def _stdout_to_stderr():
    """pybullet's C code prints banners to file descriptor 1; keep stdout clean for --json."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


with _stdout_to_stderr():
    import pybullet
    from pybullet_utils.bullet_client import BulletClient

MM = 1.0e-3  # metres per millimetre
MS = 1.0e-3  # seconds per millisecond
KN = 1.0e3  # newtons per kilonewton

# The pulse basis is not part of the buck config: callers pass it (config.yaml pulse.basis_file).
REQUIRED_SECTIONS = (
    "solver",
    "buck_motion",
    "interior",
    "steering",
    "airbag",
    "belt",
    "occupant",
)


def load_buck_config(path: str | Path) -> dict:
    """Read config/buck.yaml; missing top-level sections are reported by name."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"buck config not found: {path}")
    with path.open() as handle:
        config = yaml.safe_load(handle) or {}
    missing = [key for key in REQUIRED_SECTIONS if key not in config]
    if missing:
        raise ValueError(f"{path}: missing section(s) {', '.join(missing)}")
    config["_source"] = str(path)
    return config


def get(section: dict, key: str, where: str):
    """section[key] with an error naming the full key path when it is absent."""
    if key not in section:
        raise KeyError(f"buck config: missing key {where}.{key}")
    return section[key]


def vec_mm(values, where: str) -> np.ndarray:
    """A 3-vector given in mm -> metres, with a clear error on a wrong length."""
    arr = np.asarray(values, dtype=float)
    if arr.shape != (3,):
        raise ValueError(f"buck config: {where} must be 3 numbers (mm), got {values!r}")
    return arr * MM


class Client(BulletClient):
    """BulletClient that binds each pybullet function to its client id once.

    BulletClient builds a new functools.partial on every attribute access; the step loop makes
    ~25 such calls per step, which cost about a tenth of a sample's run time.
    """

    def __getattr__(self, name):
        attribute = super().__getattr__(name)
        if name != "disconnect":  # disconnect must keep resetting the client id
            self.__dict__[name] = attribute  # later lookups skip __getattr__
        return attribute


def new_client() -> Client:
    """A DIRECT (no screen) client; one per process, reused across the samples of a batch."""
    with _stdout_to_stderr():
        return Client(connection_mode=pybullet.DIRECT)


def configure_engine(client: Client, solver: dict) -> None:
    client.setPhysicsEngineParameter(
        fixedTimeStep=float(solver["time_step_s"]),
        numSolverIterations=int(solver["solver_iterations"]),
        numSubSteps=0,
        deterministicOverlappingPairs=1,
    )


def cross(a, b) -> np.ndarray:
    """3-vector cross product (numpy.cross costs ~20 us per call in the step loop)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def rot_z(angle_rad: float) -> np.ndarray:
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(angle_rad: float) -> np.ndarray:
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def quat_from_matrix(m: np.ndarray) -> tuple[float, float, float, float]:
    """Rotation matrix -> pybullet quaternion (x, y, z, w)."""
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * np.sqrt(trace + 1.0)
        w, x = 0.25 * s, (m[2, 1] - m[1, 2]) / s
        y, z = (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x = (m[2, 1] - m[1, 2]) / s, 0.25 * s
        y, z = (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s
        y, z = 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s
        y, z = (m[1, 2] + m[2, 1]) / s, 0.25 * s
    return (float(x), float(y), float(z), float(w))


def matrix_from_quat(q) -> np.ndarray:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


class YawFrame:
    """Buck <-> simulation frame: the buck turns by yaw about a vertical axis through axis_m."""

    def __init__(self, axis_xy_m):
        self.axis = np.array([axis_xy_m[0], axis_xy_m[1], 0.0])
        self.rz = np.eye(3)
        self.yaw = 0.0

    def set_yaw(self, yaw_rad: float) -> None:
        if yaw_rad != self.yaw:
            self.rz = rot_z(yaw_rad)
            self.yaw = float(yaw_rad)

    def to_sim(self, p_buck):
        return self.rz @ (np.asarray(p_buck) - self.axis) + self.axis

    def to_buck(self, p_sim):
        return self.rz.T @ (np.asarray(p_sim) - self.axis) + self.axis

    def to_buck_rows(self, points_sim) -> np.ndarray:
        """to_buck of each row of a (k, 3) array, in one product."""
        return (np.asarray(points_sim, float).reshape(-1, 3) - self.axis) @ self.rz + self.axis
