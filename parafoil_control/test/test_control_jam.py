"""Brake jam detection and steering with the brake that is left (issue 16)."""
import math

import pytest
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_control.core import JamDetector, TrackingController


def actuator(tau_s, rate_per_s):
    """A first-order lag with a rate limit, stepped at 100 Hz over each 0.1 s control period."""
    state = [0.0]

    def step(cmd):
        for _ in range(10):
            d = (cmd - state[0]) * (1.0 - math.exp(-0.01 / tau_s))
            state[0] += max(-rate_per_s * 0.01, min(rate_per_s * 0.01, d))
        return state[0]
    return step


@pytest.mark.parametrize("tau_s,rate", [(0.05, 10.0), (0.5, 0.3), (2.0, 0.1)])
def test_a_working_actuator_is_never_called_jammed(tau_s, rate):
    """However slow its lag or rate limit, a working actuator moves towards its command."""
    det = JamDetector()
    left, right = actuator(tau_s, rate), actuator(tau_s, rate)
    for k in range(600):
        cmd = (0.6 if (k // 50) % 2 else 0.05, 0.3 + 0.3 * math.sin(0.05 * k))   # steps and a sine
        det.update(0.1 * k, cmd, (left(cmd[0]), right(cmd[1])))
    assert not det.any


def test_a_frozen_brake_is_found_within_the_detection_time():
    det = JamDetector()
    found = None
    for k in range(100):
        t = 0.1 * k
        actual_left = 0.3 if t >= 2.0 else 0.3 * t / 2.0          # freezes at 0.3 from t = 2 s
        side = det.update(t, (0.6 if k % 2 else 0.05, 0.2), (actual_left, 0.2))   # commanded away from 0.3
        if side is not None:
            found = (side, t)
    assert found[0] == 0 and det.jammed[0] == pytest.approx(0.3)
    assert 2.0 < found[1] <= 2.0 + JamDetector.STILL_S + 0.25
    assert det.jammed[1] is None


def test_after_a_jam_the_free_brake_steers_and_the_authority_is_one_sided():
    c = TrackingController(scales=VehicleScales(0.5, 0.0, 0.25, 7.0, 3.0))
    c.jam.jammed[1] = 0.0                     # right brake stuck fully up: no right turn left
    lo, hi = c.turn_authority()
    assert lo == pytest.approx(0.0) and hi == pytest.approx(0.5)
    cmd = c._finish(0.0, 0.2, 0.2, "track")   # a left turn: the left brake alone
    assert cmd.right == 0.0 and cmd.left == pytest.approx(0.4)
    cmd = c._finish(0.1, 0.2, -0.2, "track")  # a right turn asked: the best left is none
    assert cmd.right == 0.0 and cmd.left == 0.0
