"""Three-point belt as a massless webbing chain with slip rings, computed each step.

Nodes: retractor -> D-ring -> shoulder points on the thorax -> buckle slip ring -> lap points
on the pelvis -> outboard anchor. Each segment i has an unstretched length u_i and tension
T_i = EA (L_i - u_i) / u_i (taut only) plus strain-rate damping; EA from 8 % strain at 10 kN.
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

from .world import KN, MM

FIXED, THORAX, PELVIS = "fixed", "thorax", "pelvis"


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
        fixed = {
            k: np.asarray(bc[k], float) * MM
            for k in ("retractor_mm", "d_ring_mm", "buckle_mm", "outboard_anchor_mm")
        }
        # node list: (kind, point) -- body points in the link's CoM frame
        nodes = [(FIXED, fixed["retractor_mm"]), (FIXED, fixed["d_ring_mm"])]
        for pt in bc["shoulder_points"]:
            if pt["link"] != THORAX:
                raise ValueError("buck config: belt.shoulder_points must lie on link 'thorax'")
            nodes.append((THORAX, np.asarray(pt["point_mm"], float) * MM))
        nodes.append((FIXED, fixed["buckle_mm"]))
        for pt in bc["lap_points"]:
            if pt["link"] != PELVIS:
                raise ValueError("buck config: belt.lap_points must lie on link 'pelvis'")
            # given relative to the H-point in buck axes; the pelvis frame sits at its CoM
            nodes.append((PELVIS, np.asarray(pt["point_mm"], float) * MM - pelvis_com_rest))
        nodes.append((FIXED, fixed["outboard_anchor_mm"]))
        self.kinds = [k for k, _ in nodes]
        self.local = [p for _, p in nodes]
        self.n_seg = len(nodes) - 1
        self.i_buckle = self.kinds.index(FIXED, 2)
        self.i_shoulder = 1  # segment D-ring -> first shoulder point (upper shoulder belt)
        self.i_lap = self.n_seg - 1  # segment last lap point -> outboard anchor
        mu_body = float(sample["belt_friction"])
        mu = [mu_body] * (len(nodes) - 2)
        mu[0] = float(bc["d_ring_friction"])
        mu[self.i_buckle - 1] = float(sample["buckle_friction"])
        self.mu = mu  # slip node j+1 between segments j and j+1
        self.pretensioner = pretensioner
        self.limiter = limiter
        self.f_pre = float(sample["belt_pretensioner_kn"]) * KN
        self.f_lim = float(sample["belt_limiter_kn"]) * KN
        self.pre_t = np.asarray(bc["pretensioner_curve_ms"], float) * MM
        self.pre_f = np.asarray(bc["pretensioner_curve_force"], float)
        self.pre_stroke = bc["pretensioner_max_stroke_mm"] * MM
        self.lim_x = np.asarray(bc["limiter_curve_mm"], float) * MM
        self.lim_f = np.asarray(bc["limiter_curve_force"], float)
        self.k_lock = bc["locked_spool_stiffness_kn_per_m"] * KN
        self.t_trigger = t_trigger_s
        self.u = None
        self.strain_prev = None
        self.payout = 0.0
        self.payout_min = 0.0
        self.reeled = 0.0
        self.tension = np.zeros(self.n_seg)
        self.locked = False

    # ---- geometry ----
    def node_positions(self, frame, thorax_pose, pelvis_pose) -> np.ndarray:
        out = np.empty((len(self.kinds), 3))
        for i, (kind, p) in enumerate(zip(self.kinds, self.local)):
            if kind == FIXED:
                out[i] = frame.to_sim(p)
            elif kind == THORAX:
                out[i] = thorax_pose[0] + thorax_pose[1] @ p
            else:
                out[i] = pelvis_pose[0] + pelvis_pose[1] @ p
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
        self.u = length / (1.0 + self.comfort / self.ea)
        self.strain_prev = length / self.u - 1.0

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
        """Update the webbing; returns the force on each node (n_nodes, 3)."""
        length, unit = self._lengths(nodes)
        length[0] += self.spool_extra
        u = self.u
        ea = self.ea

        def tension(i):
            s = length[i] - u[i]
            return ea * s / u[i] if s > 0.0 else 0.0

        self._spool(t, tension(0), ea / u[0])
        cos_wrap = -np.einsum("ij,ij->i", unit[:-1], unit[1:])  # -d_prev . d_next at node j+1
        capstan = [
            math.exp(m * (math.pi - math.acos(max(-1.0, min(1.0, cw)))))
            for m, cw in zip(self.mu, cos_wrap)
        ]
        for _ in range(3):
            for j in range(self.n_seg - 1):
                ta, tb = tension(j), tension(j + 1)
                ka, kb = ea / u[j], ea / u[j + 1]
                e = capstan[j]
                if ta > e * tb:  # webbing slides into segment j
                    d = (ta - e * tb) / (ka + e * kb)
                elif tb > e * ta:
                    d = -(tb - e * ta) / (kb + e * ka)
                else:
                    continue
                d = max(-0.5 * u[j], min(0.5 * u[j + 1], d))
                u[j] += d
                u[j + 1] -= d
        stretch = length - u
        strain = stretch / u
        # damping on the material strain rate (webbing sliding through a ring is not strain)
        rate = (strain - self.strain_prev) / dt
        self.strain_prev = strain
        t_el = np.where(stretch > 0.0, ea * strain, 0.0)
        damp = np.where(stretch > 0.0, ea * self.tau * rate, 0.0)
        # the spool segment's force is set by the retractor law; elsewhere damping is bounded
        # by the elastic force so that a sudden slip cannot produce a force spike
        damp[0] = 0.0
        damp = np.clip(damp, -t_el, 0.5 * t_el)
        self.tension = np.maximum(t_el + damp, 0.0)
        forces = np.zeros_like(nodes)
        forces[:-1] += self.tension[:, None] * unit
        forces[1:] -= self.tension[:, None] * unit
        return forces

    @property
    def body_nodes(self):
        return [(i, kind) for i, kind in enumerate(self.kinds) if kind != FIXED]

    @property
    def shoulder_force_n(self) -> float:
        return float(self.tension[self.i_shoulder])

    @property
    def lap_force_n(self) -> float:
        return float(self.tension[self.i_lap])

    @property
    def retractor_force_n(self) -> float:
        return float(self.tension[0])
