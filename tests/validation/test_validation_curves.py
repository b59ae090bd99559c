"""Risk curves with delta-method bands (validation.curves)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import special
from validation_cases import synthetic_cases

from stochbuck import validation as v


@pytest.fixture(scope="module")
def field_fit() -> v.FieldFit:
    return v.fit_field_risk(synthetic_cases(), "ais3", ["delta_v_kmh", "age_years"])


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
