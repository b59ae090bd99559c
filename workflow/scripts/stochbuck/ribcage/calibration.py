"""PMHS calibration checks of the rib cage: hub and belt stiffness, pendulum impacts, risk vs deflection.

Each function runs one standard load case on a RibCage (which it resets) and returns plain
numbers, so tests, docs/ribcage.md and the benchmark use the same definitions:

  hub_indentation   quasi-static 152 mm hub on the mid-sternum along the sternal normal
                    (Cavanaugh et al. 1988: 6-10 N/mm over 25 mm of hub stroke);
  belt_loading      quasi-static diagonal belt from the outboard shoulder across the sternum to
                    the inboard lower ribs, ends pulled posteriorly (table-top loading, Kent et al.
                    2003/2004: diagonal belt about 3x stiffer than the hub);
  belt_ramp         the same diagonal belt driven dynamically: the mid-sternal deflection ramped
                    at a set rate and held (Kent et al. 2004 loaded the belt with a hydraulic
                    actuator; Salzar et al. 2009 ramp-hold tests at 0.5-1.2 m/s);
  hub_ramp_secant_n_per_mm  the 152 mm hub driven into the chest at a set rate, spine fixed
                    (Kent et al. 2004 table-top hub tests);
  pendulum_impact   rigid impactor of given mass and speed against a free-back thorax whose spine
                    is a rigid mass (Kroell et al. 1971/1974 hub impacts; `haffner_impact`,
                    Haffner et al. 1996 lower thorax impacts; `viano_impact`, Viano et al. 1989
                    side impacts);
  deflection_at_risk  chest deflection (% of chest depth) at which P(NFR >= 1) reaches a level for
                    an age, scaling a static load case (Kent et al. 2003: 50 % at ~35 % for age 30,
                    ~13 % for age 70);
  calibrate_costovertebral  the costovertebral stiffness whose static diagonal belt reaches
                    50 % risk of any fracture at Kent et al. 2003's deflection (the calibration
                    of docs/calibration.md), searched within its config bounds;
  belt_at_deflection  the quasi-static diagonal belt whose tension gives a set mid-sternal
                    deflection (% of chest depth): its rib strains against the gauge strains at
                    fracture of Duma et al. 2005's table-top belt tests (1.1-2.5 %, every
                    fracture within 35 % compression).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from .. import risk
from .cage import RibCage
from .loads import BeltLoad, BeltState, HubLoad
from .params import read_config

# The actuator of belt_ramp: a stiff spring (N/m) between the prescribed and the actual
# mid-sternal deflection sets the belt tension, so the deflection follows the ramp to within
# ~2 mm at 5 kN (a displacement-controlled test) while the load stays an explicit belt tension.
RAMP_ACTUATOR_N_PER_M = 2.0e6
MAX_DEFLECTION_FRACTION = 0.6  # beyond 60 % of chest depth the risk search gives up
HUB_DIAMETER_M = 0.152  # Kroell / Cavanaugh hub (6 in)
LOBDELL_BODY_MASS_KG = 27.2  # Lobdell et al. 1973: effective mass behind the chest wall
# Table-top diagonal belt (chosen, thorax frame): from the upper outboard chest across the sternum
# to the inboard costal margin; the ends leave the chest at its anterolateral edges and are pulled
# posteriorly (towards the table), so the belt wraps the chest and carries no shoulder load.
DIAGONAL_BELT_PATH_M = np.array(
    [
        [-1.00, 0.17, 0.11],
        [0.05, 0.12, 0.07],
        [0.12, 0.00, -0.04],
        [0.10, -0.10, -0.14],
        [-1.00, -0.15, -0.20],
    ]
)


def sternal_normal(cage: RibCage) -> np.ndarray:
    """Outward unit normal of the sternum in the sagittal plane at the mid-sternum."""
    xs = cage.geometry.x0_m[cage.geometry.sternum]
    tangent = xs[-1] - xs[0]
    normal = np.array([-tangent[2], 0.0, tangent[0]])
    return normal / np.linalg.norm(normal)


def first_contact(cage: RibCage, axis_point: np.ndarray, direction: np.ndarray, diameter_m: float):
    """Face centre at which a flat disc travelling along `direction` first touches the skin."""
    geom = cage.geometry
    rel = geom.skin0_m - axis_point
    along = rel @ direction
    radial = np.linalg.norm(rel - np.outer(along, direction), axis=1)
    under = (radial <= 0.5 * diameter_m) & (geom.normal @ direction < 0.0)
    if not np.any(under):
        raise ValueError("the impactor axis misses the chest")
    return axis_point + along[under].min() * direction


@dataclass(frozen=True)
class StaticCase:
    force_n: float  # applied load along the loading direction (belt: total posterior pull)
    stroke_mm: float  # hub travel from first contact (hub only; NaN for the belt)
    deflection_mm: float  # mid-sternal skeletal deflection along x relative to the spine
    rib_strain: np.ndarray  # (24,)
    converged: bool

    @property
    def stiffness_n_per_mm(self) -> float:
        """Force over chest deflection (the same measure for every load case)."""
        return self.force_n / self.deflection_mm

    @property
    def stroke_stiffness_n_per_mm(self) -> float:
        """Hub force over hub stroke (Cavanaugh's quasi-static measure, flesh included)."""
        return self.force_n / self.stroke_mm


def _hub_approach(
    cage: RibCage,
    diameter_m: float,
    centre_yz_m: tuple[float, float] | None = None,
    direction: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Reset the cage; the hub's face centre at first skin contact and its unit direction of
    travel (default: onto the mid-sternum along the inward sternal normal)."""
    cage.reset()
    d = -sternal_normal(cage) if direction is None else np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    centre = cage.mid_sternum_m if centre_yz_m is None else np.array([0.0, *centre_yz_m])
    return first_contact(cage, centre, d, diameter_m), d


def hub_indentation(
    cage: RibCage,
    stroke_m: float = 0.025,
    diameter_m: float = HUB_DIAMETER_M,
    centre_yz_m: tuple[float, float] | None = None,
    direction: np.ndarray | None = None,
) -> StaticCase:
    """Quasi-static rigid hub pushed `stroke_m` past first skin contact."""
    c0, d = _hub_approach(cage, diameter_m, centre_yz_m, direction)
    result = cage.solve_static(HubLoad(c0 + stroke_m * d, d, diameter_m))
    return StaticCase(
        force_n=float(result.load.force_n @ d),
        stroke_mm=stroke_m * 1e3,
        deflection_mm=result.chest_deflection_mm,
        rib_strain=result.rib_strain,
        converged=result.converged,
    )


def belt_loading(
    cage: RibCage, tension_n: float, path_m: np.ndarray = DIAGONAL_BELT_PATH_M
) -> StaticCase:
    """Quasi-static belt of tension T; force = its posterior pull on the body (cage + shoulder)."""
    cage.reset()
    result = cage.solve_static(BeltLoad(path_m, tension_n))
    return StaticCase(
        force_n=float(-result.load.force_n[0]),
        stroke_mm=float("nan"),
        deflection_mm=result.chest_deflection_mm,
        rib_strain=result.rib_strain,
        converged=result.converged,
    )


@dataclass(frozen=True)
class ImpactResult:
    t_s: np.ndarray
    force_n: np.ndarray  # impactor contact force
    stroke_mm: np.ndarray  # impactor travel relative to the spine since first contact
    deflection_mm: np.ndarray  # mid-sternal skeletal deflection along x
    peak_rib_strain: np.ndarray  # (24,)
    status: str

    @property
    def peak_force_n(self) -> float:
        return float(self.force_n.max())

    @property
    def peak_stroke_mm(self) -> float:
        return float(self.stroke_mm.max())


@dataclass(frozen=True)
class RampResult:
    t_s: np.ndarray
    force_n: np.ndarray  # the belt's posterior pull on the body (cage + shoulder), as belt_loading
    deflection_mm: np.ndarray  # mid-sternal skeletal deflection along x
    ramp_end_s: float

    def index_at(self, t_s: float) -> int:
        """The first record at or after t_s."""
        k = int(np.searchsorted(self.t_s, t_s))
        if k >= self.t_s.size:
            raise ValueError(f"the run ends before {t_s} s")
        return k

    @property
    def secant_n_per_mm(self) -> float:
        """Force over deflection at the end of the ramp."""
        k = self.index_at(self.ramp_end_s)
        return float(self.force_n[k] / self.deflection_mm[k])

    def relaxed_fraction(self, hold_s: float) -> float:
        """Force `hold_s` into the hold over the force at the end of the ramp."""
        at_end = self.index_at(self.ramp_end_s)
        return float(self.force_n[self.index_at(self.ramp_end_s + hold_s)] / self.force_n[at_end])


def belt_ramp(
    cage: RibCage,
    rate_mps: float,
    deflection_m: float = 0.04,
    hold_s: float = 0.1,
    path_m: np.ndarray = DIAGONAL_BELT_PATH_M,
    dt_s: float = 1.0e-4,
) -> RampResult:
    """Table-top diagonal belt, displacement-controlled: the mid-sternal deflection is ramped at
    `rate_mps` to `deflection_m` and held for `hold_s`; the spine is fixed. The belt tension
    comes from the actuator spring acting on the deflection error (half of it per belt end)."""
    if rate_mps <= 0.0 or deflection_m <= 0.0:
        raise ValueError("belt_ramp needs a positive rate_mps and deflection_m")
    cage.reset()
    state, ramp_end_s = BeltState(), deflection_m / rate_mps
    n = int(np.ceil((ramp_end_s + hold_s) / dt_s - 1e-9))  # the run covers the ramp's end
    t, force, defl = (np.zeros(n) for _ in range(3))
    for k in range(n):
        target_m = min(rate_mps * k * dt_s, deflection_m)
        error_m = target_m - cage.chest_deflection_mm(peak=False) * 1e-3
        tension_n = 0.5 * RAMP_ACTUATOR_N_PER_M * max(error_m, 0.0)
        cage.step(dt_s, BeltLoad(path_m, tension_n, state=state))
        t[k], force[k] = (k + 1) * dt_s, float(-cage.last_load.force_n[0])
        defl[k] = cage.chest_deflection_mm(peak=False)
        if not cage.ok:
            raise RuntimeError(f"belt_ramp: the rib cage failed ({cage.status})")
    return RampResult(t, force, defl, ramp_end_s)


def hub_ramp_secant_n_per_mm(
    cage: RibCage, rate_mps: float, stroke_m: float = 0.04, dt_s: float = 1.0e-4
) -> float:
    """Table-top hub, displacement-controlled: the 152 mm hub driven along the sternal normal
    from first skin contact at `rate_mps`, spine fixed; its force over its stroke (N/mm) when
    the stroke reaches `stroke_m` (the measure of Kent et al. 2004's hub displacement)."""
    if rate_mps <= 0.0 or stroke_m <= 0.0:
        raise ValueError("hub_ramp_secant_n_per_mm needs a positive rate_mps and stroke_m")
    c0, d = _hub_approach(cage, HUB_DIAMETER_M)
    n = int(round(stroke_m / rate_mps / dt_s))
    for k in range(n):
        cage.step(dt_s, HubLoad(c0 + stroke_m * (k + 1) / n * d, d, HUB_DIAMETER_M))
        if not cage.ok:
            raise RuntimeError(f"hub_ramp_secant_n_per_mm: the rib cage failed ({cage.status})")
    return float(cage.last_load.force_n @ d) / (stroke_m * 1e3)


def pendulum_impact(
    cage: RibCage,
    mass_kg: float,
    speed_mps: float,
    diameter_m: float = HUB_DIAMETER_M,
    centre_yz_m: tuple[float, float] | None = None,
    direction: np.ndarray | None = None,
    body_mass_kg: float = LOBDELL_BODY_MASS_KG,
    duration_s: float = 0.08,
    dt_s: float = 1.0e-4,
) -> ImpactResult:
    """Rigid flat impactor against the chest; the spine is a free rigid mass (translation only).

    The cage runs in the spine frame, which accelerates with the reaction the cage passes on;
    the body mass includes the cage's own mass, as the buck's thorax does.
    """
    c0, d = _hub_approach(cage, diameter_m, centre_yz_m, direction)
    s_rel, v_imp, v_body, a_body = 0.0, speed_mps, 0.0, 0.0
    n = int(round(duration_s / dt_s))
    t, force, stroke, defl = (np.zeros(n) for _ in range(4))
    for k in range(n):
        reaction, _ = cage.step(dt_s, HubLoad(c0 + s_rel * d, d, diameter_m), a_body * d)
        f = float(cage.last_load.force_n @ d)
        v_imp -= f / mass_kg * dt_s
        a_body = float(reaction @ d) / body_mass_kg
        v_body += a_body * dt_s
        s_rel += (v_imp - v_body) * dt_s
        t[k], force[k], stroke[k] = (k + 1) * dt_s, f, s_rel * 1e3
        defl[k] = cage.chest_deflection_mm(peak=False)
        if s_rel < -0.005 or not cage.ok:  # impactor has left the chest
            t, force, stroke, defl = t[: k + 1], force[: k + 1], stroke[: k + 1], defl[: k + 1]
            break
    return ImpactResult(t, force, stroke, defl, cage.peak_rib_strain_array(), cage.status)


def haffner_impact(cage: RibCage) -> ImpactResult:
    """Haffner et al. 1996's lower-thorax pendulum: 23.5 kg at 4.3 m/s, a 150 mm face on the
    lower inboard (right) anterior thorax, along -x."""
    return pendulum_impact(
        cage, 23.5, 4.3, 0.150, centre_yz_m=(-0.07, -0.12), direction=np.array([-1.0, 0.0, 0.0])
    )


def viano_impact(cage: RibCage) -> ImpactResult:
    """Viano et al. 1989's side pendulum: 23.4 kg at 4.4 m/s, a 150 mm face at the xiphoid,
    from the outboard side 30 deg forward of lateral (the saferhbm/validation set-up)."""
    angle = np.radians(30.0)
    toward_spine = np.array([-np.sin(angle), -np.cos(angle), 0.0])
    return pendulum_impact(
        cage, 23.4, 4.4, 0.150, centre_yz_m=(0.0, -0.125), direction=toward_spine
    )


def any_fracture_probability(
    rib_strain: np.ndarray, age_years: float, fit: risk.WeibullFit
) -> float:
    """P(NFR >= 1) for the 24 rib strains at an age (Poisson-binomial of independent ribs)."""
    p = risk.rib_fracture_probability(np.asarray(rib_strain), age_years, fit)
    return float(1.0 - risk.poisson_binomial_pmf(p)[0])


def deflection_at_risk(
    cage: RibCage,
    age_years: float,
    case: str = "belt",
    probability: float = 0.5,
    fit: risk.WeibullFit | None = None,
) -> float:
    """Chest deflection (% of chest depth) at which P(NFR >= 1) = `probability`.

    case "belt": the diagonal belt; "hub": the 152 mm hub. The load is found by root search on
    static solutions, so contact and wrapping nonlinearities are kept. nan when the risk is not
    reached before the chest is crushed flat or bottoms out on its contents (more load, no more
    sternal deflection).
    """
    fit = risk.fit_weibull() if fit is None else fit
    depth_mm = cage.geometry.chest_depth_m * 1e3

    @functools.cache  # the bracket and the root search ask for the same levels again
    def solve(level: float) -> StaticCase:
        if case == "belt":
            return belt_loading(cage, level)
        if case == "hub":
            return hub_indentation(cage, level)
        raise ValueError(f"unknown load case {case!r}; expected 'belt' or 'hub'")

    def excess(level: float) -> float:
        return any_fracture_probability(solve(level).rib_strain, age_years, fit) - probability

    lo = 100.0 if case == "belt" else 0.002
    if excess(lo) > 0.0:
        return float("nan")
    bracket = _doubling_bracket(
        excess, lambda level: solve(level).deflection_mm, lo, MAX_DEFLECTION_FRACTION * depth_mm
    )
    if bracket is None:
        return float("nan")
    level = optimize.brentq(excess, *bracket, xtol=1e-3 * bracket[0])
    return solve(level).deflection_mm / depth_mm * 100.0


@dataclass(frozen=True)
class JointCalibration:
    scale: float  # on joints.costovertebral_stiffness_nm_per_rad
    stiffness_nm_per_rad: float
    deflection_pct: float  # the belt's 50 % risk deflection there (% of chest depth)
    residual_pct: float  # deflection_pct - target (points of chest depth)
    at_bound: bool  # no root inside the bounds: the bound nearer the target


def calibrate_costovertebral(
    cfg: dict | None = None, age_years: float = 30.0, target_pct: float = 35.0, fit=None
) -> JointCalibration:
    """The costovertebral stiffness scale (config free_parameters bounds) at which the static
    diagonal belt reaches 50 % risk of any fracture at `target_pct` of chest depth at
    `age_years` (Kent et al. 2003: 35 % at 30). A stiffer rib head strains the ribs more per
    deflection, so the risk deflection falls with the scale: Brent's root search between the
    bounds, or the bound nearer the target when the target lies outside their range."""
    cfg = read_config() if cfg is None else cfg
    fit = risk.fit_weibull() if fit is None else fit
    nominal = float(cfg["joints"]["costovertebral_stiffness_nm_per_rad"])

    @functools.cache
    def residual(scale: float) -> float:
        cage = RibCage.from_config(cfg, overrides={"costovertebral_stiffness_scale": scale})
        return deflection_at_risk(cage, age_years, "belt", fit=fit) - target_pct

    lo, hi = (float(b) for b in cfg["free_parameters"]["costovertebral_stiffness_scale"]["bounds"])
    if residual(lo) * residual(hi) > 0.0:
        scale, at_bound = (lo if abs(residual(lo)) < abs(residual(hi)) else hi), True
    else:
        scale, at_bound = optimize.brentq(residual, lo, hi, xtol=1e-3), False
    return JointCalibration(
        scale, scale * nominal, residual(scale) + target_pct, residual(scale), at_bound
    )


def _doubling_bracket(excess, deflection_mm, lo: float, max_deflection_mm: float):
    """(lo, hi) with excess(hi) >= 0, doubling the load from lo; None when the chest is crushed
    past max_deflection_mm or has bottomed out on its contents first (more load, no more
    sternal deflection)."""
    hi = 2.0 * lo
    while excess(hi) < 0.0:
        reached = deflection_mm(hi)
        if reached > max_deflection_mm or reached <= deflection_mm(lo):
            return None
        lo, hi = hi, 2.0 * hi
    return lo, hi


def belt_at_deflection(cage: RibCage, deflection_pct: float) -> StaticCase:
    """The quasi-static diagonal belt (belt_loading) whose tension gives a mid-sternal
    deflection of deflection_pct % of the chest depth (Brent's root on the tension, to 0.01 mm).
    ValueError when the deflection is not in (0, MAX_DEFLECTION_FRACTION) of the depth."""
    depth_mm = cage.geometry.chest_depth_m * 1e3
    target_mm = deflection_pct / 100.0 * depth_mm
    if not 0.0 < target_mm < MAX_DEFLECTION_FRACTION * depth_mm:
        raise ValueError(
            f"deflection_pct must lie in (0, {100 * MAX_DEFLECTION_FRACTION:.0f}) % of the "
            f"chest depth, got {deflection_pct}"
        )

    @functools.cache
    def solve(tension_n: float) -> StaticCase:
        return belt_loading(cage, tension_n)

    def excess(tension_n: float) -> float:
        return solve(tension_n).deflection_mm - target_mm

    bracket = _doubling_bracket(
        excess, lambda tension_n: solve(tension_n).deflection_mm, 10.0,
        MAX_DEFLECTION_FRACTION * depth_mm,
    )  # fmt: skip
    if bracket is None:
        raise ValueError(f"the diagonal belt cannot deflect the chest by {deflection_pct} %")
    tension = optimize.brentq(excess, *bracket, xtol=1e-6, rtol=1e-10)
    return solve(tension)
