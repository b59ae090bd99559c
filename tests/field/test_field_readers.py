"""Readers of the 2000-2014 occupant extract and the NHTSA yearly tables (field.readers)."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest
from field_cases import (
    NASS_DIR,
    OCCUPANTS_CSV,
    coded_tables,
    needs_nass,
    write_tables,
)

from stochbuck import field


@pytest.fixture(scope="module")
def occupants() -> pd.DataFrame:
    return field.read_cds_occupants(OCCUPANTS_CSV)


@pytest.fixture(scope="module")
def cds2015():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        table = field.read_cds_yearly(NASS_DIR, 2015)
    return table, [w for w in caught if issubclass(w.category, field.FieldDataWarning)]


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


def test_yearly_reader_on_numeric_codes(tmp_path):
    write_tables(coded_tables(), tmp_path)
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
    tables = coded_tables()
    write_tables({**tables, "oa": tables["oa"].drop(columns="OCCNO")}, tmp_path)
    with pytest.raises(ValueError, match=r"cds2015_oa\.csv: column 'OCCNO'"):
        field.read_cds_yearly(tmp_path, 2015)
    write_tables({**tables, "accident": tables["accident"].drop(columns="RATWGT")}, tmp_path)
    with pytest.raises(ValueError, match=r"cds2015_accident\.csv: column 'RATWGT'"):
        field.read_cds_yearly(tmp_path, 2015)
    write_tables({**tables, "gv": tables["gv"].assign(VEHNO=[1, "one"])}, tmp_path)
    with pytest.raises(ValueError, match=r"cds2015_gv\.csv: column 'VEHNO': non-numeric"):
        field.read_cds_yearly(tmp_path, 2015)
    # an unknown label in a coded column is not an error: it becomes NA and is reported
    write_tables({**tables, "gv": tables["gv"].assign(DVLONG=["-29", "fast"])}, tmp_path)
    with pytest.warns(field.FieldDataWarning, match=r"cds2015_gv\.csv DVLONG: unknown labels"):
        table = field.read_cds_yearly(tmp_path, 2015)
    assert np.isnan(table.loc[1, "delta_v_kmh"])
    write_tables(tables, tmp_path)
    (tmp_path / "cds2015_ve.csv").unlink()
    with pytest.raises(FileNotFoundError, match=r"cds2015_ve\.csv"):
        field.read_cds_yearly(tmp_path, 2015)


def test_yearly_reader_warns_when_a_table_or_column_is_missing(tmp_path):
    tables = coded_tables()
    del tables["vi"]
    tables["oa"] = tables["oa"].drop(columns="AGE")
    write_tables(tables, tmp_path)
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
    clock = {"10 O": (-80, -45, 177), "11 O": (-45, -10, 347), "12 O": (-15, 15, 1019)}
    for label, (lo, hi, n) in clock.items():
        pdof = m.loc[m["dof1"] == label, "pdof_deg"].dropna()
        assert len(pdof) == n and pdof.between(lo, hi).all()
        # the median sits near the clock's centre (30 deg per hour, 12 o'clock = 0)
        centre = {"10 O": -60.0, "11 O": -30.0, "12 O": 0.0}[label]
        assert abs(pdof.median() - centre) < 10.0


@needs_nass
def test_2015_selection_loses_every_case_to_the_wiped_age(cds2015):
    table, _ = cds2015
    _, flow = field.select_thesis_cohort(table, years=(2015, 2015))
    assert flow["n"].tolist() == [5479, 5479, 4641, 2053, 1432, 661, 639, 639, 0]
