"""Lumped-mass frontal crash model and a synthetic EDR pulse library.

The thesis derived its pulse-shape basis from 649 NASS/CDS EDR records, which this project does
not have. This module generates a stand-in library from a one-degree-of-freedom crash model so
that the shape analysis of `stochbuck.pulse` has documented input.

Model (relative crush x between the vehicle and its partner, closing speed v):

    mu * dv/dt = -F,   dx/dt = v,   mu = m1 m2 / (m1 + m2)   (rigid barrier: mu = m1)

Loading (v > 0): each front structure has a force-deflection law (`FrontStructure`): rail
folding at a mean crush force with an initial buckling overshoot, progressive stiffening
k1 x + k3 x^3, and an engine stack-up that rises and then collapses. The law is scaled by the
engaged share of the structure, s = overlap (a narrow overlap engages one rail and is soft).
Two vehicles: their structures act in series (see `_pair_force_law`). A viscous term c v adds
the strain-rate resistance that makes real pulses rise steeply at contact. Unloading (v < 0):
elastic with a high unloading stiffness from the maximum crush,
F = F_max - k_unload (x_max - x), which gives the small restitution of real crashes
(coefficient 0.12-0.24 in the library, 10-90 %) and ends the pulse
when F reaches 0.

Vehicle-1 (the subject car) compartment deceleration is F / m1. Time zero is first contact;
the EDR record samples delta-V(t) every 10 ms from there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

KMH_TO_MPS = 1.0 / 3.6
EDR_STEP_S = 0.010
FINE_STEP_S = 1.0e-4
# The force law is piecewise smooth on a 1 mm table; 1 ms steps with tight tolerances resolve
# the 50-150 ms pulses (dense output then gives the fine 0.1 ms pulse).
ODE_MAX_STEP_S = 1.0e-3


def _hump(u):
    """u exp(1 - u) for u > 0, else 0: rises to 1 at u = 1 and decays (a collapse)."""
    u = np.maximum(np.asarray(u, dtype=float), 0.0)
    return u * np.exp(1.0 - u)


@dataclass(frozen=True)
class FrontStructure:
    """Force-deflection law of one front structure (full engagement), SI units.

    - The longitudinal rails fold at a mean crush force reached over `rail_rise_m`, after an
      initial buckling peak `rail_peak_ratio` times higher (the classic axial-crush behaviour
      of thin-walled tubes).
    - The crushed material stiffens progressively, k1 x + k3 x^3.
    - After `engine_gap_m` the engine block stacks up against the barrier and the firewall; its
      force rises to `engine_force_n` over `engine_stroke_m` and then falls as the engine
      mounts give way and the block is pushed down and back.
    """

    rail_force_n: float
    rail_peak_ratio: float
    rail_rise_m: float
    k1_n_per_m: float
    k3_n_per_m3: float
    engine_gap_m: float
    engine_force_n: float
    engine_stroke_m: float

    def monotone_force_n(self, crush_m):
        """The rising part of the law (mean folding force and stiffening)."""
        crush_m = np.maximum(np.asarray(crush_m, dtype=float), 0.0)
        return (
            self.rail_force_n * -np.expm1(-crush_m / self.rail_rise_m)
            + self.k1_n_per_m * crush_m
            + self.k3_n_per_m3 * crush_m**3
        )

    def collapse_force_n(self, crush_m):
        """The rise-and-collapse parts: rail buckling overshoot and engine stack-up."""
        crush_m = np.asarray(crush_m, dtype=float)
        overshoot_n = self.rail_force_n * (self.rail_peak_ratio - 1.0)
        return overshoot_n * _hump(crush_m / self.rail_rise_m) + self.engine_force_n * _hump(
            (crush_m - self.engine_gap_m) / self.engine_stroke_m
        )

    def force_n(self, crush_m):
        return self.monotone_force_n(crush_m) + self.collapse_force_n(crush_m)


@dataclass(frozen=True)
class CrashCase:
    """One frontal impact of vehicle 1 against a partner (partner_mass_kg None = rigid wall)."""

    mass_kg: float
    structure: FrontStructure
    partner_mass_kg: float | None
    partner_structure: FrontStructure | None
    overlap: float
    closing_speed_kmh: float
    damping_ratio: float
    unload_stiffness_factor: float


def _pair_force_law(case: CrashCase, crush_grid_m: np.ndarray) -> np.ndarray:
    """Loading force vs total crush of the colliding pair, tabulated on crush_grid_m.

    Barrier: the subject structure. Two vehicles: the rising parts act as springs in series
    (inverted on a common force grid, x_total(F) = x1(F) + x2(F)); the rise-and-collapse
    parts are those of the vehicle with the weaker rails, which crushes first, at the total
    crush (an approximation that avoids the snap-through of softening springs in series).
    """
    own = case.structure
    if case.partner_structure is None:
        return case.overlap * own.force_n(crush_grid_m)
    partner = case.partner_structure
    x_fine_m = np.linspace(0.0, crush_grid_m[-1], 4001)
    f_own = own.monotone_force_n(x_fine_m)
    f_partner = partner.monotone_force_n(x_fine_m)
    f_grid = np.linspace(0.0, min(f_own[-1], f_partner[-1]), 4001)
    x_total_m = np.interp(f_grid, f_own, x_fine_m) + np.interp(f_grid, f_partner, x_fine_m)
    weaker = own if own.rail_force_n <= partner.rail_force_n else partner
    series_n = np.interp(crush_grid_m, x_total_m, f_grid)
    return case.overlap * (series_n + weaker.collapse_force_n(crush_grid_m))


def simulate_crash(case: CrashCase, t_end_s: float = 0.4) -> dict:
    """Integrate one crash; returns fine time, deceleration and delta-V of vehicle 1."""
    reduced_mass_kg = _reduced_mass_kg(case)
    load_force_n = _loading_force_law(case, reduced_mass_kg)
    v0_mps = case.closing_speed_kmh * KMH_TO_MPS
    first = _loading_phase(load_force_n, reduced_mass_kg, v0_mps, t_end_s)
    if first.status != 1:
        raise RuntimeError(f"crash did not stop within {t_end_s} s (case {case})")
    t_stop_s = first.t_events[0][0]
    x_max_m = first.y_events[0][0][0]
    f_max_n = load_force_n(x_max_m, 0.0)
    secant_n_per_m = f_max_n / x_max_m
    k_unload_n_per_m = case.unload_stiffness_factor * secant_n_per_m
    second, unload_force_n = _unloading_phase(
        f_max_n, k_unload_n_per_m, x_max_m, reduced_mass_kg, t_stop_s, t_end_s
    )
    t_sep_s = second.t_events[0][0] if second.status == 1 else second.t[-1]
    t_fine_s, decel_mps2, dv_mps = _fine_pulse(
        first, second, load_force_n, unload_force_n, t_stop_s, t_sep_s, case.mass_kg
    )
    # Exact vehicle-1 delta-V from momentum: closing speed change times the mass share.
    v_sep_mps = second.sol(t_sep_s)[1]
    mass_share = reduced_mass_kg / case.mass_kg
    return {
        "t_s": t_fine_s,
        "decel_mps2": decel_mps2,
        "dv_mps": dv_mps,
        "duration_s": float(t_sep_s),
        "delta_v_momentum_mps": float((v0_mps - v_sep_mps) * mass_share),
        "max_crush_m": float(x_max_m),
    }


def _reduced_mass_kg(case: CrashCase) -> float:
    if case.partner_mass_kg is None:
        return case.mass_kg
    return case.mass_kg * case.partner_mass_kg / (case.mass_kg + case.partner_mass_kg)


def _loading_force_law(case: CrashCase, reduced_mass_kg: float):
    """Loading force F(x, v): the pair's force law on a 1 mm table plus the viscous term c v
    (v > 0), c at `damping_ratio` of critical for the law's initial stiffness."""
    crush_grid_m = np.linspace(0.0, 3.0, 3001)
    load_table_n = _pair_force_law(case, crush_grid_m)
    initial_stiffness_n_per_m = load_table_n[1] / crush_grid_m[1]
    damping_ns_per_m = (
        case.damping_ratio * 2.0 * np.sqrt(initial_stiffness_n_per_m * reduced_mass_kg)
    )

    def load_force_n(x_m, v_mps):
        static_n = np.interp(x_m, crush_grid_m, load_table_n)
        return static_n + damping_ns_per_m * np.maximum(v_mps, 0.0)

    return load_force_n


def _until(rhs, event, t_span_s, y0):
    """solve_ivp of (crush, closing speed) up to the first downward zero of event(t, y)."""
    event.terminal = True
    event.direction = -1
    return solve_ivp(
        rhs,
        t_span_s,
        y0,
        events=event,
        dense_output=True,
        max_step=ODE_MAX_STEP_S,
        rtol=1e-8,
        atol=1e-9,
    )


def _loading_phase(load_force_n, reduced_mass_kg: float, v0_mps: float, t_end_s: float):
    """From first contact until the closing speed reaches 0 (maximum crush)."""

    def loading(_t, y):
        return [y[1], -load_force_n(y[0], y[1]) / reduced_mass_kg]

    def stopped(_t, y):
        return y[1]

    return _until(loading, stopped, (0.0, t_end_s), [0.0, v0_mps])


def _unloading_phase(f_max_n, k_unload_n_per_m, x_max_m, reduced_mass_kg, t_stop_s, t_end_s):
    """Elastic unloading from the maximum crush until the force reaches 0 (separation); the
    solution and the unloading force law F(x)."""

    def unload_force_n(x_m):
        return np.maximum(f_max_n - k_unload_n_per_m * (x_max_m - x_m), 0.0)

    def unloading(_t, y):
        return [y[1], -unload_force_n(y[0]) / reduced_mass_kg]

    def separated(_t, y):
        return f_max_n - k_unload_n_per_m * (x_max_m - y[0])

    second = _until(unloading, separated, (t_stop_s, t_end_s), [x_max_m, 0.0])
    return second, unload_force_n


def _fine_pulse(first, second, load_force_n, unload_force_n, t_stop_s, t_sep_s, mass_kg):
    """Both phases on one fine grid: time, vehicle-1 deceleration from the force law, and its
    delta-V (trapezoidal integral)."""
    t_fine_s = np.arange(0.0, t_sep_s + FINE_STEP_S, FINE_STEP_S)
    in_loading = t_fine_s <= t_stop_s
    force_n = np.zeros_like(t_fine_s)
    x1, v1 = first.sol(t_fine_s[in_loading])
    force_n[in_loading] = load_force_n(x1, v1)
    in_unloading = ~in_loading & (t_fine_s < t_sep_s)
    force_n[in_unloading] = unload_force_n(second.sol(t_fine_s[in_unloading])[0])
    decel_mps2 = force_n / mass_kg
    steps = np.diff(t_fine_s)
    dv_mps = np.concatenate([[0.0], np.cumsum(0.5 * (decel_mps2[1:] + decel_mps2[:-1]) * steps)])
    return t_fine_s, decel_mps2, dv_mps


def edr_record(t_s, dv_mps, record_length_s: float, step_s: float = EDR_STEP_S) -> np.ndarray:
    """Delta-V sampled every step_s from 0 up to record_length_s (held after the pulse)."""
    t_edr_s = np.arange(0.0, record_length_s + 1e-9, step_s)
    return np.interp(t_edr_s, t_s, dv_mps)


BARRIER_SHARE = 0.25
GRAVITY_MPS2 = 9.81
RAIL_OMEGA2_PER_S2 = 150.0


def _draw_structure(rng: np.random.Generator, mass_kg: float) -> FrontStructure:
    # Forces and stiffnesses scale with mass, so that mass alone does not change the pulse
    # (NCAP pulses of small and large cars are alike). With mid-range values a full-width
    # 56 km/h rigid-barrier impact gives about 0.5 m of crush, a 36 g peak and 72 ms, near
    # typical US NCAP results (0.5-0.7 m, 30-50 g, 70-100 ms); the ranges add the spread.
    k1 = mass_kg * RAIL_OMEGA2_PER_S2 * rng.lognormal(0.0, 0.4)
    stiffening = rng.uniform(0.0, 2.0)  # k3 x^3 equals stiffening * k1 x at x = 0.5 m
    return FrontStructure(
        rail_force_n=mass_kg * GRAVITY_MPS2 * rng.uniform(2.0, 8.0),
        rail_peak_ratio=rng.uniform(1.0, 1.6),
        rail_rise_m=rng.uniform(0.05, 0.20),
        k1_n_per_m=k1,
        k3_n_per_m3=stiffening * k1 / 0.5**2,
        engine_gap_m=rng.uniform(0.25, 0.6),
        engine_force_n=mass_kg * GRAVITY_MPS2 * rng.uniform(5.0, 25.0),
        engine_stroke_m=rng.uniform(0.05, 0.20),
    )


def draw_case(rng: np.random.Generator) -> CrashCase:
    """One crash configuration from the library distributions (documented in the .md)."""
    mass_kg = rng.uniform(1000.0, 2500.0)
    structure = _draw_structure(rng, mass_kg)
    if rng.uniform() < BARRIER_SHARE:
        partner_mass_kg, partner_structure = None, None
        mass_share = 1.0
    else:
        partner_mass_kg = rng.uniform(1000.0, 2500.0)
        partner_structure = _draw_structure(rng, partner_mass_kg)
        mass_share = partner_mass_kg / (mass_kg + partner_mass_kg)
    # The closing speed is set from a log-uniform target delta-V so that the library covers
    # the kept field range (16-80 km/h) evenly on a log scale; restitution (0.12-0.24) is ignored
    # here, so the realised delta-V is somewhat higher than the target.
    target_delta_v_kmh = np.exp(rng.uniform(np.log(12.0), np.log(80.0)))
    return CrashCase(
        mass_kg=mass_kg,
        structure=structure,
        partner_mass_kg=partner_mass_kg,
        partner_structure=partner_structure,
        overlap=rng.uniform(0.25, 1.0),
        closing_speed_kmh=target_delta_v_kmh / mass_share,
        damping_ratio=rng.uniform(0.05, 0.35),
        unload_stiffness_factor=rng.uniform(8.0, 30.0),
    )


# EDR record lengths (s) and their shares: short records cut long pulses, which the
# completeness classification then has to catch.
RECORD_LENGTHS_S = (0.07, 0.10, 0.15, 0.20, 0.25)
RECORD_LENGTH_SHARES = (0.10, 0.15, 0.40, 0.20, 0.15)


def _draw_pdof_deg(rng: np.random.Generator) -> float:
    """Thesis Table 10 PDOF: normal(-2.2, 21.2) deg truncated to [-45, 0], by rejection."""
    while True:
        pdof_deg = rng.normal(-2.2, 21.2)
        if -45.0 <= pdof_deg <= 0.0:
            return float(pdof_deg)


def pulse_library(n_cases: int, seed: int) -> list[dict]:
    """n_cases synthetic crashes, deterministic per seed.

    Each record: delta_v_kmh (vehicle 1, integral of the fine pulse), delta_v_momentum_kmh
    (the same from momentum, a check), duration_ms (true pulse end), peak_decel_mps2, the EDR
    record (edr_t_s, edr_dv_mps at 10 ms steps over the record length; edr_dvx/dvy_mps split
    along a principal direction of force pdof_deg drawn from thesis Table 10), the fine pulse
    (t_s, decel_mps2, dv_mps at 0.1 ms) and the CrashCase.
    """
    if n_cases < 1:
        raise ValueError(f"n_cases must be at least 1, got {n_cases}")
    records = []
    for case_seed in np.random.SeedSequence(seed).spawn(n_cases):
        rng = np.random.default_rng(case_seed)
        case = draw_case(rng)
        result = simulate_crash(case)
        record_length_s = rng.choice(RECORD_LENGTHS_S, p=RECORD_LENGTH_SHARES)
        pdof_deg = _draw_pdof_deg(rng)
        edr_dv_mps = edr_record(result["t_s"], result["dv_mps"], record_length_s)
        records.append(
            {
                "delta_v_kmh": result["dv_mps"][-1] / KMH_TO_MPS,
                "delta_v_momentum_kmh": result["delta_v_momentum_mps"] / KMH_TO_MPS,
                "duration_ms": result["duration_s"] * 1e3,
                "peak_decel_mps2": float(result["decel_mps2"].max()),
                "edr_t_s": np.arange(edr_dv_mps.size) * EDR_STEP_S,
                "edr_dv_mps": edr_dv_mps,
                "edr_dvx_mps": edr_dv_mps * np.cos(np.radians(pdof_deg)),
                "edr_dvy_mps": edr_dv_mps * np.sin(np.radians(pdof_deg)),
                "pdof_deg": pdof_deg,
                "t_s": result["t_s"],
                "decel_mps2": result["decel_mps2"],
                "dv_mps": result["dv_mps"],
                "case": case,
            }
        )
    return records
