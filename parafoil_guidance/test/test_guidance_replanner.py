"""Replanner energy margin: the planned time to go against its closed form."""
import pytest
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_guidance.core import DescentModel
from parafoil_guidance.core.replanner import Replanner, ReplanSettings

# k = 0.5 rad/s: the floor of 4 / k is 8 s; airspeed 6.8 m/s: the gust fractions 0.06 / 0.12 are ~0.4 / 0.8 m/s
SCALES = VehicleScales(turn_gain_rps=0.5, turn_bias_rps=0.0, turn_time_constant_s=0.25, speed_mps=6.8,
                       sink_rate_mps=3.0)


@pytest.mark.parametrize("rms, expected_fraction", [(0.2, 0.0), (0.4, 0.0), (0.6, 0.5), (0.8, 1.0), (1.5, 1.0)])
def test_energy_margin_scales_with_the_gust_rms_above_the_still_air_floor(rms, expected_fraction):
    """Planned time to go = floor + (t_rem - floor) (1 - m f), f = clip((rms - 0.4) / (0.8 - 0.4), 0, 1):
    no margin in still air (the estimator's RMS from navigation noise), the full one in turbulence."""
    s = ReplanSettings(time_margin=0.2, time_margin_floor_turns=4.0, margin_gust_floor=0.4 / 6.8,
                       margin_gust_reference=0.8 / 6.8)
    r = Replanner(s)
    r.set_vehicle(SCALES)
    r.sink, r.airspeed = 3.0, 6.8
    r.wind_estimator._ms = rms ** 2
    z = 120.0
    t_rem = float(DescentModel(z, 1.0, 3.0).time_at_altitude_s(0.0))
    planned = float(DescentModel(z, 1.0, r._planning_sink(z, r.derived())).time_at_altitude_s(0.0))
    assert planned == pytest.approx(8.0 + (t_rem - 8.0) * (1.0 - 0.2 * expected_fraction), rel=1e-9)


def test_no_margin_in_the_last_seconds():
    r = Replanner(ReplanSettings(time_margin=0.2, time_margin_floor_turns=4.0))
    r.set_vehicle(SCALES)
    r.sink, r.airspeed = 3.0, 6.8
    r.wind_estimator._ms = 4.0
    assert r._planning_sink(20.0, r.derived()) == 3.0     # 6.7 s to go: below the floor
