"""EM baseline on a kinematic vehicle: the phase sequence, and the final approach into the wind."""
import math

import numpy as np
import pytest
from parafoil_common.core import NavState, WindProfile, landing_heading_rad, wrap_pi
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_guidance.core import make_guidance

# a Snowflake-class vehicle: 0.5 rad/s at full deflection, 7 m/s, 3 m/s sink
SCALES = VehicleScales(turn_gain_rps=0.5, turn_bias_rps=0.0, turn_time_constant_s=0.25, speed_mps=7.0,
                       sink_rate_mps=3.0)


def em_for(scales=SCALES):
    em = make_guidance("em")
    em.set_vehicle(scales)
    return em


def fly_kinematic(wind, x=-300.0, y=200.0, z=400.0, heading=0.0, airspeed=7.0, sink=3.0, rate=0.3, dt=0.1):
    """Point mass turning at most `rate` toward the commanded heading; returns (phases, final heading, x, y)."""
    em = em_for()
    phases, w = [], np.array(wind(0.0))
    t = 0.0
    while z > 0.0:
        v = airspeed * np.array([math.cos(heading), math.sin(heading)]) + w
        cmd = em.step(NavState(t, np.array([x, y, z]), np.array([v[0], v[1], -sink]), heading, 0.0), wind)
        if not phases or phases[-1] != cmd.phase:
            phases.append(cmd.phase)
        heading += float(np.clip(wrap_pi(cmd.heading_rad - heading), -rate * dt, rate * dt))
        x, y, z, t = x + v[0] * dt, y + v[1] * dt, z - sink * dt, t + dt
    return phases, heading, x, y, em.landing_heading(wind)


@pytest.mark.parametrize("wind_to_deg", [0.0, 120.0, 250.0])
def test_em_runs_its_phases_and_lands_into_the_wind(wind_to_deg):
    a = math.radians(wind_to_deg)
    wind = WindProfile.constant(2.0 * math.cos(a), 2.0 * math.sin(a))
    phases, heading, x, y, psi_f = fly_kinematic(wind)
    assert psi_f == pytest.approx(landing_heading_rad(wind)) and psi_f == pytest.approx(wrap_pi(a + math.pi))
    assert phases[0] == "homing" and phases[-1] == "final_approach"
    assert phases.index("to_ftp") < phases.index("final_turn") < phases.index("final_approach")
    assert abs(wrap_pi(heading - psi_f)) < math.radians(30)   # final leg into the wind (crabbing to the target)
    assert math.hypot(x, y) < 60.0                            # the baseline's accuracy class, not a target


def test_em_in_calm_air_lands_on_the_shared_fallback_heading():
    """One landing-heading rule: in calm air the EM's final approach uses the same fallback as the SCP."""
    phases, heading, x, y, psi_f = fly_kinematic(WindProfile.calm())
    assert psi_f == 0.0 and abs(wrap_pi(heading - psi_f)) < math.radians(30)


def test_em_ignores_a_non_finite_sample_and_dead_reckons_after_a_fix():
    em = em_for()
    wind = WindProfile.constant(1.0, 0.0)
    bad = NavState(0.1, np.full(3, np.nan), np.full(3, np.inf), float("nan"), 0.0)
    assert em.step(bad, wind) is None and em.output is None and em.last_error    # no fix yet: nothing to go on
    good = em.step(NavState(0.2, np.array([-200.0, 0.0, 300.0]), np.array([7.0, 0.0, -3.0]), 0.0, 0.0), wind)
    phase = em.phase
    bad.t = 0.3
    out = em.step(bad, wind)                     # after a fix: the command comes from dead reckoning
    assert em.nav_filter.mode == "dead_reckoning" and out is not good and em.phase == phase
    assert math.isfinite(out.heading_rad) and out.heading_rad == pytest.approx(good.heading_rad, abs=0.05)


def test_em_without_the_heading_constraint_homes_after_the_energy_management():
    """heading_constraint false (the paper's EM): no final-turn point and no final turn into the
    wind; it leaves the energy management with the height to reach the target (times the margin)
    and homes on it."""
    import dataclasses
    wind = WindProfile.constant(0.0, 2.0)
    em = em_for()
    em.s = dataclasses.replace(em.s, heading_constraint=False)
    phases, t, w = [], 0.0, np.array(wind(0.0))
    x, y, z, heading = -300.0, 200.0, 400.0, 0.0
    while z > 0.0:
        v = 7.0 * np.array([math.cos(heading), math.sin(heading)]) + w
        cmd = em.step(NavState(t, np.array([x, y, z]), np.array([v[0], v[1], -3.0]), heading, 0.0), wind)
        if not phases or phases[-1] != cmd.phase:
            phases.append(cmd.phase)
        heading += float(np.clip(wrap_pi(cmd.heading_rad - heading), -0.03, 0.03))
        x, y, z, t = x + v[0] * 0.1, y + v[1] * 0.1, z - 0.3, t + 0.1
    assert "to_ftp" not in phases and "final_turn" not in phases and phases[-1] == "final_approach"
    assert phases.index("energy_management") < phases.index("final_approach")
    assert math.hypot(x, y) < 60.0                            # the baseline's accuracy class, not a target
