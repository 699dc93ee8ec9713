"""The identification manoeuvre on the 6-DOF plant, every bundled vehicle, in light turbulence
with navigation noise: what it reports against the plant's own steady turns and glide (the
vehicle_tables method, a second measurement) and its step response."""
import math

import numpy as np
import pytest
from parafoil_control.core import TrackingController, identification
from parafoil_sim.core.scenario import FlightConditions, build_sim, truth_wind
from parafoil_sim.core.vehicle import bundled_vehicles, load_vehicle
from parafoil_sim.vehicle_tables import steady


def _step_mean_lag_s(vehicle):
    """The mean lag of the turn rate's response to a 0 -> 0.5 asymmetric step in still air: the
    area between the normalized response and 1 (tau for a first-order lag; half the ramp plus
    the lag for a rate-limited actuator): a second method, on a noise-free flight."""
    fc = FlightConditions(vehicle=vehicle, turbulence="none", wind_speed_mps=0.0, z_m=1500.0)
    sim = build_sim(fc, truth_wind(fc))
    ts, rs = [], []
    for i in range(500):
        nav = sim.step(0.2, 0.2 + (0.5 if i >= 100 else 0.0), 0.1)
        ts.append(nav.t)
        rs.append(nav.yaw_rate_rps)
    ts, rs = np.array(ts), np.array(rs)
    r0, r1 = rs[90:100].mean(), rs[-50:].mean()
    frac = (rs - r0) / (r1 - r0)
    return float(np.sum(1.0 - frac[100:]) * 0.1)


@pytest.mark.parametrize("vehicle", bundled_vehicles())
def test_identification_measures_the_plant(vehicle):
    fc = FlightConditions(vehicle=vehicle, turbulence="light", z_m=1200.0, wind_speed_mps=3.0, seed=4,
                          nav_position_std_m=0.3, nav_velocity_std_mps=0.05, nav_heading_std_rad=math.radians(1))
    sim = build_sim(fc, truth_wind(fc))
    wind = truth_wind(fc)
    ctrl = TrackingController()
    nav = sim.nav()
    while ctrl.scales is None:
        cmd = ctrl.follow(nav, None, wind=lambda z: wind(z)[:2])
        nav = sim.step(cmd.left, cmd.right, 0.1)
        assert nav.t < 60.0
    v = ctrl.scales
    veh = load_vehicle(vehicle)
    rate_left, _, _ = steady(veh, 0.45, 0.0)      # da = -0.45 about ds = 0.225 (the manoeuvre's trim)
    rate_right, air, sink = steady(veh, 0.0, 0.45)
    _, air_trim, sink_trim = steady(veh, 0.2, 0.2)
    k_plant = abs(rate_right - rate_left) / 0.9
    # the steps last a few lags; the plant's slow spiral tail adds up to ~10 % over the 40 s of the
    # steady turn: the identified gain is within 15 %, on the low (gentler-plan) side
    assert 0.85 * k_plant <= v.turn_gain_rps <= 1.05 * k_plant
    assert v.turn_time_constant_s == pytest.approx(_step_mean_lag_s(vehicle), rel=0.3)
    assert v.speed_mps == pytest.approx(air_trim, rel=0.1)
    assert v.sink_rate_mps == pytest.approx(sink_trim, rel=0.1)
    # the first step also turns towards the target (up to MAX_STEP_S); the others end when settled
    assert nav.t < identification.LEAD_S + 3 * identification.MAX_STEP_S
