"""Rib cage configuration: read config/ribcage.yaml, apply the free parameters, convert to SI."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

MM = 1.0e-3
MPA = 1.0e6
GPA = 1.0e9
N_LEVELS = 12
N_STERNAL = 7  # ribs 1-7 reach the sternum through their own cartilage

DEFAULT_CONFIG = Path(__file__).resolve().parents[4] / "config" / "ribcage.yaml"


@dataclass(frozen=True)
class Section:
    """Beam section: axial and bending stiffness and the lever arms used for strain (SI)."""

    youngs_modulus_pa: float
    area_m2: float
    inertia_in_m4: (
        float  # bending in the rib's own plane (lever across the pleural-cutaneous width)
    )
    inertia_out_m4: (
        float  # bending out of the rib plane (lever across the superior-inferior height)
    )
    lever_in_m: float  # neutral axis to the cortical mid-layer, in-plane bending
    lever_out_m: float


def hollow_ellipse(e_pa: float, height_m: float, width_m: float, wall_m: float) -> Section:
    """Cortical shell of an elliptical rib section; levers to the shell's mid-thickness."""
    a, b = 0.5 * height_m, 0.5 * width_m  # semi-axes: superior-inferior, pleural-cutaneous
    t = min(wall_m, 0.95 * min(a, b))
    ai, bi = a - t, b - t
    return Section(
        youngs_modulus_pa=e_pa,
        area_m2=np.pi * (a * b - ai * bi),
        inertia_in_m4=0.25 * np.pi * (a * b**3 - ai * bi**3),
        inertia_out_m4=0.25 * np.pi * (a**3 * b - ai**3 * bi),
        lever_in_m=b - 0.5 * t,
        lever_out_m=a - 0.5 * t,
    )


def solid_ellipse(e_pa: float, height_m: float, width_m: float) -> Section:
    a, b = 0.5 * height_m, 0.5 * width_m
    return Section(e_pa, np.pi * a * b, 0.25 * np.pi * a * b**3, 0.25 * np.pi * a**3 * b, b, a)


def solid_rectangle(e_pa: float, width_m: float, thickness_m: float) -> Section:
    """Sternum: in-plane = sagittal bending (lever across the thickness)."""
    return Section(
        e_pa,
        width_m * thickness_m,
        width_m * thickness_m**3 / 12.0,
        thickness_m * width_m**3 / 12.0,
        0.5 * thickness_m,
        0.5 * width_m,
    )


@dataclass(frozen=True)
class CageParams:
    """Everything the geometry and the network need, in SI units."""

    geometry: dict  # per-level arrays in m (see geometry.build_geometry)
    bone: Section  # lateral (mid-rib) section; see bone_section for the regional variation
    bone_dims: tuple[float, float, float, float]  # E (Pa), height, width, wall (m) of `bone`
    regional_fraction: np.ndarray
    regional_moment_nm: np.ndarray
    level_dims: dict  # rib level -> (E, height, width, wall) where a level differs from `bone`
    cartilage: Section
    sternum: Section
    poisson_ratio: float
    cortex_yield_pa: float  # bilinear cortex of the yielding joints (yielding.py)
    cortex_ultimate_pa: float
    cortex_ultimate_strain: float
    costovertebral_nm_per_rad: float
    intercostal_n_per_m: float
    intercostal_max_gap_m: float
    visceral_stiffness_n_per_m3: float
    abdominal_stiffness_n_per_m3: float
    flesh_modulus_pa: float
    areal_density_kg_per_m2: float
    visceral_damping_ns2_per_m4: float  # quadratic dashpots per area: force c |v| v
    visceral_damping_linear_speed_mps: float  # the implicit step's linearisation speed
    structural_damping_beta_s: float
    max_displacement_m: float
    free: dict  # the free-parameter values in use
    # one-sided support of the costal arch by the abdominal contents beyond an inward depth
    # (0 stiffness: off)
    abdominal_bottoming_onset_m: float = 0.0
    abdominal_bottoming_n_per_m3: float = 0.0
    thoracic_bottoming_onset_m: float = float("inf")  # the same support for every other node
    # x of the vertebral bodies' front: the thoracic onset is scaled by each node's room to it
    # (nan: the same onset everywhere)
    vertebral_front_x_m: float = float("nan")
    # the thoracic inlet's depth from the jugular notch back to the T1 body (nan: no inlet)
    thoracic_inlet_depth_m: float = float("nan")


def read_config(source: str | Path | dict | None = None) -> dict:
    """The raw ribcage config as a dict (a path, an already loaded dict, or the default file)."""
    if source is None:
        source = DEFAULT_CONFIG
    if isinstance(source, dict):
        return source
    with open(source) as handle:
        return yaml.safe_load(handle)


def _levels(values, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.shape != (N_LEVELS,):
        raise ValueError(
            f"ribcage config: geometry.{name} needs {N_LEVELS} values, got {arr.shape}"
        )
    return arr


def free_parameter_values(cfg: dict, overrides: dict | None = None) -> dict:
    """Nominal free parameters with `overrides` applied; unknown names or out-of-bounds values raise."""
    spec = cfg["free_parameters"]
    for name, entry in spec.items():
        if not isinstance(entry, dict) or "nominal" not in entry or "bounds" not in entry:
            raise ValueError(
                f"ribcage config: free_parameters.{name} needs 'nominal' and 'bounds', "
                f"got {entry!r}"
            )
    values = {name: float(entry["nominal"]) for name, entry in spec.items()}
    for name, value in (overrides or {}).items():
        if name not in spec:
            raise ValueError(
                f"unknown rib cage free parameter {name!r}; expected one of {list(spec)}"
            )
        lo, hi = (float(b) for b in spec[name]["bounds"])
        if not lo <= float(value) <= hi:
            raise ValueError(
                f"rib cage free parameter {name}={value} outside its bounds [{lo}, {hi}]"
            )
        values[name] = float(value)
    return values


def build_params(cfg: dict, overrides: dict | None = None) -> CageParams:
    free = free_parameter_values(cfg, overrides)
    geometry = _geometry_si(cfg)
    b = cfg["section"]["bone"]
    bone_dims, level_dims = _bone_dims(b, free)
    frac, moment = _regional_strength(b)
    cartilage, sternum = _cartilage_and_sternum(cfg["section"], free)
    soft = _soft_tissue(cfg["soft_tissue"], free)
    return CageParams(
        geometry=geometry,
        bone=hollow_ellipse(*bone_dims),
        bone_dims=bone_dims,
        regional_fraction=frac,
        regional_moment_nm=moment,
        level_dims=level_dims,
        cartilage=cartilage,
        sternum=sternum,
        poisson_ratio=float(b["poisson_ratio"]),
        cortex_yield_pa=_number(b, "yield_stress_mpa", True, "section.bone") * 1e6,
        cortex_ultimate_pa=_number(b, "ultimate_stress_mpa", True, "section.bone") * 1e6,
        cortex_ultimate_strain=_number(b, "ultimate_strain_pct", True, "section.bone") / 100.0,
        costovertebral_nm_per_rad=float(cfg["joints"]["costovertebral_stiffness_nm_per_rad"])
        * free["costovertebral_stiffness_scale"],
        max_displacement_m=float(cfg["integrator"]["max_displacement_mm"]) * MM,
        free=free,
        **soft,
    )


def _geometry_si(cfg: dict) -> dict:
    """The geometry section in SI (the per-level arrays checked for 12 values)."""
    g = cfg["geometry"]
    st = g["sternum"]
    attach = np.asarray(st["attach_z_mm"], float)
    if attach.shape != (N_STERNAL,):
        raise ValueError("ribcage config: geometry.sternum.attach_z_mm needs 7 values (ribs 1-7)")
    geometry = {
        "head_z_top_m": g["head_z_top_mm"] * MM,
        "level_spacing_m": g["level_spacing_mm"] * MM,
        "head_x_m": g["head_x_mm"] * MM,
        "head_y_m": g["head_y_mm"] * MM,
        "bone_segment_m": g["bone_segment_mm"] * MM,
        "cartilage_segment_m": g["cartilage_segment_mm"] * MM,
        "soft_tissue_m": g["soft_tissue_mm"] * MM,
        "anterior_skin_radius_m": g["anterior_skin_radius_mm"] * MM,
        "max_soft_tissue_m": g["max_soft_tissue_mm"] * MM,
        "chest_depth_m": g["chest_depth_mm"] * MM,
        "sternum_width_m": cfg["section"]["sternum"]["width_mm"] * MM,
        "notch_z_m": st["notch_z_mm"] * MM,
        "attach_z_m": attach * MM,
        "xiphoid_tip_z_m": st["xiphoid_tip_z_mm"] * MM,
        "clavicle_sternal_end_y_m": g["clavicle"]["sternal_end_y_mm"] * MM,
        "clavicle_acromion_y_m": g["clavicle"]["acromion_y_mm"] * MM,
        "costal_margin_join": {int(k): int(v) for k, v in g["costal_margin_join"].items()},
        "costal_margin_join_fraction": float(g["costal_margin_join_fraction"]),
        "interchondral_levels": [tuple(int(v) for v in pair) for pair in g["interchondral_levels"]],
    }
    for name in (
        "angle_x_mm",
        "angle_y_mm",
        "widest_x_mm",
        "half_breadth_mm",
        "anterior_x_mm",
        "drop_mm",
    ):
        geometry[name.replace("_mm", "_m")] = _levels(g[name], name) * MM
    geometry["bone_arc_length_m"] = (
        _levels(g["bone_arc_length_mm"], "bone_arc_length_mm") * MM * float(g["arc_length_scale"])
    )
    return geometry


def _bone_dims(b: dict, free: dict) -> tuple[tuple, dict]:
    """(E, height, width, wall) of the lateral bone section, and of each level that differs."""
    s = free["section_scale"]
    bone_dims = (
        b["youngs_modulus_gpa"] * GPA,
        b["height_mm"] * MM * s,
        b["width_mm"] * MM * s,
        b["cortical_thickness_mm"] * MM * free["cortical_thickness_scale"],
    )
    level_dims = {
        int(level): (
            bone_dims[0],
            dims.get("height_mm", b["height_mm"]) * MM * s,
            dims.get("width_mm", b["width_mm"]) * MM * s,
            bone_dims[3],
        )
        for level, dims in (b.get("level_overrides") or {}).items()
    }
    return bone_dims, level_dims


def _regional_strength(b: dict) -> tuple[np.ndarray, np.ndarray]:
    """Arc fractions and the peak bending moments there (see bone_section)."""
    frac = np.asarray(b["regional_arc_fraction"], float)
    moment = np.asarray(b["regional_peak_moment_nm"], float)
    if frac.shape != moment.shape or np.any(np.diff(frac) <= 0) or np.any(moment <= 0):
        raise ValueError("ribcage config: regional_arc_fraction must rise, with positive moments")
    return frac, moment


def _cartilage_and_sternum(sec: dict, free: dict) -> tuple[Section, Section]:
    c = sec["cartilage"]
    cartilage = solid_ellipse(
        c["youngs_modulus_mpa"] * MPA * free["cartilage_stiffness_scale"],
        c["height_mm"] * MM,
        c["width_mm"] * MM,
    )
    t = sec["sternum"]
    sternum = solid_rectangle(
        t["youngs_modulus_gpa"] * GPA, t["width_mm"] * MM, t["thickness_mm"] * MM
    )
    return cartilage, sternum


def _number(section: dict, key: str, positive: bool = False, where: str = "soft_tissue") -> float:
    """section[key] as a float >= 0 (> 0 if positive), or a ValueError naming where.key."""
    if key not in section:
        raise ValueError(f"ribcage config: {where}.{key} is missing")
    value = float(section[key])
    if not (value > 0.0 if positive else value >= 0.0):
        kind = "positive" if positive else "non-negative"
        raise ValueError(f"ribcage config: {where}.{key} must be a {kind} number")
    return value


def _soft_tissue(soft: dict, free: dict) -> dict:
    """The CageParams fields of the soft-tissue section: membranes, supports, flesh, damping."""
    omega_ref = 2.0 * np.pi * float(soft["structural_damping_frequency_hz"])
    zeta = free["structural_damping_ratio"]
    return dict(
        intercostal_n_per_m=float(soft["intercostal_membrane_n_per_m"])
        * free["intercostal_stiffness_scale"],
        intercostal_max_gap_m=float(soft["intercostal_max_gap_mm"]) * MM,
        visceral_stiffness_n_per_m3=float(soft["visceral_stiffness_n_per_m3"]),
        abdominal_stiffness_n_per_m3=float(soft["abdominal_stiffness_n_per_m3"]),
        flesh_modulus_pa=float(soft["flesh_modulus_kpa"]) * 1e3,
        areal_density_kg_per_m2=float(soft["areal_density_kg_per_m2"]),
        visceral_damping_ns2_per_m4=_number(soft, "visceral_damping_ns2_per_m4")
        * free["visceral_damping_scale"],
        visceral_damping_linear_speed_mps=_number(
            soft, "visceral_damping_linear_speed_mps", positive=True
        ),
        structural_damping_beta_s=2.0 * zeta / omega_ref,
        abdominal_bottoming_onset_m=float(soft.get("abdominal_bottoming_onset_mm", 0.0)) * MM,
        abdominal_bottoming_n_per_m3=float(soft.get("abdominal_bottoming_n_per_m3", 0.0)),
        thoracic_bottoming_onset_m=float(soft.get("thoracic_bottoming_onset_mm", float("inf")))
        * MM,
        vertebral_front_x_m=float(soft.get("vertebral_front_x_mm", float("nan"))) * MM,
        thoracic_inlet_depth_m=float(soft.get("thoracic_inlet_depth_mm", float("nan"))) * MM,
    )


def bone_section(p: CageParams, arc_fraction: float, level: int) -> Section:
    """Rib section of a level at a position along its bony arc (0 = head, 1 = junction).

    Sizes scale with sqrt(peak moment / lateral peak moment): for a thin cortical wall the
    section modulus grows with the square of the size, so bending strength follows the
    published regional peak moments.
    """
    moment = np.interp(arc_fraction, p.regional_fraction, p.regional_moment_nm)
    lateral = np.interp(0.5, p.regional_fraction, p.regional_moment_nm)
    scale = np.sqrt(moment / lateral)
    e, h, w, t = p.level_dims.get(level, p.bone_dims)
    return hollow_ellipse(e, h * scale, w * scale, t)
