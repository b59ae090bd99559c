"""Node layout of the rib cage in the thorax (spine) frame: 24 rib chains, costal cartilage, sternum.

Each rib is a chain of nodes from its head (costovertebral joint, fixed to the spine) along its
centreline to the costochondral junction, then along its costal cartilage to the sternum (ribs
1-7), to the cartilage of the rib above (ribs 8-10, the costal margin) or to a free tip (11-12).

Rib centreline, projected on the transverse plane (outboard side, y > 0; the inboard side is
its mirror image y -> -y, so a mid-sagittal load gives exactly mirrored responses):
  neck: a cubic Hermite curve from the head, running posterolaterally, to the rib angle;
  posterior quarter: an ellipse arc from the rib angle (posterior-most point) to the widest point;
  anterior quarter: an ellipse arc from the widest point to the anterior vertex on the midline
  (the sternum centreline for ribs 1-7).
Along the bony part the rib falls linearly with arc length by `drop` (ribs slope downwards
anteriorly); the bony arc length is the anatomy-table value, which fixes where the costochondral
junction lies; sternal cartilages then run on along the curve, rising or falling linearly to
their sternal attachment height. Cartilages 8-10 leave the curve at the junction on a Hermite
curve to a node halfway along the cartilage above.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .params import N_LEVELS, N_STERNAL, CageParams

BONE, CARTILAGE, STERNUM = 0, 1, 2
SIDES = ("in", "out")  # inboard = -y (towards the vehicle centre), outboard = +y (door side)
SIDE_SIGN = {"in": -1.0, "out": 1.0}
MAX_TRIBUTARY_WIDTH_M = 0.05  # cap on a node's strip width where the next rib is far away


@dataclass(frozen=True)
class RibChain:
    """One rib: node indices from the head to the end node and where bone turns into cartilage."""

    name: str  # e.g. "out_4"
    level: int  # 1..12
    side: str  # "in" | "out"
    nodes: np.ndarray  # node indices, head first
    n_bone_segments: int  # segments 0..n_bone_segments-1 are bone, the rest cartilage
    end: str  # "sternum" | "costal_margin" | "free"


@dataclass(frozen=True)
class CageGeometry:
    x0_m: np.ndarray  # (n, 3) rest positions in the thorax frame
    fixed: np.ndarray  # (n,) bool: rib heads (costovertebral joints) move with the spine
    kind: np.ndarray  # (n,) BONE / CARTILAGE / STERNUM
    level: np.ndarray  # (n,) rib level 1..12, 0 for the sternum
    side: np.ndarray  # (n,) +1 outboard, -1 inboard, 0 sternum
    normal: np.ndarray  # (n, 3) outward unit normal of the chest wall at the node
    plane_normal: np.ndarray  # (n, 3) normal of the rib's plane (section's superior axis)
    area_m2: np.ndarray  # (n,) tributary area of the chest wall carried by the node
    soft_tissue_m: np.ndarray  # (n,) flesh thickness: skin offset along the normal
    flesh_modulus_pa: float  # compression modulus of the flesh (stiffness per area = E / thickness)
    ribs: tuple[RibChain, ...]  # in the order in_1..in_12, out_1..out_12 (risk.rib_columns)
    sternum: np.ndarray  # sternum node indices, top (jugular notch) to bottom (xiphoid tip)
    intercostal: np.ndarray  # (m, 2) node pairs joined by intercostal links
    interchondral: np.ndarray  # (m, 2) cartilage node pairs joined by interchondral joints
    mid_sternum_z_m: float  # height of the chest-deflection point on the sternum
    clavicle_y_m: tuple[float, float]  # sternal end and acromion, lateral distance from midline
    chest_depth_m: float

    def clavicle_nodes(self, outboard: bool) -> np.ndarray:
        """Medial end of a clavicle: the manubrium nodes and that side's first costal cartilage."""
        rib1 = self.ribs[len(self.ribs) // 2 if outboard else 0]
        cartilage = rib1.nodes[rib1.n_bone_segments : -1]
        return np.concatenate([self.sternum[:2], cartilage])

    @property
    def n_nodes(self) -> int:
        return len(self.x0_m)

    @cached_property
    def mid_sternum(self) -> tuple[int, int, float]:
        """The chest-deflection point: (upper node, lower node, weight of the lower), linear
        between the two sternum nodes around `mid_sternum_z_m`."""
        z = self.x0_m[self.sternum, 2]
        below = int(np.searchsorted(-z, -self.mid_sternum_z_m))
        upper, lower = int(self.sternum[below - 1]), int(self.sternum[below])
        w = float((z[below - 1] - self.mid_sternum_z_m) / (z[below - 1] - z[below]))
        return upper, lower, w

    @cached_property
    def front_nodes(self) -> np.ndarray:
        """Nodes whose skin faces forward (candidates for belt contact)."""
        return np.flatnonzero(self.normal[:, 0] > 0.0)

    @cached_property
    def skin_offset_m(self) -> np.ndarray:
        """(n, 3) offset of each node's skin point: the soft-tissue thickness along the normal."""
        return self.soft_tissue_m[:, None] * self.normal

    @cached_property
    def skin0_m(self) -> np.ndarray:
        """Rest skin points: each node offset outward by the soft-tissue thickness."""
        return self.x0_m + self.skin_offset_m

    def skin_points(self, positions_m: np.ndarray) -> np.ndarray:
        """Skin points of the deformed cage (normals kept at rest: small-rotation model)."""
        return positions_m + self.skin_offset_m  # the offset is cached: loads ask every step

    def edges(self) -> np.ndarray:
        """(m, 2) node pairs of every rib, cartilage and sternum segment (for drawing)."""
        pairs = [np.column_stack([r.nodes[:-1], r.nodes[1:]]) for r in self.ribs]
        pairs.append(np.column_stack([self.sternum[:-1], self.sternum[1:]]))
        return np.vstack(pairs)


def _hermite(p0, p1, m0, m1, n: int) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n)[:, None]
    h00 = 2 * t**3 - 3 * t**2 + 1
    h10 = t**3 - 2 * t**2 + t
    h01 = -2 * t**3 + 3 * t**2
    h11 = t**3 - t**2
    return h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1


def _arc_length(points: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def _resample(points: np.ndarray, s: np.ndarray, s_new: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(s_new, s, points[:, d]) for d in range(points.shape[1])])


def rib_curve_xy(g: dict, k: int, n: int = 400) -> np.ndarray:
    """Dense transverse-plane centreline of the outboard rib at level index k (0-based)."""
    head = np.array([g["head_x_m"], g["head_y_m"]])
    ax, ay = g["angle_x_m"][k], g["angle_y_m"][k]
    wx, b, nx = g["widest_x_m"][k], g["half_breadth_m"][k], g["anterior_x_m"][k]
    a_post, a_ant = wx - ax, nx - wx
    if a_post <= 0.0 or a_ant <= 0.0 or b <= ay:
        raise ValueError(f"rib {k + 1}: angle_x < widest_x < anterior_x and angle_y < half_breadth")
    angle = np.array([ax, ay])
    reach = np.linalg.norm(angle - head)
    neck = _hermite(head, angle, angle - head, np.array([0.0, reach]), n // 4)
    phi = np.linspace(np.pi, 0.5 * np.pi, n)
    posterior = np.column_stack([wx + a_post * np.cos(phi), ay + (b - ay) * np.sin(phi)])
    phi = np.linspace(0.5 * np.pi, 0.0, n)
    anterior = np.column_stack([wx + a_ant * np.cos(phi), b * np.sin(phi)])
    return np.vstack([neck, posterior[1:], anterior[1:]])


def _outboard_chains(g: dict) -> list[dict]:
    """Node coordinates of the 12 outboard ribs (y > 0) and the sternum attachment points."""
    chains = []
    z_top, dz = g["head_z_top_m"], g["level_spacing_m"]
    for k in range(N_LEVELS):
        xy = rib_curve_xy(g, k)
        s = _arc_length(xy)
        z_head = z_top - dz * k
        length, drop = g["bone_arc_length_m"][k], g["drop_m"][k]
        if length <= drop:
            raise ValueError(f"rib {k + 1}: bone arc length must exceed its drop")
        s_cc = np.sqrt(length**2 - drop**2)  # z falls linearly with s, so 3-D length = `length`
        level = k + 1
        sternal = level <= N_STERNAL
        if s_cc >= s[-1] - (0.02 if sternal else 0.0):
            raise ValueError(
                f"rib {level}: bony arc {length * 1e3:.0f} mm leaves no room on its "
                f"{s[-1] * 1e3:.0f} mm centreline; widen the rib or shorten arc_length_scale"
            )
        n_bone = max(2, int(round(length / g["bone_segment_m"])))
        s_bone = np.linspace(0.0, s_cc, n_bone + 1)
        bone = np.column_stack([_resample(xy, s, s_bone), z_head - drop * s_bone / s_cc])
        chain = {"level": level, "bone": bone, "end": "free"}
        if sternal:
            z_cc, z_att = bone[-1, 2], g["attach_z_m"][k]
            # the cartilage ends at the sternal edge, where the curve is half a sternum wide
            ant = s > s[-1] - 0.5 * np.pi * g["half_breadth_m"][k]  # anterior quarter only
            s_edge = np.interp(0.5 * g["sternum_width_m"], xy[ant, 1][::-1], s[ant][::-1])
            if s_cc >= s_edge - 0.01:
                raise ValueError(f"rib {level}: no room for costal cartilage before the sternum")
            s_c = np.linspace(s_cc, s_edge, 200)
            xy_c = _resample(xy, s, s_c)
            path = np.column_stack([xy_c, z_cc + (z_att - z_cc) * (s_c - s_cc) / (s_edge - s_cc)])
            chain["sternum_point"] = np.array([xy[-1, 0], 0.0, z_att])
            chain["cartilage_path"] = path
            chain["end"] = "sternum"
        elif level in g["costal_margin_join"]:
            chain["end"] = "costal_margin"
            # tangent of the rib at the junction (3-D, including the fall)
            tan_xy = _resample(xy, s, np.array([s_cc - 1e-3, s_cc]))
            tangent = np.append(np.diff(tan_xy, axis=0)[0], -drop * 1e-3 / s_cc)
            chain["junction_tangent"] = tangent / np.linalg.norm(tangent)
        chains.append(chain)
    return chains


def _discretise_cartilage(path: np.ndarray, seg: float) -> np.ndarray:
    """Cartilage nodes along a dense path, excluding the junction node, including the end point."""
    s = _arc_length(path)
    n = max(1, int(round(s[-1] / seg)))
    return _resample(path, s, np.linspace(0.0, s[-1], n + 1))[1:]


def _best_plane_normal(points: np.ndarray) -> np.ndarray:
    centred = points - points.mean(axis=0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][-1]
    return normal if normal[2] >= 0.0 else -normal


def _sternum_points(g: dict, chains: list[dict]) -> np.ndarray:
    """Sternum centreline: the sternal ribs' anterior vertices, extended to notch and xiphoid."""
    attach = np.array([c["sternum_point"] for c in chains[:N_STERNAL]])

    def along(p_a, p_b, z):
        return p_a + (p_b - p_a) * (z - p_a[2]) / (p_b[2] - p_a[2])

    notch = along(attach[0], attach[1], g["notch_z_m"])
    tip = along(attach[-2], attach[-1], g["xiphoid_tip_z_m"])
    return np.vstack([notch, attach, tip])


def _outboard_nodes(g: dict, chains: list[dict], sternum_x: np.ndarray):
    """Outboard node coordinates per rib (head first, end node last) and what the end node is:
    ("sternum", sternum index), ("rib", (upper level, index in that rib)) or ("free", -1).
    Levels go in order because cartilages 8-10 end on the cartilage above."""
    nodes: list[np.ndarray] = []
    ends: list[tuple] = []
    for k, c in enumerate(chains):
        bone = c["bone"]
        if c["end"] == "sternum":
            # cartilage up to the sternal edge, then the sternal link to the centreline node
            cart = _discretise_cartilage(c["cartilage_path"], g["cartilage_segment_m"])
            cart = np.vstack([cart, sternum_x[k + 1]])
            ends.append(("sternum", k + 1))
        elif c["end"] == "costal_margin":
            upper_level = g["costal_margin_join"][c["level"]]
            upper_nodes = nodes[upper_level - 1]
            n_up_bone = len(chains[upper_level - 1]["bone"])
            n_up_cart = len(upper_nodes) - n_up_bone - 1  # own cartilage nodes (end excluded)
            if n_up_cart < 1:
                raise ValueError(f"rib {upper_level}: cartilage too short for the costal margin")
            fraction = g["costal_margin_join_fraction"]
            j = n_up_bone - 1 + int(np.clip(round(fraction * n_up_cart), 1, n_up_cart))
            target = upper_nodes[j]
            reach = np.linalg.norm(target - bone[-1])
            path = _hermite(bone[-1], target, reach * c["junction_tangent"], target - bone[-1], 200)
            cart = _discretise_cartilage(path, g["cartilage_segment_m"])
            cart[-1] = target
            ends.append(("rib", (upper_level, j)))
        else:
            cart = np.empty((0, 3))
            ends.append(("free", -1))
        nodes.append(np.vstack([bone, cart]))
    return nodes, ends


def build_geometry(p: CageParams) -> CageGeometry:
    g = p.geometry
    chains = _outboard_chains(g)
    sternum_x = _sternum_points(g, chains)
    out_nodes, ends = _outboard_nodes(g, chains, sternum_x)

    # Global numbering: sternum first, then ribs in_1..in_12, out_1..out_12 (the inboard rib is
    # the outboard one mirrored, y -> -y). Each rib owns its nodes except a shared end node.
    sternum_idx = np.arange(len(sternum_x))
    positions, kind, level_of, side_of, owned_start = _number_nodes(chains, out_nodes, sternum_x)
    ribs = _rib_chains(chains, out_nodes, ends, owned_start, sternum_idx)

    x0 = np.vstack(positions)
    kind_a = np.concatenate(kind)
    fixed = np.zeros(len(x0), bool)
    fixed[[r.nodes[0] for r in ribs]] = True  # rib heads move with the spine
    plane_normal, normal = _normals(x0, ribs, sternum_idx, g)
    return CageGeometry(
        x0_m=x0,
        fixed=fixed,
        kind=kind_a,
        level=np.concatenate(level_of),
        side=np.concatenate(side_of),
        normal=normal,
        plane_normal=plane_normal,
        area_m2=_tributary_area(x0, ribs, sternum_idx, p),
        soft_tissue_m=_soft_tissue(x0, normal, sternum_idx, g),
        flesh_modulus_pa=p.flesh_modulus_pa,
        ribs=tuple(ribs),
        sternum=sternum_idx,
        intercostal=_intercostal_links(x0, ribs, p.intercostal_max_gap_m),
        interchondral=_interchondral_links(x0, ribs, kind_a, g["interchondral_levels"]),
        mid_sternum_z_m=0.5 * (g["notch_z_m"] + g["attach_z_m"][-1]),
        clavicle_y_m=(g["clavicle_sternal_end_y_m"], g["clavicle_acromion_y_m"]),
        chest_depth_m=g["chest_depth_m"],
    )


def _number_nodes(chains: list[dict], out_nodes: list[np.ndarray], sternum_x: np.ndarray):
    """Node positions, kind, level and side (+1 outboard, -1 inboard, 0 sternum), as lists of
    per-chain blocks in the global order, and the first global index of each rib's own nodes,
    keyed by (side, level)."""
    positions, kind = [sternum_x], [np.full(len(sternum_x), STERNUM)]
    level_of, side_of = [np.zeros(len(sternum_x), int)], [np.zeros(len(sternum_x), int)]
    owned_start: dict[tuple[str, int], int] = {}
    n_next = len(sternum_x)
    for side in SIDES:
        sign = SIDE_SIGN[side]
        for k, c in enumerate(chains):
            own = out_nodes[k] if c["end"] == "free" else out_nodes[k][:-1]
            owned_start[(side, c["level"])] = n_next
            positions.append(own * np.array([1.0, sign, 1.0]))
            n_bone_nodes = len(c["bone"])
            kind.append(np.where(np.arange(len(own)) < n_bone_nodes, BONE, CARTILAGE))
            level_of.append(np.full(len(own), c["level"]))
            side_of.append(np.full(len(own), int(sign)))
            n_next += len(own)
    return positions, kind, level_of, side_of, owned_start


def _rib_chains(chains, out_nodes, ends, owned_start, sternum_idx) -> list[RibChain]:
    """Each rib's chain of global node indices: its own nodes, then the shared end node (on the
    sternum or on the cartilage above) unless the rib ends free."""
    ribs = []
    for side in SIDES:
        for k, c in enumerate(chains):
            start = owned_start[(side, c["level"])]
            n_own = len(out_nodes[k]) - (0 if c["end"] == "free" else 1)
            idx = list(range(start, start + n_own))
            end_kind, ref = ends[k]
            if end_kind == "sternum":
                idx.append(int(sternum_idx[ref]))
            elif end_kind == "rib":
                upper_level, j = ref
                idx.append(owned_start[(side, upper_level)] + j)
            ribs.append(
                RibChain(
                    name=f"{side}_{c['level']}",
                    level=c["level"],
                    side=side,
                    nodes=np.asarray(idx, dtype=int),
                    n_bone_segments=len(c["bone"]) - 1,
                    end=c["end"],
                )
            )
    return ribs


def _soft_tissue(x0, normal, sternum_idx, g) -> np.ndarray:
    """Flesh thickness per node: the minimum, or what reaches the smooth anterior envelope.

    Envelope: x_env(y, z) = sternal skin line(z) - y^2 / (2 R) over the height of the sternum
    (pectoral region); an anterior-facing node there gets the thickness along its normal that
    brings its skin point out to it (at most the maximum). Below the sternum (costal margin) and
    elsewhere the flesh keeps its minimum thickness.
    """
    h0 = g["soft_tissue_m"]
    z_st = x0[sternum_idx, 2]
    front = x0[sternum_idx, 0] + h0  # sternal skin line (sternum centreline + flesh)
    order = np.argsort(z_st)
    x_env = np.interp(x0[:, 2], z_st[order], front[order]) - x0[:, 1] ** 2 / (
        2.0 * g["anterior_skin_radius_m"]
    )
    nx = normal[:, 0]
    pectoral = (nx > 0.2) & (x0[:, 2] >= z_st.min()) & (x0[:, 2] <= z_st.max())
    need = np.divide(x_env - x0[:, 0], nx, out=np.zeros(len(x0)), where=pectoral)
    return np.clip(need, h0, g["max_soft_tissue_m"])


def _owned(rib: RibChain) -> np.ndarray:
    """The rib's own nodes (its shared end node belongs to the sternum or the upper rib)."""
    return rib.nodes if rib.end == "free" else rib.nodes[:-1]


def _normals(x0, ribs, sternum_idx, g) -> tuple[np.ndarray, np.ndarray]:
    n = len(x0)
    plane = np.zeros((n, 3))
    outward = np.zeros((n, 3))
    plane[sternum_idx] = (0.0, 1.0, 0.0)  # sternum: in-plane bending is sagittal
    outward[sternum_idx] = (1.0, 0.0, 0.0)
    for rib in ribs:
        pts = x0[rib.nodes]
        n_plane = _best_plane_normal(pts[: rib.n_bone_segments + 1])
        tangent = np.gradient(pts, axis=0)
        out = np.cross(tangent, n_plane)
        out /= np.linalg.norm(out, axis=1, keepdims=True)
        centre = np.column_stack(
            [np.full(len(pts), g["widest_x_m"][rib.level - 1]), np.zeros(len(pts)), pts[:, 2]]
        )
        flip = np.sum(out * (pts - centre), axis=1) < 0.0
        out[flip] *= -1.0
        own = _owned(rib)
        plane[own] = n_plane
        outward[own] = out[: len(own)]
    return plane, outward


def _tributary_area(x0, ribs, sternum_idx, p: CageParams) -> np.ndarray:
    """Chest-wall area per node: half the adjacent segment lengths x the strip between levels."""
    n = len(x0)
    along = np.zeros(n)
    for chain, n_own in [(r.nodes, len(_owned(r))) for r in ribs] + [
        (sternum_idx, len(sternum_idx))
    ]:
        half = 0.5 * np.linalg.norm(np.diff(x0[chain], axis=0), axis=1)
        contrib = np.zeros(len(chain))
        contrib[:-1] += half
        contrib[1:] += half
        along[chain[:n_own]] += contrib[:n_own]  # a shared end node keeps its owner's value
    width = np.full(n, p.geometry["sternum_width_m"])
    by_level = {(r.side, r.level): _owned(r) for r in ribs}
    for rib in ribs:
        own = by_level[(rib.side, rib.level)]
        gaps = []
        for other in (rib.level - 1, rib.level + 1):
            if (rib.side, other) in by_level:
                nb = x0[by_level[(rib.side, other)]]
                gaps.append(np.linalg.norm(x0[own][:, None, :] - nb[None], axis=2).min(axis=1))
        width[own] = np.minimum(np.mean(gaps, axis=0), MAX_TRIBUTARY_WIDTH_M)
    return along * width


def _interchondral_links(x0, ribs, kind, levels) -> np.ndarray:
    """Interchondral joints: the two closest cartilage node pairs of each listed level pair."""
    by_level = {(r.side, r.level): _owned(r) for r in ribs}
    pairs = []
    for side in SIDES:
        for upper_level, lower_level in levels:
            upper = by_level[(side, upper_level)]
            lower = by_level[(side, lower_level)]
            upper = upper[kind[upper] == CARTILAGE]
            lower = lower[kind[lower] == CARTILAGE]
            if not (len(upper) and len(lower)):
                continue
            d = np.linalg.norm(x0[upper][:, None, :] - x0[lower][None, :, :], axis=2)
            for flat in np.argsort(d, axis=None)[:2]:
                i, j = np.unravel_index(flat, d.shape)
                pairs.append((upper[i], lower[j]))
    return np.asarray(pairs, dtype=int).reshape(-1, 2)


def _intercostal_links(x0, ribs, max_gap: float) -> np.ndarray:
    """Truss membrane between levels: nearest node below plus its two neighbours (oblique fibres)."""
    by_level = {(r.side, r.level): _owned(r)[1:] for r in ribs}  # heads are fixed: skip them
    pairs = []
    for (side, level), upper in by_level.items():
        lower = by_level.get((side, level + 1))
        if lower is None:
            continue
        d = np.linalg.norm(x0[upper][:, None, :] - x0[lower][None, :, :], axis=2)
        nearest = d.argmin(axis=1)
        for i, j in zip(range(len(upper)), nearest):
            if d[i, j] > max_gap:
                continue
            for jj in (j - 1, j, j + 1):
                if 0 <= jj < len(lower) and d[i, jj] <= 1.3 * max_gap:
                    pairs.append((upper[i], lower[jj]))
    return np.asarray(pairs, dtype=int).reshape(-1, 2)
