"""Tests of the crash-pulse basis, EDR processing, SVD analysis, yaw and lumped-mass model."""

from __future__ import annotations

from dataclasses import replace

import matplotlib.image
import numpy as np
import pytest
from conftest import REPO

from stochbuck import pulse
from stochbuck.pulse import crash_model

N_POINTS = 50
T_NORM = np.linspace(0.0, 1.0, N_POINTS)


def _half_sine_basis(n_eigvecs: int = 3, seed: int = 0) -> pulse.PulseBasis:
    mean_shape = 0.5 * np.pi * np.sin(np.pi * T_NORM)
    rng = np.random.default_rng(seed)
    # Orthonormal vectors with zero trapezoid area, so any EV keeps the unit area.
    weights = np.full(N_POINTS, T_NORM[1])
    weights[[0, -1]] *= 0.5  # trapezoid weights
    raw = rng.normal(size=(N_POINTS, n_eigvecs))
    raw -= np.outer(np.ones(N_POINTS), weights @ raw) / weights.sum()
    q, _ = np.linalg.qr(np.column_stack([weights, raw]))
    return pulse.PulseBasis(T_NORM, mean_shape, q[:, 1:].T, source="test")


# ---- basis I/O and reconstruction ----


def test_basis_csv_round_trip(tmp_path):
    basis = _half_sine_basis()
    path = tmp_path / "basis.csv"
    pulse.save_pulse_basis(basis, path)
    loaded = pulse.load_pulse_basis(path)
    np.testing.assert_allclose(loaded.eigvecs, basis.eigvecs, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(loaded.mean_shape, basis.mean_shape, rtol=1e-8)
    assert loaded.source == "test"


def test_malformed_basis_names_file_and_column(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t_norm,mean_shape,eigvec_1,eigvec_3\n0,0,0,0\n1,0,0,0\n")
    with pytest.raises(ValueError, match="bad.csv.*eigvec"):
        pulse.load_pulse_basis(path)
    path.write_text("t_norm,eigvec_1\n0,0\n1,0\n")
    with pytest.raises(ValueError, match="mean_shape"):
        pulse.load_pulse_basis(path)


def test_committed_default_basis_is_valid():
    basis = pulse.load_pulse_basis(REPO / "resources" / "pulse_basis_lumped_mass.csv")
    assert basis.n_eigvecs == 10
    assert np.trapezoid(basis.mean_shape, basis.t_norm) == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(basis.eigvecs @ basis.eigvecs.T, np.eye(10), atol=1e-6)
    np.testing.assert_allclose(np.trapezoid(basis.eigvecs, basis.t_norm, axis=1), 0.0, atol=1e-6)


@pytest.mark.parametrize("ev", [[], [1.0], [0.5, -1.0, 0.7], [6.0, -4.0, 3.0]])
@pytest.mark.parametrize("dt_s", [1e-4, 1e-3, 7e-3])
def test_acceleration_pulse_area_equals_delta_v(ev, dt_s):
    basis = _half_sine_basis()
    t_s, decel = pulse.acceleration_pulse(basis, 48.0, 103.0, ev, dt_s)
    np.testing.assert_allclose(np.diff(t_s), dt_s)
    assert t_s[-1] >= 0.103 - 1e-12 and t_s[-2] < 0.103
    assert pulse.delta_v_history(t_s, decel)[-1] == pytest.approx(48.0 / 3.6, rel=1e-12)
    assert decel.min() >= 0.0


def test_acceleration_pulse_keeps_negative_lobes_when_asked_and_matches_formula():
    basis = _half_sine_basis()
    ev = [8.0, 0.0, 0.0]
    t_s, decel = pulse.acceleration_pulse(basis, 36.0, 100.0, ev, 1e-4, clip_negative=False)
    expected = 10.0 * np.interp(t_s / 0.1, T_NORM, basis.shape(ev)) / 0.1
    np.testing.assert_allclose(decel, expected, rtol=2e-3, atol=1e-6 * np.abs(expected).max())
    assert decel.min() < 0.0


def test_too_many_eigenvalues_is_an_error():
    with pytest.raises(ValueError, match="only 3 eigenvectors"):
        pulse.acceleration_pulse(_half_sine_basis(), 30.0, 100.0, [0, 0, 0, 1], 1e-3)


# ---- EDR processing ----


def test_half_step_acceleration_exact_on_linear_and_quadratic_dv():
    t_s = np.arange(0.0, 0.151, 0.01)
    t_mid, accel = pulse.half_step_acceleration(t_s, 200.0 * t_s)
    np.testing.assert_allclose(accel, 200.0)
    np.testing.assert_allclose(t_mid, t_s[:-1] + 0.005)
    # dV = 3 t + 400 t^2 -> a = 3 + 800 t, exact at the half steps
    _, accel = pulse.half_step_acceleration(t_s, 3.0 * t_s + 400.0 * t_s**2)
    np.testing.assert_allclose(accel, 3.0 + 800.0 * t_mid, rtol=1e-12)


@pytest.mark.parametrize(
    ("ratio", "expected"),
    [
        (0.0, "complete"),
        (0.1499, "complete"),
        (0.15, "nearly_complete"),
        (0.45, "nearly_complete"),
        (0.4501, "incomplete"),
        (1.0, "incomplete"),
    ],
)
def test_completeness_class_boundaries(ratio, expected):
    assert pulse.classify_completeness(ratio) == expected


def _half_sine_record(delta_v_kmh, duration_s, record_length_s):
    t_fine = np.linspace(0.0, 0.4, 40001)
    dv_end = delta_v_kmh / 3.6
    phase = np.clip(t_fine / duration_s, 0.0, 1.0)
    dv_fine = dv_end * 0.5 * (1.0 - np.cos(np.pi * phase))
    t_edr = np.arange(0.0, record_length_s + 1e-9, 0.01)
    return {"edr_t_s": t_edr, "edr_dv_mps": np.interp(t_edr, t_fine, dv_fine)}


def test_edr_selection_drops_incomplete_and_slow_cases():
    records = [
        _half_sine_record(40.0, 0.095, 0.20),  # complete
        _half_sine_record(40.0, 0.140, 0.13),  # cut near the end -> last/peak ~0.33
        _half_sine_record(40.0, 0.200, 0.10),  # cut at the peak -> incomplete
        _half_sine_record(12.0, 0.095, 0.20),  # below 16 km/h
    ]
    table = pulse.process_edr_records(records)
    assert table["completeness"].tolist() == [
        "complete",
        "nearly_complete",
        "incomplete",
        "complete",
    ]
    assert table["kept"].tolist() == [True, True, False, False]
    assert table.loc[0, "duration_ms"] == pytest.approx(95.0, abs=2.0)
    assert table.loc[0, "delta_v_kmh"] == pytest.approx(40.0, rel=1e-6)


@pytest.mark.parametrize("duration_s", [0.085, 0.1, 0.112, 0.119])
def test_normalised_shape_recovers_a_half_sine_pulse(duration_s):
    shape = pulse.normalised_shape(**_record_args(_half_sine_record(50.0, duration_s, 0.25)))
    assert shape["ended_in_record"]
    assert shape["duration_ms"] == pytest.approx(duration_s * 1e3, abs=0.5)
    assert np.trapezoid(shape["shape"], T_NORM) == pytest.approx(1.0)
    reference = 0.5 * np.pi * np.sin(np.pi * T_NORM)
    assert np.abs(shape["shape"] - reference).max() < 0.03


def _record_args(record):
    return {"t_s": record["edr_t_s"], "dv_mps": record["edr_dv_mps"]}


def test_pulse_angle_at_peak_longitudinal_delta_v():
    t = np.linspace(0.0, 0.2, 21)
    dvx = np.where(t <= 0.12, 10.0 * t / 0.12, 10.0 - 5.0 * (t - 0.12))  # peak at 120 ms
    dvy = np.where(t <= 0.12, -3.0 * t / 0.12, -3.0 - 40.0 * (t - 0.12))
    assert pulse.pulse_angle_deg(dvx, dvy) == pytest.approx(np.degrees(np.arctan(-0.3)))


# ---- SVD analysis ----


def test_svd_recovers_known_basis_and_ev_regressions():
    true_basis = _half_sine_basis(n_eigvecs=3, seed=3)
    rng = np.random.default_rng(11)
    n_pulses = 4000
    delta_v = rng.uniform(16.0, 80.0, n_pulses)
    intercepts = np.array([-0.5, 1.0, -0.3])
    slopes = np.array([0.015, -0.030, 0.010])
    sigmas = np.array([3.0, 1.5, 0.7])
    evs = intercepts + np.outer(delta_v, slopes) + rng.normal(size=(n_pulses, 3)) * sigmas
    shapes = true_basis.mean_shape + evs @ true_basis.eigvecs
    shapes += rng.normal(scale=1e-3, size=shapes.shape)

    basis, eigenvalues = pulse.fit_shape_basis(shapes, T_NORM, n_eigvecs=5)
    overlap = basis.eigvecs[:3] @ true_basis.eigvecs.T
    signs = np.sign(np.diag(overlap))
    assert np.all(np.abs(np.diag(overlap)) > 0.998)
    basis, eigenvalues = pulse.flip_eigvecs(basis, eigenvalues, np.r_[signs, 1.0, 1.0])

    table = pulse.ev_regressions(eigenvalues, delta_v, n_evs=3)
    standard_error = sigmas / (delta_v.std() * np.sqrt(n_pulses))
    assert np.all(np.abs(table["slope"].to_numpy() - slopes) < 4.0 * standard_error)
    np.testing.assert_allclose(table["sigma"], sigmas, rtol=0.05)
    assert table.loc[1, "p_value"] < 1e-6
    # The sample mean absorbs the EV means, so the recovered EVs are centred.
    np.testing.assert_allclose(table["mean"], 0.0, atol=1e-9)
    # EVs 4-5 only see the 1e-3 noise.
    assert eigenvalues[:, 3:].std() < 5e-3


def test_orient_by_shape_follows_the_thesis_meanings():
    t = T_NORM
    mean_shape = 0.5 * np.pi * np.sin(np.pi * t)
    earlier = -(t - 0.5)  # adds early, removes late
    wider = np.cos(2.0 * np.pi * t)  # adds at both ends, removes in the middle
    raw = np.vstack([-earlier, -wider, earlier + 0.1 * np.sin(4 * np.pi * t)])
    raw = raw - np.trapezoid(raw, t, axis=1)[:, None]
    raw /= np.linalg.norm(raw, axis=1)[:, None]
    basis = pulse.PulseBasis(t, mean_shape, raw, "test")
    oriented, evs = pulse.orient_by_shape(basis, np.ones((2, 3)))
    np.testing.assert_allclose(evs[0], [-1.0, -1.0, 1.0])
    assert np.trapezoid(t * oriented.eigvecs[0], t) < 0.0
    assert oriented.eigvecs[1][N_POINTS // 2] < 0.0 < oriented.eigvecs[1][0]


# ---- lumped-mass model ----


def _barrier_case(speed_kmh: float) -> crash_model.CrashCase:
    mass_kg = 1500.0
    structure = crash_model.FrontStructure(
        rail_force_n=mass_kg * 9.81 * 5.0,
        rail_peak_ratio=1.3,
        rail_rise_m=0.125,
        k1_n_per_m=mass_kg * 150.0,
        k3_n_per_m3=mass_kg * 150.0 / 0.25,
        engine_gap_m=0.42,
        engine_force_n=mass_kg * 9.81 * 15.0,
        engine_stroke_m=0.12,
    )
    return crash_model.CrashCase(mass_kg, structure, None, None, 1.0, speed_kmh, 0.2, 19.0)


def test_ncap_like_barrier_impact_is_realistic():
    result = crash_model.simulate_crash(_barrier_case(56.0))
    assert 0.4 < result["max_crush_m"] < 0.8
    assert 25.0 < result["decel_mps2"].max() / 9.81 < 50.0
    assert 0.06 < result["duration_s"] < 0.11


def test_higher_impact_speed_gives_larger_delta_v_and_peak():
    slow = crash_model.simulate_crash(_barrier_case(30.0))
    fast = crash_model.simulate_crash(_barrier_case(60.0))
    assert fast["dv_mps"][-1] > slow["dv_mps"][-1] > 30.0 / 3.6
    assert fast["decel_mps2"].max() > 1.3 * slow["decel_mps2"].max()
    for result in (slow, fast):
        # Integral of the fine pulse equals the momentum delta-V (restitution included).
        assert result["dv_mps"][-1] == pytest.approx(result["delta_v_momentum_mps"], rel=2e-3)


def test_two_vehicle_crash_splits_delta_v_by_mass():
    case = _barrier_case(60.0)
    heavy_partner = replace(case, partner_mass_kg=3000.0, partner_structure=case.structure)
    light_partner = replace(case, partner_mass_kg=750.0, partner_structure=case.structure)
    dv_heavy = crash_model.simulate_crash(heavy_partner)["dv_mps"][-1]
    dv_light = crash_model.simulate_crash(light_partner)["dv_mps"][-1]
    assert dv_heavy > 1.5 * dv_light


@pytest.fixture(scope="module")
def library():
    return crash_model.pulse_library(120, seed=7)


def test_library_is_deterministic_per_seed(library):
    again = crash_model.pulse_library(3, seed=7)
    other = crash_model.pulse_library(3, seed=8)
    for a, b in zip(library[:3], again):
        np.testing.assert_array_equal(a["edr_dv_mps"], b["edr_dv_mps"])
    assert not np.allclose(library[0]["delta_v_kmh"], other[0]["delta_v_kmh"])


def test_library_records_are_consistent(library):
    for record in library[:20]:
        area_kmh = np.trapezoid(record["decel_mps2"], record["t_s"]) * 3.6
        assert area_kmh == pytest.approx(record["delta_v_momentum_kmh"], rel=2e-3)
        assert -45.0 <= record["pdof_deg"] <= 0.0
        np.testing.assert_allclose(np.diff(record["edr_t_s"]), 0.01)
        assert record["edr_dv_mps"][0] == 0.0


def test_reconstruction_error_falls_with_eigenvector_count(library):
    basis, _, table = pulse.basis_from_records(library)
    shapes = np.vstack(table.loc[table["kept"], "shape"].to_list())
    errors = pulse.reconstruction_error(basis, shapes)
    medians = errors["median"].to_numpy()
    assert np.all(np.diff(medians) < 0.0)
    assert medians[-1] < 0.02
    assert errors["n_eigvecs"].tolist() == [1, 3, 5, 10]


# ---- yaw ----


def test_yaw_rate_reading_of_the_published_factor():
    rate = pulse.yaw_rate_history(-0.0068, np.array([0.0, 50.0 / 3.6]))
    assert np.degrees(rate[1]) == pytest.approx(94.4, abs=0.1)
    assert rate[0] == 0.0


def test_fit_yaw_scale_recovers_known_factor():
    rng = np.random.default_rng(5)
    true_scale = -0.0071
    dv_histories, yaw_histories = [], []
    for delta_v_kmh in (25.0, 40.0, 56.0, 64.0):
        basis = _half_sine_basis()
        t_s, decel = pulse.acceleration_pulse(basis, delta_v_kmh, 110.0, [], 1e-3)
        dv = pulse.delta_v_history(t_s, decel)
        dv_histories.append(dv)
        noise = rng.normal(scale=0.05, size=dv.size)
        yaw_histories.append(pulse.yaw_rate_history(true_scale, dv) + noise)
    assert pulse.fit_yaw_scale(yaw_histories, dv_histories) == pytest.approx(true_scale, rel=0.01)


# ---- Table 8 from config and figures ----


def test_published_ev_regressions_from_parameters_yaml():
    import yaml

    with open(REPO / "config" / "parameters.yaml") as handle:
        parameters = yaml.safe_load(handle)["parameters"]
    table = pulse.ev_regressions_from_parameters(parameters)
    np.testing.assert_allclose(table["slope"], [0.015, -0.030, 0.010])
    np.testing.assert_allclose(table["sigma"], [1.64, 1.05, 0.74])
    with pytest.raises(KeyError, match="ev2"):
        pulse.ev_regressions_from_parameters({"ev1": parameters["ev1"]})


def test_figures_are_written_with_labels_and_legends(tmp_path, library):
    from stochbuck.pulse import plots as pulse_plots

    basis, eigenvalues, table = pulse.basis_from_records(library)
    kept = table[table["kept"]]
    regressions = {"library": pulse.ev_regressions(eigenvalues, kept["delta_v_kmh"])}
    figures = {
        "fig26.png": pulse_plots.plot_eigenvectors(basis, path=tmp_path / "fig26.png"),
        "fig27.png": pulse_plots.plot_shape_vs_delta_v(
            basis, regressions, path=tmp_path / "fig27.png"
        ),
        "fig09.png": pulse_plots.plot_reconstruction(
            basis, kept["shape"].iloc[0], path=tmp_path / "fig09.png"
        ),
    }
    for name, fig in figures.items():
        # the saved PNG is the drawn figure at the saved resolution
        image = matplotlib.image.imread(tmp_path / name)
        width, height = fig.get_size_inches() * 150
        assert image.shape[:2] == (round(height), round(width))
        for ax in fig.axes:
            assert ax.get_title() and ax.get_xlabel() and ax.get_ylabel()
            assert ax.get_legend() is not None
    # Figure 26 draws the basis itself; Figure 9's rebuilds approach the pulse as EVs are added
    vectors = figures["fig26.png"].axes[1].get_lines()
    for i in range(3):
        np.testing.assert_array_equal(vectors[i].get_ydata(), basis.eigvecs[i])
    drawn = [line.get_ydata() for line in figures["fig09.png"].axes[0].get_lines()]
    # (orthonormal eigenvectors: the least-squares residual never grows with more of them)
    errors = [np.linalg.norm(rebuild - drawn[0]) for rebuild in drawn[1:]]
    assert len(errors) == 4 and errors == sorted(errors, reverse=True) and errors[-1] < errors[0]
    # Figure 27 lines are the regression means: at 20 km/h mean + sum (a + b 20) e_i.
    line = figures["fig27.png"].axes[0].get_lines()[0]
    reg = regressions["library"]
    expected = basis.shape(reg["intercept"].to_numpy() + 20.0 * reg["slope"].to_numpy())
    np.testing.assert_allclose(line.get_ydata(), expected)
    with pytest.raises(ValueError, match="asked for 12"):
        pulse_plots.plot_reconstruction(basis, kept["shape"].iloc[0], n_eigvecs_list=(12,))
