"""NavFilter: dead reckoning through a GNSS outage, and the outlier gate (issue 16)."""
import math

import numpy as np
import pytest
from parafoil_common.core import NavFilter, NavState

VA, WIND, RATE, PSI0, SINK = 7.0, np.array([2.0, -1.0]), 0.08, 0.3, 3.0


def truth(t):
    """A steady turn in a steady wind: heading psi0 + r t, ground velocity V_a e(psi) + w."""
    psi = PSI0 + RATE * t
    x = VA / RATE * (math.sin(psi) - math.sin(PSI0)) + WIND[0] * t
    y = -VA / RATE * (math.cos(psi) - math.cos(PSI0)) + WIND[1] * t
    vel = np.array([VA * math.cos(psi) + WIND[0], VA * math.sin(psi) + WIND[1], -SINK])
    return NavState(t, np.array([x, y, 500.0 - SINK * t]), vel, psi, RATE)


def lost(nav):
    return NavState(nav.t, np.full(3, np.nan), np.full(3, np.nan), nav.heading_rad, nav.yaw_rate_rps)


def test_dead_reckoning_through_a_ten_second_outage_in_a_turn():
    f = NavFilter()
    for k in range(300):                         # 30 s of fixes: the turn makes airspeed and wind observable
        f.update(truth(0.1 * k))
    errors = []
    for k in range(300, 400):                    # 10 s without position and velocity
        out = f.update(lost(truth(0.1 * k)))
        assert f.mode == "dead_reckoning" and np.all(np.isfinite(out.position_m))
        errors.append(float(np.hypot(*(out.position_m[:2] - truth(0.1 * k).position_m[:2]))))
    assert max(errors) < 0.5                     # ~73 m flown through the air
    assert abs(out.position_m[2] - truth(39.9).position_m[2]) < 1e-6
    back = f.update(truth(40.0))
    assert f.fix_returned and f.mode == "gnss" and np.array_equal(back.position_m, truth(40.0).position_m)
    f.update(truth(40.1))
    assert not f.fix_returned and f.dead_reckoned == 100


def test_an_outlier_is_rejected_and_counted():
    f = NavFilter()
    for k in range(100):
        f.update(truth(0.1 * k))
    bad = truth(10.0)
    bad.position_m = bad.position_m + np.array([15.0, -20.0, 0.0])
    bad.heading_rad += math.radians(25.0)
    out = f.update(bad)
    assert f.mode == "outlier_rejected" and f.outliers == 1
    assert np.hypot(*(out.position_m[:2] - truth(10.0).position_m[:2])) < 0.05
    assert out.heading_rad == pytest.approx(truth(10.0).heading_rad, abs=1e-9)
    assert f.update(truth(10.1)).position_m[0] == truth(10.1).position_m[0] and f.mode == "gnss"


def test_a_fix_that_stays_away_from_the_prediction_is_believed_after_five_samples():
    """A real jump (e.g. a navigation reset): the prediction drifted, not the fix."""
    f = NavFilter()
    for k in range(50):
        f.update(truth(0.1 * k))
    shift = np.array([30.0, 0.0, 0.0])
    modes = []
    for k in range(50, 60):
        n = truth(0.1 * k)
        n.position_m = n.position_m + shift
        f.update(n)
        modes.append(f.mode)
    assert modes[:5] == ["outlier_rejected"] * 5 and modes[5:] == ["gnss"] * 5


def test_good_samples_pass_through_unchanged():
    f = NavFilter()
    for k in range(200):
        n = truth(0.1 * k)
        assert f.update(n) is n and f.mode == "gnss"
    assert f.outliers == 0


def test_no_covariance_wind_up_on_a_long_straight_leg():
    """Two minutes straight (only V_air + w along the heading is observable), then an outage in a
    gentle turn: the dead reckoning stays sane (the split of V_air and w cannot run away)."""
    f = NavFilter()
    psi = 0.4
    v = np.array([VA * math.cos(psi) + WIND[0], VA * math.sin(psi) + WIND[1], -SINK])
    pos = np.zeros(3)
    for k in range(1200):
        f.update(NavState(0.1 * k, pos + v * 0.1 * k, v, psi, 0.0))
    start = pos + v * 119.9
    worst = 0.0
    for k in range(1, 101):                      # 10 s outage while turning at 0.05 rad/s
        t, h = 119.9 + 0.1 * k, psi + 0.05 * 0.1 * k
        out = f.update(NavState(t, np.full(3, np.nan), np.full(3, np.nan), h, 0.05))
        x = start[0] + VA / 0.05 * (math.sin(h) - math.sin(psi)) + WIND[0] * 0.1 * k
        y = start[1] - VA / 0.05 * (math.cos(h) - math.cos(psi)) + WIND[1] * 0.1 * k
        worst = max(worst, math.hypot(out.position_m[0] - x, out.position_m[1] - y))
    assert worst < 0.1 * VA * 10.0               # within 10 % of the 70 m flown


def test_a_shared_filter_answers_both_consumers_as_two_filters_would():
    """SharedNavFilter (the closed loop's guidance and controller on one filter): fixes, outliers and
    an outage, each sample handed in twice, give exactly the samples, modes and counts of two
    separate NavFilters fed the same sequence."""
    from parafoil_common.core.navigation import SharedNavFilter
    rng = np.random.default_rng(3)
    first, second, shared = NavFilter(), NavFilter(), SharedNavFilter()
    for k in range(400):
        nav = truth(0.1 * k)
        if 150 <= k < 200:
            nav = lost(nav)
        elif k % 37 == 0:
            nav = NavState(nav.t, nav.position_m + rng.normal(0.0, 30.0, 3), nav.velocity_mps, nav.heading_rad,
                           nav.yaw_rate_rps)
        for separate in (first, second):
            want = separate.update(nav)
            got = shared.update(nav)
            assert got.t == want.t and got.heading_rad == want.heading_rad
            assert np.array_equal(got.position_m, want.position_m) and np.array_equal(got.velocity_mps,
                                                                                    want.velocity_mps)
            assert (shared.mode, shared.fix_returned) == (separate.mode, separate.fix_returned)
    assert (shared.outliers, shared.dead_reckoned) == (first.outliers, first.dead_reckoned) == (
        second.outliers, second.dead_reckoned)
    assert shared.outliers > 0 and shared.dead_reckoned == 50
