"""Derived gains: stated relative to the identified vehicle, they scale with it as the loop
shapes say, and reproduce the hand-tuned values the Snowflake flew before (issue 14)."""
import dataclasses

import pytest
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_control.core import ControllerGains

# what the identification manoeuvre measures on the Snowflake in the default campaign's conditions
# (0.1 s navigation latency: the mean lag is ~0.4 s, of which ~0.23 s is the canopy and winch)
SNOWFLAKE = VehicleScales(turn_gain_rps=0.47, turn_bias_rps=0.0, turn_time_constant_s=0.40, speed_mps=6.8,
                          sink_rate_mps=3.0)
HAND_TUNED = {"k_heading": 0.8, "k_cross": 0.015, "cross_sat_m": 25.0, "max_turn_rate_rps": 0.45,
              "k_along": 0.02, "k_along_i": 0.002, "flare_altitude_m": 4.0}


def test_defaults_reproduce_the_snowflake_hand_tuning():
    """All but the cross-track gain: its damping ratio went from the hand tuning's 1.25 to 0.7
    (session 17) and 0.55 (session 23, with the feedforward lead; docs/history.md), so k_cross
    (1 / zeta^2) is (1.25 / zeta)^2 times the hand-tuned."""
    d = dataclasses.asdict(ControllerGains().derive(SNOWFLAKE))
    for name, value in HAND_TUNED.items():
        if name == "k_cross":
            value *= (1.25 / ControllerGains().cross_track_damping) ** 2
        assert d[name] == pytest.approx(value, rel=0.1), name


def test_gains_scale_with_the_vehicle():
    """A vehicle twice as fast with the same turn dynamics: lengths double, k_cross halves
    (constant cross-track damping), heading gain unchanged; twice the time constant halves the
    heading gain and quarters k_cross."""
    g = ControllerGains()
    a = g.derive(SNOWFLAKE)
    fast = g.derive(dataclasses.replace(SNOWFLAKE, speed_mps=2 * SNOWFLAKE.speed_mps))
    assert fast.cross_sat_m == pytest.approx(2 * a.cross_sat_m) and fast.k_along == pytest.approx(a.k_along / 2)
    assert fast.k_cross == pytest.approx(a.k_cross / 2) and fast.k_heading == pytest.approx(a.k_heading)
    slow = g.derive(dataclasses.replace(SNOWFLAKE, turn_time_constant_s=2 * SNOWFLAKE.turn_time_constant_s))
    assert slow.k_heading == pytest.approx(a.k_heading / 2) and slow.k_cross == pytest.approx(a.k_cross / 4)
    assert slow.flare_altitude_m == pytest.approx(2 * a.flare_altitude_m)
