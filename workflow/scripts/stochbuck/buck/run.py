"""Run one sample or a batch through the buck: build, settle (cached), pulse, peaks.

Per sample: resetSimulation, build interior, steering, occupant, belt and airbag from the
sample's parameters, put the occupant in its settled posture (settled once per process and
configuration under gravity alone, so a sample's result never depends on the batch), then step
through the pulse. Numerical failures (non-finite state, blow-up, deep penetration) end the run
with a status string instead of an exception.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .airbag import Airbag
from .belt import Belt
from .interior import Interior, build_parts
from .kinematics import BuckMotion, buck_motion, end_time_s, ip_beam
from .occupant import Occupant
from .padding import SidePads
from .steering import Steering
from .thorax import ThoraxLoadHistory
from .world import (
    KN,
    MM,
    YawFrame,
    configure_engine,
    cross,
    load_buck_config,
    matrix_from_quat,
    new_client,
    quat_from_matrix,
)

N_RIBS = 12
PEAK_COLUMNS = (
    ["sample", "status"]
    + [f"rib_strain_in_{i}" for i in range(1, N_RIBS + 1)]
    + [f"rib_strain_out_{i}" for i in range(1, N_RIBS + 1)]
    + [
        "chest_deflection_mm",
        "shoulder_belt_force_kn",
        "lap_belt_force_kn",
        "side_structure_contact",
        "runtime_s",
        "head_excursion_mm",
        "head_lateral_excursion_mm",
        "thorax_lateral_excursion_mm",
        "pelvis_excursion_mm",
        "retractor_force_kn",
        "airbag_force_kn",
        "knee_force_kn",
        "column_stroke_mm",
        "side_structure_force_kn",
        "side_structure_contact_ms",
        "airbag_contact_ms",
        "peak_chest_load_ms",
    ]
)
# chosen: the lower rim presses the chest along ~200 mm of its arc (a 190 mm rim radius
# subtends +-30 deg there); five points 50 mm apart along the rim's lateral axis
RIM_LINE_OFFSETS_M = (-0.1, -0.05, 0.0, 0.05, 0.1)
SWITCHES = ("airbag_enabled", "pretensioner_enabled", "limiter_enabled")
PHASE1 = (
    "airbag_radius_mm",
    "steering_slide_mm",
    "steering_rotation_deg",
    "side_structure_distance_mm",
    "ip_distance_mm",
    "airbag_pressure_scale",
    "airbag_trigger_ms",
    "steering_column_force_kn",
    "steering_rim_force_kn",
    "belt_pretensioner_kn",
    "belt_limiter_kn",
    "knee_stiffness_kn_per_100mm",
    "belt_friction",
    "seat_friction",
    "ip_friction",
    "airbag_friction",
    "door_friction",
    "buckle_friction",
)
PHASE3 = (
    "delta_v_kmh",
    "pdof_deg",
    "duration_ms",
    "ev1",
    "ev2",
    "ev3",
    "yaw_scale",
    "ip_intrusion_mm",
    "floor_intrusion_mm",
)
# Settling uses fixed, sample-independent values (Table 5 means), so the settled posture is
# the same for every sample; the sample's own geometry and frictions act from t = 0.
SETTLE_SAMPLE = {
    "airbag_radius_mm": 332.0,
    "steering_slide_mm": 0.0,
    "steering_rotation_deg": 0.0,
    "side_structure_distance_mm": 0.0,
    "ip_distance_mm": 0.0,
    "airbag_pressure_scale": 1.31,
    "airbag_trigger_ms": 20.9,
    "steering_column_force_kn": 4.8,
    "steering_rim_force_kn": 2.8,
    "belt_pretensioner_kn": 1.93,
    "belt_limiter_kn": 3.94,
    "knee_stiffness_kn_per_100mm": 9.45,
    "belt_friction": 0.3,
    "seat_friction": 0.3,
    "ip_friction": 0.3,
    "airbag_friction": 0.3,
    "door_friction": 0.3,
    "buckle_friction": 0.18,
    "delta_v_kmh": 1.0,
    "pdof_deg": 0.0,
    "duration_ms": 100.0,
    "ev1": 0.0,
    "ev2": 0.0,
    "ev3": 0.0,
    "yaw_scale": 0.0,
    "ip_intrusion_mm": 0.0,
    "floor_intrusion_mm": 0.0,
}


class NumericalFailure(RuntimeError):
    """The run left the physically meaningful regime; the message becomes the status."""


@dataclass
class SampleResult:
    sample: int
    status: str
    peaks: dict
    histories: dict = field(default_factory=dict)  # 1 ms arrays, buck frame
    thorax: ThoraxLoadHistory | None = None
    runtime_s: float = float("nan")


def _flag(sample: dict, key: str) -> bool:
    value = sample.get(key, True)
    if isinstance(value, str):
        if value.lower() in ("true", "1", "yes", "on"):
            return True
        if value.lower() in ("false", "0", "no", "off"):
            return False
        raise ValueError(f"{key} must be true or false, got {value!r}")
    return bool(value) if not (isinstance(value, float) and np.isnan(value)) else True


def check_sample(sample: dict) -> None:
    missing = [k for k in PHASE1 + PHASE3 if k not in sample]
    if missing:
        raise KeyError(f"sample lacks parameter(s): {', '.join(missing)}")


class _Model:
    """All bodies of one sample in one pybullet world."""

    def __init__(self, client, cfg: dict, sample: dict, motion: BuckMotion | None):
        self.client = client
        self.cfg = cfg
        solver = cfg["solver"]
        self.dt = float(solver["time_step_s"])
        client.resetSimulation()
        configure_engine(client, solver)
        client.setGravity(0.0, 0.0, -cfg["buck_motion"]["gravity_mps2"])
        self.steering = Steering(client, cfg, sample)
        nominal = Steering(client, cfg, SETTLE_SAMPLE) if sample is not SETTLE_SAMPLE else None
        ref = nominal or self.steering
        grips = ref.grip_points(cfg["occupant"]["hand_grip_clock_deg"])
        if nominal is not None:  # only its grip geometry was needed
            client.removeBody(nominal.body)
        self.occupant = Occupant(client, cfg["occupant"], grips)
        occ = self.occupant
        segs = {s.name: s for s in occ.segments}
        th = segs["thigh_left"]
        knee_front = th.joint_world + th.axes[:, 2] * (
            np.linalg.norm(segs["shank_left"].joint_world - th.joint_world) + th.shape["radius"]
        )
        head = segs["head"]
        head_back = head.com_world - np.array([head.shape["radius"] - 0.01, 0.0, 0.0])
        intr = motion.ip_intrusion_m if motion is not None else 0.0
        flo = motion.floor_intrusion_m if motion is not None else 0.0
        self.beam = ip_beam(cfg["buck_motion"]["ip_intrusion_profile"], intr)
        self.interior = Interior(
            client, build_parts(cfg, sample, knee_front, head_back), self.beam, flo
        )
        self._filter_collisions()
        self.grips = []
        self.pelvis_com_rest = segs["pelvis"].com_world

    def _filter_collisions(self) -> None:
        c, occ, st = self.client, self.occupant, self.steering
        for part in self.interior.parts:
            for link in (-1, 0, 1):
                c.setCollisionFilterPair(st.body, part.body, link, -1, 0)
        bolster = self.interior.body("knee_bolster")
        for name in ("shank_left", "shank_right", "foot_left", "foot_right"):
            c.setCollisionFilterPair(occ.body, bolster, occ.link(name), -1, 0)
        for name in ("forearm_left", "forearm_right"):  # hands hold the rim via the grip
            c.setCollisionFilterPair(occ.body, st.body, occ.link(name), 1, 0)

    def attach_grips(self, force_n: float) -> None:
        c, occ, st = self.client, self.occupant, self.steering
        hub, rot, _ = st.hub_state()
        for name in ("forearm_left", "forearm_right"):
            seg = next(s for s in occ.segments if s.name == name)
            link = occ.link(name)
            ls = c.getLinkState(occ.body, link)
            com, r_link = np.asarray(ls[0]), matrix_from_quat(ls[1])
            grip_sim = com + r_link @ (seg.axes.T @ (seg.shape["grip"] - seg.com_world))
            cid = c.createConstraint(
                occ.body,
                link,
                st.body,
                1,
                c.JOINT_POINT2POINT,
                [0, 0, 0],
                (r_link.T @ (grip_sim - com)).tolist(),
                (rot.T @ (grip_sim - hub)).tolist(),
            )
            c.changeConstraint(cid, maxForce=force_n)
            self.grips.append(cid)

    def step_occupant_only(self) -> None:
        self.occupant.apply_joint_torques()
        self.steering.apply_rim_torque()
        self.client.stepSimulation()


_SETTLE_CACHE: dict = {}


def _config_key(cfg: dict) -> str:
    relevant = {k: cfg[k] for k in ("solver", "interior", "steering", "occupant")}
    return hashlib.sha1(json.dumps(relevant, sort_keys=True, default=str).encode()).hexdigest()


def settled_state(client, cfg: dict):
    """Occupant state after settling under gravity (cached per configuration)."""
    key = _config_key(cfg)
    if key not in _SETTLE_CACHE:
        model = _Model(client, cfg, SETTLE_SAMPLE, None)
        model.attach_grips(cfg["steering"]["grip_force_n"])
        n = int(round(cfg["solver"]["settle_time_s"] / model.dt))
        for _ in range(n):
            model.step_occupant_only()
        _SETTLE_CACHE[key] = model.occupant.get_state()
    return _SETTLE_CACHE[key]


def _peaks_template(sample_id: int) -> dict:
    peaks = {name: np.nan for name in PEAK_COLUMNS}
    peaks["sample"] = sample_id
    peaks["status"] = "ok"
    peaks["side_structure_contact"] = False
    return peaks


def _contact_force(client, body_a: int, body_b: int):
    """(total normal force N, force-weighted point, deepest penetration m) of a body pair."""
    pts = client.getContactPoints(bodyA=body_a, bodyB=body_b)
    if not pts:
        return 0.0, np.zeros(3), 0.0, []
    f = np.array([p[9] for p in pts])
    pos = np.array([p[5] for p in pts])
    normal = np.array([p[7] for p in pts])  # from B to A
    links = [p[3] for p in pts]
    depth = -min(p[8] for p in pts)
    total = float(f.sum())
    point = (f[:, None] * pos).sum(axis=0) / total if total > 0 else pos.mean(axis=0)
    return total, point, depth, list(zip(links, f, normal))


def run_sample(
    sample: dict,
    buck_config: dict,
    pulse_basis,
    client=None,
    with_pulse: bool = True,
    stop_at_s: float | None = None,
    image_path=None,
    rib_cage=None,
) -> SampleResult:
    """Simulate one sample.

    with_pulse=False keeps the buck at rest (settling checks); stop_at_s ends the run early;
    image_path renders a PNG of the scene at the last step (TinyRenderer, offscreen).
    rib_cage (a stochbuck.ribcage.RibCage) turns the recorded thorax loads into the 24 peak rib
    strains and the chest deflection; without it those columns stay NaN.
    """
    start = time.perf_counter()
    sample = dict(sample)
    check_sample(sample)
    sample_id = int(sample.get("sample", 0))
    own_client = client is None
    client = client or new_client()
    peaks = _peaks_template(sample_id)
    try:
        result = _simulate(
            client, sample, buck_config, pulse_basis, with_pulse, stop_at_s, peaks, image_path
        )
    finally:
        if own_client:
            client.disconnect()
    if rib_cage is not None and result.status == "ok":
        _fill_rib_strains(result, rib_cage)
    result.runtime_s = time.perf_counter() - start
    result.peaks["runtime_s"] = result.runtime_s
    return result


def _simulate(client, sample, cfg, basis, with_pulse, stop_at_s, peaks, image_path):
    solver = cfg["solver"]
    dt = float(solver["time_step_s"])
    t_end = end_time_s(float(sample["duration_ms"]), solver)
    if stop_at_s is not None:
        t_end = min(t_end, stop_at_s)
    motion = buck_motion(sample, basis, dt, t_end, with_pulse=with_pulse)
    state = settled_state(client, cfg)
    model = _Model(client, cfg, sample, motion)
    occ, st, interior = model.occupant, model.steering, model.interior
    occ.set_state(state)
    model.attach_grips(cfg["steering"]["grip_force_n"])
    # without a pulse there is no crash: nothing triggers the pretensioner or the airbag
    airbag_on = _flag(sample, "airbag_enabled") and with_pulse
    pretensioner_on = _flag(sample, "pretensioner_enabled") and with_pulse
    t_trig = float(sample["airbag_trigger_ms"]) * MM
    belt = Belt(
        cfg,
        sample,
        model.pelvis_com_rest,
        pretensioner_on,
        _flag(sample, "limiter_enabled"),
        t_trig,
    )
    airbag = Airbag(cfg, sample, airbag_on, dt)
    sphere_spec = [
        (occ.link(s["link"]), np.asarray(s["centre_mm"], float) * MM, s["radius_mm"] * MM)
        for s in cfg["airbag"]["contact_spheres"]
    ]
    link_head, link_thorax = occ.link("head"), occ.link("thorax")
    g = float(cfg["buck_motion"]["gravity_mps2"])
    n_int = int(solver["interior_update_interval_steps"])
    n_mon = int(solver["monitor_interval_steps"])
    n_rec = max(1, int(round(solver["record_interval_s"] / dt)))
    max_pen = solver["max_penetration_mm"] * MM
    max_speed = float(solver["max_speed_mps"])
    side_bodies = [interior.body(n) for n in Interior.SIDE_STRUCTURE]
    bolster = interior.body("knee_bolster")
    link_abdomen = occ.link("abdomen")
    body_link = {"thorax": link_thorax, "abdomen": link_abdomen, "pelvis": -1}
    belt_body_nodes = [(i, body_link[kind]) for i, kind in belt.body_nodes]
    # belt points the rib cage feels: on the thorax, and on the abdomen at the lower ribs
    cage_belt_links = (link_thorax, link_abdomen)
    apply_force, world_frame = client.applyExternalForce, client.WORLD_FRAME

    def sphere_states(ls, thorax_pose):
        """(centre, velocity, radius) of each airbag contact sphere in the simulation frame."""
        out = []
        for link, centre, radius in sphere_spec:
            state = ls[0] if link == link_thorax else ls[1]
            r_l = thorax_pose[1] if link == link_thorax else matrix_from_quat(state[1])
            offset = r_l @ centre
            c = np.asarray(state[0]) + offset
            v = np.asarray(state[6]) + cross(state[7], offset)
            out.append((c, v, radius))
        return out

    axis_mm = cfg["buck_motion"]["yaw_axis_mm"]
    frame = YawFrame(np.asarray(axis_mm, float) * MM)
    # crushable door trim / arm rest: an explicit crush law on the torso links (padding.py)
    crush_parts = [interior.by_name[n] for n in Interior.SIDE_STRUCTURE]
    crush_parts = [p for p in crush_parts if p.crush is not None]
    # a door load on the upper arm presses the arm against the lateral chest wall: this share
    # of it loads the chest (mechanism II) as well as the shoulder
    arm_share = float(cfg["interior"].get("arm_to_chest_share", 0.0))
    if not 0.0 <= arm_share <= 1.0:
        raise ValueError(
            f"buck config: interior.arm_to_chest_share must be in [0, 1], got {arm_share}"
        )
    arm_links = [occ.link("upper_arm_left"), occ.link("upper_arm_right")]
    chest_share = {link_abdomen: 1.0, link_thorax: 1.0} | {a: arm_share for a in arm_links}
    pads = None
    if crush_parts:
        pads = SidePads(
            client,
            occ.body,
            [(p.name, p.body, p.crush, p.friction) for p in crush_parts],
            [-1, link_abdomen, link_thorax, *arm_links],
            chest_share,
            frame.axis[:2],
        )
        pad_slots = [side_bodies.index(p.body) for p in crush_parts]
    # the abdomen's state only when a belt point or a crushable pad needs it (one more query);
    # the pads also need the upper arms'
    need_abdomen = belt.on_abdomen or pads is not None
    state_links = [link_thorax, link_head] + ([link_abdomen] if need_abdomen else [])
    state_links += arm_links if pads is not None else []

    def thorax_and_pelvis():
        ls = client.getLinkStates(occ.body, state_links, computeLinkVelocity=1)
        pos, orn = client.getBasePositionAndOrientation(occ.body)
        return ls, (np.asarray(pos), matrix_from_quat(orn))

    def abdomen_pose_of(ls):
        return (np.asarray(ls[2][0]), matrix_from_quat(ls[2][1])) if belt.on_abdomen else None

    ls, pelvis_pose = thorax_and_pelvis()
    thorax_pose = (np.asarray(ls[0][0]), matrix_from_quat(ls[0][1]))
    abdomen_pose = abdomen_pose_of(ls)
    belt.fit(belt.node_positions(frame, thorax_pose, pelvis_pose, abdomen_pose))
    head0, pelvis0, thorax0 = np.asarray(ls[1][0]), pelvis_pose[0].copy(), thorax_pose[0].copy()

    rec = {
        k: []
        for k in (
            "t_s",
            "head_m",
            "thorax_m",
            "pelvis_m",
            "shoulder_belt_n",
            "lap_belt_n",
            "retractor_n",
            "payout_m",
            "airbag_n",
            "airbag_pressure_pa",
            "side_structure_n",
            "knee_n",
            "yaw_rad",
            "column_stroke_m",
            "chest_load_n",
        )
    }
    thorax_hist = ThoraxLoadHistory()
    side_force = knee_force = 0.0
    side_f = np.zeros(len(side_bodies))
    side_pts = np.zeros((len(side_bodies), 3))
    rim_force = np.zeros(3)
    rim_point = np.zeros(3)
    first_side = np.nan
    q_col = 0.0
    status = "ok"
    last_loads = None
    n_steps = motion.n_steps
    gravity = motion.gravity_history(g)
    try:
        for k in range(n_steps):
            t = k * dt
            yaw = motion.yaw_rad[k]
            frame.set_yaw(yaw)
            client.setGravity(*gravity[k])
            if k % n_int == 0 and (interior.has_intrusion or motion.yaw_rad[k] != 0.0 or k == 0):
                frac = motion.crush_fraction[k]
                interior.update(frame, motion.yaw_rate_radps[k], frac)
                st.update_base(frame, frac * model.beam[0](0.0))
            occ.apply_joint_torques()
            q_col, _ = st.apply_rim_torque()
            ls, pelvis_pose = thorax_and_pelvis()
            thorax_pose = (np.asarray(ls[0][0]), matrix_from_quat(ls[0][1]))
            abdomen_pose = abdomen_pose_of(ls)
            nodes = belt.node_positions(frame, thorax_pose, pelvis_pose, abdomen_pose)
            forces = belt.step(t, dt, nodes)
            node_list = nodes.tolist()
            for i, link in belt_body_nodes:
                apply_force(occ.body, link, forces[i], node_list[i], world_frame)
            hub, st_rot, hub_vel = st.hub_state()
            axis = st_rot[:, 2]
            bag_on = airbag.unfolded(t) > 0.0
            spheres = []
            if bag_on:  # before the trigger the bag has no face to touch
                spheres = sphere_states(ls, thorax_pose)
                bag_forces, bag_total = airbag.contact(t, hub, axis, hub_vel, spheres)
                hub_list = hub.tolist()
                for (link, _, radius), (c, _, _), f in zip(sphere_spec, spheres, bag_forces):
                    if f[0] != 0.0 or f[1] != 0.0 or f[2] != 0.0:
                        point = (c - radius * axis).tolist()
                        apply_force(occ.body, link, f, point, world_frame)
                        apply_force(st.body, 1, [-f[0], -f[1], -f[2]], hub_list, world_frame)
            else:
                bag_forces, bag_total = [[0.0, 0.0, 0.0]] * len(sphere_spec), 0.0
            if pads is not None:
                lin_p, ang_p = client.getBaseVelocity(occ.body)
                kin = {
                    -1: (pelvis_pose[0], np.asarray(lin_p), np.asarray(ang_p)),
                    link_abdomen: (
                        np.asarray(ls[2][0]),
                        np.asarray(ls[2][6]),
                        np.asarray(ls[2][7]),
                    ),
                    link_thorax: (thorax_pose[0], np.asarray(ls[0][6]), np.asarray(ls[0][7])),
                }
                for link, state in zip(arm_links, ls[3:5]):
                    kin[link] = (np.asarray(state[0]), np.asarray(state[6]), np.asarray(state[7]))
                pads.step(motion.yaw_rate_radps[k], kin)
            client.stepSimulation()

            if k % n_mon == 0:
                # one contact query for the whole occupant, grouped by the other body
                side_force, depth = 0.0, 0.0
                # per side part (door, arm rest): a door-plus-arm-rest centre of pressure would
                # put the load between the two parts, where neither touches the chest
                side_f = np.zeros(len(side_bodies))
                side_pts = np.zeros((len(side_bodies), 3))
                knee_force, rim_n, rim_point = 0.0, 0.0, np.zeros(3)
                for pt in client.getContactPoints(bodyA=occ.body):
                    other, link, f = pt[2], pt[3], pt[9]
                    if other == bolster:
                        knee_force += f
                        continue
                    depth = max(depth, -pt[8])
                    if other in side_bodies:
                        # mechanism II: the torso striking door / arm rest (the upper arms by
                        # their share pressed onto the chest, forearms excluded)
                        share = chest_share.get(link, 0.0) if f > 0.0 else 0.0
                        if share > 0.0:
                            j = side_bodies.index(other)
                            side_pts[j] += np.asarray(pt[5]) * share * f
                            side_f[j] += share * f
                            side_force += share * f
                    elif other == st.body and f > 0.0:
                        rim_point = (rim_point * rim_n + np.asarray(pt[5]) * f) / (rim_n + f)
                        rim_n += f
                rim_force = rim_n * axis
                if pads is not None:  # torso on the crushable pads: forces applied this step
                    for slot, f, p in zip(pad_slots, pads.force_by_part, pads.point_by_part):
                        side_pts[slot] += p * f
                        side_f[slot] += f
                        side_force += f
                    depth = max(depth, pads.deepest_m)
                side_pts /= np.maximum(side_f, 1e-12)[:, None]
                if side_force > 0.0 and not np.isfinite(first_side):
                    first_side = t
                if depth > max_pen:
                    raise NumericalFailure(f"deep penetration ({depth / MM:.0f} mm)")
                lin, _ = client.getBaseVelocity(occ.body)
                speeds = [np.linalg.norm(lin), np.linalg.norm(ls[0][6]), np.linalg.norm(ls[1][6])]
                if not np.all(np.isfinite(speeds)) or not np.all(np.isfinite(nodes)):
                    raise NumericalFailure("non-finite state")
                if max(speeds) > max_speed:
                    raise NumericalFailure(f"blow-up (link speed {max(speeds):.0f} m/s)")

            if k % n_rec == 0:
                belt_pts = [nodes[i] for i, link in belt_body_nodes if link in cage_belt_links]
                belt_f = [
                    np.asarray(forces[i]) for i, link in belt_body_nodes if link in cage_belt_links
                ]
                bag_pts, bag_f = [], []
                spheres = spheres or sphere_states(ls, thorax_pose)
                for (link, _, radius), sphere, f in zip(sphere_spec, spheres, bag_forces):
                    if link == link_thorax:
                        bag_pts.append(sphere[0] - radius * axis)
                        bag_f.append(np.asarray(f))
                rz_t = frame.rz.T
                to_buck = frame.to_buck
                chest_total = np.sum(belt_f, axis=0) + np.sum(bag_f, axis=0)
                rec["t_s"].append(t)
                rec["head_m"].append(to_buck(ls[1][0]))
                rec["thorax_m"].append(to_buck(thorax_pose[0]))
                rec["pelvis_m"].append(to_buck(pelvis_pose[0]))
                rec["shoulder_belt_n"].append(belt.shoulder_force_n)
                rec["lap_belt_n"].append(belt.lap_force_n)
                rec["retractor_n"].append(belt.retractor_force_n)
                rec["payout_m"].append(belt.payout - belt.payout_min)
                rec["airbag_n"].append(bag_total)
                rec["airbag_pressure_pa"].append(airbag.gauge_pressure_pa)
                rec["side_structure_n"].append(side_force)
                rec["knee_n"].append(knee_force)
                rec["yaw_rad"].append(yaw)
                rec["column_stroke_m"].append(-q_col)
                rec["chest_load_n"].append(float(np.linalg.norm(chest_total)))
                q_th = quat_from_matrix(rz_t @ thorax_pose[1])
                last_loads = {
                    "belt": ([to_buck(p) for p in belt_pts], [rz_t @ f for f in belt_f]),
                    "airbag": ([to_buck(p) for p in bag_pts], [rz_t @ f for f in bag_f]),
                    "side_structure": (
                        [to_buck(p) for p in side_pts],
                        [np.array([0.0, -f, 0.0]) for f in side_f],
                    ),
                    # the rim is a line, not a point: its resultant is spread along the
                    # rim's lateral axis (a point load of up to 10 kN would punch the cage)
                    "steering_rim": (
                        [to_buck(rim_point + o * st_rot[:, 1]) for o in RIM_LINE_OFFSETS_M],
                        [rz_t @ rim_force / len(RIM_LINE_OFFSETS_M)] * len(RIM_LINE_OFFSETS_M),
                    ),
                }
                thorax_hist.append(t, to_buck(thorax_pose[0]), q_th, last_loads)
    except NumericalFailure as err:
        status = str(err)
    except (FloatingPointError, ValueError, np.linalg.LinAlgError) as err:
        status = f"numerical error: {err}"

    if image_path is not None:
        from .render import draw_scene, snapshot

        draw_scene(client, model, belt, airbag, frame, n_steps * dt)
        snapshot(client, image_path)
    hist = {k: np.asarray(v) for k, v in rec.items()}
    if hist["t_s"].size:
        _fill_peaks(peaks, hist, head0, thorax0, pelvis0, airbag.first_contact_s, first_side)
    peaks["status"] = status
    return SampleResult(int(peaks["sample"]), status, peaks, hist, thorax_hist)


def _fill_peaks(peaks, hist, head0, thorax0, pelvis0, bag_contact_s, side_contact_s) -> None:
    head = hist["head_m"] - head0
    thorax = hist["thorax_m"] - thorax0
    pelvis = hist["pelvis_m"] - pelvis0
    peaks["head_excursion_mm"] = float(head[:, 0].max()) / MM
    peaks["head_lateral_excursion_mm"] = float(head[:, 1].max()) / MM
    peaks["thorax_lateral_excursion_mm"] = float(thorax[:, 1].max()) / MM
    peaks["pelvis_excursion_mm"] = float(pelvis[:, 0].max()) / MM
    peaks["shoulder_belt_force_kn"] = float(hist["shoulder_belt_n"].max()) / KN
    peaks["lap_belt_force_kn"] = float(hist["lap_belt_n"].max()) / KN
    peaks["retractor_force_kn"] = float(hist["retractor_n"].max()) / KN
    peaks["airbag_force_kn"] = float(hist["airbag_n"].max()) / KN
    peaks["knee_force_kn"] = float(hist["knee_n"].max()) / KN
    peaks["column_stroke_mm"] = float(hist["column_stroke_m"].max()) / MM
    peaks["side_structure_force_kn"] = float(hist["side_structure_n"].max()) / KN
    peaks["side_structure_contact"] = bool(np.isfinite(side_contact_s))
    peaks["side_structure_contact_ms"] = side_contact_s / MM
    peaks["airbag_contact_ms"] = bag_contact_s / MM
    peaks["peak_chest_load_ms"] = float(hist["t_s"][int(np.argmax(hist["chest_load_n"]))]) / MM


def _fill_rib_strains(result: SampleResult, rib_cage) -> None:
    """Replay the thorax load history through the rib cage (one-way: the rigid thorax carries
    the restraint loads, the cage turns them into rib strains; see docs/ribcage.md)."""
    from ..ribcage.replay import replay_history

    replay = replay_history(rib_cage, result.thorax)
    if replay.status != "ok":
        result.status = f"rib cage {replay.status}"
        result.peaks["status"] = result.status
        return
    result.peaks.update(replay.peak_rib_strains)
    result.peaks["chest_deflection_mm"] = float(replay.chest_deflection_mm)


def run_batch(samples: pd.DataFrame, buck_config: dict, pulse_basis, rib_cage=None) -> pd.DataFrame:
    """One row per sample (PEAK_COLUMNS), reusing one DIRECT client for the whole batch."""
    records = samples.to_dict("records")
    for rec in records:
        check_sample(rec)
    client = new_client()
    rows = []
    try:
        for i, rec in enumerate(records):
            rec.setdefault("sample", i)
            try:
                result = run_sample(rec, buck_config, pulse_basis, client=client, rib_cage=rib_cage)
                rows.append(result.peaks)
            except (NumericalFailure, FloatingPointError, ValueError, np.linalg.LinAlgError) as err:
                peaks = _peaks_template(int(rec["sample"]))
                peaks["status"] = f"failed: {err}"
                rows.append(peaks)
    finally:
        client.disconnect()
    table = pd.DataFrame(rows, columns=PEAK_COLUMNS)
    table["side_structure_contact"] = table["side_structure_contact"].astype(bool)
    return table


def run_batch_from_files(
    samples: pd.DataFrame, buck_path, basis_path, ribcage_path
) -> pd.DataFrame:
    """run_batch with the buck config, pulse basis and rib cage read from their files (the
    workflow's batch rules)."""
    from ..pulse import load_pulse_basis
    from ..ribcage import RibCage

    cage = RibCage.from_config(ribcage_path)
    return run_batch(samples, load_buck_config(buck_path), load_pulse_basis(basis_path), cage)


def write_batch(peaks: pd.DataFrame, path, log) -> None:
    """The batch's peaks table to parquet, one status line per sample to `log`."""
    peaks.to_parquet(path, index=False)
    for row in peaks.itertuples():
        print(f"sample {row.sample}: {row.status} ({row.runtime_s:.2f} s)", file=log)
