"""The sink damper (ControllerGains.sink_damping) against the 6-DOF plant: after a turn, the
canopy's pitch oscillation swings its sink rate; braking in proportion to the sink's departure
from its mean must make that swing smaller than the same flight without it. The second flight
(sink_damping 0) is the independent expectation; the closed form of the damper's input is checked
on its own."""
import math

import numpy as np
import pytest
from parafoil_common.core import HeadingCommand, NavState, WindProfile
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_control.core import ControllerGains, TrackingController
from parafoil_sim.core.environment.wind import TurbulenceSettings
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator
from parafoil_sim.core.vehicle import load_vehicle

# the vehicles' trim turn gain, speed and sink (ros2 run parafoil_sim vehicle_tables) and the turn lag
# the identification finds (benchmarks/derived_settings.py): the damper's low-pass is 7.5 of it
SCALES = {"heavy": VehicleScales(turn_gain_rps=0.119, turn_bias_rps=0.0, turn_time_constant_s=0.82, speed_mps=16.7,
                                 sink_rate_mps=7.5),
          "snowflake": VehicleScales(turn_gain_rps=0.51, turn_bias_rps=0.0, turn_time_constant_s=0.45,
                                     speed_mps=6.7, sink_rate_mps=3.04)}


def _sink_swing(name, damping):
    """RMS of the sink's departure from its linear trend (m/s) over the 60 turn lags after a heading
    reversal, flown in still air by the controller's heading hold."""
    v = SCALES[name]
    c = TrackingController(ControllerGains(sink_damping=damping), v)
    sim = Simulator(SimConfig(vehicle=load_vehicle(name), wind_profile=WindProfile.calm(),
                              turbulence=TurbulenceSettings(level="none"), initial=InitialState(0.0, 0.0, 3000.0, 0.0)))
    dt, tau = 0.1, v.turn_time_constant_s
    nav, sinks, t_turned = sim.nav(), [], None
    while sim.t < 200.0 * tau:
        heading = 0.0 if sim.t < 40.0 * tau else math.pi
        cmd = c.follow(nav, HeadingCommand(nav.t, heading))
        reversed_ = abs(math.remainder(nav.heading_rad - math.pi, 2 * math.pi)) < 0.05
        if t_turned is None and sim.t > 40.0 * tau and reversed_:
            t_turned = sim.t
        if t_turned is not None and sim.t < t_turned + 60.0 * tau:
            sinks.append(-float(nav.velocity_mps[2]))
        nav = sim.step(cmd.left, cmd.right, dt)
    s = np.array(sinks)
    k = np.arange(s.size)
    return float(np.std(s - np.polyval(np.polyfit(k, s, 1), k)))    # the density's slow trend out


@pytest.mark.parametrize("name", ["heavy", "snowflake"])
def test_the_sink_damper_shrinks_the_pitch_swing_after_a_turn(name):
    free, damped = _sink_swing(name, 0.0), _sink_swing(name, 1.0)
    assert free > 0.01 * SCALES[name].sink_rate_mps, (name, free)    # a swing to damp: the test means something
    assert damped < 0.85 * free, (name, free, damped)      # measured: 0.79 (heavy), 0.66 (Snowflake)


def test_the_damper_brakes_by_the_sinks_departure_from_its_first_order_low_pass():
    """A sink stepping from 7 to 8 m/s at t = 0: the low-pass is 8 - exp(-t / T) (T =
    sink_filter_time_constants x tau), and the symmetric brake above the trim is sink_damping x
    (8 - low-pass) / low-pass (closed form); no departure on the first sample."""
    v = SCALES["heavy"]
    c = TrackingController(ControllerGains(sink_damping=1.0), v)
    T = c.g.sink_filter_time_constants * v.turn_time_constant_s
    assert c.d.sink_filter_tau_s == pytest.approx(T)
    for k in range(40):
        t = k * 0.1
        sink = 7.0 if k == 0 else 8.0
        cmd = c.follow(NavState(t, np.array([0.0, 0.0, 500.0]), np.array([16.7, 0.0, -sink]), 0.0, 0.0),
                       HeadingCommand(t, 0.0))
        mean = 7.0 if k == 0 else 8.0 - math.exp(-t / T)
        assert cmd.sym == pytest.approx(c.g.ds_trim + (sink - mean) / mean, abs=1e-9), k
    off = TrackingController(ControllerGains(sink_damping=0.0), v)
    for k in range(5):
        cmd = off.follow(NavState(0.1 * k, np.array([0.0, 0.0, 500.0]), np.array([16.7, 0.0, -7.0 - k]), 0.0, 0.0),
                         HeadingCommand(0.1 * k, 0.0))
        assert cmd.sym == pytest.approx(off.g.ds_trim)
