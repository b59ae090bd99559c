"""Restraint and contact loads on the rib cage nodes, described in the thorax frame.

Every load is a small frozen dataclass with `apply(geom, positions_m, velocities_mps) ->
LoadResult`, so the buck can rebuild the description each step (new belt path and tension, bag
pressure, door position) and hand a list to `RibCage.step`. Loads act on the skin points (each
node offset outward by the soft-tissue thickness). A LoadResult carries the node forces, the part
of the load that misses the cage and goes straight to the rigid thorax (`direct_*`, e.g. a belt
bearing on the shoulder), and the applied resultant force and moment about the thorax origin.

  BeltLoad        the webbing as a taut string of tension T along its route (a polyline from the
              D-ring side to the hip side, given by the buck) over the flesh of the nodes within
              half a belt width of it: the string's height follows from T x curvature = flesh
              pressure, the flesh reaction goes to the nodes under it (see belt_loads).
  AirbagLoad      a sphere of gauge pressure p: nodes whose skin lies inside it and faces it get
              p x tributary area along their inward normal.
  SidePlane   door trim (a plane with optional extent), and
  ArmRest     a cylinder: penalty contact per unit area, in series with the flesh layer, with a
              dashpot on the skin's closing speed (surface at rest in the thorax frame).
  HubLoad         a rigid flat disc (pendulum / hub impactor) moving along its axis: flesh-layer
              penalty on the nodes under the disc.
  PointLoads  given forces at given points (e.g. a contact resultant and its centre of
              pressure from the buck), spread over the nodes within a radius.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from scipy.linalg.lapack import dgtsv as gtsv

from .geometry import CageGeometry

BELT_WIDTH_M = 0.048  # standard webbing
BELT_SAMPLE_M = 0.010  # resolution of the lifted belt profile along its path
AIRBAG_EDGE_M = 0.02  # pressure fades in over the outer 20 mm of the bag's sphere
STRING_TOL_M = 1.0e-5  # webbing height convergence (0.01 mm)
FLESH_BOTTOM_FRACTION = 0.6  # flesh stiffens tenfold beyond 60 % compression (bottoming out)
FLESH_BOTTOM_FACTOR = 10.0


@dataclass
class LoadResult:
    forces_n: np.ndarray  # (n, 3) node forces, thorax frame
    direct_force_n: np.ndarray = field(default_factory=lambda: np.zeros(3))
    direct_moment_nm: np.ndarray = field(default_factory=lambda: np.zeros(3))
    force_n: np.ndarray = field(default_factory=lambda: np.zeros(3))  # applied resultant
    moment_nm: np.ndarray = field(default_factory=lambda: np.zeros(3))  # about the origin
    # Load tangent stiffness per node (n, 3, 3), -dF/dx (N/m), for the static solver's Newton
    # steps: a pressing force along d gives k d d^T (its change of direction is left out).
    stiffness_n_per_m: np.ndarray | None = None
    in_contact: bool = False

    def __iadd__(self, other: LoadResult) -> LoadResult:
        """Add `other` into this result's arrays (the cage sums a step's loads into one)."""
        self.forces_n += other.forces_n
        self.direct_force_n += other.direct_force_n
        self.direct_moment_nm += other.direct_moment_nm
        self.force_n += other.force_n
        self.moment_nm += other.moment_nm
        if other.stiffness_n_per_m is not None:
            if self.stiffness_n_per_m is None:
                self.stiffness_n_per_m = np.zeros_like(other.stiffness_n_per_m)
            self.stiffness_n_per_m += other.stiffness_n_per_m
        self.in_contact = self.in_contact or other.in_contact
        return self

    def __add__(self, other: LoadResult) -> LoadResult:
        stiffness = self.stiffness_n_per_m
        total = LoadResult(
            self.forces_n.copy(),
            self.direct_force_n.copy(),
            self.direct_moment_nm.copy(),
            self.force_n.copy(),
            self.moment_nm.copy(),
            None if stiffness is None else stiffness.copy(),
            self.in_contact,
        )
        total += other
        return total


def no_load(n_nodes: int) -> LoadResult:
    return LoadResult(np.zeros((n_nodes, 3)))


@njit(cache=True)
def moment_sum(points: np.ndarray, forces: np.ndarray) -> np.ndarray:
    """sum_i points_i x forces_i, (k, 3) each (a compiled loop: called several times a step)."""
    mx, my, mz = 0.0, 0.0, 0.0
    for i in range(points.shape[0]):
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        fx, fy, fz = forces[i, 0], forces[i, 1], forces[i, 2]
        mx += y * fz - z * fy
        my += z * fx - x * fz
        mz += x * fy - y * fx
    return np.array([mx, my, mz])


@njit(cache=True)
def resultant(points: np.ndarray, forces: np.ndarray):
    """(sum of forces (3,), moment_sum (3,), whether any force component is nonzero) of the
    forces (k, 3) at points (k, 3) in one compiled pass (the cage sums these every step). The
    force sum runs as numpy's column sum does: the first row, then the others in turn."""
    force = np.zeros(3)
    nonzero = False
    for i in range(forces.shape[0]):
        for c in range(3):
            force[c] = forces[i, c] if i == 0 else force[c] + forces[i, c]
            nonzero = nonzero or forces[i, c] != 0.0
    return force, moment_sum(points, forces), nonzero


def load_result(
    forces, positions, direct_force=None, direct_moment=None, stiffness=None
) -> LoadResult:
    """The LoadResult of node forces (n, 3) at positions (n, 3), plus any force and moment
    that passes to the thorax directly: its resultant, moment and contact flag."""
    direct_force = np.zeros(3) if direct_force is None else direct_force
    direct_moment = np.zeros(3) if direct_moment is None else direct_moment
    force, moment, nonzero = resultant(positions, forces)
    return LoadResult(
        forces_n=forces,
        direct_force_n=direct_force,
        direct_moment_nm=direct_moment,
        force_n=force + direct_force,
        moment_nm=moment + direct_moment,
        stiffness_n_per_m=stiffness,
        in_contact=nonzero or bool(direct_force.any()),
    )


def _unit(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0.0)


def flesh_pressure(geom: CageGeometry, nodes: np.ndarray, penetration_m: np.ndarray):
    """Pressure (Pa) and tangent stiffness (N/m^3) of the flesh over `nodes` compressed by
    `penetration_m`: E / thickness, stiffening tenfold beyond 60 % compression."""
    thickness = geom.soft_tissue_m[nodes]
    k = geom.flesh_modulus_pa / thickness
    knee = FLESH_BOTTOM_FRACTION * thickness
    pen = np.maximum(penetration_m, 0.0)
    pressure = k * np.minimum(pen, knee) + FLESH_BOTTOM_FACTOR * k * np.maximum(pen - knee, 0.0)
    return pressure, k * np.where(pen > knee, FLESH_BOTTOM_FACTOR, 1.0)


def _penalty(geom, nodes, penetration, surface_n_per_m3):
    """Contact pressure and its tangent: the surface (per unit area) in series with the flesh."""
    flesh, k_flesh = flesh_pressure(geom, nodes, penetration)
    if np.isinf(surface_n_per_m3):
        return flesh, k_flesh
    # series springs, using the flesh's secant stiffness at this compression
    secant = np.divide(flesh, penetration, out=k_flesh.copy(), where=penetration > 0.0)
    k_eff = 1.0 / (1.0 / surface_n_per_m3 + 1.0 / secant)
    return k_eff * np.maximum(penetration, 0.0), 1.0 / (1.0 / surface_n_per_m3 + 1.0 / k_flesh)


def _contact_result(geom, positions, velocities, active, penetration, direction, surface, damping):
    """Node forces p A along `direction` (unit, per node) for the active nodes."""
    if not active.any():
        return no_load(len(positions))
    idx = np.flatnonzero(active)
    pen = penetration[idx]
    d = direction[idx]
    area = geom.area_m2[idx]
    pressure, k_tan = _penalty(geom, idx, pen, surface)
    # dashpot only while compressing, and never pulling the skin back out
    closing = -np.sum(velocities[idx] * d, axis=1)
    pressure = np.maximum(pressure + damping * np.maximum(closing, 0.0), 0.0)
    forces = np.zeros_like(positions)
    stiffness = np.zeros((len(positions), 3, 3))
    forces[idx] = (pressure * area)[:, None] * d
    stiffness[idx] = (k_tan * area)[:, None, None] * d[:, :, None] * d[:, None, :]
    return load_result(forces, positions, stiffness=stiffness)


@dataclass(frozen=True)
class BeltLoad:
    """Shoulder belt: path (k, 3) from the D-ring side to the hip side, tension (N).

    Pass the same `state` (a BeltState) every step to warm-start the webbing solution and reuse
    the route while the path moves less than a millimetre; results do not depend on it.
    """

    path_m: np.ndarray
    tension_n: float
    width_m: float = BELT_WIDTH_M
    state: BeltState | None = None

    def apply(self, geom, positions, velocities=None) -> LoadResult:
        return belt_loads(geom, positions, self.path_m, self.tension_n, self.width_m, self.state)


@dataclass(frozen=True)
class AirbagLoad:
    centre_m: np.ndarray
    radius_m: float
    pressure_pa: float  # gauge

    def apply(self, geom, positions, velocities=None) -> LoadResult:
        return airbag_loads(geom, positions, self.centre_m, self.radius_m, self.pressure_pa)


@dataclass(frozen=True)
class SidePlane:
    """Door trim: plane through `point_m` with unit `normal` pointing towards the occupant."""

    point_m: np.ndarray
    normal: np.ndarray
    stiffness_n_per_m3: float  # surface stiffness per unit area (inf = rigid)
    damping_ns_per_m3: float = 0.0
    x_range_m: tuple[float, float] = (-np.inf, np.inf)
    z_range_m: tuple[float, float] = (-np.inf, np.inf)

    def apply(self, geom, positions, velocities=None) -> LoadResult:
        return plane_contact(geom, positions, _vel(velocities, positions), self)


@dataclass(frozen=True)
class ArmRest:
    """Cylinder of `radius_m` about the axis through `axis_point_m` along `axis`."""

    axis_point_m: np.ndarray
    axis: np.ndarray
    radius_m: float
    stiffness_n_per_m3: float
    damping_ns_per_m3: float = 0.0
    half_length_m: float = np.inf

    def apply(self, geom, positions, velocities=None) -> LoadResult:
        return cylinder_contact(geom, positions, _vel(velocities, positions), self)


@dataclass(frozen=True)
class HubLoad:
    """Rigid flat impactor face: centre, unit direction of travel (into the body), diameter."""

    face_centre_m: np.ndarray
    direction: np.ndarray
    diameter_m: float
    damping_ns_per_m3: float = 0.0

    def apply(self, geom, positions, velocities=None) -> LoadResult:
        return hub_loads(geom, positions, _vel(velocities, positions), self)


@dataclass(frozen=True)
class PointLoads:
    """Forces (k, 3) at points (k, 3), each spread over the nodes within `radius_m`."""

    points_m: np.ndarray
    forces_n: np.ndarray
    radius_m: float = 0.05
    # footprint=True: a pad pushed along its force (door trim, arm rest) loads the skin it meets
    # within radius_m of the force's line of action, however far along the line the recorded
    # point lies (a rigid-link contact point sits inside or outside the cage's skin)
    footprint: bool = False

    def apply(self, geom, positions, velocities=None) -> LoadResult:
        return point_loads(
            geom, positions, self.points_m, self.forces_n, self.radius_m, self.footprint
        )


def _vel(velocities, positions):
    return np.zeros_like(positions) if velocities is None else velocities


# --- belt -------------------------------------------------------------------------------------------


def _project_on_polyline(q: np.ndarray, poly: np.ndarray):
    """Arc-length position and distance of points q (n, 2) on the polyline poly (k, 2)."""
    a, ab = poly[:-1], np.diff(poly, axis=0)
    seg_len2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18)
    s0 = np.concatenate([[0.0], np.cumsum(np.sqrt(seg_len2))])[:-1]
    rel = q[:, None, :] - a[None]
    t = np.clip(np.einsum("nkj,kj->nk", rel, ab) / seg_len2, 0.0, 1.0)
    off = rel - t[..., None] * ab[None]
    dist2 = np.einsum("nkj,nkj->nk", off, off)
    best = dist2.argmin(axis=1)
    rows = np.arange(len(q))
    return s0[best] + t[rows, best] * np.sqrt(seg_len2[best]), np.sqrt(dist2[rows, best])


@dataclass
class BeltState:
    """Warm start of a belt between steps: its route over the rest shape and webbing heights."""

    path_m: np.ndarray | None = None
    route: _BeltRoute | None = None
    x_m: np.ndarray | None = None


@dataclass(frozen=True)
class _BeltRoute:
    """What depends only on the path and the rest shape: stretches, nodes under them, supports."""

    s_pts: np.ndarray  # stretch centres along the projected path, plus both ends
    path_s: np.ndarray  # arc length of the path points
    nodes: np.ndarray  # nodes under the webbing, sorted by stretch
    node_bin: np.ndarray  # their stretch
    bins: np.ndarray  # the stretches that have nodes, and where each starts in `nodes`
    bin_start: np.ndarray
    share: np.ndarray  # their share of the stretch's load (by tributary area)
    k_bin: np.ndarray  # flesh foundation stiffness per stretch (N/m)
    on_cage: np.ndarray
    fixed: np.ndarray  # ends and supports off the cage
    x_fixed: np.ndarray


ROUTE_REUSE_M = 1.0e-3  # a path that moved less than this keeps its route


def _belt_route(geom, path: np.ndarray, width_m: float) -> _BeltRoute:
    yz = path[:, 1:]
    s_path = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(yz, axis=0), axis=1))])
    total = s_path[-1]
    n_bins = max(int(np.ceil(total / BELT_SAMPLE_M)), 1)
    ds = total / n_bins
    s_pts = np.concatenate([[0.0], (np.arange(n_bins) + 0.5) * ds, [total]])
    m = n_bins + 2
    # Which nodes lie under the webbing is decided on the rest shape (small-displacement model),
    # so the contact set cannot flip as the chest deflects; their current skin sets the heights.
    front = geom.front_nodes
    rest_yz = geom.skin0_m[front, 1:]
    s_node, d_node = _project_on_polyline(rest_yz, yz)
    sel = (d_node <= 0.5 * width_m) & (s_node > 0.0) & (s_node < total)
    node_bin = np.minimum((s_node[sel] / ds).astype(int), n_bins - 1) + 1
    order = np.argsort(node_bin, kind="stable")
    nodes, node_bin = front[sel][order], node_bin[order]
    bins, bin_start = np.unique(node_bin, return_index=True)
    area = geom.area_m2[nodes]
    share = area / np.bincount(node_bin, weights=area, minlength=m)[node_bin]
    thickness = np.full(m, np.inf)
    np.minimum.at(thickness, node_bin, geom.soft_tissue_m[nodes])
    on_cage = np.isfinite(thickness)
    k_bin = np.zeros(m)
    k_bin[on_cage] = geom.flesh_modulus_pa / thickness[on_cage] * width_m * ds
    fixed = np.zeros(m, bool)
    fixed[[0, -1]] = True
    x_fixed = np.zeros(m)
    x_fixed[0], x_fixed[-1] = path[0, 0], path[-1, 0]
    inner = path[1:-1]
    if len(inner):
        gap = np.linalg.norm(rest_yz[None] - inner[:, None, 1:], axis=2).min(axis=1)
        off = gap > width_m  # a route point this far from the front of the chest is off the cage
        support = np.minimum((s_path[1:-1][off] / ds).astype(int), n_bins - 1) + 1
        fixed[support] = True
        x_fixed[support] = inner[off, 0]
    return _BeltRoute(
        s_pts, s_path, nodes, node_bin, bins, bin_start, share, k_bin, on_cage, fixed, x_fixed
    )


def belt_loads(
    geom, positions, path_m, tension_n, width_m=BELT_WIDTH_M, state: BeltState | None = None
) -> LoadResult:
    """Wrapping load of a shoulder belt of tension T lying over the chest along `path_m`.

    path_m[0] and path_m[-1] are where the webbing leaves the chest region (D-ring side, hip or
    buckle side) and stay fixed; the interior points give the route in the frontal (y, z)
    projection. Along the route the webbing is a taut string of tension T over an elastic
    foundation, the flesh under it (E / thickness per unit area, `width_m` wide, under each
    10 mm stretch the skin of its highest node): T x'' = flesh pressure x width. Solved for
    the webbing's height x with an active contact set, this spreads the wrapping pressure
    (T x curvature) smoothly along the chest instead of onto the single most prominent node.
    An interior route point farther than a belt width from the front of the chest holds the
    webbing at its own x. Its reaction T (u_prev + u_next) goes straight to the thorax, except
    on the clavicle (a support above the jugular notch, between the sternoclavicular joint and
    the acromion): the clavicle is a simply supported strut, so its medial end takes the
    lever-rule share, spread over the manubrium and, through the costoclavicular ligament, the
    first costal cartilage of that side; the shoulder takes the rest.
    """
    path = np.asarray(path_m, dtype=float)
    n = len(positions)
    if tension_n <= 0.0 or len(path) < 2:
        return no_load(n)
    route = _current_route(geom, path, width_m, state)
    ground = _webbing_ground(geom, route, positions)
    guess = state.x_m if state is not None else None
    x, contact = _string_on_foundation(
        route.s_pts, ground, route.k_bin, route.fixed, route.x_fixed, tension_n, guess
    )
    if state is not None:
        state.x_m = x

    nodes, node_bin = route.nodes, route.node_bin
    push = np.zeros(len(route.s_pts))  # flesh reaction per stretch (N)
    push[contact] = route.k_bin[contact] * (ground[contact] - x[contact])
    forces = np.zeros((n, 3))
    stiffness = np.zeros((n, 3, 3))
    forces[nodes, 0] = -push[node_bin] * route.share
    stiffness[nodes, 0, 0] = np.where(contact[node_bin], route.k_bin[node_bin] * route.share, 0.0)
    direct_f, direct_m = _support_reactions(geom, route, path, x, tension_n, forces)
    return load_result(forces, positions, direct_f, direct_m, stiffness)


def _current_route(geom, path: np.ndarray, width_m: float, state: BeltState | None) -> _BeltRoute:
    """The state's route if the path moved less than ROUTE_REUSE_M since it was made, else a
    new one (kept in the state, whose warm start it drops)."""
    reuse = (
        state is not None
        and state.path_m is not None
        and state.path_m.shape == path.shape
        and np.abs(state.path_m - path).max() < ROUTE_REUSE_M
    )
    route = state.route if reuse else _belt_route(geom, path, width_m)
    if state is not None and not reuse:
        state.path_m, state.route, state.x_m = path.copy(), route, None
    return route


def _webbing_ground(geom, route: _BeltRoute, positions) -> np.ndarray:
    """Per stretch, the skin height x of its highest node under the webbing (-inf: none)."""
    nodes = route.nodes
    skin_x = positions[nodes, 0] + geom.soft_tissue_m[nodes] * geom.normal[nodes, 0]
    ground = np.full(len(route.s_pts), -np.inf)
    if len(nodes):
        ground[route.bins] = np.maximum.reduceat(skin_x, route.bin_start)
    return ground


def _support_reactions(geom, route: _BeltRoute, path, x, tension_n, forces):
    """Force and moment on the thorax from the webbing's interior supports off the cage, the
    clavicle's sternal share of each added to `forces` (the medial clavicle nodes) in place."""
    direct_f, direct_m = np.zeros(3), np.zeros(3)
    for b in np.flatnonzero(route.fixed[1:-1]) + 1:
        s3 = route.s_pts[b - 1 : b + 2]
        pts = np.column_stack(
            [x[b - 1 : b + 2]] + [np.interp(s3, route.path_s, path[:, d]) for d in (1, 2)]
        )
        f = tension_n * (_unit(pts[0] - pts[1]) + _unit(pts[2] - pts[1]))
        sternal = _clavicle_share(geom, pts[1])
        if sternal > 0.0:
            medial = geom.clavicle_nodes(pts[1, 1] > 0.0)
            forces[medial] += sternal * f / len(medial)
        direct_f += (1.0 - sternal) * f
        direct_m += moment_sum(pts[1:2], (1.0 - sternal) * f[None])
    return direct_f, direct_m


def _clavicle_share(geom, point: np.ndarray) -> float:
    """Share of a shoulder support's load that the clavicle passes to the manubrium."""
    notch = geom.x0_m[geom.sternum[0]]
    inner, outer = geom.clavicle_y_m
    lateral = abs(point[1])
    if point[2] < notch[2] or not inner <= lateral <= outer:
        return 0.0
    return (outer - lateral) / (outer - inner)


def _string_on_foundation(s, ground, k, fixed, x_fixed, tension, guess=None, max_iter: int = 30):
    """Height x of a taut string (tension T) over one-sided springs k to `ground`.

    Equilibrium of stretch i along x: T (x[i-1] - x[i]) / L[i-1] + T (x[i+1] - x[i]) / L[i]
    + c[i] k[i] (ground[i] - x[i]) = 0, with L the 3-D length of each piece (so a steep free span
    to a far anchor pulls with at most T) and c = 1 where the string touches (x < ground).
    Fixed-point iteration on L and the contact set, starting from `guess` (the last step's
    solution) or from the chord between supports.
    """
    h = np.diff(s)
    free = ~fixed
    has_ground = np.isfinite(ground)
    g = np.where(has_ground, ground, 0.0)
    kg = k * g
    if guess is not None and len(guess) == len(s):
        x = guess
    else:
        idx = np.flatnonzero(fixed)
        x = np.interp(s, s[idx], x_fixed[idx])
        x = np.where(has_ground & free, np.maximum(x, g), x)
    contact = has_ground & free & (x <= g)
    free_lo, free_up = free[1:], free[:-1]
    base = fixed.astype(float)
    rhs_fixed = np.where(fixed, x_fixed, 0.0)
    for _ in range(max_iter):
        coupling = tension / np.sqrt(h * h + np.diff(x) ** 2)
        diag = base + np.where(contact, k, 0.0)
        diag[1:] += free_lo * coupling
        diag[:-1] += free_up * coupling
        rhs = rhs_fixed + contact * kg
        x_new = gtsv(-(free_lo * coupling), diag, -(free_up * coupling), rhs)[3]
        new_contact = has_ground & free & (x_new < g)
        done = np.abs(x_new - x).max() < STRING_TOL_M and np.array_equal(new_contact, contact)
        x, contact = x_new, new_contact
        if done:
            break
    return x, contact


# --- pressure and penalty contacts ------------------------------------------------------------------


def airbag_loads(
    geom, positions, centre_m, radius_m, pressure_pa, edge_m=AIRBAG_EDGE_M
) -> LoadResult:
    """Gauge pressure on the skin inside the bag's sphere, along each node's inward normal.

    The pressure fades in over the outer `edge_m` of the sphere (the bag's fabric rounds off
    towards the contact edge), so the load changes continuously as the chest moves in or out.
    """
    n = len(positions)
    if pressure_pa <= 0.0:
        return no_load(n)
    centre = np.asarray(centre_m, float)
    # only skin facing the bag's centre can touch it
    facing = np.flatnonzero(np.einsum("ij,ij->i", geom.normal, centre - positions) > 0.0)
    skin = positions[facing] + geom.soft_tissue_m[facing, None] * geom.normal[facing]
    depth = radius_m - np.linalg.norm(centre - skin, axis=1)
    touch = depth > 0.0
    if not touch.any():
        return no_load(n)
    inside = facing[touch]
    weight = np.minimum(depth[touch] / edge_m, 1.0)
    forces = np.zeros((n, 3))
    forces[inside] = -(pressure_pa * weight * geom.area_m2[inside])[:, None] * geom.normal[inside]
    # in the edge band the load falls as the skin recedes: a spring p A / edge along the normal
    k_edge = np.where(depth[touch] < edge_m, pressure_pa * geom.area_m2[inside] / edge_m, 0.0)
    stiffness = np.zeros((n, 3, 3))
    normal = geom.normal[inside]
    stiffness[inside] = k_edge[:, None, None] * normal[:, :, None] * normal[:, None, :]
    return load_result(forces, positions, stiffness=stiffness)


def plane_contact(geom, positions, velocities, plane: SidePlane) -> LoadResult:
    nrm = _unit(np.asarray(plane.normal, float))
    facing = np.flatnonzero(geom.normal @ nrm < 0.0)  # skin that faces the plane
    skin = positions[facing] + geom.soft_tissue_m[facing, None] * geom.normal[facing]
    pen = -((skin - np.asarray(plane.point_m, float)) @ nrm)
    inside = (
        (pen > 0.0)
        & (skin[:, 0] >= plane.x_range_m[0])
        & (skin[:, 0] <= plane.x_range_m[1])
        & (skin[:, 2] >= plane.z_range_m[0])
        & (skin[:, 2] <= plane.z_range_m[1])
    )
    if not inside.any():
        return no_load(len(positions))
    active = np.zeros(len(positions), bool)
    active[facing[inside]] = True
    penetration = np.zeros(len(positions))
    penetration[facing] = pen
    direction = np.broadcast_to(nrm, positions.shape)
    return _contact_result(
        geom,
        positions,
        velocities,
        active,
        penetration,
        direction,
        plane.stiffness_n_per_m3,
        plane.damping_ns_per_m3,
    )


def cylinder_contact(geom, positions, velocities, arm: ArmRest) -> LoadResult:
    skin = geom.skin_points(positions)
    axis = _unit(np.asarray(arm.axis, float))
    rel = skin - np.asarray(arm.axis_point_m, float)
    along = rel @ axis
    radial = rel - along[:, None] * axis
    dist = np.linalg.norm(radial, axis=1)
    out = _unit(radial)  # from the axis towards the skin: the push direction
    pen = arm.radius_m - dist
    active = (
        (pen > 0.0)
        & (np.abs(along) <= arm.half_length_m)
        & (np.sum(geom.normal * out, axis=1) < 0.0)
    )
    return _contact_result(
        geom, positions, velocities, active, pen, out, arm.stiffness_n_per_m3, arm.damping_ns_per_m3
    )


def hub_loads(geom, positions, velocities, hub: HubLoad) -> LoadResult:
    skin = geom.skin_points(positions)
    d = _unit(np.asarray(hub.direction, float))
    rel = skin - np.asarray(hub.face_centre_m, float)
    pen = -(rel @ d)  # skin behind the advancing face
    radial = np.linalg.norm(rel - np.outer(rel @ d, d), axis=1)
    active = (pen > 0.0) & (radial <= 0.5 * hub.diameter_m) & (geom.normal @ d < 0.0)
    direction = np.tile(d, (len(skin), 1))
    return _contact_result(
        geom, positions, velocities, active, pen, direction, np.inf, hub.damping_ns_per_m3
    )


def point_loads(geom, positions, points_m, forces_n, radius_m=0.05, footprint=False) -> LoadResult:
    """Each force spread over the skin within `radius_m` of its point that it pushes into.

    footprint: distance measured normal to the force (a pad's footprint along its line of
    action); only the skin layer first met along the line takes it (within radius_m of the most
    upstream facing skin point; the far side of the chest is excluded), and a footprint that
    reaches past the cage's edge loads the ribs with the part of it on the skin only
    (FULL_FOOTPRINT_COVERAGE). A force, or the part of one, that finds no skin goes straight to
    the thorax.
    """
    points = np.atleast_2d(np.asarray(points_m, float))
    loads = np.atleast_2d(np.asarray(forces_n, float))
    skin = geom.skin_points(positions)
    forces, direct = spread_point_forces(geom, skin, points, loads, radius_m, footprint)
    return load_result(forces, positions, *_off_skin_load(points, loads, direct))


@njit(cache=True)
def _off_skin_load(points, forces, off_skin):
    """Force and moment of the shares off_skin (k,) of the forces (k, 3) at points (k, 3)
    that found no skin, added in turn (a share of 1 leaves the force exactly as it is)."""
    direct_f, direct_m = np.zeros(3), np.zeros(3)
    for i in range(points.shape[0]):
        if off_skin[i] > 0.0:
            part = off_skin[i] * forces[i : i + 1]
            direct_f += part[0]
            direct_m += moment_sum(points[i : i + 1], part)
    return direct_f, direct_m


@njit(cache=True)
def summed_point_loads(
    positions, skin_offset, normal, area, node_forces, points, forces, bounds, radius, footprint,
    full_weight,
):  # fmt: skip
    """RibCage.evaluate_loads of [node_forces, PointLoads group 0, group 1, ...] in one compiled
    call, every sum in the order of LoadResult.__iadd__ from a zero result (the coupled buck's
    per-step load, buck.chest_step): group g is points[bounds[g]:bounds[g + 1]] with its
    forces, radius[g], footprint[g] and full_weight[g] (full_footprint_weight), thorax frame.
    Returns the node forces, the direct force and moment, the resultant force and moment about
    the origin and the contact flag."""
    n = positions.shape[0]
    total = np.zeros((n, 3))
    direct_f, direct_m = np.zeros(3), np.zeros(3)
    force_n, moment_n = np.zeros(3), np.zeros(3)
    skin = np.empty((n, 3))
    for i in range(n):
        for c in range(3):
            total[i, c] += node_forces[i, c]
            skin[i, c] = positions[i, c] + skin_offset[i, c]
    f, m, contact = resultant(positions, node_forces)
    for c in range(3):
        force_n[c] += f[c] + 0.0  # load_result's resultant plus a zero direct part
        moment_n[c] += m[c] + 0.0
    for g in range(bounds.shape[0] - 1):
        pts, fs = points[bounds[g] : bounds[g + 1]], forces[bounds[g] : bounds[g + 1]]
        nodes_f, off = _spread(skin, normal, area, pts, fs, radius[g], footprint[g], full_weight[g])
        df, dm = _off_skin_load(pts, fs, off)
        f, m, nonzero = resultant(positions, nodes_f)
        for i in range(n):
            for c in range(3):
                total[i, c] += nodes_f[i, c]
        for c in range(3):
            direct_f[c] += df[c]
            direct_m[c] += dm[c]
            force_n[c] += f[c] + df[c]
            moment_n[c] += m[c] + dm[c]
        contact = contact or nonzero or df[0] != 0.0 or df[1] != 0.0 or df[2] != 0.0
    return total, direct_f, direct_m, force_n, moment_n, contact


# A pad's footprint (PointLoads footprint) is a disc of radius r on the flank with a cone-shaped
# pressure, weight pi r^2 / 3 in skin area. Where the disc reaches past the cage's edge (an arm
# rest below the costal margin) the ribs take only the covered part and the rest goes into the
# abdomen: measured along the middle of the flank (x 0, z -120..20 mm in the thorax frame, a 60 mm
# footprint pushing inboard) the nodes' cone-weighted tributary areas sum to 0.77-0.85 of the
# full weight with the cage's 10 mm segments, so 0.75 of it counts as full cover and the nodal
# discretisation does not thin a pad in the middle of the flank.
FULL_FOOTPRINT_COVERAGE = 0.75


def full_footprint_weight(radius_m: float) -> float:
    """The cone-weighted skin area that counts as a pad footprint fully on the skin."""
    return FULL_FOOTPRINT_COVERAGE * np.pi * radius_m**2 / 3.0


def spread_point_forces(geom, skin, points, forces, radius_m, footprint=False):
    """Node forces (n, 3) of point forces (k, 3) at points (k, 3) spread over the skin points
    (n, 3), and the (k,) share of each force that found no skin (see point_loads): 1 for a
    force that missed, for a pad footprint only partly on the skin the part off it, else 0.
    The coupled cage calls this every step, so the loops are compiled (_spread)."""
    full_weight = full_footprint_weight(radius_m)
    return _spread(
        np.ascontiguousarray(skin), geom.normal, geom.area_m2, np.ascontiguousarray(points),
        np.ascontiguousarray(forces), float(radius_m), bool(footprint), full_weight,
    )  # fmt: skip


@njit(cache=True)
def _spread(skin, normal, area, points, forces, radius_m, footprint, full_weight):
    """spread_point_forces' loops. A point force loads the skin within radius_m of its point
    (footprint: of its line of action) whose outward normal it pushes against; a pad's footprint
    loads only the first skin layer it meets along its line (within radius_m of the most
    upstream facing skin point: the far side of the chest is excluded), and one that reaches
    past the cage's edge loads the ribs with the part of it on the skin only."""
    n = skin.shape[0]
    node_forces = np.zeros((n, 3))
    off_skin = np.zeros(points.shape[0])
    w, dist, along = np.zeros(n), np.empty(n), np.empty(n)
    take = np.zeros(n, dtype=np.bool_)
    for i in range(points.shape[0]):
        f = forces[i]
        if f[0] == 0.0 and f[1] == 0.0 and f[2] == 0.0:
            continue  # a zero force neither loads the skin nor misses it
        off_skin[i] = _weights(
            skin, normal, area, points[i], f, radius_m, footprint, full_weight, w, dist, along,
            take,
        )  # fmt: skip
        for j in range(n):
            if take[j]:
                for c in range(3):
                    node_forces[j, c] += w[j] * f[c]
    return node_forces, off_skin


@njit(cache=True)
def _weights(skin, normal, area, point, f, radius_m, footprint, full_weight, w, dist, along, take):
    """One force's spread (_spread): fills take (the skin nodes it loads) and w (each one's share
    of the force; dist and along are work arrays) and returns the share that found no skin (1:
    none found, take all False)."""
    n = skin.shape[0]
    f_norm = math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])
    first_along = np.inf
    rel = np.empty(3)
    for j in range(n):
        for c in range(3):  # skin[j] - point without a temporary array per node
            rel[c] = skin[j, c] - point[c]
        take[j] = normal[j, 0] * f[0] + normal[j, 1] * f[1] + normal[j, 2] * f[2] < 0.0
        if footprint:
            along[j], dist[j] = _along_and_across(rel, f, f_norm)
            if take[j] and dist[j] < radius_m:
                first_along = min(first_along, along[j])
        else:
            dist[j] = math.sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2])
    total = 0.0
    for j in range(n):
        take[j] = take[j] and dist[j] < radius_m
        if footprint:
            take[j] = take[j] and along[j] <= first_along + radius_m
        if take[j]:
            total += area[j] * (1.0 - dist[j] / radius_m)
    if total == 0.0:
        take[:] = False  # a node of zero area would be taken with no weight: none is loaded
        return 1.0
    off = 0.0
    if footprint and total < full_weight:
        off = 1.0 - total / full_weight
        total = full_weight
    for j in range(n):
        if take[j]:
            w[j] = area[j] * (1.0 - dist[j] / radius_m) / total
    return off


@njit(cache=True)
def _along_and_across(rel, f, f_norm):
    """Distance of the offset rel along the line of the force f (|f| = f_norm) and across it."""
    a = (rel[0] * f[0] + rel[1] * f[1] + rel[2] * f[2]) / f_norm
    d2 = 0.0
    for c in range(3):
        perp = rel[c] - a * f[c] / f_norm
        d2 += perp * perp
    return a, math.sqrt(d2)


def footprint_displacement(geom, skin, points, directions, disp, radius_m):
    """(k,) displacement (m) of the skin under a pad's footprint at each point along its unit
    direction (k, 3), pushing into the chest: the nodes' displacements disp (n, 3) weighted as
    spread_point_forces spreads a unit force there (footprint=True), i.e. the displacement that
    does work with that force. The part of a footprint off the skin does not move."""
    full_weight = full_footprint_weight(radius_m)
    return _footprint_displacement(
        np.ascontiguousarray(skin), geom.normal, geom.area_m2, np.ascontiguousarray(points),
        np.ascontiguousarray(directions), disp, float(radius_m), full_weight,
    )  # fmt: skip


@njit(cache=True)
def _footprint_displacement(skin, normal, area, points, directions, disp, radius_m, full_weight):
    """footprint_displacement's loops: _weights' footprint branch restricted to the skin nodes
    that can be taken, with the same arithmetic in the same node order (bit-identical). A pad's
    samples share one direction, so the nodes facing it and their coordinates across it are
    found once per direction; a node farther than radius_m across the line (with a 1e-9 m margin
    for the rounding of that projection) is never taken and is skipped."""
    n, k = skin.shape[0], points.shape[0]
    out = np.zeros(k)
    facing = np.empty(n, dtype=np.int64)
    across = np.empty((n, 2))
    cand = np.empty(n, dtype=np.int64)
    dist, along, weight = np.empty(n), np.empty(n), np.empty(n)
    reach2 = (radius_m + 1e-9) ** 2
    n_facing, f_norm = 0, 0.0
    e1, e2, rel = np.zeros(3), np.zeros(3), np.zeros(3)
    for i in range(k):
        d = directions[i]
        if i == 0 or not (d[0] == directions[i - 1, 0] and d[1] == directions[i - 1, 1]
                          and d[2] == directions[i - 1, 2]):  # fmt: skip
            f_norm = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
            n_facing = _facing_nodes(skin, normal, d, f_norm, facing, across, e1, e2)
        p1 = points[i, 0] * e1[0] + points[i, 1] * e1[1] + points[i, 2] * e1[2]
        p2 = points[i, 0] * e2[0] + points[i, 1] * e2[1] + points[i, 2] * e2[2]
        first_along = np.inf
        n_cand = 0
        for m in range(n_facing):
            if (across[m, 0] - p1) ** 2 + (across[m, 1] - p2) ** 2 > reach2:
                continue
            j = facing[m]
            for c in range(3):  # skin[j] - points[i] without a temporary array per node
                rel[c] = skin[j, c] - points[i, c]
            along[n_cand], dist[n_cand] = _along_and_across(rel, d, f_norm)
            cand[n_cand] = j
            if dist[n_cand] < radius_m:
                first_along = min(first_along, along[n_cand])
            n_cand += 1
        total = 0.0
        for m in range(n_cand):
            weight[m] = 0.0
            if dist[m] < radius_m and along[m] <= first_along + radius_m:
                weight[m] = area[cand[m]] * (1.0 - dist[m] / radius_m)
                total += weight[m]
        if total == 0.0:
            continue
        total = max(total, full_weight)
        for m in range(n_cand):
            if weight[m] != 0.0:
                j = cand[m]
                out[i] += (weight[m] / total) * (
                    disp[j, 0] * d[0] + disp[j, 1] * d[1] + disp[j, 2] * d[2]
                )
    return out


@njit(cache=True)
def _facing_nodes(skin, normal, d, f_norm, facing, across, e1, e2):
    """Fills facing with the skin nodes whose outward normal the direction d (|d| = f_norm)
    pushes against, tested as _weights tests it (in node order), across with their coordinates
    on two unit axes e1, e2 normal to d (filled too, e1 from the coordinate axis least aligned
    with d); returns their count."""
    u = d / f_norm
    helper = np.zeros(3)
    helper[np.argmin(np.abs(u))] = 1.0
    a = helper - (helper @ u) * u
    e1[:] = a / math.sqrt(a @ a)
    e2[0] = u[1] * e1[2] - u[2] * e1[1]
    e2[1] = u[2] * e1[0] - u[0] * e1[2]
    e2[2] = u[0] * e1[1] - u[1] * e1[0]
    count = 0
    for j in range(skin.shape[0]):
        if normal[j, 0] * d[0] + normal[j, 1] * d[1] + normal[j, 2] * d[2] < 0.0:
            facing[count] = j
            across[count, 0] = skin[j, 0] * e1[0] + skin[j, 1] * e1[1] + skin[j, 2] * e1[2]
            across[count, 1] = skin[j, 0] * e2[0] + skin[j, 1] * e2[1] + skin[j, 2] * e2[2]
            count += 1
    return count
