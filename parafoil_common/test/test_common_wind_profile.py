"""WindProfile.lagged_in_descent against the first-order lag's closed forms."""
import math

import numpy as np
import pytest
from parafoil_common.core import WindProfile


def test_a_linear_shear_lags_by_the_length_exactly():
    """y' = (w - y) / lam along the descent through w(z) = a z settles on w(z + lam), exactly (the
    segments are stepped in closed form), once the start is ~10 lengths above."""
    p = WindProfile(np.array([0.0, 1000.0]), np.array([0.0, 10.0]), np.array([5.0, 5.0]))
    q = p.lagged_in_descent(14.0, 600.0)
    z = np.array([0.0, 50.0, 300.0, 600.0])
    assert np.allclose(q(z)[:, 0], 0.01 * (z + 14.0), atol=1e-4)
    assert np.allclose(q(z)[:, 1], 5.0, atol=1e-12)                 # a constant component is not changed
    above = np.array([800.0, 1000.0])
    assert np.array_equal(q(above), p(above))                      # above the start the table is kept


def test_a_step_of_wind_is_met_as_the_exponential():
    """A wind step at 300 m (a 2 cm ramp) is met 1 - exp(-(300 - z) / lam) of the way below it."""
    p = WindProfile(np.array([0.0, 299.99, 300.01, 1000.0]), np.array([2.0, 2.0, 0.0, 0.0]), np.zeros(4))
    q = p.lagged_in_descent(10.0, 400.0)
    for z in (297.5, 290.0, 280.0, 250.0):
        assert q(z)[0] == pytest.approx(2.0 * (1.0 - math.exp(-(300.0 - z) / 10.0)), abs=1e-5)


@pytest.mark.parametrize("length", [0.0, -1.0, float("nan")])
def test_no_lag_is_the_profile_itself(length):
    p = WindProfile(np.array([0.0, 1000.0]), np.array([0.0, 10.0]), np.array([5.0, 5.0]))
    assert p.lagged_in_descent(length, 500.0) is p
