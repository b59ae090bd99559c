"""The RibCage: the spring network integrated under the restraint loads, its strains, deflection
and status (see the package docstring for the per-step use)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from threadpoolctl import threadpool_limits

from .. import risk
from .geometry import CageGeometry, build_geometry
from .kernels import (
    StepArrays,
    add_bottoming,
    advance,
    commit,
    csr_arrays,
    mirror_state,
    record_peaks,
)
from .loads import LoadResult, load_result, no_load
from .network import EnvelopeSPD, Network, bottoming_onset_m, build_network
from .params import CageParams, build_params, read_config
from .strain import StrainOperator, build_strain_operator
from .yielding import YieldingJoints

RIB_NAMES = tuple(risk.rib_columns())  # rib_strain_in_1 .. rib_strain_out_12


@dataclass(frozen=True)
class StaticResult:
    converged: bool
    iterations: int
    rib_strain: np.ndarray  # (24,) m/m
    chest_deflection_mm: float
    load: LoadResult


class RibCage:
    def __init__(self, params: CageParams):
        self.params = params
        self.geometry: CageGeometry = build_geometry(params)
        self.network: Network = build_network(self.geometry, params)
        self.strain_operator: StrainOperator = build_strain_operator(self.network, params)
        # BLAS on one thread, as every simulation runs (buck.run.run_sample): the yielding
        # joints' moment-curvature strips are matrix-vector products, whose sums a threaded
        # OpenBLAS splits by its thread count, so their last bits (and, through the crash's
        # contacts, a run's 1e-6) would follow the process (a snakemake job has one thread)
        with threadpool_limits(limits=1, user_api="blas"):
            self.yielding = YieldingJoints(self.network, self.geometry, params)
        geom = self.geometry
        self._free_nodes = np.flatnonzero(~geom.fixed)
        # node -> its three entries in the free-DOF vector (fixed nodes never move)
        self._free_slot = np.full((geom.n_nodes, 3), -1)
        self._free_slot[self._free_nodes] = np.arange(3 * len(self._free_nodes)).reshape(-1, 3)
        self._mid_sternum = geom.mid_sternum
        self._arrays = self._step_arrays()
        n = geom.n_nodes
        self._disp, self._vel, self._pos = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        self.reset()

    def _step_arrays(self) -> StepArrays:
        """The network, bottoming and strain arrays the compiled step kernels read."""
        geom, params, net, strain = self.geometry, self.params, self.network, self.strain_operator
        # the costal arch on the abdominal contents; every other node on the thoracic contents
        # beyond their (deeper) onset, if one is set; no node at all without bottoming
        onset = bottoming_onset_m(geom, params)
        bottoming = params.abdominal_bottoming_n_per_m3 > 0.0
        nodes = np.flatnonzero(np.isfinite(onset) & ~geom.fixed & bottoming)
        k_indptr, k_indices, k_data = csr_arrays(net.stiffness)
        strain_indptr, strain_indices, strain_data = csr_arrays(strain.operator)
        return StepArrays(
            free_nodes=self._free_nodes,
            free_dof=net.free_dof,
            x0_m=np.ascontiguousarray(geom.x0_m),
            mass_kg=net.mass_kg,
            mass_nodes_kg=np.ascontiguousarray(net.mass_kg[::3]),
            damping_nodes_ns_per_m=np.ascontiguousarray(net.damping_ns_per_m[::3]),
            damping_linear_speed_mps=float(params.visceral_damping_linear_speed_mps),
            k_indptr=k_indptr,
            k_indices=k_indices,
            k_data=k_data,
            bottom_slots=self._free_slot[nodes],
            bottom_normal=np.ascontiguousarray(geom.normal[nodes]),
            bottom_k=params.abdominal_bottoming_n_per_m3 * geom.area_m2[nodes],
            bottom_onset_m=onset[nodes],
            strain_indptr=strain_indptr,
            strain_indices=strain_indices,
            strain_data=strain_data,
            lever_in_m=strain.lever_in_m,
            lever_out_m=strain.lever_out_m,
            poisson_ratio=float(strain.poisson_ratio),
            mid_sternum=self._mid_sternum,
            limit_m=float(params.max_displacement_m),
        )

    @classmethod
    def from_config(cls, cfg: str | dict | None = None, overrides: dict | None = None) -> RibCage:
        """Build from config/ribcage.yaml (or a path / dict), with free-parameter overrides."""
        return cls(build_params(read_config(cfg), overrides))

    # --- state --------------------------------------------------------------------------------------

    def reset(self) -> None:
        """Undeformed, at rest, peaks cleared, status ok."""
        n_free = self.network.n_free
        self._set_state(np.zeros(n_free), np.zeros(n_free))
        self.t_s = 0.0
        self.status = "ok"
        self._peak_site = np.zeros(self.strain_operator.n_sites)
        self._peak_mid = np.zeros(2)  # mid-sternum's inward (x) and resultant displacement (m)
        self.last_load: LoadResult = no_load(self.geometry.n_nodes)
        self.yielding.reset()

    def _set_state(self, u: np.ndarray, v: np.ndarray) -> None:
        """Free-DOF displacement and velocity, mirrored into full (n, 3) node arrays (in place:
        the buck holds displacement_view)."""
        self._u, self._v = u, v
        mirror_state(self._arrays, u, v, self._disp, self._vel, self._pos)

    @property
    def displacement_m(self) -> np.ndarray:
        """(n, 3) node displacements relative to the spine frame."""
        return self._disp.copy()

    @property
    def displacement_view(self) -> np.ndarray:
        """displacement_m without the copy (read it, never change it): the buck reads the skin
        under the belt every coupling step."""
        return self._disp

    @property
    def positions_m(self) -> np.ndarray:
        """(n, 3) node positions in the thorax frame (draw with `geometry.edges()`)."""
        return self._pos.copy()

    @property
    def positions_view(self) -> np.ndarray:
        """positions_m without the copy (read it, never change it)."""
        return self._pos

    @property
    def velocities_mps(self) -> np.ndarray:
        return self._vel.copy()

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    # --- loads --------------------------------------------------------------------------------------

    def evaluate_loads(self, loads) -> LoadResult:
        """Sum of load descriptions at the current state.

        Accepts None, a LoadResult, an (n, 3) array of node forces, an object with
        `.apply(geom, positions, velocities)`, a callable with that signature, or an iterable of
        these.
        """
        geom, x, v = self.geometry, self._pos.view(), self._vel.view()
        x.flags.writeable = v.flags.writeable = False  # loads read the state, never change it
        total = no_load(geom.n_nodes)
        for item in _as_list(loads):
            if isinstance(item, LoadResult):
                part = item
            elif isinstance(item, np.ndarray):
                part = _array_load(item, x)
            elif hasattr(item, "apply"):
                part = item.apply(geom, x, v)
            elif callable(item):
                part = item(geom, x, v)
                part = _array_load(part, x) if isinstance(part, np.ndarray) else part
            else:
                raise TypeError(f"not a rib cage load: {item!r}")
            total += part
        return total

    # --- dynamics -----------------------------------------------------------------------------------

    def step(
        self,
        dt_s: float,
        loads=None,
        frame_acceleration_mps2: np.ndarray | None = None,
        frame_angular_velocity_rps: np.ndarray | None = None,
        frame_angular_acceleration_rps2: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Advance by dt_s under `loads`; return (force_n, moment_nm) on the rigid thorax.

        The optional frame motion (thorax-frame components of the spine's linear acceleration,
        angular velocity and angular acceleration) adds the d'Alembert, centrifugal and Coriolis
        loads of the moving frame to the nodes. After a failure (status not "ok") the cage stays
        frozen and the applied loads pass straight to the thorax.
        """
        load = self.evaluate_loads(loads)
        self.last_load = load
        self.t_s += dt_s
        if not self.ok:
            return load.force_n, load.moment_nm
        # rows: linear acceleration, angular acceleration, angular velocity (zero: no load);
        # an angular acceleration alone leaves the frame at rest, as it always has
        frame = np.zeros((3, 3))
        if frame_acceleration_mps2 is not None or frame_angular_velocity_rps is not None:
            given = (
                frame_acceleration_mps2,
                frame_angular_acceleration_rps2,
                frame_angular_velocity_rps,
            )
            for row, value in zip(frame, given):
                if value is not None:
                    row[:] = value
        v_old = self._v
        if not self._advance(dt_s, load.forces_n, frame):
            return load.force_n, load.moment_nm
        inertia_force, inertia_moment = commit(
            self._arrays, dt_s, self._u, self._v, v_old, self._disp, self._vel, self._pos,
            self._peak_site, self._peak_mid,
        )  # fmt: skip
        return load.force_n - inertia_force, load.moment_nm - inertia_moment

    def coupled_state(self, dt_s: float) -> tuple:
        """What buck.chest_step's compiled step reads and writes of the cage: (step arrays,
        the factorised step matrix's first, start, factor, perm; positions, displacement,
        velocity (the (n, 3) node arrays it commits into), u, v, peak sites, peak mid-sternum;
        the yielding joints' free-DOF correction at u, then their arrays, whose plastic
        rotations it updates when it commits)."""
        s = self.network.step_solver(dt_s)
        return (
            self._arrays, s.first, s.start, s.factor, s.perm, self._pos, self._disp, self._vel,
            self._u, self._v, self._peak_site, self._peak_mid,
            self.yielding.correction_n(self._u), *self.yielding.kernel_arrays(),
        )  # fmt: skip

    def finish_coupled_step(self, dt_s, load, u_new, v_new, sound, inertia_f, inertia_m,
                            correction):  # fmt: skip
        """step()'s bookkeeping around buck.chest_step's compiled advance and commit (the cage
        was ok): a sound state was committed by the kernel, with its yielding correction at
        u_new, and is kept; an unsound one is not (the status says why); returns (force_n,
        moment_n) on the rigid thorax."""
        self.last_load = load
        self.t_s += dt_s
        if not self._accepted(u_new, v_new, sound):
            return load.force_n, load.moment_nm
        self.yielding.committed(u_new, correction)
        self._u, self._v = u_new, v_new
        return load.force_n - inertia_f, load.moment_nm - inertia_m

    def yield_node_forces(self) -> np.ndarray:
        """(n, 3) node forces of the yielding joints at the current state (yielding.py),
        added to the applied loads of the next step (internal: they sum to no load on the
        thorax)."""
        f = np.zeros(self.geometry.n_nodes * 3)
        f[self.network.free_dof] = self.yielding.correction_n(self._u)
        return f.reshape(-1, 3)

    def _advance(self, dt_s: float, node_forces: np.ndarray, frame: np.ndarray) -> bool:
        """One backward-Euler step under the (n, 3) node forces and the frame motion (see
        kernels.advance) without storing it in the node arrays (commit does). False, with the
        status set and the state kept, if the step failed."""
        solver = self.network.step_solver(dt_s)
        node_forces = np.asarray(node_forces, float) + self.yield_node_forces()
        u_new, v_new, sound = advance(
            self._arrays, solver.first, solver.start, solver.factor, solver.perm, dt_s,
            np.ascontiguousarray(node_forces, float), frame, self._pos, self._u, self._v,
        )  # fmt: skip
        if not self._accepted(u_new, v_new, sound):
            return False
        self._u, self._v = u_new, v_new
        self.yielding.commit(u_new)
        return True

    def _accepted(self, u: np.ndarray, v: np.ndarray, sound: bool) -> bool:
        """Whether a stepped state is kept: the kernel's within_limit passed (sound); else the
        status says why (_check, which fails exactly the states within_limit fails)."""
        if not sound:
            self.status = self._check(u, v)
        return sound

    def _check(self, u: np.ndarray, v: np.ndarray) -> str:
        """Why the state (u, v) is unsound ("" if it is not): non-finite, or a node displaced
        beyond the limit."""
        limit = self.params.max_displacement_m
        if not (np.all(np.isfinite(u)) and np.all(np.isfinite(v))):
            return f"unstable: non-finite state at t = {self.t_s * 1e3:.1f} ms"
        norms = np.linalg.norm(u.reshape(-1, 3), axis=1)
        i = int(np.argmax(norms))
        if norms[i] > limit:
            return (
                f"unstable: node displacement {norms[i] * 1e3:.0f} mm > "
                f"{limit * 1e3:.0f} mm at t = {self.t_s * 1e3:.1f} ms "
                f"({self.node_label(self._free_nodes[i])})"
            )
        return ""

    def node_label(self, node: int) -> str:
        """Where a node sits: 'outboard rib 11', 'inboard rib 3' or 'sternum'."""
        geom = self.geometry
        if geom.level[node] == 0:
            return "sternum"
        side = "outboard" if geom.side[node] > 0 else "inboard"
        return f"{side} rib {int(geom.level[node])}"

    def _record(self) -> None:
        record_peaks(self._arrays, self._u, self._disp, self._peak_site, self._peak_mid)

    # --- static -------------------------------------------------------------------------------------

    def solve_static(self, loads, max_iterations: int = 100, tol_m: float = 1e-7) -> StaticResult:
        """Static equilibrium K u = f(u) + f_bottoming(u) under `loads`, so the static cage is the
        one the dynamic step integrates. Newton steps with the tangent stiffness of the contacts
        and the bottoming (a 3x3 block per node) and of the yielding joints, each step halved
        until the residual falls (contact and bottoming are piecewise linear: a full step can
        jump across a kink and back). Leaves the cage at rest in that state and records its
        peaks."""
        net = self.network
        self._set_state(self._u, np.zeros(net.n_free))
        converged, it = False, 0
        u = self._u
        residual, blocks, dk, load = self._static_residual(loads, u)
        norm = float(np.linalg.norm(residual))
        for it in range(1, max_iterations + 1):
            if blocks.any() or dk.any():
                solver = EnvelopeSPD(self._static_tangent(blocks, dk), net.dof_order())
            else:
                solver = net.static_solver()
            du = solver.solve(residual)
            # converged on the full Newton step: a halved one is small without being a solution
            converged = bool(np.max(np.abs(du)) < tol_m)
            for _ in range(10):
                trial = self._static_residual(loads, u + du)
                trial_norm = float(np.linalg.norm(trial[0]))
                if trial_norm < norm or converged:
                    break
                du = 0.5 * du
            u = u + du  # the cage is in this state: the last trial's
            (residual, blocks, dk, load), norm = trial, trial_norm
            if converged:
                break
        self.last_load = load
        self.yielding.set_from_static(self._u)
        status = self._check(self._u, self._v)
        if status:
            self.status = status
        else:
            self._record()
        return StaticResult(
            converged=converged,
            iterations=it,
            rib_strain=self.rib_strains(),
            chest_deflection_mm=-self._mid_sternum_displacement()[0] * 1e3,
            load=self.last_load,
        )

    def _static_residual(
        self, loads, u: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, LoadResult]:
        """Out-of-balance force (free DOFs, N) at displacement u, the contact and bottoming
        tangent stiffness there ((free nodes, 3, 3) blocks, N/m), the yielding joints' tangent
        less their elastic stiffness (N m/rad, yielding.static_terms) and the loads' result.
        Leaves the cage in state u."""
        self._set_state(u, self._v)
        load = self.evaluate_loads(loads)
        support_n, blocks = self._bottoming(u)
        residual = load.forces_n[self._free_nodes].reshape(-1) + support_n
        residual -= self.network.stiffness @ u
        yield_n, yield_dk = self.yielding.static_terms(u)
        residual += yield_n
        if load.stiffness_n_per_m is not None:
            blocks = blocks + load.stiffness_n_per_m[self._free_nodes]
        return residual, blocks, yield_dk, load

    def _static_tangent(self, blocks: np.ndarray, dk: np.ndarray) -> sp.csr_matrix:
        """K plus the per-node tangent blocks plus the yielding joints' tangent change."""
        n = len(blocks)
        dof = 3 * np.arange(n)[:, None] + np.arange(3)
        rows = np.broadcast_to(dof[:, :, None], (n, 3, 3)).reshape(-1)
        cols = np.broadcast_to(dof[:, None, :], (n, 3, 3)).reshape(-1)
        size = self.network.n_free
        matrix = self.network.stiffness + sp.csr_matrix(
            (blocks.reshape(-1), (rows, cols)), shape=(size, size)
        )
        if dk.any():
            y = self.yielding
            matrix = matrix + y.rotation_t @ sp.diags(dk) @ y.rotation
        return sp.csr_matrix(matrix)

    def _bottoming(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The contents' push on nodes deeper than their bottoming onset (free-DOF forces, N:
        the dynamic step's own kernel) and its tangent stiffness ((free nodes, 3, 3), N/m)."""
        arr = self._arrays
        force = np.zeros_like(u)
        blocks = np.zeros((len(u) // 3, 3, 3))
        add_bottoming(arr, u, force)
        inward = -np.einsum("ij,ij->i", u[arr.bottom_slots], arr.bottom_normal)
        active = inward > arr.bottom_onset_m
        normal = arr.bottom_normal[active]
        k_nnt = arr.bottom_k[active, None, None] * normal[:, :, None] * normal[:, None, :]
        np.add.at(blocks, arr.bottom_slots[active, 0] // 3, k_nnt)
        return force, blocks

    # --- outputs ------------------------------------------------------------------------------------

    def _mid_sternum_displacement(self) -> tuple[float, float]:
        upper, lower, w = self._mid_sternum
        vec = (1.0 - w) * self._disp[upper] + w * self._disp[lower]
        return float(vec[0]), float(np.linalg.norm(vec))

    def rib_strains(self) -> np.ndarray:
        """Current strain per rib (24,), order in_1..in_12, out_1..out_12 (m/m)."""
        return self.strain_operator.rib_strain(self._u)

    def peak_rib_strain_array(self) -> np.ndarray:
        """Peak strain per rib over the event (24,), same order."""
        return np.maximum.reduceat(self._peak_site, self.strain_operator.rib_start)

    def peak_rib_strains(self) -> dict[str, float]:
        """Peaks for the peaks.parquet contract: rib_strain_in_1 .. rib_strain_out_12 (m/m)."""
        return dict(zip(RIB_NAMES, (float(e) for e in self.peak_rib_strain_array())))

    def peak_site_strain(self) -> np.ndarray:
        """Peak strain at every strain site (see strain_operator.site_rib / site_arc_fraction)."""
        return self._peak_site.copy()

    def chest_deflection_mm(self, peak: bool = True) -> float:
        """Mid-sternal compression along x relative to the spine (positive = inwards)."""
        if peak:
            return self._peak_mid[0] * 1e3
        return -self._mid_sternum_displacement()[0] * 1e3

    def chest_deflection_resultant_mm(self, peak: bool = True) -> float:
        if peak:
            return self._peak_mid[1] * 1e3
        return self._mid_sternum_displacement()[1] * 1e3

    @property
    def mid_sternum_m(self) -> np.ndarray:
        """Current position of the chest-deflection point."""
        upper, lower, w = self._mid_sternum
        return (1.0 - w) * self._pos[upper] + w * self._pos[lower]


def _as_list(loads) -> list:
    if loads is None:
        return []
    if isinstance(loads, (LoadResult, np.ndarray)) or hasattr(loads, "apply") or callable(loads):
        return [loads]
    if isinstance(loads, Iterable):
        return list(loads)
    raise TypeError(f"not a rib cage load: {loads!r}")


def _array_load(forces: np.ndarray, positions: np.ndarray) -> LoadResult:
    forces = np.asarray(forces, float)
    if forces.shape != positions.shape:
        raise ValueError(f"node forces need shape {positions.shape}, got {forces.shape}")
    return load_result(forces, positions)
