"""The thesis selection and its cohort flow (field.cohort)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from field_cases import (
    COHORT_N,
    COHORT_WEIGHTED_N,
    OCCUPANTS_CSV,
    needs_nass,
)

from stochbuck import field


@pytest.fixture(scope="module")
def occupants() -> pd.DataFrame:
    return field.read_cds_occupants(OCCUPANTS_CSV)


@pytest.fixture(scope="module")
def cohorts(occupants):
    selected, flow = field.select_thesis_cohort(occupants)
    wide, _ = field.select_thesis_cohort(occupants, pdof_window_deg=field.FRONTAL_PDOF_WINDOW_DEG)
    return selected, flow, wide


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
