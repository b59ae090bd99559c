"""Simulated risk curves on true and on WinSMASH delta-V (validation.simulated)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from validation_cases import WINSMASH, simulated_risk

from stochbuck import validation as v


@pytest.fixture(scope="module")
def sim_frame() -> pd.DataFrame:
    risk, samples = simulated_risk()
    return v.simulation_frame(risk, samples)


def test_simulation_frame_uses_ok_configured_rows(sim_frame):
    assert len(sim_frame) == 2 * 999 and 0 not in set(sim_frame["sample"])
    risk, samples = simulated_risk(n=50)
    with pytest.raises(ValueError, match="age_years"):
        v.simulation_frame(risk, samples, ages_years=(30, 50))
    with pytest.raises(ValueError, match="'delta_v_kmh'"):
        v.simulation_frame(risk, samples.drop(columns="delta_v_kmh"))


def test_fractional_fit_recovers_the_true_curve(sim_frame):
    fit = v.fit_simulated_risk(sim_frame, "ais3")
    np.testing.assert_allclose(fit.params, [-8.0, 0.20, 0.03], atol=1e-6)
    assert fit.outcome_label == "simulated rib AIS3+"


def test_winsmash_error_flattens_and_moves_curve_to_lower_delta_v(sim_frame):
    grid = np.linspace(0, 120, 241)
    kw = {"n_replicates": 15, "seed": 9, "delta_v_grid_kmh": grid}
    curves, coefs, true_fit = v.winsmash_curves(sim_frame, "ais3", **kw, **WINSMASH)
    again, coefs_again, _ = v.winsmash_curves(sim_frame, "ais3", **kw, **WINSMASH)
    pd.testing.assert_frame_equal(curves, again)
    pd.testing.assert_frame_equal(coefs, coefs_again)
    head = v.headline_table(curves, coefs).set_index(["source", "age_years"])
    true = head.loc[v.SOURCE_SIM_TRUE]
    winsmash = head.loc[v.SOURCE_SIM_WINSMASH]
    assert true.loc[30.0, "delta_v50_kmh"] == pytest.approx(35.5, abs=1e-6)
    assert (winsmash["delta_v_coef_per_kmh"] < 0.8 * true["delta_v_coef_per_kmh"]).all()
    assert (winsmash["delta_v50_kmh"] < true["delta_v50_kmh"]).all()
    # the bias moves the rising part of the curve to lower delta-V; the flattening pivots the
    # curve about a point near the upper part of the delta-V population (about 40 km/h here)
    for age in (30.0, 70.0):
        true_curve = curves.query("source == @v.SOURCE_SIM_TRUE and age_years == @age")
        ws_curve = curves.query("source == @v.SOURCE_SIM_WINSMASH and age_years == @age")
        for risk, margin_kmh in ((0.10, 8.0), (0.25, 3.0)):
            true_dv = v.curve_root_kmh(true_curve["delta_v_kmh"], true_curve["p"], risk)
            ws_dv = v.curve_root_kmh(ws_curve["delta_v_kmh"], ws_curve["p"], risk)
            assert ws_dv < true_dv - margin_kmh

    # the two effects apart: bias alone moves the curve by the factor (and steepens it) ...
    factor = WINSMASH["factor"]
    bias, bias_coefs, _ = v.winsmash_curves(sim_frame, "ais3", factor=factor, sd_kmh=0.0, **kw)
    bias_head = v.headline_table(bias, bias_coefs).set_index(["source", "age_years"])
    np.testing.assert_allclose(
        bias_head.loc[v.SOURCE_SIM_WINSMASH, "delta_v50_kmh"],
        factor * true["delta_v50_kmh"],
        rtol=1e-3,
    )
    # ... scatter alone flattens it
    scatter, scatter_coefs, _ = v.winsmash_curves(
        sim_frame, "ais3", factor=1.0, sd_kmh=WINSMASH["sd_kmh"], **kw
    )
    slope = scatter_coefs.set_index(["source", "term"])["estimate"]
    assert slope[(v.SOURCE_SIM_WINSMASH, "delta_v_kmh")] < 0.7 * true_fit.params["delta_v_kmh"]


def test_add_winsmash_error_statistics_and_floor():
    dv = np.full(200000, 40.0)
    out = v.add_winsmash_error(dv, np.random.default_rng(0), **WINSMASH)
    assert (WINSMASH["factor"], WINSMASH["sd_kmh"]) == (0.81, 8.6)  # Funk et al. 2008
    assert out.mean() == pytest.approx(0.81 * 40, abs=0.1)
    assert out.std() == pytest.approx(8.6, abs=0.1)
    # the model is the one passed in, not a built-in default
    other = v.add_winsmash_error(dv, np.random.default_rng(0), factor=0.9, sd_kmh=2.0)
    assert other.mean() == pytest.approx(36.0, abs=0.05)
    assert other.std() == pytest.approx(2.0, abs=0.05)
    low = v.add_winsmash_error(np.full(1000, 2.0), np.random.default_rng(1), **WINSMASH)
    assert low.min() == v.WINSMASH_FLOOR_KMH
    again = v.add_winsmash_error(dv, np.random.default_rng(0), **WINSMASH)
    np.testing.assert_array_equal(out, again)
    with pytest.raises(TypeError, match="factor"):
        v.add_winsmash_error(dv, np.random.default_rng(0))
