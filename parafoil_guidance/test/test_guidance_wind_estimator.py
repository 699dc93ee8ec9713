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


def crabbing_flight(est, gust, crab_full_rad, turn_gain=0.12, airspeed=17.0, seconds=300.0, turn_fraction=True):
    """A canopy turning at half its turn gain, one way then the other, whose air velocity lags the heading by
    crab_full_rad * omega / k (the 6-DOF plant's crab in turns), in a steady gust."""
    w_profile = np.array([3.0, 1.0])
    for k in range(int(seconds * 10)):
        t = 0.1 * k
        omega = 0.5 * turn_gain * (1.0 if (t % 120.0) < 60.0 else -1.0)
        psi = 0.3 + _weave_heading(t, turn_gain)
        track = psi + crab_full_rad * omega / turn_gain
        vg = airspeed * np.array([math.cos(track), math.sin(track)]) + w_profile + gust
        est.update(t, vg, psi, w_profile, airspeed if est.airspeed_mps is None else est.airspeed_mps,
                   turn_fraction=omega / turn_gain if turn_fraction else None)
    return est


def _weave_heading(t, turn_gain):
    """Heading of a weave: +0.5 k for 60 s, -0.5 k for 60 s (the integral of the crabbing_flight rate)."""
    period, rate = 120.0, 0.5 * turn_gain
    r = t % period
    return rate * (r if r <= period / 2 else period - r)


@pytest.mark.parametrize("airspeed, turn_gain, gust", [(6.6, 0.5, (0.0, 0.0)), (6.6, 0.5, (1.0, -0.5)),
                                                       (17.0, 0.12, (0.0, 0.0))])
def test_the_crab_in_turns_is_not_taken_for_a_gust(airspeed, turn_gain, gust):
    """Air velocity 0.2 rad behind the heading at a full-authority turn, turning at half of it (a small
    and a heavy canopy): the crab-aware filter finds the gust, the crab and the airspeed; without
    the yaw rate the same flight's lateral crab velocity (V x 0.1 rad) is taken for a gust."""
    est = crabbing_flight(WindEstimator(), np.array(gust), -0.2, turn_gain=turn_gain, airspeed=airspeed)
    np.testing.assert_allclose(est.gust_mps, gust, atol=0.05)
    assert est.crab_rad == pytest.approx(-0.2, abs=0.01)
    assert est.airspeed_mps == pytest.approx(airspeed, rel=0.005)
    blind = crabbing_flight(WindEstimator(), np.array(gust), -0.2, turn_gain=turn_gain, airspeed=airspeed,
                            turn_fraction=False)
    assert np.hypot(*(blind.gust_mps - gust)) > 0.05 * airspeed


def test_the_airspeed_follows_the_density_on_the_way_down():
    """A steady glide keeps its dynamic pressure: V(z) = V0 sqrt(rho(z0) / rho(z)) (the guidance's
    own density law, parafoil_guidance.core.atmosphere). Descending 1200 m at 7.9 m/s in still air,
    turning, the estimate at the ground is the airspeed there; a constant-airspeed filter is left
    at the value of the upper air."""
    from parafoil_guidance.core.atmosphere import density_kgpm3
    rho0 = float(density_kgpm3(1200.0))
    est = WindEstimator()
    for k in range(int(150.0 * 10)):
        t = 0.1 * k
        z = 1200.0 - 7.9 * t
        v = 18.0 * math.sqrt(rho0 / float(density_kgpm3(z)))
        psi = 0.3 + 0.06 * t
        vg = v * np.array([math.cos(psi), math.sin(psi)])
        est.update(t, vg, psi, np.zeros(2), 18.0 if est.airspeed_mps is None else est.airspeed_mps, z_m=z)
    v_end = 18.0 * math.sqrt(rho0 / float(density_kgpm3(z)))
    assert v_end < 0.95 * 18.0            # the air thickened: 5 % slower at the ground
    assert est.airspeed_mps == pytest.approx(v_end, rel=0.005)
    assert np.hypot(*est.gust_mps) < 0.1
