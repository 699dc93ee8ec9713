"""Replanner energy margin: the planned time to go against its closed form."""
import pytest
from parafoil_guidance.core import DescentModel
from parafoil_guidance.core.replanner import Replanner, ReplanSettings


@pytest.mark.parametrize("rms, expected_fraction", [(0.2, 0.0), (0.4, 0.0), (0.6, 0.5), (0.8, 1.0), (1.5, 1.0)])
def test_energy_margin_scales_with_the_gust_rms_above_the_still_air_floor(rms, expected_fraction):
    """Planned time to go = floor + (t_rem - floor) (1 - m f), f = clip((rms - 0.4) / (0.8 - 0.4), 0, 1):
    no margin in still air (the estimator's RMS from navigation noise), the full one in turbulence."""
    s = ReplanSettings(time_margin=0.2, time_margin_floor_s=8.0, margin_gust_floor_mps=0.4,
                       margin_gust_reference_mps=0.8)
    r = Replanner(s)
    r.sink = 3.0
    r.wind_estimator._ms = rms ** 2
    z = 120.0
    t_rem = float(DescentModel(z, 1.0, 3.0).time_at_altitude_s(0.0))
    planned = float(DescentModel(z, 1.0, r._planning_sink(z)).time_at_altitude_s(0.0))
    assert planned == pytest.approx(8.0 + (t_rem - 8.0) * (1.0 - 0.2 * expected_fraction), rel=1e-9)


def test_no_margin_in_the_last_seconds():
    r = Replanner(ReplanSettings(time_margin=0.2, time_margin_floor_s=8.0))
    r.sink = 3.0
    r.wind_estimator._ms = 4.0
    assert r._planning_sink(20.0) == 3.0     # 6.7 s to go: below the floor
