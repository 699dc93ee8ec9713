"""ReferenceTrajectory.sample: numpy.interp's result bit for bit (the second method), clamped."""
import numpy as np
import pytest
from parafoil_common.core import ReferenceTrajectory


def test_sample_equals_numpy_interp_bit_for_bit():
    rng = np.random.default_rng(0)
    for _ in range(100):
        n = int(rng.integers(2, 60))
        t = np.cumsum(rng.uniform(0.01, 5.0, n)) + rng.uniform(-100.0, 100.0)
        x, y, h = rng.normal(0, 300, n), rng.normal(0, 300, n), np.cumsum(rng.normal(0, 0.3, n))
        r = rng.normal(0, 0.2, n - 1)
        ref = ReferenceTrajectory(t, x, y, np.zeros(n), h, r, np.zeros(n))
        for q in np.concatenate([rng.uniform(t[0] - 5.0, t[-1] + 5.0, 40), t]):
            tt = float(np.clip(q, t[0], t[-1]))
            k = int(np.clip(np.searchsorted(t, tt, side="right") - 1, 0, n - 2))
            expected = (float(np.interp(tt, t, x)), float(np.interp(tt, t, y)), float(np.interp(tt, t, h)),
                        float(r[k]))
            assert tuple(ref.sample(q)) == expected


def test_ground_velocity_is_the_slope_of_the_sampled_positions():
    """Independent expectation: positions are linear between nodes, so the velocity inside a segment
    is the finite difference of sample() across it; past either end, the nearest segment's."""
    t = np.array([0.0, 2.0, 5.0])
    ref = ReferenceTrajectory(t=t, x=np.array([0.0, 10.0, 10.0]), y=np.array([0.0, 4.0, 13.0]), z=np.zeros(3),
                              heading=np.zeros(3), turn_rate=np.zeros(2), airspeed=np.zeros(3))
    for tk in (0.5, 1.9, 2.5, 4.9):
        a, b = ref.sample(tk - 0.1), ref.sample(tk + 0.1)
        expected = ((b.x_m - a.x_m) / 0.2, (b.y_m - a.y_m) / 0.2)
        assert ref.ground_velocity(tk) == pytest.approx(expected, rel=1e-9)
    assert ref.ground_velocity(-3.0) == pytest.approx((5.0, 2.0))
    assert ref.ground_velocity(9.0) == pytest.approx((0.0, 3.0))


def test_ground_velocity_without_a_segment_is_nan_not_an_exception():
    """A one-node reference or repeated stamps (a malformed message) has no velocity to give."""
    one = ReferenceTrajectory(t=np.array([3.0]), x=np.array([1.0]), y=np.array([2.0]), z=np.zeros(1),
                              heading=np.zeros(1), turn_rate=np.zeros(1), airspeed=np.zeros(1))
    same = ReferenceTrajectory(t=np.array([3.0, 3.0]), x=np.array([1.0, 5.0]), y=np.zeros(2), z=np.zeros(2),
                               heading=np.zeros(2), turn_rate=np.zeros(1), airspeed=np.zeros(2))
    for ref in (one, same):
        assert all(np.isnan(ref.ground_velocity(3.0)))
