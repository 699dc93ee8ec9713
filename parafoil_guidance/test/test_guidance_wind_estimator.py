"""In-flight gust / airspeed estimator against synthetic flights with a known answer."""
import math

import numpy as np
import pytest
from parafoil_common.core import WindProfile
from parafoil_guidance.core.wind_estimator import WindEstimator


def fly(est, gust, airspeed=6.6, turn_rate=0.1, heading_noise_deg=0.0, seconds=200.0, seed=0):
    rng = np.random.default_rng(seed)
    w_profile = np.array([2.0, -1.0])
    for k in range(int(seconds * 10)):
        t = 0.1 * k
        psi = 0.3 + turn_rate * t
        vg = airspeed * np.array([math.cos(psi), math.sin(psi)]) + w_profile + gust
        est.update(t, vg, psi + math.radians(heading_noise_deg) * rng.normal(), w_profile,
                   airspeed if est.airspeed_mps is None else est.airspeed_mps)
    return est


@pytest.mark.parametrize("gust", [(0.0, 0.0), (1.0, -0.5), (-1.5, 1.2)])
def test_turning_flight_separates_airspeed_and_gust(gust):
    est = fly(WindEstimator(), np.array(gust), airspeed=6.0)
    np.testing.assert_allclose(est.gust_mps, gust, atol=0.1)
    assert est.airspeed_mps == pytest.approx(6.0, abs=0.1)


def test_heading_noise_does_not_drag_the_airspeed_down():
    """Errors in variables: 1 deg of white heading noise at 10 Hz once biased V_a by -3 m/s in 200 s
    when every sample updated the filter; averaging keeps the bias below 0.1 m/s."""
    est = fly(WindEstimator(), np.zeros(2), turn_rate=0.0, heading_noise_deg=1.0)
    assert est.airspeed_mps == pytest.approx(6.6, abs=0.1)
    assert np.hypot(*est.gust_mps) < 0.1


def test_non_finite_samples_are_ignored_and_planning_wind_decays():
    est = WindEstimator()
    assert est.update(0.0, [np.nan, 0.0], 0.0, [0.0, 0.0], 6.0) is False
    est = fly(est, np.array([1.0, 0.0]))
    prof = WindProfile(np.array([0.0, 1000.0]), np.array([2.0, 2.0]), np.array([0.0, 0.0]))
    w = est.planning_wind(prof, z_m=300.0, sink_rate_mps=3.0)
    # now (z = 300 m): profile + gust; 100 s later (z = 0): the gust has decayed by exp(-100 / tau)
    assert w(300.0)[0] == pytest.approx(2.0 + est.gust_mps[0], abs=1e-9)
    assert w(0.0)[0] == pytest.approx(2.0 + est.gust_mps[0] * math.exp(-100.0 / est.gust_tau_s), abs=1e-6)


def test_slow_bias_converges_to_a_persistent_wind_error():
    est = fly(WindEstimator(), np.array([0.8, -0.4]), seconds=400.0)
    np.testing.assert_allclose(est.bias_mps, (0.8, -0.4), atol=0.1)


def test_planning_wind_holds_the_bias_and_decays_the_rest_of_the_gust():
    """Closed form: offset(z) = b + (g - b) exp(-(z0 - z) / (r tau)) on top of the profile."""
    est = fly(WindEstimator(), np.array([1.0, -0.5]), airspeed=6.0)
    g, b, tau = est.gust_mps, est.bias_mps, est.gust_tau_s
    profile = WindProfile(np.array([0.0, 600.0]), np.array([1.0, 2.0]), np.array([0.0, 0.0]))
    z0, sink = 300.0, 3.0
    alt = np.array([300.0, 212.5, 87.5, 0.0])   # on the 25-level grid the offset is tabulated on
    expect_decay = np.exp(-(z0 - alt) / (sink * tau))
    for gust, bias, offset in [(True, False, g[None, :] * expect_decay[:, None]),
                               (False, True, np.repeat(b[None, :], alt.size, axis=0)),
                               (True, True, b[None, :] + (g - b)[None, :] * expect_decay[:, None])]:
        w = est.planning_wind(profile, z0, sink, gust=gust, bias=bias)
        np.testing.assert_allclose(w(alt) - profile(alt), offset, atol=1e-9)
    assert est.planning_wind(profile, z0, sink, gust=False, bias=False) is profile
