"""Tests of the NASS/CDS readers, the thesis selection and the weighted field fits."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import special, stats

from stochbuck import field, field_fits, field_plots
from stochbuck.parameters import load_parameter_catalogue
from stochbuck.schema_check import check_against_schema

REPO = Path(__file__).resolve().parents[1]
NASS_DIR = REPO.parent / "shared" / "data" / "nass"
OCCUPANTS_CSV = NASS_DIR / "cds_occupants_2000_2014.csv"

needs_nass = pytest.mark.skipif(not NASS_DIR.is_dir(), reason=f"no NASS data at {NASS_DIR}")

# The thesis selection on the 2000-2014 extract, case years 2000-2012 (checked by hand: each
# step only removes rows, drivers are about 80 % of front-outboard occupants, the extract has
# no missing delta-V or age).
COHORT_N = [32644, 30718, 15126, 9424, 7462, 6098, 5897, 5897, 5897]
COHORT_WEIGHTED_N = [
    14200330.5,
    13004581.8,
    5344646.8,
    3171318.4,
    2600519.2,
    2139365.6,
    2097345.9,
    2097345.9,
    2097345.9,
]


# ---- fixtures ----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def occupants() -> pd.DataFrame:
    return field.read_cds_occupants(OCCUPANTS_CSV)


@pytest.fixture(scope="module")
def cohorts(occupants):
    selected, flow = field.select_thesis_cohort(occupants)
    wide, _ = field.select_thesis_cohort(occupants, pdof_window_deg=field.FRONTAL_PDOF_WINDOW_DEG)
    return selected, flow, wide


@pytest.fixture(scope="module")
def real_fits(cohorts):
    selected, _, wide = cohorts
    return field_fits.fit_field_parameters(selected, pdof_cohort=wide)


@pytest.fixture(scope="module")
def cds2015():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        table = field.read_cds_yearly(NASS_DIR, 2015)
    return table, [w for w in caught if issubclass(w.category, field.FieldDataWarning)]


# ---- conversions -------------------------------------------------------------------------------


def test_nass_pdof_wraps_to_study_convention():
    out = field.nass_pdof_to_study_deg([345, 0, 180, 359, 15, 90, 270, 998])
    np.testing.assert_allclose(out[:7], [-15, 0, 180, -1, 15, 90, -90])
    assert np.isnan(out[7])


def test_pdof_from_components_signs():
    # frontal (DVLONG < 0), force from the left (DVLAT > 0) -> near side (negative)
    out = field.pdof_from_components_deg([-20, -20, -20, 0, 10], [5, -5, 0, 0, 0])
    np.testing.assert_allclose(out[:3], [-np.degrees(np.arctan(0.25)), 14.036, 0.0], atol=1e-3)
    assert np.isnan(out[3])
    assert out[4] == 180.0


def test_clock_intervals_and_selection_window():
    centre, lo, hi = field.clock_to_pdof_deg([11, 12, 1, 6, 9])
    np.testing.assert_allclose(centre, [-30, 0, 30, 180, -90])
    np.testing.assert_allclose(lo, [-45, -15, 15, 165, -105])
    np.testing.assert_allclose(hi, [-15, 15, 45, 195, -75])
    assert field.clock_selection_window_deg((-45, 0)) == (-45.0, 15.0)
    assert field.clock_selection_window_deg((-75, 75)) == (-75.0, 75.0)
    keep = field.pdof_in_window([-45, -45, -15, 15, -20, 1], [-15, -45, 15, 45, -20, 1])
    np.testing.assert_array_equal(keep, [True, True, True, False, True, False])


def test_intrusion_classes_in_mm():
    point, lo, hi = field.intrusion_interval_mm([0, 1, 3, 6, 7, 9])
    np.testing.assert_allclose(lo[:5], [0, 30, 150, 610, 30])
    np.testing.assert_allclose(hi[:4], [30, 80, 300, np.inf])
    np.testing.assert_allclose(point[:4], [0, 55, 225, 610])
    assert np.isnan(lo[5])


# ---- readers: the occupant-level 2000-2014 extract ----------------------------------------------


@needs_nass
def test_occupant_reader_gives_canonical_table(occupants):
    assert list(occupants.columns) == field.CANONICAL_COLUMNS
    assert len(occupants) == 32644
    assert occupants["case_id"].is_unique
    # clock directions are interval-censored, intrus_p fills only "any intrusion"
    assert (occupants["pdof_hi_deg"] - occupants["pdof_lo_deg"] == 30).all()
    assert occupants["ip_intrusion_mm"].isna().all()
    assert occupants["floor_intrusion_mm"].isna().all()
    assert occupants["rib_ais_max"].isna().all()
    intruded = occupants["any_intrusion_lo_mm"] >= field.INTRUSION_THRESHOLD_MM
    assert intruded.sum() == 32644 - 20244  # intrus_p == 0 in 20,244 rows


@needs_nass
def test_thesis_cohort_flow_is_stable(cohorts):
    selected, flow, _ = cohorts
    assert list(flow.columns) == ["step", "n", "weighted_n"]
    assert flow["n"].tolist() == COHORT_N
    np.testing.assert_allclose(flow["weighted_n"], COHORT_WEIGHTED_N, rtol=1e-7)
    assert len(selected) == COHORT_N[-1]
    assert (selected["seat_position"] == 11).all() and (selected["damage_plane"] == "F").all()
    assert set(selected["pdof_deg"]) == {-30.0, 0.0}  # 11 and 12 o'clock
    assert selected["year"].between(2000, 2012).all() and (selected["model_year"] >= 2000).all()


@needs_nass
def test_occupant_reader_names_file_and_column(tmp_path):
    raw = pd.read_csv(OCCUPANTS_CSV, nrows=50)
    missing = tmp_path / "no_pdo1.csv"
    raw.drop(columns="pdo1").to_csv(missing, index=False)
    with pytest.raises(ValueError, match=r"no_pdo1\.csv: column 'pdo1' is missing"):
        field.read_cds_occupants(missing)
    bad = tmp_path / "bad_intrusion.csv"
    raw.assign(intrus_p=3.0).to_csv(bad, index=False)
    with pytest.raises(ValueError, match=r"bad_intrusion\.csv: column 'intrus_p'"):
        field.read_cds_occupants(bad)
    text = tmp_path / "text_age.csv"
    raw.assign(age="old").to_csv(text, index=False)
    with pytest.raises(ValueError, match=r"text_age\.csv: column 'age'"):
        field.read_cds_occupants(text)


# ---- readers: NHTSA yearly tables ----------------------------------------------------------------


def _coded_tables() -> dict[str, pd.DataFrame]:
    """Two cases in NHTSA numeric codes (as in NHTSA's own files, not relabelled)."""
    acc = pd.DataFrame(
        {"PSU": [2, 2], "CASENO": [1, 2], "RATWGT": [10.0, 30.0], "PSUSTRAT": [3, 3]}
    ).assign(YEAR=2015)
    veh = {"PSU": [2, 2], "CASENO": [1, 2], "VEHNO": [1, 1]}
    gv = pd.DataFrame(
        {
            **veh,
            "DVTOTAL": [30, np.nan],
            "DVLONG": [-29, -16],
            "DVLAT": [8, -12],
            "MODELYR": [2005, 9999],
            "ROLLOVER": [0, 2],
        }
    )
    ve = pd.DataFrame({**veh, "GAD1": ["F", "L"], "PDOF1": [345, 999]})
    oa = pd.DataFrame(
        {**veh, "OCCNO": [1, 1], "SEATPOS": [11, 13], "AGE": [42, 999], "MAIS08": [3, 0]}
    )
    oi = pd.DataFrame(
        {
            "PSU": [2, 2],
            "CASENO": [1, 1],
            "VEHNO": [1, 1],
            "OCCNO": [1, 1],
            "REGION08": [4, 8],
            "STRTYP08": [5, 5],
            "STRSPC08": [2, 10],
            "AIS08": [2, 3],
        }
    )
    vi = pd.DataFrame(
        {**veh, "INLOC1": [11, np.nan], "INCOMP1": [2, np.nan], "INMAG1": [3, np.nan]}
    ).assign(INLOC2=[11, np.nan], INCOMP2=[6, np.nan], INMAG2=[5, np.nan])
    return {"accident": acc, "gv": gv, "ve": ve, "oa": oa, "oi": oi, "vi": vi}


def _write(tables: dict[str, pd.DataFrame], directory: Path, prefix="cds2015_") -> None:
    for name, frame in tables.items():
        frame.to_csv(directory / f"{prefix}{name}.csv", index=False)


def test_yearly_reader_on_numeric_codes(tmp_path):
    _write(_coded_tables(), tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error", field.FieldDataWarning)  # complete data: no warning
        table = field.read_cds_yearly(tmp_path, 2015)
    first, second = table.iloc[0], table.iloc[1]
    assert first["pdof_deg"] == -15.0 and first["delta_v_kmh"] == 30.0  # PDOF1, DVTOTAL
    assert second["delta_v_kmh"] == pytest.approx(20.0)  # DVTOTAL missing: from components
    assert second["pdof_deg"] == pytest.approx(-np.degrees(np.arctan2(-12, 16)))
    assert first["weight"] == 10.0 and first["stratum"] == 3
    assert first["age_years"] == 42 and pd.isna(second["age_years"])
    assert first["model_year"] == 2005 and pd.isna(second["model_year"])
    assert not first["rollover"] and second["rollover"]
    assert first["damage_plane"] == "F" and first["seat_position"] == 11
    assert first["mais"] == 3 and first["rib_ais_max"] == 2  # the femur AIS 3 is not a rib
    assert second["rib_ais_max"] == 0  # uninjured (MAIS 0), no injury records
    # IP left class 3 (15-29 cm); the A-pillar (class 5) counts only for "any"
    assert (first["ip_intrusion_lo_mm"], first["ip_intrusion_hi_mm"]) == (150.0, 300.0)
    assert (first["floor_intrusion_lo_mm"], first["floor_intrusion_hi_mm"]) == (0.0, 30.0)
    assert first["any_intrusion_lo_mm"] == 460.0
    assert second["ip_intrusion_mm"] == 0.0  # inspected interior, nothing coded


def test_yearly_reader_names_file_and_column(tmp_path):
    tables = _coded_tables()
    _write({**tables, "oa": tables["oa"].drop(columns="OCCNO")}, tmp_path)
    with pytest.raises(ValueError, match=r"cds2015_oa\.csv: column 'OCCNO'"):
        field.read_cds_yearly(tmp_path, 2015)
    _write({**tables, "accident": tables["accident"].drop(columns="RATWGT")}, tmp_path)
    with pytest.raises(ValueError, match=r"cds2015_accident\.csv: column 'RATWGT'"):
        field.read_cds_yearly(tmp_path, 2015)
    _write({**tables, "gv": tables["gv"].assign(VEHNO=[1, "one"])}, tmp_path)
    with pytest.raises(ValueError, match=r"cds2015_gv\.csv: column 'VEHNO': non-numeric"):
        field.read_cds_yearly(tmp_path, 2015)
    # an unknown label in a coded column is not an error: it becomes NA and is reported
    _write({**tables, "gv": tables["gv"].assign(DVLONG=["-29", "fast"])}, tmp_path)
    with pytest.warns(field.FieldDataWarning, match=r"cds2015_gv\.csv DVLONG: unknown labels"):
        table = field.read_cds_yearly(tmp_path, 2015)
    assert np.isnan(table.loc[1, "delta_v_kmh"])
    _write(tables, tmp_path)
    (tmp_path / "cds2015_ve.csv").unlink()
    with pytest.raises(FileNotFoundError, match=r"cds2015_ve\.csv"):
        field.read_cds_yearly(tmp_path, 2015)


def test_yearly_reader_warns_when_a_table_or_column_is_missing(tmp_path):
    tables = _coded_tables()
    del tables["vi"]
    tables["oa"] = tables["oa"].drop(columns="AGE")
    _write(tables, tmp_path)
    with pytest.warns(field.FieldDataWarning, match="AGE missing.*vi.csv not found"):
        table = field.read_cds_yearly(tmp_path, 2015)
    assert table["age_years"].isna().all() and table["ip_intrusion_mm"].isna().all()


@needs_nass
def test_yearly_reader_on_shared_2015_tables(cds2015):
    table, caught = cds2015
    assert list(table.columns) == field.CANONICAL_COLUMNS
    assert len(table) == 5479 and table["case_id"].is_unique  # one row per OA occupant
    message = str(caught[0].message)
    assert len(caught) == 1
    for wiped in ("DVTOTAL has no values", "PDOF1 has no values", "age_years: 99.4 %"):
        assert wiped in message
    gv = pd.read_csv(
        NASS_DIR / "cds2015_gv.csv", usecols=["PSU", "CASENO", "VEHNO", "DVLONG", "DVLAT"]
    )
    joined = table.merge(
        gv.rename(columns=str.lower), on=["psu", "caseno", "vehno"], how="left", validate="m:1"
    )
    assert len(joined) == len(table)
    expected = np.hypot(joined["dvlong"], joined["dvlat"])
    np.testing.assert_allclose(joined["delta_v_kmh"], expected, equal_nan=True)
    assert table["delta_v_kmh"].notna().sum() == 2869
    acc = pd.read_csv(NASS_DIR / "cds2015_accident.csv", usecols=["PSU", "CASENO", "RATWGT"])
    weights = table.merge(acc.rename(columns=str.lower), on=["psu", "caseno"])
    np.testing.assert_allclose(weights["weight"], weights["ratwgt"])


@needs_nass
def test_2015_labels_are_mapped_back(cds2015):
    table, _ = cds2015
    assert table["seat_position"].value_counts()[11] == 3686  # 'FRONT LEFT SIDE'
    assert table["mais"].value_counts().to_dict() == {
        0: 1166,
        1: 911,
        2: 257,
        3: 132,
        4: 31,
        5: 25,
        6: 20,
    }
    assert table["rib_ais_max"].value_counts().to_dict() == {
        0: 2392,
        3: 80,
        1: 37,
        2: 30,
        5: 7,
        4: 4,
    }
    both = table["rib_ais_max"].notna() & table["mais"].notna()
    assert (table.loc[both, "rib_ais_max"] <= table.loc[both, "mais"]).all()
    assert table["rollover"].value_counts().to_dict() == {False: 4844, True: 520}
    lo = table["ip_intrusion_lo_mm"].value_counts().to_dict()
    assert lo == {0.0: 2288, 30.0: 25, 80.0: 15, 150.0: 15, 300.0: 5, 460.0: 1}


@needs_nass
def test_2015_pdof_sign_agrees_with_clock_direction(cds2015):
    """DOF1 keeps 10-12 o'clock labels: the PDOF derived from DVLONG/DVLAT must match them."""
    table, _ = cds2015
    ve = pd.read_csv(NASS_DIR / "cds2015_ve.csv", usecols=["PSU", "CASENO", "VEHNO", "DOF1"])
    m = table.merge(ve.rename(columns=str.lower), on=["psu", "caseno", "vehno"])
    for label, (lo, hi) in {"10 O": (-80, -45), "11 O": (-45, -10), "12 O": (-15, 15)}.items():
        pdof = m.loc[m["dof1"] == label, "pdof_deg"].dropna()
        assert len(pdof) > 100 and pdof.between(lo, hi).all()


@needs_nass
def test_2015_selection_loses_every_case_to_the_wiped_age(cds2015):
    table, _ = cds2015
    _, flow = field.select_thesis_cohort(table, years=(2015, 2015))
    assert flow["n"].tolist() == [5479, 5479, 4641, 2053, 1432, 661, 639, 639, 0]


# ---- fits: delta-V ---------------------------------------------------------------------------------


def test_lognormal_recovers_parameters():
    x = np.random.default_rng(1).lognormal(3.30, 0.40, 20000)
    fit = field_fits.fit_lognormal(x)
    assert fit["meanlog"] == pytest.approx(3.30, abs=0.01)
    assert fit["sdlog"] == pytest.approx(0.40, abs=0.01)
    true = field_fits.fit_lognormal(field_fits.remove_winsmash_bias(x))
    assert true["meanlog"] == pytest.approx(fit["meanlog"] - np.log(0.81))
    assert true["sdlog"] == pytest.approx(fit["sdlog"])


def test_weights_undo_unequal_sampling():
    """Severe crashes oversampled (as in NASS): RATWGT-style weights recover the population."""
    rng = np.random.default_rng(2)
    population = rng.lognormal(3.0, 0.4, 200000)
    p_sample = np.clip((population / 60.0) ** 1.5, 0.02, 1.0)
    sampled = rng.random(population.size) < p_sample
    x, w = population[sampled], 1.0 / p_sample[sampled]
    weighted = field_fits.fit_lognormal(x, w)
    unweighted = field_fits.fit_lognormal(x)
    assert weighted["meanlog"] == pytest.approx(3.0, abs=0.02)
    assert weighted["sdlog"] == pytest.approx(0.4, abs=0.02)
    assert unweighted["meanlog"] > 3.15  # the bias the weights remove


def _clock_sample(rng, n, mu, sigma, window=(-75.0, 75.0)):
    x = rng.normal(mu, sigma, 4 * n)
    x = x[(x >= window[0]) & (x <= window[1])][:n]
    hour = np.round(x / 30.0)
    return field.clock_to_pdof_deg(np.where(hour <= 0, hour + 12, hour))


def test_integer_weights_equal_replication():
    rng = np.random.default_rng(3)
    n = 400
    reps = rng.integers(1, 5, n)
    dv = rng.lognormal(3.3, 0.4, n)
    _, lo, hi = _clock_sample(rng, n, -3.0, 20.0)
    intruded = rng.random(n) < special.expit(-3.0 + 0.05 * dv)
    mag_lo = np.where(intruded, rng.choice([30.0, 80.0, 150.0], n), 0.0)
    mag_hi = np.where(intruded, mag_lo + 50.0, 30.0)
    age = np.floor(14 + rng.gamma(1.8, 13.0, n))

    def rep(a):
        return np.repeat(a, reps)

    pairs = [
        (field_fits.fit_lognormal(dv, reps), field_fits.fit_lognormal(rep(dv))),
        (
            field_fits.fit_truncated_normal(lo, hi, reps, -75, 75),
            field_fits.fit_truncated_normal(rep(lo), rep(hi), None, -75, 75),
        ),
        (
            field_fits.fit_hurdle_exponential(dv, mag_lo, mag_hi, reps),
            field_fits.fit_hurdle_exponential(rep(dv), rep(mag_lo), rep(mag_hi)),
        ),
        (field_fits.fit_age(age, reps), field_fits.fit_age(rep(age))),
    ]
    keys = ["meanlog", "sdlog", "mu", "sigma", "logit_intercept", "logit_slope", "rate_per_mm"]
    keys += ["shape", "scale_years"]
    for weighted, replicated in pairs:
        shared = [k for k in keys if k in weighted]
        assert shared
        for key in shared:
            assert weighted[key] == pytest.approx(replicated[key], rel=1e-5), key
        assert weighted["weighted_n"] == pytest.approx(replicated["weighted_n"])


# ---- fits: PDOF --------------------------------------------------------------------------------------


def test_truncated_normal_recovers_exact_data():
    rng = np.random.default_rng(4)
    a, b = (-45 + 2.2) / 21.2, (0 + 2.2) / 21.2
    x = stats.truncnorm.rvs(a, b, loc=-2.2, scale=21.2, size=40000, random_state=rng)
    fit = field_fits.fit_truncated_normal(x, x, None, -45.0, 0.0)
    assert fit["n_interval"] == 0 and fit["converged"]
    assert fit["mu"] == pytest.approx(-2.2, abs=2.0)
    assert fit["sigma"] == pytest.approx(21.2, abs=1.2)


def test_truncated_normal_recovers_weighted_clock_data():
    rng = np.random.default_rng(5)
    _, lo, hi = _clock_sample(rng, 20000, -3.0, 20.0)
    weights = rng.gamma(2.0, 50.0, lo.size)  # independent of PDOF: must not bias
    fit = field_fits.fit_truncated_normal(lo, hi, weights, -75.0, 75.0)
    assert fit["n_interval"] == lo.size
    assert fit["mu"] == pytest.approx(-3.0, abs=0.8)
    assert fit["sigma"] == pytest.approx(20.0, abs=0.8)


def test_truncated_normal_refuses_a_runaway_estimate():
    """Exact PDOF piled up at 0 (as in the 2015 near-side cases): no finite MLE on [-45, 0]."""
    x = -np.random.default_rng(16).exponential(8.0, 3000)
    x = x[x >= -45.0]
    with pytest.raises(ValueError, match="no finite maximum-likelihood"):
        field_fits.fit_truncated_normal(x, x, None, -45.0, 0.0)


def test_two_clock_bins_cannot_identify_the_normal():
    rng = np.random.default_rng(6)
    _, lo, hi = _clock_sample(rng, 2000, -3.0, 20.0, window=(-45.0, 15.0))
    with pytest.raises(ValueError, match="fewer than 3 distinct intervals"):
        field_fits.fit_truncated_normal(lo, hi, None, -45.0, 15.0)


# ---- fits: intrusion and age ---------------------------------------------------------------------------


def _intrusion_sample(rng, dv, intercept, slope, rate):
    intruded = rng.random(dv.size) < special.expit(intercept + slope * dv)
    magnitude = field.INTRUSION_THRESHOLD_MM + rng.exponential(1.0 / rate, dv.size)
    edges = np.array([lo for lo, _ in field.INTRUSION_CLASS_MM.values()] + [np.inf])
    k = np.searchsorted(edges, magnitude, side="right") - 1
    lo = np.where(intruded, edges[k], 0.0)
    hi = np.where(intruded, edges[k + 1], field.INTRUSION_THRESHOLD_MM)
    return lo, hi


def test_hurdle_recovers_interval_censored_classes():
    rng = np.random.default_rng(7)
    dv = rng.lognormal(3.3, 0.4, 30000)
    lo, hi = _intrusion_sample(rng, dv, -5.46, 0.074, 0.01)
    fit = field_fits.fit_hurdle_exponential(dv, lo, hi)
    assert fit["logit_intercept"] == pytest.approx(-5.46, abs=0.25)
    assert fit["logit_slope"] == pytest.approx(0.074, abs=0.005)
    assert fit["rate_per_mm"] == pytest.approx(0.01, rel=0.05)
    assert fit["n_intruded"] > 1000


def test_hurdle_weights_undo_oversampled_intrusions():
    rng = np.random.default_rng(8)
    dv = rng.lognormal(3.3, 0.4, 60000)
    lo, hi = _intrusion_sample(rng, dv, -5.15, 0.076, 0.02)
    intruded = lo >= field.INTRUSION_THRESHOLD_MM
    p_sample = np.where(intruded, 1.0, 0.25)  # keep every intruded case, a quarter of the rest
    keep = rng.random(dv.size) < p_sample
    weighted = field_fits.fit_hurdle_exponential(dv[keep], lo[keep], hi[keep], 1 / p_sample[keep])
    unweighted = field_fits.fit_hurdle_exponential(dv[keep], lo[keep], hi[keep])
    assert weighted["logit_intercept"] == pytest.approx(-5.15, abs=0.3)
    assert weighted["logit_slope"] == pytest.approx(0.076, abs=0.006)
    assert unweighted["logit_intercept"] > -4.0  # log(4) too high without the weights


def test_exponential_exact_data_closed_form():
    x = np.random.default_rng(9).exponential(1 / 0.079, 5000)
    fit = field_fits.fit_exponential(x, x)
    assert fit["rate_per_mm"] == pytest.approx(1 / x.mean())
    assert fit["rate_per_mm"] == pytest.approx(0.079, rel=0.05)


def test_logistic_cluster_standard_errors_are_larger_with_cluster_effects():
    rng = np.random.default_rng(10)
    groups = np.repeat(np.arange(24), 250)
    x = rng.uniform(10, 70, groups.size)
    shift = rng.normal(0, 0.8, 24)[groups]  # PSU-level effect the model does not know
    y = (rng.random(x.size) < special.expit(-4 + 0.07 * x + shift)).astype(float)
    naive = field_fits.fit_logistic(y, x)
    cluster = field_fits.fit_logistic(y, x, groups=groups)
    assert cluster["logit_slope"] == naive["logit_slope"]
    assert cluster["logit_intercept_se"] > 1.5 * naive["logit_intercept_se"]


def test_age_gamma_recovers_parameters():
    rng = np.random.default_rng(12)
    age = np.floor(14.0 + rng.gamma(1.8, 13.0, 20000))
    fit = field_fits.fit_age(age)
    assert fit["shape"] == pytest.approx(1.8, abs=0.1)
    assert fit["scale_years"] == pytest.approx(13.0, abs=0.8)
    assert fit["empirical_quantiles"]["q50"] == np.quantile(age, 0.5, method="inverted_cdf")
    with pytest.raises(ValueError, match="min_age_years"):
        field_fits.fit_age([13.0, 30.0])


# ---- fits on the real 2000-2012 data, and the fitted_parameters file ---------------------------------------


@needs_nass
def test_real_fits_are_stable(real_fits):
    ws, true = real_fits["delta_v_winsmash_kmh"], real_fits["delta_v_kmh"]
    assert ws["meanlog"] == pytest.approx(2.9914, abs=1e-3)
    assert ws["sdlog"] == pytest.approx(0.4060, abs=1e-3)
    assert true["meanlog"] == pytest.approx(ws["meanlog"] - np.log(0.81))
    pdof = real_fits["pdof_deg"]
    assert pdof["n"] == 7202 and pdof["fit_window_deg"] == [-75.0, 75.0]
    assert pdof["mu"] == pytest.approx(0.0, abs=0.1)
    assert pdof["sigma"] == pytest.approx(18.16, abs=0.05)
    ip = real_fits["ip_intrusion_winsmash"]
    assert ip["column_prefix"] == "any_intrusion"  # the extract has no IP-only intrusion
    assert ip["logit_intercept"] == pytest.approx(-3.379, abs=0.01)
    assert ip["logit_slope"] == pytest.approx(0.0613, abs=1e-3)
    # the true-delta-V covariate rescales the slope by 0.81, nothing else
    assert real_fits["ip_intrusion_mm"]["logit_slope"] == pytest.approx(0.81 * ip["logit_slope"])


@needs_nass
def test_near_side_clock_cohort_alone_is_refused(cohorts):
    selected, _, _ = cohorts
    with pytest.raises(ValueError, match="cannot identify"):
        field_fits.fit_field_parameters(selected)


@needs_nass
def test_fitted_parameters_replace_source_fitted_entries(real_fits, tmp_path):
    fitted = tmp_path / "fitted_parameters.yaml"
    field_fits.write_fitted_parameters(real_fits, fitted, "NASS/CDS 2000-2012")
    data = yaml.safe_load(fitted.read_text())
    check_against_schema(data, "parameters.schema.yaml", str(fitted))
    published = yaml.safe_load((REPO / "config" / "parameters.yaml").read_text())
    names = ["delta_v_kmh", "pdof_deg", "ip_intrusion_mm", "floor_intrusion_mm"]
    assert list(data["parameters"]) == names
    for name in names:
        ours, theirs = data["parameters"][name], published["parameters"][name]
        assert set(ours) - {"reference", "source"} == set(theirs) - {"reference", "source"}
    catalogue = tmp_path / "parameters.yaml"
    for name in names:
        published["parameters"][name]["source"] = "fitted"
    catalogue.write_text(yaml.safe_dump(published, sort_keys=False))
    loaded = load_parameter_catalogue(catalogue, fitted)
    assert loaded["delta_v_kmh"].spec["meanlog"] == pytest.approx(
        real_fits["delta_v_kmh"]["meanlog"], abs=1e-5
    )
    assert loaded["pdof_deg"].spec["truncation"] == {"lower": -45.0, "upper": 0.0}
    assert loaded["ip_intrusion_mm"].spec["rate_per_mm"] == pytest.approx(
        real_fits["ip_intrusion_mm"]["rate_per_mm"], rel=1e-5
    )


# ---- EDR-matched regressions (Table 6, Figure 25) -------------------------------------------------------


def _edr_table(rng, n=1000):
    edr = rng.uniform(15.0, 70.0, n)
    table = pd.DataFrame(
        {
            "edr_dvx_kmh": edr,
            "small_overlap": (rng.random(n) < 0.2).astype(int),
            "winsmash_2008": (rng.random(n) < 0.5).astype(int),
            "examiner_comment": rng.choice([-1, 0, 1], n, p=[0.15, 0.7, 0.15]),
        }
    )
    beta = field_fits.PUBLISHED["winsmash_vs_edr"]
    table["winsmash_dvx_kmh"] = edr * (
        beta["edr_dvx"]
        + beta["edr_dvx_x_small_overlap"] * table["small_overlap"]
        + beta["edr_dvx_x_winsmash_2008"] * table["winsmash_2008"]
        + beta["edr_dvx_x_examiner_comment"] * table["examiner_comment"]
    ) + rng.normal(0.0, 4.0, n)
    angle = rng.uniform(-45.0, 10.0, n)
    table["edr_pulse_angle_deg"] = angle
    table["pdof_deg"] = 0.65 * angle + rng.normal(0.0, 5.0, n)
    return table


def test_winsmash_regression_recovers_table6():
    table = _edr_table(np.random.default_rng(13))
    fit = field_fits.fit_winsmash_vs_edr(table)
    for term, value in field_fits.PUBLISHED["winsmash_vs_edr"].items():
        se = fit["standard_errors"][term]
        assert se < 0.02
        assert fit["coefficients"][term] == pytest.approx(value, abs=4 * se), term
    assert fit["residual_sd_kmh"] == pytest.approx(4.0, rel=0.1)
    slope = field_fits.fit_pdof_vs_pulse_angle(table)
    assert slope["slope_se"] < 0.02
    assert slope["slope"] == pytest.approx(0.65, abs=4 * slope["slope_se"])


def test_edr_tables_name_missing_and_bad_columns():
    table = _edr_table(np.random.default_rng(14), n=20)
    with pytest.raises(ValueError, match="edr.csv: column 'small_overlap' is missing"):
        field_fits.fit_winsmash_vs_edr(table.drop(columns="small_overlap"), source="edr.csv")
    with pytest.raises(ValueError, match="column 'examiner_comment'"):
        field_fits.fit_winsmash_vs_edr(table.assign(examiner_comment=2))
    with pytest.raises(ValueError, match="column 'pdof_deg'"):
        field_fits.fit_pdof_vs_pulse_angle(table.drop(columns="pdof_deg"))


# ---- figures 21-25 ---------------------------------------------------------------------------------------


@needs_nass
def test_field_figures_are_written(cohorts, real_fits, tmp_path):
    selected, _, wide = cohorts
    captions = [
        field_plots.plot_delta_v_fit(selected, real_fits, tmp_path / "fig21.png"),
        field_plots.plot_pdof_fit(wide, real_fits, tmp_path / "fig22.png"),
        field_plots.plot_intrusion_fit(selected, real_fits, tmp_path / "fig23.png"),
        field_plots.plot_intrusion_fit(
            selected, real_fits, tmp_path / "fig24.png", "floor_intrusion", 24
        ),
    ]
    table = _edr_table(np.random.default_rng(15), n=200)
    slope = field_fits.fit_pdof_vs_pulse_angle(table)
    captions.append(field_plots.plot_pdof_vs_pulse_angle(table, slope, tmp_path / "fig25.png"))
    for number, caption in zip(range(21, 26), captions):
        png = tmp_path / f"fig{number}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
        assert "\n" not in caption and len(caption) > 40
    assert "2.99" in captions[0] and "18.2" in captions[1] and "stand-in" in captions[2]
