"""Tracking controllers: saturation, anti-windup, NaN safety, brake mixing."""
from parafoil_control.core import ControllerGains, TrackingController, mix_brakes


def test_controller_never_emits_nan_and_saturates_cleanly():
    c = TrackingController(ControllerGains())
    cmd = c.track(0.0, 0.0, 0.0, 100.0, 0.0, 0.0, (0.0, 0.0, 0.0, 0.0))
    assert cmd.mode == "track"
    bad = c.track(0.1, float("nan"), 0.0, 100.0, 0.0, 0.0, (0.0, 0.0, 0.0, 0.0))
    assert bad.mode == "invalid_input" and (bad.left, bad.right) == (cmd.left, cmd.right)
    # a huge heading error saturates the turn-rate command and the brake
    big = c.track(0.2, 0.0, 0.0, 100.0, 0.0, 0.0, (0.0, 0.0, 3.0, 5.0))
    assert big.turn_rate_cmd_rps == c.g.max_turn_rate_rps
    assert 0.0 <= big.left <= 1.0 and 0.0 <= big.right <= 1.0
    # anti-windup: while the symmetric brake is saturated by a large along-track error, the
    # integrator does not grow (clamping), so the brake leaves saturation as soon as the error goes
    c.track(0.3, 500.0, 0.0, 100.0, 0.0, 0.0, (0.0, 0.0, 0.0, 0.0))
    i0 = c.i_along
    for k in range(200):
        cmd = c.track(0.4 + 0.1 * k, 500.0, 0.0, 100.0, 0.0, 0.0, (0.0, 0.0, 0.0, 0.0))
        assert cmd.sym == c.g.ds_max
    assert c.i_along == i0


def test_brake_mixing_keeps_asymmetry_and_bounds():
    for sym in (0.0, 0.3, 0.9, 1.0):
        for asym in (-1.0, -0.4, 0.0, 0.5, 1.0):
            l, r = mix_brakes(sym, asym)
            assert 0.0 <= l <= 1.0 and 0.0 <= r <= 1.0
            assert abs((r - l) - asym) < 1e-12
