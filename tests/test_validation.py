"""Tests of the population-based validation (stochbuck.validation, validation_plots)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import statsmodels.api as sm
from scipy import special

from stochbuck import validation as v
from stochbuck import validation_plots as vp

OCCUPANT_FILE = Path("/work/shared/data/nass/cds_occupants_2000_2014.csv")
# clock direction -> PDOF centre (deg, study convention: negative = from the left)
CLOCK_TO_PDOF_DEG = {10: -60.0, 11: -30.0, 12: 0.0, 1: 30.0, 2: 60.0}


def synthetic_cases(
    n: int = 4000,
    seed: int = 1,
    n_psu: int = 30,
    coef=(-6.0, 0.10, 0.03),
    psu_effect_sd: float = 0.0,
    integer_weights: bool = False,
) -> pd.DataFrame:
    """Field table with a known logistic truth in delta-V and age (PDOF has no effect)."""
    rng = np.random.default_rng(seed)
    psu = rng.integers(0, n_psu, n)
    delta_v = rng.lognormal(3.3, 0.4, n)
    age = rng.uniform(16, 90, n)
    effect = rng.normal(0, psu_effect_sd, n_psu)[psu]
    p = special.expit(coef[0] + coef[1] * delta_v + coef[2] * age + effect)
    injured = rng.random(n) < p
    weight = rng.integers(1, 6, n).astype(float) if integer_weights else rng.exponential(100, n)
    return pd.DataFrame(
        {
            "case_id": np.arange(n),
            "year": 2010,
            "psu": psu,
            "stratum": pd.array([pd.NA] * n, dtype="Int64"),
            "weight": weight,
            "delta_v_kmh": delta_v,
            "pdof_deg": rng.uniform(-45, 0, n),
            "ip_intrusion_mm": np.nan,
            "floor_intrusion_mm": np.nan,
            "age_years": age,
            "mais": np.where(injured, 3, rng.integers(0, 3, n)),
            "rib_ais_max": np.where(injured, 3, rng.choice([0, 2], n)),
        }
    )


@pytest.fixture(scope="module")
def field_fit() -> v.FieldFit:
    return v.fit_field_risk(synthetic_cases(), "ais3", ["delta_v_kmh", "age_years"])


# ---- weighted GLM and design-based standard errors ----------------------------------------------


def test_integer_weights_equal_replicated_rows():
    cases = synthetic_cases(n=1500, seed=3, integer_weights=True)
    terms = ["delta_v_kmh", "age_years"]
    weighted = v.fit_field_risk(cases, "ais3", terms)
    replicated = cases.loc[cases.index.repeat(cases["weight"].astype(int))].assign(weight=1.0)
    rep = v.fit_field_risk(replicated, "ais3", terms)
    np.testing.assert_allclose(weighted.params, rep.params, rtol=1e-8)
    # PSU totals of the scores are the same, so the sandwich is the same
    np.testing.assert_allclose(weighted.std_error, rep.std_error, rtol=1e-7)
    # the naive covariance keeps the sampled n (weights rescaled to mean 1)
    scale = np.sqrt(cases["weight"].mean())
    np.testing.assert_allclose(weighted.std_error_naive, scale * rep.std_error_naive, rtol=1e-7)
    assert weighted.weighted_n == pytest.approx(len(replicated))


def test_fit_recovers_known_coefficients():
    fit = v.fit_field_risk(synthetic_cases(n=20000, seed=5), "ais3", ["delta_v_kmh", "age_years"])
    truth = np.array([-6.0, 0.10, 0.03])
    z = (fit.params.to_numpy() - truth) / fit.std_error.to_numpy()
    assert np.all(np.abs(z) < 3.5), z
    assert fit.outcome_label == "rib AIS3+"
    assert fit.df_resid == 30 - 1 + 1 - 3


def test_cluster_standard_errors_exceed_naive_when_clusters_correlate():
    rng = np.random.default_rng(11)
    n, n_psu = 6000, 24
    psu = rng.integers(0, n_psu, n)
    # a PSU-level delta-V shift and a PSU-level risk shift: scores correlate within PSUs
    delta_v = 30 + 12 * rng.normal(size=n_psu)[psu] + 4 * rng.normal(size=n)
    p = special.expit(-4 + 0.08 * delta_v + rng.normal(0, 0.8, n_psu)[psu])
    cases = pd.DataFrame(
        {"psu": psu, "weight": 1.0, "delta_v_kmh": delta_v, "mais": (rng.random(n) < p) * 3}
    )
    fit = v.fit_field_risk(cases, "ais3", ["delta_v_kmh"])
    ratio = fit.std_error["delta_v_kmh"] / fit.std_error_naive["delta_v_kmh"]
    assert ratio > 2.0
    # independent cases: the sandwich agrees with the model-based SE
    iid = synthetic_cases(n=6000, seed=12, n_psu=24).assign(weight=1.0)
    fit_iid = v.fit_field_risk(iid, "ais3", ["delta_v_kmh"])
    ratio_iid = fit_iid.std_error["delta_v_kmh"] / fit_iid.std_error_naive["delta_v_kmh"]
    assert 0.7 < ratio_iid < 1.4


def test_sandwich_matches_statsmodels_cluster_up_to_its_extra_factor(field_fit):
    frame = field_fit.data
    X = field_fit.design_matrix(frame)
    w = frame["weight"].to_numpy() / frame["weight"].mean()
    model = sm.GLM(frame["y"].to_numpy(), X, family=sm.families.Binomial(), var_weights=w)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "cov_type not fully supported with var_weights"
        res = model.fit(cov_type="cluster", cov_kwds={"groups": frame["psu"].to_numpy()})
    n, k = X.shape
    np.testing.assert_allclose(res.params, field_fit.params, rtol=1e-10)
    np.testing.assert_allclose(
        np.asarray(res.bse), field_fit.std_error * np.sqrt((n - 1) / (n - k)), rtol=1e-8
    )


def test_strata_nest_psus_and_centre_within_stratum():
    rng = np.random.default_rng(2)
    n = 400
    X = np.column_stack([np.ones(n), rng.normal(size=n)])
    y = (rng.random(n) < 0.3).astype(float)
    p = np.full(n, 0.3)
    w = rng.exponential(size=n)
    stratum = rng.integers(0, 3, n)
    psu = rng.integers(0, 4, n)  # the same labels in every stratum: 12 PSUs
    cov, n_psu, n_strata = v.survey_covariance(X, y, p, w, psu, stratum)
    assert (n_psu, n_strata) == (12, 3)
    # direct computation, one stratum at a time
    wn = w / w.mean()
    bread = np.linalg.inv((X * (wn * p * (1 - p))[:, None]).T @ X)
    meat = np.zeros((2, 2))
    for h in range(3):
        totals = np.array(
            [
                (X * (wn * (y - p))[:, None])[(stratum == h) & (psu == j)].sum(axis=0)
                for j in range(4)
            ]
        )
        d = totals - totals.mean(axis=0)
        meat += 4 / 3 * d.T @ d
    np.testing.assert_allclose(cov, bread @ meat @ bread, rtol=1e-10)


def test_field_fit_rejects_bad_columns():
    cases = synthetic_cases(n=300)
    with pytest.raises(ValueError, match="'age_years'"):
        v.fit_field_risk(cases.drop(columns="age_years"), "ais3", ["delta_v_kmh", "age_years"])
    with pytest.raises(ValueError, match="'delta_v_kmh'"):
        v.fit_field_risk(cases.assign(delta_v_kmh="fast"), "ais3", ["delta_v_kmh"])
    with pytest.raises(ValueError, match="'weight'"):
        v.fit_field_risk(cases.assign(weight=-1.0), "ais3", ["delta_v_kmh"])
    partial = cases.assign(stratum=pd.array([1, pd.NA] * 150, dtype="Int64"))
    with pytest.raises(ValueError, match="'stratum'"):
        v.fit_field_risk(partial, "ais3", ["delta_v_kmh"])
    with pytest.raises(ValueError, match="outcome"):
        v.fit_field_risk(cases, "ais4", ["delta_v_kmh"])


def test_backward_elimination_keeps_significant_terms_and_delta_v():
    cases = synthetic_cases(n=6000, seed=8)
    cases.loc[:99, "pdof_deg"] = np.nan
    cases.loc[100:149, "rib_ais_max"] = np.nan
    fit, log = v.select_terms(cases, "ais3")
    assert (fit.n_cases, fit.n_dropped) == (5850, 150)
    assert fit.terms == ("delta_v_kmh", "age_years")
    actions = log.set_index("term")["action"]
    assert actions["pdof_deg"] == "removed"
    assert actions["ip_intrusion_mm"] == actions["floor_intrusion_mm"] == "set aside"
    # delta-V is kept even when it has no effect
    null = cases.assign(delta_v_kmh=np.random.default_rng(0).permutation(cases["delta_v_kmh"]))
    fit_null, _ = v.select_terms(null, "ais3", candidates=["delta_v_kmh", "pdof_deg"])
    assert fit_null.terms == ("delta_v_kmh",)
    assert fit_null.p_value["delta_v_kmh"] > 0.05


def test_risk_curve_band_and_root(field_fit):
    curve = v.risk_curve(field_fit, np.linspace(0, 100, 101), age_years=70)
    assert list(curve.columns) == ["delta_v_kmh", "p", "lo", "hi"]
    assert np.all((curve["lo"] < curve["p"]) & (curve["p"] < curve["hi"]))
    assert np.all(np.diff(curve["p"]) > 0)
    b = field_fit.params
    closed = -(b["Intercept"] + 70 * b["age_years"]) / b["delta_v_kmh"]
    root = v.curve_root_kmh(curve["delta_v_kmh"], curve["p"])
    assert root == pytest.approx(closed, rel=1e-9)
    # the term order of the model does not matter
    swapped = v.fit_field_risk(synthetic_cases(), "ais3", ["age_years", "delta_v_kmh"])
    swapped_curve = v.risk_curve(swapped, np.linspace(0, 100, 101), age_years=70)
    pd.testing.assert_frame_equal(curve, swapped_curve, rtol=1e-6)
    # on the logit scale the band is narrowest where the data are dense (median 27 km/h)
    width = special.logit(curve["hi"]) - special.logit(curve["lo"])
    assert width.iloc[27] < width.iloc[100]


# ---- under-reporting ----------------------------------------------------------------------------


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
    assert recoded.sum() > 0 and np.all(frame["y"].to_numpy()[recoded] == 0)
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


# ---- simulation side ----------------------------------------------------------------------------


def simulated_risk(n: int = 1000, seed: int = 4, coef=(-8.0, 0.20, 0.03)):
    """Risk and design tables with a known logistic truth: AIS3+ 50 % at 35.5 km/h, age 30."""
    rng = np.random.default_rng(seed)
    samples = pd.DataFrame(
        {
            "sample": np.arange(n),
            "delta_v_kmh": rng.lognormal(3.30, 0.40, n),
            "pdof_deg": rng.uniform(-45, 0, n),
            "age_years": rng.uniform(16, 90, n),
        }
    )
    rows = []
    for age in (30.0, 70.0):
        eta = coef[0] + coef[1] * samples["delta_v_kmh"] + coef[2] * age
        rows.append(
            pd.DataFrame(
                {
                    "sample": samples["sample"],
                    "age_years": age,
                    "age_source": "configured",
                    "status": "ok",
                    "p_ais2": special.expit(eta + 1.0),
                    "p_ais3": special.expit(eta),
                }
            )
        )
    risk = pd.concat(rows, ignore_index=True)
    risk.loc[risk["sample"] == 0, ["status", "p_ais2", "p_ais3"]] = ["timeout", np.nan, np.nan]
    return risk, samples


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
    curves, coefs, true_fit = v.winsmash_curves(sim_frame, "ais3", **kw)
    again, coefs_again, _ = v.winsmash_curves(sim_frame, "ais3", **kw)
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
    bias, bias_coefs, _ = v.winsmash_curves(sim_frame, "ais3", sd_kmh=0.0, **kw)
    bias_head = v.headline_table(bias, bias_coefs).set_index(["source", "age_years"])
    np.testing.assert_allclose(
        bias_head.loc[v.SOURCE_SIM_WINSMASH, "delta_v50_kmh"],
        0.81 * true["delta_v50_kmh"],
        rtol=1e-3,
    )
    # ... scatter alone flattens it
    scatter, scatter_coefs, _ = v.winsmash_curves(sim_frame, "ais3", factor=1.0, **kw)
    slope = scatter_coefs.set_index(["source", "term"])["estimate"]
    assert slope[(v.SOURCE_SIM_WINSMASH, "delta_v_kmh")] < 0.7 * true_fit.params["delta_v_kmh"]


def test_add_winsmash_error_statistics_and_floor():
    dv = np.full(200000, 40.0)
    out = v.add_winsmash_error(dv, np.random.default_rng(0))
    assert out.mean() == pytest.approx(0.81 * 40, abs=0.1)
    assert out.std() == pytest.approx(8.6, abs=0.1)
    low = v.add_winsmash_error(np.full(1000, 2.0), np.random.default_rng(1))
    assert low.min() == v.WINSMASH_FLOOR_KMH
    np.testing.assert_array_equal(out, v.add_winsmash_error(dv, np.random.default_rng(0)))


# ---- full regression ----------------------------------------------------------------------------


def full_design(n: int = 400, seed: int = 6):
    rng = np.random.default_rng(seed)
    samples = pd.DataFrame(
        {
            "sample": np.arange(n),
            "delta_v_kmh": rng.uniform(10, 70, n),
            "belt_friction": rng.uniform(0.2, 0.4, n),
            "pdof_deg": rng.uniform(-45, 0, n),
            "belt_limiter_kn": rng.normal(3.94, 0.69, n),
            "airbag_radius_mm": rng.normal(332, 18, n),
            "age_years": rng.uniform(16, 90, n),
        }
    )
    # by coefficient belt friction (-3.0 /-) beats delta-V (0.08 /km/h); by practical
    # significance (coefficient x central 95 % width) delta-V is about eight times larger
    eta = -5 + 0.08 * samples["delta_v_kmh"] - 3.0 * samples["belt_friction"]
    risk = pd.DataFrame(
        {
            "sample": samples["sample"],
            "age_years": samples["age_years"],
            "age_source": "sampled",
            "status": "ok",
            "p_ais3": special.expit(eta),
        }
    )
    return risk, samples


def test_full_regression_ranks_the_parameters_that_matter():
    risk, samples = full_design()
    reg = v.full_regression(risk, samples)
    assert list(reg.table.columns) == v.REGRESSION_COLUMNS
    assert reg.table["term"].tolist() == ["Intercept", *samples.columns[1:-1], "age_years"]
    assert reg.status == "ok"
    ranking = reg.ranking()
    assert ranking["term"].tolist()[:2] == ["delta_v_kmh", "belt_friction"]
    assert ranking["practical_significance"].iloc[0] == 1.0
    est = reg.table.set_index("term")["estimate"]
    assert est["delta_v_kmh"] == pytest.approx(0.08, rel=1e-5)
    assert est["belt_friction"] == pytest.approx(-3.0, rel=1e-4)
    assert abs(est["belt_friction"]) > abs(est["delta_v_kmh"])
    assert ranking["practical_significance"].iloc[2] < 1e-3


def test_full_regression_reports_constant_and_collinear_columns():
    risk, samples = full_design(n=60)
    samples = samples.assign(seat_friction=0.3, limiter_copy_kn=2 * samples["belt_limiter_kn"])
    reg = v.full_regression(risk, samples)
    assert reg.term_status["seat_friction"] == "constant"
    assert reg.term_status["limiter_copy_kn"] == "collinear"
    assert reg.status.startswith("reduced") and "seat_friction" in reg.status
    assert list(reg.table.columns) == v.REGRESSION_COLUMNS
    assert reg.table.set_index("term").loc["seat_friction"].isna().all()
    assert "seat_friction" not in reg.ranking()["term"].tolist()
    flat = v.full_regression(risk.assign(p_ais3=0.0), samples)
    assert flat.status.startswith("failed") and flat.ranking().empty
    configured = risk.assign(age_source="configured", age_years=70.0)
    at70 = v.full_regression(configured, samples, age_source="configured", age_years=70)
    assert "age_years" not in at70.table["term"].tolist()


# ---- headline numbers, summary and figures ------------------------------------------------------


def test_summary_says_when_field_data_are_missing(sim_frame):
    curves, coefs, _ = v.winsmash_curves(sim_frame, "ais3", n_replicates=2, seed=1)
    head = v.headline_table(curves, coefs)
    assert {"delta_v50_kmh", "odds_ratio_per_10kmh", "age_coef_per_year"} <= set(head.columns)
    risk, samples = full_design(n=80)
    reg = v.full_regression(risk, samples)
    status = pd.DataFrame({"sample": [0, 0, 1, 2], "status": ["timeout", "timeout", "ok", "nan"]})
    flagged = v.flagged_runs(status)
    assert flagged["n_samples"].sum() == 2
    text = v.summary_markdown(head, reg, flagged)
    unstable = pd.DataFrame(
        {
            "sample": [3, 7, 9],
            "status": [
                "rib cage unstable: node displacement 151 mm > 150 mm at t = 69.3 ms",
                "rib cage unstable: node displacement 155 mm > 150 mm at t = 80.5 ms",
                "blow-up (link speed 61 m/s)",
            ],
        }
    )
    kinds = v.flagged_runs(unstable)
    assert kinds["n_samples"].tolist() == [2, 1]
    assert kinds.loc[0, "status"] == "rib cage unstable: node displacement # mm > # mm at t = # ms"
    assert kinds.loc[0, "samples"] == "3 7"
    assert "No field data were given" in text
    assert "`field_data.nass_dir`" in text and '"Field data"' in text
    assert "2 samples have a non-ok status" in text and "delta_v_kmh" in text
    with_field = v.summary_markdown(head, reg, flagged, field_description="NASS/CDS, n = 10")
    assert "No field data" not in with_field and "NASS/CDS, n = 10" in with_field


def test_figures_are_written(tmp_path, field_fit, sim_frame):
    grid = np.linspace(0, 100, 51)
    field = v.field_curves(field_fit, grid)
    under, _ = v.under_reported_curves(field_fit, n_replicates=2, delta_v_grid_kmh=grid)
    parts = [field, under]
    for outcome in v.OUTCOMES:
        c, _, _ = v.winsmash_curves(sim_frame, outcome, n_replicates=2, delta_v_grid_kmh=grid)
        parts.append(c)
    curves = pd.concat(parts, ignore_index=True)
    risk, samples = full_design(n=80)
    captions = [
        vp.plot_field_vs_simulation(curves, tmp_path / "fig33.png"),
        vp.plot_under_reporting(curves, tmp_path / "fig34.png"),
        vp.plot_true_vs_winsmash(curves, tmp_path / "fig39.png"),
        vp.plot_practical_significance(v.full_regression(risk, samples), tmp_path / "fig40.png"),
        vp.plot_field_vs_simulation(
            curves[curves["source"].str.startswith("simulation")], tmp_path / "fig33_sim.png"
        ),
    ]
    assert "no field data" in captions[-1]
    for name in ("fig33", "fig34", "fig39", "fig40", "fig33_sim"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000


# ---- the real NASS/CDS 2000-2014 occupant file --------------------------------------------------


@pytest.fixture(scope="module")
def real_cases() -> pd.DataFrame:
    if not OCCUPANT_FILE.exists():
        pytest.skip(f"{OCCUPANT_FILE} not present")
    raw = pd.read_csv(OCCUPANT_FILE)
    keep = (
        raw["bmode"].eq("Frontal")
        & raw["seatpos"].eq(11)
        & raw["modelyr"].ge(2000)
        & raw["gyear"].between(2000, 2012)
        & raw["age"].ge(16)
    )
    sel = raw[keep]
    return pd.DataFrame(
        {
            "case_id": np.arange(len(sel)),
            "year": sel["gyear"].to_numpy(),
            "psu": sel["psu"].to_numpy(),
            "weight": sel["ratwgt"].to_numpy(dtype=float),
            "delta_v_kmh": sel["dvtotal"].to_numpy(dtype=float),
            "pdof_deg": sel["pdo1"].map(CLOCK_TO_PDOF_DEG).to_numpy(),
            "ip_intrusion_mm": np.nan,
            "floor_intrusion_mm": np.nan,
            "age_years": sel["age"].to_numpy(dtype=float),
            "mais": sel["mais"].to_numpy(),
        }
    )


def test_real_file_mais3_risk_rises_with_delta_v_and_age(real_cases):
    fit, log = v.select_terms(real_cases, "ais3")
    assert fit.outcome_label == "MAIS3+"  # the file has no rib codes
    assert fit.n_cases == len(real_cases) == 8050 and fit.n_psu == 27
    assert {"delta_v_kmh", "age_years"} <= set(fit.terms)
    for term in ("delta_v_kmh", "age_years"):
        assert fit.params[term] > 0 and fit.p_value[term] < 0.05
    assert log.set_index("term").loc["ip_intrusion_mm", "reason"] == "no data"
    curves = v.field_curves(fit)
    dv50 = {a: v.curve_root_kmh(c["delta_v_kmh"], c["p"]) for a, c in curves.groupby("age_years")}
    assert 30 < dv50[70.0] < dv50[30.0] < 100
