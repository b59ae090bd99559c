"""Three-point belt as a massless webbing chain with slip rings, computed each step.

Nodes: retractor -> D-ring -> shoulder points on the thorax or abdomen -> buckle slip ring ->
lap points on the pelvis -> outboard anchor. Each segment i has an unstretched length u_i and
tension T_i = EA (L_i - u_i) / u_i (taut only) plus strain-rate damping; EA from 8 % strain at
10 kN.
At every routing node webbing slides between neighbouring segments when the capstan limit
T_high / T_low <= exp(mu theta) is exceeded (theta = wrap angle from the node geometry; mu =
d_ring_friction at the D-ring, buckle_friction at the buckle, belt_friction on the body). The
retractor end follows the spool law: comfort tension before the crash, then locked; the
pretensioner reels in while the webbing tension is below its force (0-30 ms after trigger);
the load limiter pays out when the retractor-side tension exceeds the limiter curve (force vs
spool-out). Node forces are applied to the torso and pelvis as external forces, so the
limiter caps the force along the webbing exactly (a point-to-point constraint cannot).
"""

from __future__ import annotations

import math

import numpy as np

from .world import KN, MM, MS

FIXED, THORAX, ABDOMEN, PELVIS = "fixed", "thorax", "abdomen", "pelvis"


class Belt:
    def __init__(
        self,
        cfg: dict,
        sample: dict,
        pelvis_com_rest: np.ndarray,
        pretensioner: bool,
        limiter: bool,
        t_trigger_s: float,
    ):
        bc = cfg["belt"]
        self.ea = 10.0 * KN / float(bc["webbing_strain_at_10kn"])
        self.tau = float(bc["webbing_damping_time_s"])
        self.spool_extra = bc["spool_webbing_mm"] * MM
        self.comfort = float(bc["comfort_tension_n"])
        self._route(bc, pelvis_com_rest)
        mu_body = float(sample["belt_friction"])
        mu = [mu_body] * (len(self.kinds) - 2)
        mu[0] = float(bc["d_ring_friction"])
        mu[self.i_buckle - 1] = float(sample["buckle_friction"])
        self.mu = mu  # slip node j+1 between segments j and j+1
        self._spool_laws(bc, sample, pretensioner, limiter, t_trigger_s)
        self.u = None
        self.strain_prev = None
        self.tension = [0.0] * self.n_seg

    def _route(self, bc: dict, pelvis_com_rest: np.ndarray) -> None:
        """Node list: (kind, point), body points in the link's CoM frame; segment indices."""
        fixed = {
            k: np.asarray(bc[k], float) * MM
            for k in ("retractor_mm", "d_ring_mm", "buckle_mm", "outboard_anchor_mm")
        }
        nodes = [(FIXED, fixed["retractor_mm"]), (FIXED, fixed["d_ring_mm"])]
        for pt in bc["shoulder_points"]:
            if pt["link"] not in (THORAX, ABDOMEN):
                raise ValueError(
                    "buck config: belt.shoulder_points must lie on link 'thorax' or 'abdomen'"
                )
            nodes.append((pt["link"], np.asarray(pt["point_mm"], float) * MM))
        nodes.append((FIXED, fixed["buckle_mm"]))
        for pt in bc["lap_points"]:
            if pt["link"] != PELVIS:
                raise ValueError("buck config: belt.lap_points must lie on link 'pelvis'")
            # given relative to the H-point in buck axes; the pelvis frame sits at its CoM
            nodes.append((PELVIS, np.asarray(pt["point_mm"], float) * MM - pelvis_com_rest))
        nodes.append((FIXED, fixed["outboard_anchor_mm"]))
        self.kinds = [k for k, _ in nodes]
        self.local = [p for _, p in nodes]
        self._fixed_yaw, self._fixed_sim = None, None
        # per-kind index and local-point arrays: node positions as batched transforms per link
        for kind in (FIXED, THORAX, ABDOMEN, PELVIS):
            idx = [i for i, k in enumerate(self.kinds) if k == kind]
            setattr(self, f"_{kind}_idx", idx)
            setattr(self, f"_{kind}_local", np.array([self.local[i] for i in idx]).reshape(-1, 3))
        self.n_seg = len(nodes) - 1
        self.i_buckle = self.kinds.index(FIXED, 2)
        self.i_shoulder = 1  # segment D-ring -> first shoulder point (upper shoulder belt)
        self.i_lap = self.n_seg - 1  # segment last lap point -> outboard anchor

    def _spool_laws(self, bc, sample, pretensioner: bool, limiter: bool, t_trigger_s: float):
        """Pretensioner, load limiter and locked-spool settings, and the spool's state."""
        self.pretensioner = pretensioner
        self.limiter = limiter
        self.f_pre = float(sample["belt_pretensioner_kn"]) * KN
        self.f_lim = float(sample["belt_limiter_kn"]) * KN
        self.pre_t = np.asarray(bc["pretensioner_curve_ms"], float) * MS
        self.pre_f = np.asarray(bc["pretensioner_curve_force"], float)
        self.pre_stroke = bc["pretensioner_max_stroke_mm"] * MM
        self.lim_x = np.asarray(bc["limiter_curve_mm"], float) * MM
        self.lim_f = np.asarray(bc["limiter_curve_force"], float)
        self.k_lock = bc["locked_spool_stiffness_kn_per_m"] * KN
        self.t_trigger = t_trigger_s
        self.payout = 0.0
        self.payout_min = 0.0
        self.reeled = 0.0
        self.locked = False

    # ---- geometry ----
    def node_positions(self, frame, thorax_pose, pelvis_pose, abdomen_pose=None) -> np.ndarray:
        out = np.empty((len(self.kinds), 3))
        fixed = self._fixed_idx
        if self._fixed_yaw != frame.yaw:  # anchorages move only when the buck yaws
            self._fixed_sim = (self._fixed_local - frame.axis) @ frame.rz.T + frame.axis
            self._fixed_yaw = frame.yaw
        out[fixed] = self._fixed_sim
        out[self._thorax_idx] = thorax_pose[0] + self._thorax_local @ thorax_pose[1].T
        out[self._pelvis_idx] = pelvis_pose[0] + self._pelvis_local @ pelvis_pose[1].T
        if self.on_abdomen:
            out[self._abdomen_idx] = abdomen_pose[0] + self._abdomen_local @ abdomen_pose[1].T
        return out

    @staticmethod
    def _lengths(nodes: np.ndarray):
        diff = nodes[1:] - nodes[:-1]
        length = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        return length, diff / length[:, None]

    def fit(self, nodes: np.ndarray) -> None:
        """Snug belt on the settled occupant: every segment at the comfort tension."""
        length, _ = self._lengths(nodes)
        length[0] += self.spool_extra
        self.u = (length / (1.0 + self.comfort / self.ea)).tolist()
        self.strain_prev = (length / np.asarray(self.u) - 1.0).tolist()

    # ---- spool ----
    def _spool_limit(self) -> float:
        """Tension the locked spool holds before paying out at the current spool-out."""
        x = self.payout - self.payout_min
        if self.limiter:
            return self.f_lim * float(np.interp(x, self.lim_x, self.lim_f))
        return self.k_lock * max(x, 0.0)

    def _spool(self, t: float, tension0: float, k0: float) -> None:
        if t < 0.0:  # unlocked: retraction spring keeps the comfort tension
            delta = (tension0 - self.comfort) / k0
            self.payout += delta
            self.u[0] += delta
            self.payout_min = self.payout
            return
        t_rel = t - self.t_trigger
        if self.pretensioner and 0.0 <= t_rel <= self.pre_t[-1] and self.reeled < self.pre_stroke:
            f_pt = self.f_pre * float(np.interp(t_rel, self.pre_t, self.pre_f))
            if tension0 < f_pt:
                delta = min((f_pt - tension0) / k0, self.pre_stroke - self.reeled)
                self.reeled += delta
                self.payout -= delta
                self.u[0] -= delta
                self.payout_min = min(self.payout_min, self.payout)
                return
        limit = self._spool_limit()
        if tension0 > limit:
            x = self.payout - self.payout_min
            slope = (
                (self.f_lim * float(np.interp(x + 1e-4, self.lim_x, self.lim_f)) - limit) / 1e-4
                if self.limiter
                else self.k_lock
            )
            delta = (tension0 - limit) / (k0 + max(slope, 0.0))
            self.payout += delta
            self.u[0] += delta

    # ---- one step ----
    def step(self, t: float, dt: float, nodes: np.ndarray):
        """Update the webbing; returns the force on each node (n_nodes, 3).

        Plain floats instead of numpy: ~10 segments per step, where numpy's per-call overhead
        would cost more than the arithmetic.
        """
        length, unit = self._segments(nodes.tolist())
        length[0] += self.spool_extra
        u, ea = self.u, self.ea
        s0 = length[0] - u[0]
        self._spool(t, ea * s0 / u[0] if s0 > 0.0 else 0.0, ea / u[0])
        self._slip(length, self._capstan_factors(unit))
        self.tension = self._tensions(length, dt)
        return self._node_forces(unit)

    def _segments(self, pts: list) -> tuple[list, list]:
        """Length and unit vector of every webbing segment between the nodes pts."""
        n_seg = self.n_seg
        length, unit = [0.0] * n_seg, [None] * n_seg
        for i in range(n_seg):
            a, b = pts[i], pts[i + 1]
            dx, dy, dz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
            seg = math.sqrt(dx * dx + dy * dy + dz * dz)
            length[i] = seg
            unit[i] = (dx / seg, dy / seg, dz / seg)
        return length, unit

    def _capstan_factors(self, unit: list) -> list:
        """exp(mu theta) at every slip node, theta the wrap angle between its two segments."""
        capstan = []
        for j, m in enumerate(self.mu):
            a, b = unit[j], unit[j + 1]
            cw = -(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])  # -d_prev . d_next at node j+1
            capstan.append(math.exp(m * (math.pi - math.acos(max(-1.0, min(1.0, cw))))))
        return capstan

    def _slip(self, length: list, capstan: list) -> None:
        """Webbing slides through the slip nodes where the capstan limit is exceeded (up to
        three sweeps along the belt), moving unstretched length between segments."""
        u, ea = self.u, self.ea
        for _ in range(3):
            slipped = False
            for j in range(self.n_seg - 1):
                ua, ub = u[j], u[j + 1]
                sa, sb = length[j] - ua, length[j + 1] - ub
                ta = ea * sa / ua if sa > 0.0 else 0.0
                tb = ea * sb / ub if sb > 0.0 else 0.0
                ka, kb = ea / ua, ea / ub
                e = capstan[j]
                if ta > e * tb:  # webbing slides into segment j
                    d = (ta - e * tb) / (ka + e * kb)
                elif tb > e * ta:
                    d = -(tb - e * ta) / (kb + e * ka)
                else:
                    continue
                d = max(-0.5 * ua, min(0.5 * ub, d))
                u[j] = ua + d
                u[j + 1] = ub - d
                slipped = True
            if not slipped:  # a sweep without slip leaves nothing for the next one to do
                break

    def _tensions(self, length: list, dt: float) -> list:
        """Elastic plus strain-rate-damping tension of every segment (taut only)."""
        u, ea = self.u, self.ea
        tension = [0.0] * self.n_seg
        inv_dt = 1.0 / dt
        for i in range(self.n_seg):
            stretch = length[i] - u[i]
            strain = stretch / u[i]
            rate = (strain - self.strain_prev[i]) * inv_dt
            self.strain_prev[i] = strain
            if stretch <= 0.0:
                continue
            t_el = ea * strain
            # damping on the material strain rate (webbing sliding through a ring is not
            # strain); the spool segment's force is set by the retractor law; elsewhere
            # damping is bounded by the elastic force so a sudden slip cannot spike the force
            damp = 0.0 if i == 0 else max(-t_el, min(0.5 * t_el, ea * self.tau * rate))
            tension[i] = max(t_el + damp, 0.0)
        return tension

    def _node_forces(self, unit: list) -> list:
        """Force on each node from the tensions of its two segments."""
        forces = [[0.0, 0.0, 0.0] for _ in range(self.n_seg + 1)]
        for i in range(self.n_seg):
            f, d = self.tension[i], unit[i]
            fa, fb = forces[i], forces[i + 1]
            fa[0] += f * d[0]
            fa[1] += f * d[1]
            fa[2] += f * d[2]
            fb[0] -= f * d[0]
            fb[1] -= f * d[1]
            fb[2] -= f * d[2]
        return forces

    @property
    def body_nodes(self):
        return [(i, kind) for i, kind in enumerate(self.kinds) if kind != FIXED]

    @property
    def on_abdomen(self) -> bool:
        """Whether a routing point lies on the abdomen (its pose is then needed each step)."""
        return bool(self._abdomen_idx)

    @property
    def shoulder_force_n(self) -> float:
        return float(self.tension[self.i_shoulder])

    @property
    def lap_force_n(self) -> float:
        return float(self.tension[self.i_lap])

    @property
    def retractor_force_n(self) -> float:
        return float(self.tension[0])
