"""Thesis Figure 2: the bolt Monte Carlo reproduces the published mean stress."""

import numpy as np
import pytest

from stochbuck.design.bolt import bolt_monte_carlo, bolt_stress_mpa


def test_deterministic_stress_is_one_mpa():
    assert bolt_stress_mpa(100 * np.pi / 4, 10.0) == pytest.approx(1.0)


def test_mean_stress_matches_thesis_and_second_order_theory():
    stress, summary = bolt_monte_carlo(10.0, 1.0, 100 * np.pi / 4, 100_000, seed=2)
    row = summary.iloc[0]
    # thesis: mean about 1.03 MPa; second-order expansion of 100/d^2: 1 + 3 (sigma/mu)^2
    assert row.mean_stress_mpa == pytest.approx(1.03, abs=0.005)
    se = stress.std() / np.sqrt(stress.size)
    assert abs(row.mean_stress_mpa - (1 + 3 * 0.01 + 15 * 0.0001)) < 5 * se
    assert row.skewness > 0.5  # right-skewed, as in the figure
    assert row.median_stress_mpa == pytest.approx(1.0, abs=0.005)
