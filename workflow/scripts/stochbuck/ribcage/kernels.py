"""Compiled per-step kernels of the rib cage (RibCage.step calls two per coupling step).

`advance` builds the backward-Euler right-hand side (applied node loads, the moving frame's
d'Alembert loads, abdominal bottoming) and solves it with the envelope Cholesky factor of the
step matrix (`envelope_factor`, `envelope_solve`); `commit` stores the new state and returns
the reaction on the thorax and records the peaks. They replaced numpy code step by step and
keep its rounding: each sum runs in the order numpy's routine used (noted where it is not the
plain left-to-right one), so the results are bit-identical to that code. The envelope solve has
no numpy twin: the factor's sums run in the fixed order of `_dot`, the solve's forward sweep in
the compiled order of `_dot_vectorised` (so its last bits depend on the CPU's vector width).
On other hardware the frame loads' small matrix products copy the fused multiply-adds of OpenBLAS's
gemm kernel on CPUs with FMA (x86-64 since Haswell, where numpy's matmul ran them); on a CPU
without FMA numpy's matmul rounded each product, and those loads differ in the last bit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from .loads import moment_sum


@intrinsic
def _fma(typingctx, a, b, c):
    """a * b + c rounded once (llvm.fma: one instruction on CPUs with FMA)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn_type = ir.FunctionType(d, [d, d, d])
        return builder.call(
            cgutils.get_or_insert_function(builder.module, fn_type, "llvm.fma.f64"), args
        )

    return sig, codegen


@njit(cache=True)
def _matmul_dot(a, i, b_t, j):
    """Row i of a dotted with row j of b_t: element (i, j) of a @ b_t.T as numpy's matmul
    rounds it (OpenBLAS's gemm kernel: a fused multiply-add chain over the three terms)."""
    return _fma(a[i, 2], b_t[j, 2], _fma(a[i, 1], b_t[j, 1], a[i, 0] * b_t[j, 0]))


@njit(cache=True)
def _cross_matrix(w):
    """W with W @ r = w x r."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


@njit(cache=True)
def _dot(a, b):
    """a . b over two equal-length vectors in four interleaved partial sums, added as
    (s0 + s1) + (s2 + s3): a fixed order (so the same on every machine) that does not wait on
    one running sum."""
    n = a.shape[0]
    s0 = s1 = s2 = s3 = 0.0
    m = n - n % 4
    for k in range(0, m, 4):
        s0 += a[k] * b[k]
        s1 += a[k + 1] * b[k + 1]
        s2 += a[k + 2] * b[k + 2]
        s3 += a[k + 3] * b[k + 3]
    for k in range(m, n):
        s0 += a[k] * b[k]
    return (s0 + s1) + (s2 + s3)


@njit(cache=True, fastmath={"reassoc"})
def _dot_vectorised(a, b):
    """a . b with the additions regrouped as the compiler vectorises them (fastmath reassoc
    only: every product and sum is still rounded, no fused multiply-add): about three times as
    fast as `_dot` on AVX2. The order is fixed by the compiled code, so a machine gives the same
    result every time; CPUs with another vector width group the additions otherwise and differ
    in the last bits, as OpenBLAS's kernels do."""
    s = 0.0
    for k in range(a.shape[0]):
        s += a[k] * b[k]
    return s


@njit(cache=True)
def envelope_factor(first, start, values):
    """Cholesky factor L (A = L L^T) in place of A's lower envelope: row i holds columns
    first[i]..i at values[start[i]:start[i + 1]], and L has no entry outside A's envelope.
    Returns 0, or the 1-based row at which A is not positive definite."""
    for i in range(first.shape[0]):
        fi, pi = first[i], start[i]
        for j in range(fi, i):
            fj, pj = first[j], start[j]
            k0 = max(fi, fj)
            dot = _dot(values[pi + k0 - fi : pi + j - fi], values[pj + k0 - fj : pj + j - fj])
            values[pi + j - fi] = (values[pi + j - fi] - dot) / values[pj + j - fj]
        diag = values[pi + i - fi] - _dot(values[pi : pi + i - fi], values[pi : pi + i - fi])
        if not diag > 0.0:
            return i + 1
        values[pi + i - fi] = math.sqrt(diag)
    return 0


@njit(cache=True)
def envelope_solve(first, start, values, perm, rhs):
    """Solve A x = rhs with envelope_factor's L of A reordered by perm: L y = b row by row
    (a vectorised dot over the row: the forward sweep was two thirds of the solve), then
    L^T x = y column by column (L's rows are L^T's columns)."""
    n = first.shape[0]
    y = np.empty(n)
    for i in range(n):
        y[i] = rhs[perm[i]]
    for i in range(n):
        p, m = start[i], i - first[i]
        y[i] = (y[i] - _dot_vectorised(values[p : p + m], y[first[i] : i])) / values[p + m]
    for i in range(n - 1, -1, -1):
        p, m = start[i], i - first[i]
        xi = y[i] / values[p + m]
        y[i] = xi
        row, head = values[p : p + m], y[first[i] : i]
        for k in range(m):
            head[k] -= row[k] * xi
    x = np.empty(n)
    for i in range(n):
        x[perm[i]] = y[i]
    return x


@njit(cache=True)
def csr_matvec(indptr, indices, data, x):
    """A @ x for a CSR matrix, each row summed in order from 0.0 as scipy's csr_matvec does.
    Unsigned index arrays (csr_arrays): without the wrap of negative indices the loop runs at
    scipy's speed, twice as fast as with signed ones."""
    out = np.empty(indptr.shape[0] - 1)
    for i in range(out.shape[0]):
        s = 0.0
        for jj in range(indptr[i], indptr[i + 1]):
            s += data[jj] * x[indices[jj]]
        out[i] = s
    return out


def csr_arrays(a) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A scipy CSR matrix's (indptr, indices, data) for csr_matvec."""
    return a.indptr.astype(np.uint32), a.indices.astype(np.uint32), a.data


@njit(cache=True)
def site_strains(indptr, indices, data, u, lever_in_m, lever_out_m, poisson_ratio):
    """First principal strain at every strain site (see strain.py): the operator's rows are
    the sites' axial strain, kappa_in and kappa_out, in three blocks."""
    measures = csr_matvec(indptr, indices, data, u)
    n = lever_in_m.shape[0]
    out = np.empty(n)
    for s in range(n):
        e = measures[s]
        bending = math.hypot(measures[n + s] * lever_in_m[s], measures[2 * n + s] * lever_out_m[s])
        out[s] = first_principal_strain(e, bending, poisson_ratio)
    return out


@njit(cache=True)
def first_principal_strain(axial: float, bending: float, poisson_ratio: float) -> float:
    """A site's strain from its axial and bending strain (strain.py): the tensile face's
    axial + bending, or the compressive face's Poisson expansion, whichever is larger."""
    return max(axial + bending, poisson_ratio * (bending - axial))


class StepArrays(NamedTuple):
    """What the kernels need of the cage, fixed at construction (free-DOF order)."""

    free_nodes: np.ndarray  # (n_free_nodes,)
    free_dof: np.ndarray  # (3 n_free_nodes,) into the flat (n, 3) node arrays
    x0_m: np.ndarray  # (n, 3) rest positions
    mass_kg: np.ndarray  # per free DOF
    mass_nodes_kg: np.ndarray  # per free node
    damping_nodes_ns_per_m: np.ndarray  # per free node: the visceral dashpot, linearised
    damping_linear_speed_mps: float  # the speed it is linearised at
    k_indptr: np.ndarray  # stiffness K (CSR)
    k_indices: np.ndarray
    k_data: np.ndarray
    bottom_slots: np.ndarray  # (m, 3) free DOFs of the bottoming nodes (m may be 0)
    bottom_normal: np.ndarray  # (m, 3)
    bottom_k: np.ndarray  # (m,) N/m^3 x area: N/m
    bottom_onset_m: np.ndarray  # (m,)
    strain_indptr: np.ndarray  # strain operator (CSR)
    strain_indices: np.ndarray
    strain_data: np.ndarray
    lever_in_m: np.ndarray
    lever_out_m: np.ndarray
    poisson_ratio: float
    mid_sternum: tuple  # (upper node, lower node, weight of the lower)
    limit_m: float  # a node displaced farther than this leaves the state unsound (RibCage._check)


@njit(cache=True)
def _frame_forces(c, pos, v, acc, alpha, omega, f):
    """Add the moving frame's d'Alembert, Euler, centrifugal and Coriolis loads to the free-node
    forces f (n_free_nodes, 3): -m (acc + alpha x r + w x (w x r) + 2 w x v), each cross
    product as the row products r @ W^T with W the cross-product matrix, summed in that order."""
    a_m, w_m = _cross_matrix(alpha), _cross_matrix(omega)
    ww = np.empty((3, 3))
    w_t = w_m.T.copy()  # (W @ W)[i, j] = row i of W . column j of W
    for i in range(3):
        for j in range(3):
            ww[i, j] = _matmul_dot(w_m, i, w_t, j)
    for k in range(f.shape[0]):
        node = c.free_nodes[k]
        for j in range(3):
            a = 0.0 + acc[j]
            a = a + _matmul_dot(pos, node, a_m, j)
            a = (a + _matmul_dot(pos, node, ww, j)) + 2.0 * _matmul_dot(v, k, w_m, j)
            f[k, j] += -c.mass_nodes_kg[k] * a


@njit(cache=True)
def add_bottoming(c, u, f):
    """Add the abdominal contents' push on nodes pushed deeper than their onset (stiffness x
    excess depth, along the outward normal) to the free-DOF forces f."""
    for i in range(c.bottom_slots.shape[0]):
        s, nrm = c.bottom_slots[i], c.bottom_normal[i]
        # u . normal as numpy's einsum summed it: two lanes wide, (0 + 2) + 1
        inward = (u[s[0]] * nrm[0] + u[s[2]] * nrm[2]) + u[s[1]] * nrm[1]
        excess = -inward - c.bottom_onset_m[i]
        if excess > 0.0:
            push = c.bottom_k[i] * excess
            for j in range(3):
                f[s[j]] += push * nrm[j]


@njit(cache=True)
def _add_quadratic_damping(c, dt_s, v, f):
    """Add the quadratic part of the visceral dashpots to the free-DOF forces f: the step
    matrix carries each node's dashpot c linearised at the speed v_lin, so the force -c |v| / v_lin
    v of the quadratic dashpot is reached by adding c (1 - |v| / v_lin) v at the step's start
    velocity. Implicit c with this explicit rest is stable while |v| / v_lin stays below
    2 (m / (dt c) + 1); beyond 0.9 of that the ratio is held (a guard: no crash speed reaches it
    at the calibrated damping)."""
    for k in range(c.free_nodes.shape[0]):
        damping, mass = c.damping_nodes_ns_per_m[k], c.mass_nodes_kg[k]
        if damping <= 0.0:
            continue
        vx, vy, vz = v[3 * k], v[3 * k + 1], v[3 * k + 2]
        ratio = math.sqrt(vx * vx + vy * vy + vz * vz) / c.damping_linear_speed_mps
        ratio = min(ratio, 1.8 * (mass / (dt_s * damping) + 1.0))
        extra = damping * (1.0 - ratio)
        f[3 * k] += extra * vx
        f[3 * k + 1] += extra * vy
        f[3 * k + 2] += extra * vz


@njit(cache=True)
def advance(c, first, start, factor, perm, dt_s, node_forces, frame, pos, u, v):
    """One backward-Euler step: (M + dt C + dt^2 K) v1 = M v0 + dt (f - K u0), u1 = u0 + dt v1
    (C: the visceral dashpots linearised, plus beta K; f includes their quadratic rest).
    node_forces (n, 3) applied loads, frame (3, 3) rows: the frame's linear acceleration,
    angular acceleration and angular velocity; (first, start, factor, perm) the factorised
    step matrix (envelope_factor). Returns (u1, v1, whether no node of u1 is beyond the
    displacement limit and the state is finite: within_limit; then the step is sound)."""
    f = np.empty((c.free_nodes.shape[0], 3))
    for k in range(f.shape[0]):
        for j in range(3):
            f[k, j] = node_forces[c.free_nodes[k], j]
    _frame_forces(c, pos, v.reshape(-1, 3), frame[0], frame[1], frame[2], f)
    f_free = f.reshape(-1)
    add_bottoming(c, u, f_free)
    _add_quadratic_damping(c, dt_s, v, f_free)
    ku = csr_matvec(c.k_indptr, c.k_indices, c.k_data, u)
    rhs = np.empty_like(u)
    for i in range(rhs.shape[0]):
        rhs[i] = c.mass_kg[i] * v[i] + dt_s * (f_free[i] - ku[i])
    v_new = envelope_solve(first, start, factor, perm, rhs)
    u_new = np.empty_like(u)
    for i in range(u.shape[0]):
        u_new[i] = u[i] + dt_s * v_new[i]
    return u_new, v_new, within_limit(u_new, v_new, c.limit_m)


@njit(cache=True)
def within_limit(u, v, limit_m):
    """RibCage._check's verdict on the free-DOF state (u, v) without its reason: every value
    finite and no node displaced by more than limit_m (each node's norm summed as numpy's norm
    sums it, (x^2 + y^2) + z^2, so the two never disagree)."""
    for i in range(v.shape[0]):
        if not math.isfinite(v[i]):
            return False
    for k in range(u.shape[0] // 3):
        x, y, z = u[3 * k], u[3 * k + 1], u[3 * k + 2]
        if not math.sqrt((x * x + y * y) + z * z) <= limit_m:  # nan and inf fail too
            return False
    return True


@njit(cache=True)
def mirror_state(c, u, v, disp, vel, pos):
    """Free-DOF displacement and velocity into the (n, 3) node arrays, positions x0 + disp."""
    disp_flat, vel_flat = disp.reshape(-1), vel.reshape(-1)
    for i in range(c.free_dof.shape[0]):
        disp_flat[c.free_dof[i]] = u[i]
        vel_flat[c.free_dof[i]] = v[i]
    for i in range(pos.shape[0]):
        for j in range(3):
            pos[i, j] = c.x0_m[i, j] + disp[i, j]


@njit(cache=True)
def record_peaks(c, u, disp, peak_site, peak_mid):
    """Raise the peak site strains and the mid-sternum's peak inward (x) and resultant
    displacement (peak_mid, m) to the current state's."""
    strain = site_strains(
        c.strain_indptr, c.strain_indices, c.strain_data, u, c.lever_in_m, c.lever_out_m,
        c.poisson_ratio,
    )  # fmt: skip
    for s in range(strain.shape[0]):
        peak_site[s] = max(peak_site[s], strain[s])
    upper, lower, w = c.mid_sternum
    vec = (1.0 - w) * disp[upper] + w * disp[lower]
    peak_mid[0] = max(peak_mid[0], -vec[0])
    peak_mid[1] = max(peak_mid[1], math.sqrt(vec[0] * vec[0] + vec[1] * vec[1] + vec[2] * vec[2]))


@njit(cache=True)
def commit(c, dt_s, u, v, v_old, disp, vel, pos, peak_site, peak_mid):
    """Store the stepped state (u, v), record the peaks and return the inertia of the cage
    nodes relative to the spine over the step: (sum of m dv / dt (N), its moment (N m))."""
    mirror_state(c, u, v, disp, vel, pos)
    n = c.free_nodes.shape[0]
    inertia = np.empty((n, 3))
    for k in range(n):
        for j in range(3):
            inertia[k, j] = (c.mass_nodes_kg[k] * (v[3 * k + j] - v_old[3 * k + j])) / dt_s
    force = inertia[0].copy()  # numpy's column sum: first row, then the others in turn
    for k in range(1, n):
        force += inertia[k]
    x_free = np.empty((n, 3))
    for k in range(n):
        x_free[k] = pos[c.free_nodes[k]]
    record_peaks(c, u, disp, peak_site, peak_mid)
    return force, moment_sum(x_free, inertia)
