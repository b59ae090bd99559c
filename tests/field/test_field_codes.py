"""PDOF, clock-direction and intrusion-class conversions (field.codes)."""

from __future__ import annotations

import numpy as np

from stochbuck import field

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
