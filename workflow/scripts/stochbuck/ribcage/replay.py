"""Run the rib cage on a recorded buck load history (stochbuck.buck.thorax.ThoraxLoadHistory).

The buck records, every record interval, the thorax pose in the buck frame and each restraint's
load points and forces on the thorax (belt routing points, airbag contact points, side-structure
and steering-rim contact resultants at their centres of pressure). Replaying moves those into
the thorax frame, spreads each force over the skin around its point (PointLoads) and integrates
the cage with a few substeps per record interval, the loads interpolated linearly in between.

This is the offline path (the buck's rigid thorax does not feel the cage). For two-way coupling
the buck calls RibCage.step every step with Belt / Airbag / PointLoads descriptions instead.

Every population sample is replayed, so the loop is lean: all records are moved to the thorax
frame and interpolated up front, each substep spreads a group's forces in one pass
(loads.spread_point_forces) and advances the cage without the load resultants and the reaction
on the thorax (RibCage._advance), and the strain peaks are taken over blocks of states. The
results are bit-for-bit those of calling RibCage.step with PointLoads every substep, and must
stay so: a force spread over nodes at the edge of its radius makes the replay ill-conditioned
(a 1e-14 change in the recorded forces moves peak rib strains by up to 1 %), so any arithmetic
in the loads or the integrator that rounds differently changes results, not just the last bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cage import RibCage
from .loads import PointLoads, spread_point_forces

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


def _thorax_frame_history(arrays: dict, n: int, sources) -> tuple[np.ndarray, np.ndarray]:
    """thorax_frame_loads of the first n records at once: points and forces (n, k, 3)."""
    # one record at a time as thorax_frame_loads does: a vectorised quaternion norm rounds
    # differently, and a replay amplifies last-bit changes (see loads.spread_point_forces)
    rot = np.array([matrix_from_quat_xyzw(q) for q in arrays["quat_xyzw"][:n]]).reshape(n, 3, 3)
    origin = np.asarray(arrays["position_m"], float)[:n].reshape(n, 1, 3)
    points, forces = [np.zeros((n, 0, 3))], [np.zeros((n, 0, 3))]
    for source in sources:
        p = np.asarray(arrays[f"{source}_points_m"], float)[:n].reshape(n, -1, 3)
        f = np.asarray(arrays[f"{source}_forces_n"], float)[:n].reshape(n, -1, 3)
        points.append((p - origin) @ rot)  # R^T (p - origin), row by row
        forces.append(f @ rot)
    return np.concatenate(points, axis=1), np.concatenate(forces, axis=1)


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
    spreads = _group_loads(arrays, len(t), sources, substeps, radius_m, side_radius_m)
    no_force = np.zeros(len(cage.network.free_dof))
    states = _StateBuffer(cage)
    last = len(t) - 1
    for k in range(1, len(t)):
        dt = (t[k] - t[k - 1]) / substeps
        solver = cage.network.step_solver(dt) if substeps > 0 else None
        for j in range(substeps):
            if not cage.ok or (k == last and j == substeps - 1):
                # RibCage.step itself: after a failure it keeps the cage frozen, and on the
                # final substep it leaves cage.last_load as a step-by-step replay did
                loads = [PointLoads(p[k - 1, j], f[k - 1, j], r, fp) for r, fp, p, f, _ in spreads]
                cage.step(dt, loads)
            elif _lean_substep(cage, dt, solver, spreads, k - 1, j, no_force):
                states.add(cage._u)
        deflection[k] = cage.chest_deflection_mm(peak=False)
    states.flush()
    return ReplayResult(
        cage.peak_rib_strains(), cage.chest_deflection_mm(), cage.status, t, deflection
    )


def _group_loads(arrays: dict, n: int, sources, substeps: int, radius_m, side_radius_m) -> list:
    """Per load group, the point-spread sources and the side-pad footprints (a group without
    sources left out): its radius, footprint flag and its loads at every substep
    (_substep_loads, (n - 1, substeps, ...))."""
    groups = [
        ([s for s in sources if s not in SIDE_SOURCES], radius_m, False),
        ([s for s in sources if s in SIDE_SOURCES], side_radius_m, True),
    ]
    groups = [g for g in groups if g[0]]
    return [
        (radius, footprint, *_substep_loads(arrays, n, group_sources, substeps))
        for group_sources, radius, footprint in groups
    ]


def _lean_substep(cage: RibCage, dt: float, solver, spreads: list, i: int, j: int, no_force):
    """Substep j after record i: RibCage.step without what a replay does not use (the load
    resultants and the reaction on the thorax, whose peaks the caller records in blocks).
    False if the step failed (RibCage._advance: status set, state kept).

    The groups' node forces add up in the order RibCage.evaluate_loads adds them (a group
    without force would add exact zeros, so it is left out).
    """
    geom = cage.geometry
    cage.t_s += dt
    skin = geom.skin_points(cage._pos)
    node_forces = None
    for radius, footprint, p, f, loaded in spreads:
        if loaded[i, j]:
            part, _ = spread_point_forces(geom, skin, p[i, j], f[i, j], radius, footprint)
            node_forces = part if node_forces is None else node_forces + part
    f_free = no_force if node_forces is None else node_forces.reshape(-1)[cage.network.free_dof]
    return cage._advance(dt, f_free, solver)


def _substep_loads(arrays: dict, n: int, sources, substeps: int):
    """Points and forces of `sources` in the thorax frame at every substep, interpolated
    linearly between the n records, (n - 1, substeps, k, 3) each, and whether any force acts,
    (n - 1, substeps): substep j (1..substeps) after record i is (1 - j/s) rec[i] + j/s rec[i+1].
    """
    points, forces = _thorax_frame_history(arrays, n, sources)
    w = (np.arange(1, substeps + 1) / substeps)[:, None, None]
    p_sub = (1 - w) * points[:-1, None] + w * points[1:, None]
    f_sub = (1 - w) * forces[:-1, None] + w * forces[1:, None]
    return p_sub, f_sub, f_sub.any(axis=(2, 3))


class _StateBuffer:
    """Collects a run's free-DOF displacements and records their peaks in blocks."""

    BLOCK = 64  # states per block: one sparse product each, its arrays still cache-sized

    def __init__(self, cage: RibCage):
        self.cage = cage
        self.rows = np.empty((self.BLOCK, cage.network.n_free))
        self.n = 0

    def add(self, u: np.ndarray) -> None:
        self.rows[self.n] = u
        self.n += 1
        if self.n == self.BLOCK:
            self.flush()

    def flush(self) -> None:
        self.cage._record_states(self.rows[: self.n])
        self.n = 0
