"""Run the rib cage on a recorded buck load history (stochbuck.buck.thorax.ThoraxLoadHistory).

The buck records, every record interval, the thorax pose in the buck frame and each restraint's
load points and forces on the thorax (belt routing points, airbag contact points, side-structure
and steering-rim contact resultants at their centres of pressure). Replaying moves those into
the thorax frame, spreads each force over the skin around its point (PointLoads) and integrates
the cage with a few substeps per record interval, the loads interpolated linearly in between.

This is the offline path (the buck's rigid thorax does not feel the cage). For two-way coupling
the buck calls RibCage.step every step with Belt / Airbag / PointLoads descriptions instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import RibCage
from .loads import PointLoads

SOURCES = ("belt", "airbag", "side_structure", "steering_rim")  # buck.thorax.LOAD_SOURCES
CONTACT_RADIUS_M = 0.06  # chosen: a recorded point force spreads over the skin within 60 mm
SIDE_SOURCES = ("side_structure",)
# chosen: half the 80 mm arm-rest height plus the flesh's spread of a pad load (~20 mm); the
# door trim's contact patch on the chest is of the same size once the arm rest takes the load
SIDE_FOOTPRINT_RADIUS_M = 0.06


def matrix_from_quat_xyzw(q: np.ndarray) -> np.ndarray:
    x, y, z, w = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def thorax_frame_loads(arrays: dict, k: int, sources=SOURCES) -> tuple[np.ndarray, np.ndarray]:
    """The recorded load points and forces of record k from `sources`, in the thorax frame."""
    rot = matrix_from_quat_xyzw(arrays["quat_xyzw"][k])
    origin = arrays["position_m"][k]
    points, forces = [np.zeros((0, 3))], [np.zeros((0, 3))]
    for source in sources:
        p = np.asarray(arrays[f"{source}_points_m"][k], float).reshape(-1, 3)
        f = np.asarray(arrays[f"{source}_forces_n"][k], float).reshape(-1, 3)
        points.append((p - origin) @ rot)  # R^T (p - origin), row by row
        forces.append(f @ rot)
    return np.vstack(points), np.vstack(forces)


@dataclass(frozen=True)
class ReplayResult:
    peak_rib_strains: dict  # rib_strain_in_1 .. rib_strain_out_12 (m/m)
    chest_deflection_mm: float  # peak mid-sternal compression
    status: str
    t_s: np.ndarray  # at the records
    deflection_mm: np.ndarray  # mid-sternal compression at the records


def replay_history(
    cage: RibCage,
    history,
    substeps: int = 4,
    radius_m: float = CONTACT_RADIUS_M,
    sources=SOURCES,
    side_radius_m: float = SIDE_FOOTPRINT_RADIUS_M,
) -> ReplayResult:
    """Integrate the cage through a ThoraxLoadHistory (or its `as_arrays()` dict).

    sources: the load sources replayed (a subset attributes strain to belt + airbag alone).
    Side-structure forces (door, arm rest) are spread as pad footprints along their line of
    action (PointLoads footprint): their recorded centre of pressure lies on the buck's rigid
    trunk ellipsoids, not on the cage's skin, and a point spread around it would miss the ribs
    the pad actually presses on.
    """
    arrays = history.as_arrays() if hasattr(history, "as_arrays") else history
    t = np.asarray(arrays["t_s"], float)
    cage.reset()
    deflection = np.zeros(len(t))
    if len(t) == 0:
        return ReplayResult(cage.peak_rib_strains(), 0.0, cage.status, t, deflection)
    groups = [
        ([s for s in sources if s not in SIDE_SOURCES], radius_m, False),
        ([s for s in sources if s in SIDE_SOURCES], side_radius_m, True),
    ]
    groups = [g for g in groups if g[0]]
    prev = [thorax_frame_loads(arrays, 0, g[0]) for g in groups]
    for k in range(1, len(t)):
        now = [thorax_frame_loads(arrays, k, g[0]) for g in groups]
        dt = (t[k] - t[k - 1]) / substeps
        for j in range(1, substeps + 1):
            w = j / substeps
            loads = [
                PointLoads((1 - w) * p0 + w * p1, (1 - w) * f0 + w * f1, radius, footprint)
                for (_, radius, footprint), (p0, f0), (p1, f1) in zip(groups, prev, now)
            ]
            cage.step(dt, loads)
        deflection[k] = cage.chest_deflection_mm(peak=False)
        prev = now
    return ReplayResult(
        cage.peak_rib_strains(), cage.chest_deflection_mm(), cage.status, t, deflection
    )
