"""The rib cage's compiled step kernels against plain numpy / scipy references."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg

from stochbuck.ribcage import RibCage
from stochbuck.ribcage.kernels import (
    _dot_vectorised,
    csr_arrays,
    csr_matvec,
    envelope_solve,
    within_limit,
)
from stochbuck.ribcage.loads import PointLoads, moment_sum, resultant
from stochbuck.ribcage.network import (
    EnvelopeSPD,
    abdominal_nodes,
    envelope_size,
    spectral_order,
)
from stochbuck.ribcage.yielding import KAPPA_GRID_PER_M

DT_S = 2.0e-4  # the buck's coupling step (solver.ribcage_interval_steps x 0.2 ms)


@pytest.fixture(scope="module")
def cage() -> RibCage:
    return RibCage.from_config()


def test_envelope_solve_and_sparse_product_match_scipy(cage):
    # the step matrix's envelope Cholesky solves its system as scipy's sparse LU does, to
    # rounding; the row sums of K u are scipy's, bit for bit
    net = cage.network
    solver = net.step_solver(DT_S)
    rhs = np.random.default_rng(1).normal(size=net.n_free)
    x = envelope_solve(solver.first, solver.start, solver.factor, solver.perm, rhs)
    expected = scipy.sparse.linalg.spsolve(sp.csc_matrix(cage.network.step_matrix(DT_S)), rhs)
    np.testing.assert_allclose(x, expected, rtol=0.0, atol=1e-12 * np.abs(expected).max())
    np.testing.assert_array_equal(csr_matvec(*csr_arrays(net.stiffness), rhs), net.stiffness @ rhs)
    op = cage.strain_operator
    u = 1.0e-3 * rhs
    np.testing.assert_array_equal(op.site_strain(u), _site_strain(op, u))


def test_the_solve_s_vectorised_dot_is_a_dot_at_every_length_and_repeats_itself():
    # the forward sweep's dot runs over rows of 0 to ~200 entries: the vector lanes' remainder
    # must be summed too, and one machine must give the same bits on every call
    rng = np.random.default_rng(7)
    a, b = rng.normal(size=300), rng.normal(size=300)
    for n in range(0, 300, 7):
        got = _dot_vectorised(a[:n], b[:n])
        exact = float(np.sum(a[:n].astype(np.longdouble) * b[:n].astype(np.longdouble)))
        assert abs(got - exact) <= 1e-14 * max(1.0, float(np.abs(a[:n] * b[:n]).sum()))
        assert _dot_vectorised(a[:n], b[:n]) == got
    assert _dot_vectorised(a[:0], b[:0]) == 0.0


def test_the_envelope_factor_is_the_cholesky_factor():
    """On a small SPD matrix with a ragged envelope the factor equals the dense Cholesky factor
    inside the envelope; a matrix that is not positive definite is refused."""
    rng = np.random.default_rng(5)
    dense = np.diag(np.full(12, 4.0))
    for i, j in [(3, 0), (5, 4), (7, 2), (9, 8), (11, 6), (11, 10)]:
        dense[i, j] = dense[j, i] = rng.uniform(-1.0, 1.0)
    solver = EnvelopeSPD(sp.csr_matrix(dense), np.arange(12))
    lower = np.linalg.cholesky(dense)
    for i in range(12):
        row = solver.factor[solver.start[i] : solver.start[i + 1]]
        np.testing.assert_allclose(row, lower[i, solver.first[i] : i + 1], atol=1e-14)
        assert not lower[i, : solver.first[i]].any()
    rhs = rng.normal(size=12)
    np.testing.assert_allclose(solver.solve(rhs), np.linalg.solve(dense, rhs), atol=1e-13)
    dense[4, 4] = -1.0
    with pytest.raises(np.linalg.LinAlgError, match="not positive definite"):
        EnvelopeSPD(sp.csr_matrix(dense), np.arange(12))


def _site_strain(op, u):
    """strain.py's site strain law in numpy."""
    e, k_in, k_out = (op.operator @ u).reshape(3, -1)
    bending = np.hypot(k_in * op.lever_in_m, k_out * op.lever_out_m)
    return np.maximum(e + bending, op.poisson_ratio * (bending - e))


def _pushed_in_state(cage, rng):
    """Free-DOF (u, v): small random motion, with the lower costal arch pushed in 50 mm along
    its normals (beyond the 40 mm bottoming onset)."""
    geom = cage.geometry
    free = np.flatnonzero(~geom.fixed)
    u = rng.normal(scale=2.0e-3, size=(len(free), 3))
    arch = abdominal_nodes(geom)[free] & (geom.x0_m[free, 2] < np.median(geom.x0_m[free, 2]))
    u[arch] -= 0.05 * geom.normal[free][arch]
    v = rng.normal(scale=0.5, size=(len(free), 3))
    v[:5] *= 20.0  # a few nodes faster than the quadratic dashpots' stability guard
    return u.reshape(-1), v.reshape(-1)


def _reference_step(cage, u, v, node_forces, acc, omega, alpha):
    """One backward-Euler step written out with numpy: (u1, v1, reaction force, moment)."""
    geom, net, p = cage.geometry, cage.network, cage.params
    free = np.flatnonzero(~geom.fixed)
    mass = net.mass_kg[::3][:, None]
    x = geom.x0_m[free] + u.reshape(-1, 3)
    vel = v.reshape(-1, 3)
    frame = acc + np.cross(alpha, x) + np.cross(omega, np.cross(omega, x))
    f = node_forces[free] - mass * (frame + 2.0 * np.cross(omega, vel))
    onset = np.where(
        abdominal_nodes(geom), p.abdominal_bottoming_onset_m, p.thoracic_bottoming_onset_m
    )[free]
    depth = -np.sum(u.reshape(-1, 3) * geom.normal[free], axis=1)
    excess = np.where(np.isfinite(onset), np.maximum(depth - onset, 0.0), 0.0)
    assert excess.max() > 0.0  # the case exercises the bottoming
    f += (p.abdominal_bottoming_n_per_m3 * geom.area_m2[free] * excess)[:, None] * geom.normal[free]
    # the quadratic dashpots' part beyond their linearisation in the step matrix, held at
    # 0.9 of the explicit part's stability limit
    c_lin = net.damping_ns_per_m[::3]
    ratio = np.linalg.norm(vel, axis=1) / p.visceral_damping_linear_speed_mps
    ratio = np.minimum(ratio, 1.8 * (net.mass_kg[::3] / (DT_S * c_lin) + 1.0))
    assert ratio.max() > 1.0 > ratio.min()  # the case has nodes either side of the linear speed
    f += (c_lin * (1.0 - ratio))[:, None] * vel
    f += _yield_correction(cage, u).reshape(-1, 3)
    k = net.stiffness
    step_matrix = (net.beta_s * DT_S + DT_S**2) * k + sp.diags(
        net.mass_kg + DT_S * net.damping_ns_per_m
    )
    rhs = net.mass_kg * v + DT_S * (f.reshape(-1) - k @ u)
    v1 = np.linalg.solve(step_matrix.toarray(), rhs)
    u1 = u + DT_S * v1
    inertia = mass * (v1 - v).reshape(-1, 3) / DT_S
    x1 = geom.x0_m[free] + u1.reshape(-1, 3)
    return u1, v1, -inertia.sum(axis=0), -np.cross(x1, inertia).sum(axis=0)


def _yield_correction(cage, u):
    """The yielding joints' lagged force (no plastic rotation yet): each interior bony joint's
    elastic moment k theta less its moment bounded by the section's backbone."""
    y = cage.yielding
    theta = y.rotation @ u
    bound = np.array(
        [
            np.interp(abs(t) * kappa, KAPPA_GRID_PER_M, table)
            for t, kappa, table in zip(theta, y.kappa_per_rad, y.backbone_nm)
        ]
    )
    elastic = y.k_nm_per_rad * theta
    assert (np.abs(elastic) > bound).any()  # the case yields some joints
    moment = np.sign(theta) * np.minimum(np.abs(elastic), bound)
    return y.rotation_t @ (elastic - moment)


def test_the_step_matrix_is_ordered_for_a_small_envelope(cage):
    """The cage's step matrix is factorised in the smaller-envelope of two orderings: the
    spectral one is a permutation with each node's DOFs together, the same on every call, and
    on the cage (a U of rib levels) holds far fewer entries than reverse Cuthill-McKee's
    (measured 140 k against 389 k); the factor solves the unpermuted system."""
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    a = sp.csr_matrix(cage.network.step_matrix(DT_S))
    order = spectral_order(a)
    assert np.array_equal(np.sort(order), np.arange(a.shape[0]))
    assert np.array_equal(order.reshape(-1, 3) % 3, np.tile(np.arange(3), (a.shape[0] // 3, 1)))
    assert np.array_equal(order, spectral_order(a))
    rcm = reverse_cuthill_mckee(a, symmetric_mode=True)
    assert envelope_size(a, order) < 0.5 * envelope_size(a, rcm)
    solver = EnvelopeSPD(a)
    assert solver.envelope_size == envelope_size(a, order)
    rhs = np.random.default_rng(3).normal(size=a.shape[0])
    np.testing.assert_allclose(a @ solver.solve(rhs), rhs, rtol=0.0, atol=1e-9 * np.abs(rhs).max())


def test_step_matches_a_numpy_reference_step(cage):
    """Frame loads, bottoming, the yielding joints' force, solve, reaction and peak record of
    RibCage.step (the kernels advance and commit) against the same step written out with
    numpy."""
    rng = np.random.default_rng(7)
    u, v = _pushed_in_state(cage, rng)
    node_forces = rng.normal(scale=20.0, size=(cage.geometry.n_nodes, 3))
    acc, omega, alpha = np.array([-300.0, 20.0, 40.0]), np.array([2.0, -5.0, 8.0]), np.ones(3)
    cage.reset()
    cage._set_state(u, v)
    force, moment = cage.step(DT_S, node_forces, acc, omega, alpha)
    u1, v1, inertia_force, inertia_moment = _reference_step(
        cage, u, v, node_forces, acc, omega, alpha
    )
    free = np.flatnonzero(~cage.geometry.fixed)
    scale = np.abs(u1).max()
    np.testing.assert_allclose(cage.displacement_m[free].reshape(-1), u1, atol=1e-9 * scale)
    applied = cage.last_load
    np.testing.assert_allclose(force - applied.force_n, inertia_force, rtol=1e-7)
    np.testing.assert_allclose(moment - applied.moment_nm, inertia_moment, rtol=1e-7)
    # peaks of the one step from rest-cleared peaks: the stepped state's strains
    strain = _site_strain(cage.strain_operator, u1)
    np.testing.assert_allclose(cage.peak_site_strain(), np.maximum(strain, 0.0), atol=1e-9)
    upper, lower, w = cage._mid_sternum
    mid = (1.0 - w) * cage.displacement_m[upper] + w * cage.displacement_m[lower]
    assert cage.chest_deflection_mm() == pytest.approx(max(-mid[0], 0.0) * 1e3, abs=1e-9)
    assert cage.chest_deflection_resultant_mm() == pytest.approx(np.linalg.norm(mid) * 1e3)


def test_load_resultant_sums_as_numpy():
    rng = np.random.default_rng(3)
    points, forces = rng.normal(size=(271, 3)), rng.normal(size=(271, 3))
    forces[:100] = 0.0
    force, moment, nonzero = resultant(points, forces)
    np.testing.assert_array_equal(force, forces.sum(axis=0))
    np.testing.assert_array_equal(moment, moment_sum(points, forces))
    np.testing.assert_allclose(moment, np.cross(points, forces).sum(axis=0), rtol=1e-12)
    assert nonzero and not resultant(points, 0.0 * forces)[2]
    np.testing.assert_array_equal(resultant(np.zeros((0, 3)), np.zeros((0, 3)))[0], np.zeros(3))


def test_point_force_off_the_skin_goes_to_the_thorax_and_sums_leave_the_parts_alone(cage):
    geom, pos = cage.geometry, cage.positions_m
    front = geom.front_nodes[np.argmax(geom.skin0_m[geom.front_nodes, 0])]
    near = geom.skin0_m[front] + np.array([0.005, 0.0, 0.0])
    far = np.array([0.6, 0.3, 0.2])  # no skin within the radius
    f_near, f_far = np.array([-800.0, 0.0, 0.0]), np.array([-200.0, 50.0, 0.0])
    load = PointLoads(np.vstack([near, far]), np.vstack([f_near, f_far]), 0.05).apply(geom, pos)
    np.testing.assert_array_equal(load.direct_force_n, f_far)
    np.testing.assert_allclose(load.direct_moment_nm, np.cross(far, f_far), rtol=1e-12)
    np.testing.assert_allclose(load.forces_n.sum(axis=0), f_near, rtol=1e-12)
    np.testing.assert_allclose(load.force_n, f_near + f_far, rtol=1e-12)
    assert load.in_contact
    before = load.forces_n.copy(), load.force_n.copy()
    total = load + load
    np.testing.assert_array_equal(total.force_n, 2.0 * load.force_n)
    np.testing.assert_array_equal(load.forces_n, before[0])  # + copies, += adds in place
    np.testing.assert_array_equal(load.force_n, before[1])


def test_the_static_solve_s_bottoming_tangent_is_the_step_force_s_derivative(cage):
    """The static solve takes the contents' support from the step kernel itself and adds its
    tangent for the Newton steps: each node's 3x3 tangent block is the force's derivative (a
    central difference of the kernel's force, the off-axis terms included), and only nodes
    deeper than their onset feel either."""
    from stochbuck.ribcage.kernels import add_bottoming

    arrays = cage._arrays
    rng = np.random.default_rng(3)
    u = 0.06 * rng.normal(size=cage.network.n_free)
    force, blocks = cage._bottoming(u)
    step_n = np.zeros_like(u)
    add_bottoming(arrays, u, step_n)
    np.testing.assert_array_equal(force, step_n)
    assert force.any()
    deep = -np.einsum("ij,ij->i", u[arrays.bottom_slots], arrays.bottom_normal)
    active = deep > arrays.bottom_onset_m + 1e-6  # clear of the kink for the difference
    shallow = arrays.bottom_slots[deep < arrays.bottom_onset_m]
    assert not force[shallow].any() and not blocks[shallow[:, 0] // 3].any()
    h = 1e-8
    off_axis = 0.0
    for slots in arrays.bottom_slots[active][:10]:
        for axis, dof in enumerate(slots):
            plus, minus = np.zeros_like(u), np.zeros_like(u)
            up, um = u.copy(), u.copy()
            up[dof] += h
            um[dof] -= h
            add_bottoming(arrays, up, plus)
            add_bottoming(arrays, um, minus)
            # restoring: the force falls as u grows
            derivative = -(plus[slots] - minus[slots]) / (2.0 * h)
            column = blocks[slots[0] // 3, :, axis]
            np.testing.assert_allclose(column, derivative, rtol=1e-5, atol=1e-3)
            off_axis = max(off_axis, np.abs(np.delete(column, axis)).max())
    assert off_axis > 1e3  # the block couples the axes (N/m): a diagonal alone would miss it


def test_the_step_kernels_soundness_is_the_cages_own_check(cage):
    """A step is committed inside the compiled step only when RibCage._check would find nothing
    wrong: a node just inside or just beyond the 150 mm limit, a non-finite displacement or
    velocity, decided alike."""
    limit = cage.params.max_displacement_m
    n = cage.network.n_free
    rng = np.random.default_rng(7)
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    for scale in (0.5, np.nextafter(1.0, 0.0), 1.0, np.nextafter(1.0, 2.0), 1.5):
        for bad in (None, "u_nan", "v_inf"):
            u, v = 1e-3 * rng.normal(size=n), rng.normal(size=n)
            u[30:33] = direction * limit * scale
            if bad == "u_nan":
                u[5] = np.nan
            elif bad == "v_inf":
                v[8] = np.inf
            assert within_limit(u, v, limit) == (cage._check(u, v) == "")
