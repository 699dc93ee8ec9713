"""Faults of the truth simulator (core/faults.py): each one does what it says, in both plant paths."""
import math

import numpy as np
import pytest
from parafoil_common.core import WindProfile
from parafoil_sim.core.environment.wind import TurbulenceSettings
from parafoil_sim.core.faults import Faults
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator
from parafoil_sim.core.vehicle import load_vehicle

NO_FAULTS = Faults()


def sim(faults=NO_FAULTS, compiled=True, z=300.0, seed=3):
    return Simulator(SimConfig(vehicle=load_vehicle("snowflake"), wind_profile=WindProfile.calm(),
                               turbulence=TurbulenceSettings(level="none"), initial=InitialState(0.0, 0.0, z, 0.0),
                               seed=seed, compiled=compiled, faults=faults))


def fly(s, left, right, seconds, dt=0.1):
    navs = []
    for _ in range(int(round(seconds / dt))):
        navs.append(s.step(left, right, dt))
    return navs


@pytest.mark.parametrize("compiled", [True, False])
def test_rigging_asymmetry_is_a_constant_asymmetric_deflection(compiled):
    """Offset 0.1 with both brakes at 0.3 settles into the turn of no offset with 0.25 / 0.35
    (the same da and ds once the actuators have settled)."""
    a = sim(Faults(rigging_asymmetry=0.1), compiled, z=600.0)
    b = sim(Faults(), compiled, z=600.0)
    na = fly(a, 0.3, 0.3, 60.0)[-1]
    nb = fly(b, 0.25, 0.35, 60.0)[-1]
    assert na.yaw_rate_rps < -0.05                      # a steady right turn with both brakes equal
    assert na.yaw_rate_rps == pytest.approx(nb.yaw_rate_rps, rel=1e-6)
    assert a.airspeed_mps() == pytest.approx(b.airspeed_mps(), rel=1e-6)
    assert a.fault_flags() == ["rigging_asymmetry:+0.100"]


def test_turn_rate_scale_scales_the_steady_turn_rate():
    rates = {}
    for scale in (1.0, 0.7, 1.3):
        s = sim(Faults(turn_rate_scale=scale), z=600.0)
        fly(s, 0.0, 0.4, 40.0)                       # a steady right turn
        rates[scale] = np.mean([s.step(0.0, 0.4, 0.1).yaw_rate_rps for _ in range(50)])
    # the steady yaw rate balances Cnda da against the yaw damping: close to proportional to Cnda
    assert rates[0.7] / rates[1.0] == pytest.approx(0.7, rel=0.1)
    assert rates[1.3] / rates[1.0] == pytest.approx(1.3, rel=0.1)


@pytest.mark.parametrize("compiled", [True, False])
def test_a_jammed_brake_freezes_where_it_is(compiled):
    s = sim(Faults(brake_jam="left", brake_jam_altitude_m=250.0), compiled)
    navs = fly(s, 0.6, 0.1, 8.0)                  # left brake pulled towards 0.6
    while -s.state[2] > 250.0:
        navs.append(s.step(0.6, 0.1, 0.1))
    jam_pos = s.brakes[0]
    assert 0.0 < jam_pos <= 0.6
    fly(s, 0.0, 0.9, 5.0)                         # commands change; the left brake does not
    assert s.brakes[0] == jam_pos and s.brakes[1] > 0.8
    assert s.fault_flags() == ["brake_jam_left"] and s.fault_events["brake_jam_left"] > 0


def test_gnss_outage_removes_position_and_velocity_for_its_length():
    s = sim(Faults(gnss_outage_s=10.0, gnss_outage_altitude_m=250.0))
    navs = [s.nav()] + fly(s, 0.1, 0.1, 60.0)
    lost = [n for n in navs if not np.all(np.isfinite(n.position_m))]
    assert lost and all(not np.any(np.isfinite(n.velocity_mps)) for n in lost)
    assert all(math.isfinite(n.heading_rad) and math.isfinite(n.yaw_rate_rps) for n in navs)
    t0 = s.fault_events["gnss_outage"]
    assert lost[0].t == pytest.approx(t0) and lost[-1].t == pytest.approx(t0 + 9.9, abs=1e-6)
    assert len(lost) == 100


def test_navigation_outliers_come_at_their_rate_and_size():
    s = sim(Faults(nav_outlier_rate_hz=0.5), z=600.0, seed=5)
    truth, meas = [], []
    for _ in range(1500):                       # 150 s
        nav = s.step(0.1, 0.1, 0.1)
        truth.append(s.truth()["position_m"])
        meas.append(nav.position_m)
    jump = np.hypot(*(np.array(meas) - np.array(truth))[:, :2].T)
    assert s.outliers == int(np.sum(jump > 1e-9))
    assert 75 - 3 * math.sqrt(75) < s.outliers < 75 + 3 * math.sqrt(75)      # Poisson, 0.5 Hz x 150 s
    assert np.all((jump[jump > 0] >= 10.0 - 1e-9) & (jump[jump > 0] <= 50.0 + 1e-9))
    assert s.fault_flags() == [f"nav_outliers:{s.outliers}"]


def test_no_fault_changes_nothing():
    a, b = sim(), sim(Faults(rigging_asymmetry=0.0, turn_rate_scale=1.0))
    fly(a, 0.2, 0.3, 10.0)
    fly(b, 0.2, 0.3, 10.0)
    assert np.array_equal(a.state, b.state) and a.fault_flags() == []
