"""Recoding non-injured field cases for missed injuries (validation.under_reporting)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from validation_cases import synthetic_cases

from stochbuck import validation as v


@pytest.fixture(scope="module")
def field_fit() -> v.FieldFit:
    return v.fit_field_risk(synthetic_cases(), "ais3", ["delta_v_kmh", "age_years"])


@pytest.mark.parametrize("rate", [0.5, 0.7])
def test_recode_reaches_rate_exactly_and_deterministically(field_fit, rate):
    frame = field_fit.data
    risk = field_fit.predict(frame)
    observed = frame.loc[frame["y"] == 1, "weight"].sum()
    out = v.recode_under_reporting(frame, rate, risk, np.random.default_rng(7))
    true_total = out.loc[out["y"] == 1, "weight"].sum()
    assert observed / true_total == pytest.approx(1 - rate, rel=1e-12)
    assert out["weight"].sum() == pytest.approx(frame["weight"].sum(), rel=1e-12)
    assert len(out) == len(frame) + 1  # only the last case is split
    recoded = out.iloc[: len(frame)]["y"].to_numpy() > frame["y"].to_numpy()
    assert np.all(frame["y"].to_numpy()[recoded] == 0)
    # whole recoded cases plus the injured part of the split one add exactly the missed weight
    split = out.iloc[-1]
    added = frame.loc[recoded, "weight"].sum() + split["weight"]
    assert split["y"] == 1 and added == pytest.approx(observed * rate / (1 - rate), rel=1e-12)
    again = v.recode_under_reporting(frame, rate, risk, np.random.default_rng(7))
    pd.testing.assert_frame_equal(out, again)
    other = v.recode_under_reporting(frame, rate, risk, np.random.default_rng(8))
    assert not out["y"].equals(other["y"])


def test_recode_prefers_high_risk_cases_and_checks_input(field_fit):
    frame = field_fit.data
    risk = field_fit.predict(frame)
    risk[frame["delta_v_kmh"].to_numpy() < 20] = 0.0  # never recoded
    hits = np.zeros(len(frame))
    for seed in range(20):
        out = v.recode_under_reporting(frame, 0.5, risk, np.random.default_rng(seed))
        hits += out["y"].to_numpy()[: len(frame)] > frame["y"].to_numpy()
    assert hits[frame["delta_v_kmh"].to_numpy() < 20].sum() == 0
    healthy = frame["y"].to_numpy() == 0
    high = healthy & (risk > np.quantile(risk[healthy], 0.9))
    low = healthy & (risk > 0) & (risk < np.quantile(risk[healthy & (risk > 0)], 0.5))
    assert hits[high].mean() > 2 * hits[low].mean()
    pd.testing.assert_frame_equal(
        v.recode_under_reporting(frame, 0.0, risk, np.random.default_rng(0)), frame
    )
    with pytest.raises(ValueError, match="rate"):
        v.recode_under_reporting(frame, 1.0, risk, np.random.default_rng(0))
    with pytest.raises(ValueError, match="'y'"):
        v.recode_under_reporting(frame.assign(y=0.5), 0.5, risk, np.random.default_rng(0))


def test_under_reported_curves_rise_with_rate_and_repeat(field_fit):
    grid = np.linspace(0, 100, 51)
    curves, coefs = v.under_reported_curves(
        field_fit, n_replicates=4, seed=3, delta_v_grid_kmh=grid
    )
    again, _ = v.under_reported_curves(field_fit, n_replicates=4, seed=3, delta_v_grid_kmh=grid)
    pd.testing.assert_frame_equal(curves, again)
    assert list(curves.columns) == v.CURVE_COLUMNS
    base = v.field_curves(field_fit, grid)
    at = (base["age_years"] == 30) & (base["delta_v_kmh"] == 40)
    p0 = base.loc[at, "p"].item()
    p50, p70 = (
        curves.query("under_reporting_rate == @r and age_years == 30 and delta_v_kmh == 40")[
            "p"
        ].item()
        for r in (0.5, 0.7)
    )
    assert p0 < p50 < p70
    assert set(coefs["n_replicates"]) == {4}
