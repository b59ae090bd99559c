"""The buck motion's derived histories (buck.kinematics)."""

import numpy as np
import pytest

from stochbuck.buck.kinematics import interval_means


@pytest.mark.parametrize("every", [1, 2, 3, 7])
def test_interval_means_are_each_windows_numpy_mean_bit_for_bit(every):
    """The rib cage's field at step k: the mean of the rows of the steps since its last step,
    all windows at once, equal to numpy's mean of each window (the step loop used that)."""
    rows = [tuple(v) for v in np.random.default_rng(3).normal(0.0, 80.0, (40, 3)).tolist()]
    got = interval_means(rows, every)
    for k in range(len(rows)):
        window = rows[max(k - every, 0) : k] or rows[k : k + 1]
        np.testing.assert_array_equal(got[k], np.mean(np.asarray(window, float), axis=0))


def test_interval_means_of_a_constant_field_are_that_field():
    rows = [(1.5, -2.0, -9.81)] * 9
    np.testing.assert_array_equal(interval_means(rows, 4), np.tile(rows[0], (9, 1)))
