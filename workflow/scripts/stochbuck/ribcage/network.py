"""Spring network of the rib cage: linear stiffness, mass and damping, and its implicit integrator.

Elements (all linearised about the rest shape; displacements are taken in the spine frame):
  axial    EA/L along every rib, cartilage and sternum segment;
  bending  angle springs at every interior chain node, two axes: the rib-plane normal (in-plane
           bending, EI_in) and the in-plane axis normal to the tangent (out-of-plane, EI_out);
           k = 1 / (L1 / 2EI_1 + L2 / 2EI_2), the two half-segments in series (this also gives
           the costochondral junction its soft cartilage side);
  root     a rotational spring (costovertebral stiffness) between the first segment and the spine
           about the two axes normal to it (turning about the rib neck stays free);
  sternum  each sternal cartilage ends in a short link of sternum section to the sternum node;
           the two links of a level join through a bending joint (the sternum's width);
  intercostal    axial springs of a truss membrane between neighbouring levels;
  interchondral  short cartilage bars where cartilages 5-9 touch;
  support  an isotropic spring per node to the spine frame per unit area: lungs and heart above
           the xiphisternal junction, liver, stomach and spleen below it.
With point nodes a chain has no twist degree of freedom; the out-of-plane measure also responds
to twist where the rib is tightly curved, which stands in for the rib's torsional stiffness.

Damping C = diag(c_visceral * area) + beta K. Integration: backward Euler,
  (M + dt C + dt^2 K) v1 = M v0 + dt (f - K u0),  u1 = u0 + dt v1,
unconditionally stable for the linear network; the system matrix is factorised once per dt.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.sparse.csgraph import reverse_cuthill_mckee

from .geometry import BONE, CARTILAGE, STERNUM, CageGeometry
from .kernels import envelope_factor, envelope_solve
from .params import CageParams, bone_section


@dataclass(frozen=True)
class Measures:
    """Linear measures of the deformation: rows of B map the full displacement vector (3n)."""

    axial: sp.csr_matrix  # segment elongation (m), one row per segment
    bend_in: sp.csr_matrix  # joint rotation (rad) about the in-plane bending axis
    bend_out: sp.csr_matrix  # joint rotation (rad) about the out-of-plane bending axis
    seg_nodes: np.ndarray  # (n_seg, 2)
    seg_length_m: np.ndarray
    seg_kind: np.ndarray  # BONE / CARTILAGE / STERNUM
    k_axial: np.ndarray
    joint_nodes: np.ndarray  # (n_joint, 3), -1 for a fixed ghost point
    k_in: np.ndarray
    k_out: np.ndarray
    joint_rib: np.ndarray  # rib index (0..23) or -1 (sternum)
    joint_pos: np.ndarray  # position along the rib chain (0 = root)
    seg_rib: np.ndarray
    seg_pos: np.ndarray


def _rows(nodes: np.ndarray, coeff: np.ndarray, n_nodes: int) -> sp.csr_matrix:
    """Sparse rows: row r = sum_m coeff[r, m] . delta(nodes[r, m]); node -1 is skipped (fixed)."""
    n_rows, n_per = nodes.shape
    r = np.repeat(np.arange(n_rows), n_per * 3)
    c = (3 * nodes[:, :, None] + np.arange(3)).reshape(-1)
    v = coeff.reshape(-1)
    keep = np.repeat(nodes.reshape(-1) >= 0, 3)
    return sp.csr_matrix((v[keep], (r[keep], c[keep])), shape=(n_rows, 3 * n_nodes))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _joint_axes(t1, t2, plane_normal):
    """In-plane bending axis: the rib-plane normal made normal to the mean tangent.

    Where the plane normal runs along the tangent (the transverse beam across the sternum),
    the superior axis z takes its place.
    """
    t_mean = _unit(t1 + t2)

    def normal_part(v):
        return v - np.sum(v * t_mean, axis=1, keepdims=True) * t_mean

    a_in = normal_part(plane_normal)
    degenerate = np.linalg.norm(a_in, axis=1) < 1e-6
    if degenerate.any():
        a_in[degenerate] = normal_part(np.tile([0.0, 0.0, 1.0], (len(t1), 1)))[degenerate]
    a_in = _unit(a_in)
    return a_in, np.cross(t_mean, a_in)


def build_measures(geom: CageGeometry, p: CageParams) -> Measures:
    n = geom.n_nodes
    seg_nodes, seg_kind, seg_rib, seg_pos, sections, joints = _chain_elements(geom, p)
    joints += _sternal_beam_joints(geom, seg_nodes)
    seg_nodes = np.asarray(seg_nodes)
    length, t, ea, ei_seg = _segment_properties(geom.x0_m, seg_nodes, sections)

    jn = np.asarray([jt[:3] for jt in joints])
    t1, l1, t2, l2 = _joint_segments(geom.x0_m, jn)
    a_in, a_out = _joint_axes(t1, t2, geom.plane_normal[jn[:, 1]])
    seg_a = np.array([jt[3] for jt in joints])
    seg_b = np.array([jt[4] for jt in joints])

    def series(axis):
        # the two half-segments in series: 1 / (L1 / 2 EI_1 + L2 / 2 EI_2)
        return 1.0 / (0.5 * l1 / ei_seg[axis][seg_a] + 0.5 * l2 / ei_seg[axis][seg_b])

    root_nodes, r_t, r_l, r_a_in, r_a_out = _root_joints(geom)
    all_nodes = np.vstack([jn, root_nodes])

    def bend_rows(axis_j, axis_r):
        interior = _bend_coefficients(axis_j, t1, l1, t2, l2)
        return _rows(all_nodes, np.concatenate([interior, _root_coefficients(axis_r, r_t, r_l)]), n)

    n_roots = len(root_nodes)
    k_root = np.full(n_roots, p.costovertebral_nm_per_rad)
    return Measures(
        axial=_rows(seg_nodes, np.stack([-t, t], axis=1), n),
        bend_in=bend_rows(a_in, r_a_in),
        bend_out=bend_rows(a_out, r_a_out),
        seg_nodes=seg_nodes,
        seg_length_m=length,
        seg_kind=np.asarray(seg_kind),
        k_axial=ea / length,
        joint_nodes=all_nodes,
        k_in=np.concatenate([series("in"), k_root]),
        k_out=np.concatenate([series("out"), k_root]),
        joint_rib=np.concatenate([[jt[5] for jt in joints], np.arange(n_roots)]).astype(int),
        joint_pos=np.concatenate([[jt[6] for jt in joints], np.zeros(n_roots)]).astype(int),
        seg_rib=np.asarray(seg_rib),
        seg_pos=np.asarray(seg_pos),
    )


def _chain_elements(geom: CageGeometry, p: CageParams):
    """Segments of every rib chain and the sternum (nodes, kind, rib, chain position, section)
    and the bending joints between consecutive segments."""
    seg_nodes, seg_kind, seg_rib, seg_pos = [], [], [], []
    sections = []
    joints = []  # (i, j, k, segment (i, j), segment (j, k), rib, chain position)
    chains = [(r.nodes, r.n_bone_segments, i, r.end == "sternum") for i, r in enumerate(geom.ribs)]
    chains.append((geom.sternum, -1, -1, False))
    for nodes, n_bone, rib, sternal in chains:
        n_seg = len(nodes) - 1
        first = len(seg_nodes)
        for s in range(n_seg):
            # a sternal rib's last segment is the link across the sternum's half width
            link = sternal and s == n_seg - 1
            kind = STERNUM if (rib < 0 or link) else (BONE if s < n_bone else CARTILAGE)
            seg_kind.append(kind)
            if kind == BONE:
                sections.append(bone_section(p, (s + 0.5) / n_bone, geom.ribs[rib].level))
            else:
                sections.append(p.cartilage if kind == CARTILAGE else p.sternum)
            seg_nodes.append((nodes[s], nodes[s + 1]))
            seg_rib.append(rib)
            seg_pos.append(s)
        for j in range(1, n_seg):
            joints.append((nodes[j - 1], nodes[j], nodes[j + 1], first + j - 1, first + j, rib, j))
    return seg_nodes, seg_kind, seg_rib, seg_pos, sections, joints


def _sternal_beam_joints(geom: CageGeometry, seg_nodes: list) -> list:
    """The two sternal links of a level form a stiff transverse beam through the sternum node:
    one joint per sternal level, in the layout of _chain_elements' joints (rib and position -1)."""
    n_half = len(geom.ribs) // 2
    last_seg = {}
    for idx, (a, b) in enumerate(seg_nodes):
        last_seg[(a, b)] = idx
    joints = []
    for inboard, outboard in zip(geom.ribs[:n_half], geom.ribs[n_half:]):
        if inboard.end == "sternum":
            seg_in = last_seg[(inboard.nodes[-2], inboard.nodes[-1])]
            seg_out = last_seg[(outboard.nodes[-2], outboard.nodes[-1])]
            joints.append(
                (inboard.nodes[-2], inboard.nodes[-1], outboard.nodes[-2], seg_in, seg_out, -1, -1)
            )
    return joints


def _segment_properties(x: np.ndarray, seg_nodes: np.ndarray, sections: list):
    """Length, unit tangent, EA and EI (both axes) of every segment."""
    d = x[seg_nodes[:, 1]] - x[seg_nodes[:, 0]]
    length = np.linalg.norm(d, axis=1)
    t = d / length[:, None]
    e_mod = np.array([sec.youngs_modulus_pa for sec in sections])
    ea = e_mod * np.array([sec.area_m2 for sec in sections])
    ei_seg = {
        "in": e_mod * np.array([sec.inertia_in_m4 for sec in sections]),
        "out": e_mod * np.array([sec.inertia_out_m4 for sec in sections]),
    }
    return length, t, ea, ei_seg


def _joint_segments(x: np.ndarray, jn: np.ndarray):
    """Unit tangents and lengths of the segments (i, j) and (j, k) at each joint (i, j, k)."""
    d1 = x[jn[:, 1]] - x[jn[:, 0]]
    d2 = x[jn[:, 2]] - x[jn[:, 1]]
    l1, l2 = np.linalg.norm(d1, axis=1), np.linalg.norm(d2, axis=1)
    return d1 / l1[:, None], l1, d2 / l2[:, None], l2


def _root_joints(geom: CageGeometry):
    """Roots: a fixed ghost point behind the head continues the first segment. Their nodes
    (ghost -1, head, first node), the first segment's tangent and length, and bending axes."""
    x = geom.x0_m
    heads = np.array([r.nodes[0] for r in geom.ribs])
    firsts = np.array([r.nodes[1] for r in geom.ribs])
    r_d = x[firsts] - x[heads]
    r_l = np.linalg.norm(r_d, axis=1)
    r_t = r_d / r_l[:, None]
    r_a_in, r_a_out = _joint_axes(r_t, r_t, geom.plane_normal[heads])
    root_nodes = np.column_stack([np.full(len(heads), -1), heads, firsts])
    return root_nodes, r_t, r_l, r_a_in, r_a_out


def _bend_coefficients(axis, t1, l1, t2, l2) -> np.ndarray:
    """Coefficients of d_i, d_j, d_k in the rotation of an interior joint about `axis`:
    theta = (d_k - d_j).(a x t2)/L2 - (d_j - d_i).(a x t1)/L1."""
    c1 = np.cross(axis, t1) / l1[:, None]
    c2 = np.cross(axis, t2) / l2[:, None]
    return np.stack([c1, -c1 - c2, c2], axis=1)


def _root_coefficients(axis, r_t, r_l) -> np.ndarray:
    """The same for a root: only the first node moves (the ghost point and the head are fixed)."""
    cr = np.cross(axis, r_t) / r_l[:, None]
    return np.stack([np.zeros_like(cr), np.zeros_like(cr), cr], axis=1)


@dataclass
class Network:
    """Free-DOF stiffness, mass and damping of the cage, plus the factorised step matrices."""

    geom: CageGeometry
    measures: Measures
    free_dof: np.ndarray  # indices of the free degrees of freedom in the full 3n vector
    stiffness: sp.csr_matrix  # K on the free DOFs (N/m)
    mass_kg: np.ndarray  # per free DOF
    damping_ns_per_m: np.ndarray  # visceral dashpots per free DOF, linearised (kernels.advance)
    beta_s: float  # stiffness-proportional damping
    _step_cache: dict = field(default_factory=dict, repr=False)

    @property
    def n_free(self) -> int:
        return len(self.free_dof)

    def dof_order(self) -> np.ndarray:
        """The DOF ordering of every matrix factorised here: they all have the pattern of K plus
        its diagonal, so it is found once (compact_order) and shared."""
        if "order" not in self._step_cache:
            self._step_cache["order"] = compact_order(
                sp.csr_matrix(self.stiffness + sp.identity(self.n_free))
            )
        return self._step_cache["order"]

    def step_matrix(self, dt_s: float) -> sp.spmatrix:
        """The backward-Euler step matrix M + dt C + dt^2 K (C = visceral dashpots + beta K)."""
        return (self.beta_s * dt_s + dt_s**2) * self.stiffness + sp.diags(
            self.mass_kg + dt_s * self.damping_ns_per_m
        )

    def step_solver(self, dt_s: float) -> EnvelopeSPD:
        """Factorised step_matrix for this time step (cached per dt)."""
        key = round(dt_s, 12)
        if key not in self._step_cache:
            self._step_cache[key] = EnvelopeSPD(self.step_matrix(dt_s), self.dof_order())
        return self._step_cache[key]

    def static_solver(self) -> EnvelopeSPD:
        """Factorised K, for a static step with no contact or yield tangent (cached)."""
        if "static" not in self._step_cache:
            self._step_cache["static"] = EnvelopeSPD(self.stiffness, self.dof_order())
        return self._step_cache["static"]


class EnvelopeSPD:
    """Cholesky factor of a sparse SPD matrix in envelope (skyline) form after a reordering
    (`perm`, else compact_order's): row i keeps columns first[i]..i, where the factor's fill
    stays. On the cage the envelope holds a third of a band's entries (spectral ordering,
    10 mm segments: 140 k against 442 k), and the solve reads each entry once per sweep."""

    def __init__(self, a: sp.spmatrix, perm: np.ndarray | None = None):
        a = sp.csr_matrix(a)
        self.perm = compact_order(a) if perm is None else perm
        lower, self.first = _lower_envelope(a, self.perm)
        rows = np.repeat(np.arange(a.shape[0]), np.diff(lower.indptr))
        self.start = np.concatenate([[0], np.cumsum(np.arange(a.shape[0]) - self.first + 1)])
        self.factor = np.zeros(self.start[-1])
        self.factor[self.start[rows] + lower.indices - self.first[rows]] = lower.data
        failed = envelope_factor(self.first, self.start, self.factor)
        if failed:
            raise np.linalg.LinAlgError(f"matrix not positive definite (reordered row {failed})")

    @property
    def envelope_size(self) -> int:
        return int(self.start[-1])

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        rhs = np.asarray(rhs, float)
        if rhs.shape != (self.first.shape[0],):
            raise ValueError(f"right-hand side needs {self.first.shape[0]} rows, got {rhs.shape}")
        return envelope_solve(self.first, self.start, self.factor, self.perm, rhs)


def _lower_envelope(a: sp.csr_matrix, perm: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray]:
    """The lower triangle of a reordered by perm (CSR, sorted indices) and the column of each
    row's first entry (the diagonal for an empty row)."""
    lower = sp.csr_matrix(sp.tril(sp.csr_matrix(a)[perm][:, perm]))
    lower.sort_indices()
    n = lower.shape[0]
    first = np.arange(n)
    nonempty = np.diff(lower.indptr) > 0
    first[nonempty] = lower.indices[lower.indptr[:-1][nonempty]]
    return lower, np.minimum(first, np.arange(n))


def compact_order(a: sp.csr_matrix) -> np.ndarray:
    """The smaller-envelope of a reverse Cuthill-McKee and a spectral ordering of a's DOFs."""
    orders = [reverse_cuthill_mckee(a, symmetric_mode=True), spectral_order(a)]
    return orders[int(np.argmin([envelope_size(a, perm) for perm in orders]))]


def envelope_size(a: sp.csr_matrix, perm: np.ndarray) -> int:
    """Entries of the lower envelope of a reordered by perm (diagonal included)."""
    _, first = _lower_envelope(a, perm)
    return int(np.sum(np.arange(a.shape[0]) - first + 1))


def spectral_order(a: sp.csr_matrix, dof_per_node: int = 3) -> np.ndarray:
    """DOF ordering by the nodes' Fiedler vector (second eigenvector of the node graph's
    Laplacian), each node's DOFs kept together. On the cage, a U of rib levels round the
    sternum, it runs from one side's rib heads to the other's; with 10 mm segments its
    envelope is 140 k entries against reverse Cuthill-McKee's 389 k. Dense LAPACK eigh, with
    the sign fixed so the largest component is positive: the same matrix always gives the same
    order."""
    n_nodes = a.shape[0] // dof_per_node
    if n_nodes * dof_per_node != a.shape[0] or n_nodes < 3:
        return np.arange(a.shape[0])
    coo = sp.coo_matrix(a)
    adj = sp.coo_matrix(
        (np.ones(coo.nnz), (coo.row // dof_per_node, coo.col // dof_per_node)),
        shape=(n_nodes, n_nodes),
    ).toarray()
    np.fill_diagonal(adj, 0.0)
    adj = (adj > 0.0).astype(float)
    laplacian = np.diag(adj.sum(axis=1)) - adj
    _, vec = scipy.linalg.eigh(laplacian, subset_by_index=[1, 1])
    fiedler = vec[:, 0]
    if fiedler[np.argmax(np.abs(fiedler))] < 0.0:
        fiedler = -fiedler
    nodes = np.argsort(fiedler, kind="stable")
    return (dof_per_node * nodes[:, None] + np.arange(dof_per_node)).ravel()


def abdominal_nodes(geom: CageGeometry) -> np.ndarray:
    """(n,) bool: rib and cartilage nodes below the xiphisternal junction, where the liver,
    stomach and spleen fill the costal arch."""
    xiphisternal_z = geom.x0_m[geom.sternum[-2], 2]
    return (geom.x0_m[:, 2] < xiphisternal_z) & (geom.kind != STERNUM)


def bottoming_onset_m(geom: CageGeometry, p: CageParams) -> np.ndarray:
    """(n,) inward depth (m) past which each node rests on the contents: the abdominal onset on
    the costal arch; elsewhere the thoracic onset at the mid-sternum, scaled by the node's room
    to the front of the vertebral bodies (its horizontal distance to their mid-line front), so
    the shallow thoracic inlet bottoms out sooner than the deep mid-chest."""
    onset = np.full(geom.n_nodes, p.thoracic_bottoming_onset_m)
    if np.isfinite(p.vertebral_front_x_m):
        front_x = _vertebral_front_x_m(geom, p)
        room = np.hypot(geom.x0_m[:, 0] - front_x, geom.x0_m[:, 1])
        upper, lower, w = geom.mid_sternum
        mid_x = (1.0 - w) * geom.x0_m[upper, 0] + w * geom.x0_m[lower, 0]
        onset = onset * room / (mid_x - p.vertebral_front_x_m)
    return np.where(abdominal_nodes(geom), p.abdominal_bottoming_onset_m, onset)


def _vertebral_front_x_m(geom: CageGeometry, p: CageParams) -> np.ndarray:
    """(n,) x of the vertebral bodies' front at each node's height: `vertebral_front_x_m` from
    the mid-sternum down; up to the jugular notch it comes forward to the thoracic inlet's
    depth behind the notch (the upper spine's kyphosis brings T1 close behind the manubrium)."""
    z = geom.x0_m[:, 2]
    if not np.isfinite(p.thoracic_inlet_depth_m):
        return np.full(geom.n_nodes, p.vertebral_front_x_m)
    notch = geom.sternum[0]
    notch_x, notch_z = geom.x0_m[notch, 0], geom.x0_m[notch, 2]
    inlet_x = notch_x - p.thoracic_inlet_depth_m
    return np.interp(z, [geom.mid_sternum_z_m, notch_z], [p.vertebral_front_x_m, inlet_x])


def build_network(geom: CageGeometry, p: CageParams) -> Network:
    m = build_measures(geom, p)
    k = (
        m.axial.T @ sp.diags(m.k_axial) @ m.axial
        + m.bend_in.T @ sp.diags(m.k_in) @ m.bend_in
        + m.bend_out.T @ sp.diags(m.k_out) @ m.bend_out
    )
    along = _along_length(geom)
    ic = geom.intercostal  # membrane strip: E t x (half the upper node's length) / link length
    k = k + _link_stiffness(geom, ic, p.intercostal_n_per_m * 0.5 * along[ic[:, 0]])
    ch = geom.interchondral  # cartilage bars: E A / length
    k = k + _link_stiffness(
        geom, ch, np.full(len(ch), p.cartilage.youngs_modulus_pa * p.cartilage.area_m2)
    )
    area3 = np.repeat(geom.area_m2, 3)
    abdominal = abdominal_nodes(geom)
    support = np.where(abdominal, p.abdominal_stiffness_n_per_m3, p.visceral_stiffness_n_per_m3)
    k = k + sp.diags(np.repeat(support, 3) * area3)
    free_dof = np.flatnonzero(np.repeat(~geom.fixed, 3))
    k_free = sp.csr_matrix(k)[free_dof][:, free_dof]
    return Network(
        geom=geom,
        measures=m,
        free_dof=free_dof,
        stiffness=sp.csr_matrix(k_free),
        mass_kg=p.areal_density_kg_per_m2 * area3[free_dof],
        damping_ns_per_m=p.visceral_damping_ns2_per_m4
        * p.visceral_damping_linear_speed_mps
        * area3[free_dof],
        beta_s=p.structural_damping_beta_s,
    )


def _link_stiffness(geom: CageGeometry, pairs: np.ndarray, k_times_length: np.ndarray):
    """Stiffness matrix of axial links between node pairs, each k = k_times_length / length."""
    d = geom.x0_m[pairs[:, 1]] - geom.x0_m[pairs[:, 0]]
    length = np.linalg.norm(d, axis=1)
    t = d / length[:, None]
    rows = _rows(pairs, np.stack([-t, t], axis=1), geom.n_nodes)
    return rows.T @ sp.diags(k_times_length / length) @ rows


def _along_length(geom: CageGeometry) -> np.ndarray:
    """Length of chain carried by each node (half of each adjacent segment)."""
    along = np.zeros(geom.n_nodes)
    for chain in [r.nodes for r in geom.ribs] + [geom.sternum]:
        half = 0.5 * np.linalg.norm(np.diff(geom.x0_m[chain], axis=0), axis=1)
        np.add.at(along, chain[:-1], half)
        np.add.at(along, chain[1:], half)
    return along
