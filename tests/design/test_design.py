"""The Latin-hypercube design: marginals, truncations, strata, conditional means, determinism."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import statsmodels.api as sm
from scipy import special, stats

from stochbuck.config.settings import load_config, population_age_marginal
from stochbuck.design import latin_hypercube, lhs_columns, sample_design

N = 2000


@pytest.fixture(scope="module")
def age(repo):
    return population_age_marginal(load_config(repo / "config" / "config.yaml"))


@pytest.fixture(scope="module")
def design(catalogue, age):
    return sample_design(catalogue, N, seed=11, age=age)


def test_every_marginal_passes_ks(design, catalogue, age):
    """Continuous marginals vs their exact target CDF; conditional ones via standardised residuals."""
    full = {**catalogue, "age_years": age}
    for name, marginal in full.items():
        x = design[name].to_numpy()
        if marginal.family == "hurdle_exponential":
            continue  # tested separately: it has an atom at zero
        if marginal.family == "conditional_normal":
            s = marginal.spec
            z = (x - s["intercept"] - s["slope"] * design[marginal.covariate]) / s["sigma"]
            p = stats.kstest(z, "norm").pvalue
        else:
            p = stats.kstest(x, lambda v, m=marginal: m.cdf(v)).pvalue
        # an LHS matches its marginals far better than iid sampling; 1e-3 keeps false alarms away
        assert p > 1e-3, f"{name}: KS p = {p:.2g}"


def test_hurdle_intrusions(design, catalogue):
    for name in ("ip_intrusion_mm", "floor_intrusion_mm"):
        marginal = catalogue[name]
        x = design[name].to_numpy()
        p = marginal.intrusion_probability(design["delta_v_kmh"])
        intruded = x > 0
        expected = p.sum()
        sd = np.sqrt((p * (1 - p)).sum())
        assert abs(intruded.sum() - expected) < 4 * sd, name
        # magnitudes of intruded cases are exponential with the configured rate
        rate = marginal.spec["rate_per_mm"]
        pvalue = stats.kstest(x[intruded], "expon", args=(0, 1 / rate)).pvalue
        assert pvalue > 1e-3, name
        # intrusion becomes more likely with delta-V, as the logistic model says
        fit = sm.Logit(intruded.astype(float), sm.add_constant(design["delta_v_kmh"])).fit(disp=0)
        assert fit.params.iloc[1] > 0, name


def test_truncation_bounds_never_violated(design, catalogue):
    for name, marginal in catalogue.items():
        lo, hi = marginal.bounds
        x = design[name]
        assert x.min() >= lo and x.max() <= hi, name
    assert design["pdof_deg"].between(-45, 0).all()
    assert design["side_structure_distance_mm"].between(-60, 20).all()
    assert design["knee_stiffness_kn_per_100mm"].between(3, 20).all()


def test_lhs_hits_every_stratum_once():
    n, d = 500, 31
    u = latin_hypercube(n, d, seed=3, optimization="random-cd")
    strata = np.floor(u * n).astype(int)
    for j in range(d):
        assert np.array_equal(np.sort(strata[:, j]), np.arange(n)), f"column {j}"


def test_design_columns_follow_the_contract(design, catalogue):
    assert list(design.columns) == ["sample", *catalogue, "age_years"]
    assert design["sample"].tolist() == list(range(N))
    assert design["sample"].dtype == np.int64
    assert not design.isna().any().any()
    # 27 parameters, the two hurdles use two LHS columns each
    assert len(catalogue) == 27
    assert len(lhs_columns(catalogue)) == 29


def test_ev_conditional_means_recovered(design, catalogue):
    for name in ("ev1", "ev2", "ev3"):
        s = catalogue[name].spec
        fit = sm.OLS(design[name], sm.add_constant(design["delta_v_kmh"])).fit()
        intercept, slope = fit.params
        se_intercept, se_slope = fit.bse
        assert abs(slope - s["slope"]) < 4 * se_slope, name
        assert abs(intercept - s["intercept"]) < 4 * se_intercept, name
        assert np.sqrt(fit.scale) == pytest.approx(s["sigma"], rel=0.06), name


def test_ev2_falls_with_delta_v(design):
    """Higher delta-V -> pointier pulse (EV2 falls), earlier peak (EV3 rises)."""
    high = design["delta_v_kmh"] > design["delta_v_kmh"].quantile(0.8)
    low = design["delta_v_kmh"] < design["delta_v_kmh"].quantile(0.2)
    assert design.loc[high, "ev2"].mean() < design.loc[low, "ev2"].mean()
    assert design.loc[high, "ev3"].mean() > design.loc[low, "ev3"].mean()


def test_same_seed_same_design_other_seed_different(catalogue, age, tmp_path):
    a = sample_design(catalogue, 200, seed=5, age=age)
    b = sample_design(catalogue, 200, seed=5, age=age)
    c = sample_design(catalogue, 200, seed=6, age=age)
    a.to_parquet(tmp_path / "a.parquet", index=False)
    b.to_parquet(tmp_path / "b.parquet", index=False)
    c.to_parquet(tmp_path / "c.parquet", index=False)
    assert (tmp_path / "a.parquet").read_bytes() == (tmp_path / "b.parquet").read_bytes()
    assert (tmp_path / "a.parquet").read_bytes() != (tmp_path / "c.parquet").read_bytes()
    pd.testing.assert_frame_equal(a, b)


def test_intrusion_probability_is_the_published_logistic(catalogue):
    m = catalogue["ip_intrusion_mm"]
    assert m.intrusion_probability(50.0) == pytest.approx(special.expit(-5.46 + 0.074 * 50))
