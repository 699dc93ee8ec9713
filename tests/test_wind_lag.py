"""The wind lag the plans fly (ReplanSettings.wind_lag_lengths) against the 6-DOF plant: after a
step of horizontal wind, a canopy in a steady glide loses ground against an instant response,
delay x step, with the delay a fraction of the point-mass drag time constant T = V^2 / (2 g w)
(V the horizontal airspeed, w the sink). The default lag, 0.5 T, is that fraction."""
import numpy as np
import pytest
from parafoil_common.core import WindProfile
from parafoil_guidance.core.model import G_MPS2
from parafoil_guidance.core.replanner import ReplanSettings
from parafoil_sim.core.environment.wind import TurbulenceSettings
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator
from parafoil_sim.core.vehicle import load_vehicle


def _glide(vehicle, step_mps, dt=0.02):
    """(t, z, ground speed east, sink, x) of a straight glide east at the trim brake, the wind
    (blowing east) stepping by step_mps below 300 m."""
    wind = WindProfile(np.array([0.0, 299.95, 300.05, 5000.0]), np.array([step_mps, step_mps, 0.0, 0.0]),
                       np.zeros(4))
    sim = Simulator(SimConfig(vehicle=vehicle, wind_profile=wind, turbulence=TurbulenceSettings(level="none"),
                              initial=InitialState(0.0, 0.0, 660.0, 0.0)))
    rows = []
    while sim.truth()["position_m"][2] > 20.0:
        sim.step(0.2, 0.2, dt)
        tr = sim.truth()
        rows.append((sim.t, tr["position_m"][2], tr["velocity_mps"][0], -tr["velocity_mps"][2], tr["position_m"][0]))
    return np.array(rows)


@pytest.mark.parametrize("name", ["heavy", "medium", "snowflake"])
def test_plant_loses_about_half_a_drag_time_constant_of_ground_per_wind_step(name):
    v = load_vehicle(name)
    still = _glide(v, 0.0)
    i0 = int(np.argmax(still[:, 1] < 300.0))
    t0, speed, sink = still[i0, 0], still[i0 - 1, 2], still[i0 - 1, 3]
    T = speed ** 2 / (2.0 * G_MPS2 * sink)
    for step in (1.0, -1.0):
        r = _glide(v, step)
        n = min(len(r), len(still))
        t = r[:n, 0]
        late = (t > t0 + 8.0 * T) & (t < t0 + 12.0 * T)       # the response has settled
        delay = (step * (t[late] - t0) - (r[:n, 4][late] - still[:n, 4][late])) / step
        assert np.ptp(delay) < 0.05 * T                          # settled: a constant delay
        assert 0.35 * T < delay.mean() < 0.65 * T, (name, step, delay.mean() / T)
    assert ReplanSettings().wind_lag_lengths == 0.5


def test_the_replanner_flies_the_known_wind_lagged_by_half_a_drag_length():
    """flown_wind: the profile lagged over 0.5 V^2 / (2 g) of descent once the vehicle is known
    (V its identified airspeed); before, the profile itself."""
    from parafoil_common.core.vehicle_scales import VehicleScales
    from parafoil_guidance.core.replanner import Replanner
    p = WindProfile(np.array([0.0, 3000.0]), np.array([0.0, 30.0]), np.zeros(2))
    r = Replanner()
    assert r.flown_wind(p) is p
    r.set_vehicle(VehicleScales(turn_gain_rps=0.12, turn_bias_rps=0.0, turn_time_constant_s=0.8, speed_mps=16.7,
                                sink_rate_mps=7.5))
    lam = 0.5 * 16.7 ** 2 / (2.0 * G_MPS2)
    z = np.array([0.0, 100.0, 1000.0])
    assert np.allclose(r.flown_wind(p)(z)[:, 0], 0.01 * (z + lam), atol=1e-6)
    assert r.flown_wind(p) is r.flown_wind(p)          # computed once per known profile
