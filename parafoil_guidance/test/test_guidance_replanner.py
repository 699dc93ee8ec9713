"""Replanner: the energy margin's planned time to go against its closed form, and the final
approach's turn-rate bound against geometries only the planning bound can fly."""
import math

import numpy as np
import pytest
from parafoil_common.core import WindProfile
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


@pytest.mark.parametrize("rms, expected_fraction", [(0.2, 0.7), (0.4, 0.7), (0.6, 0.6), (0.8, 0.5), (1.5, 0.5)])
def test_planning_turn_rate_bound_follows_the_gust_scale(rms, expected_fraction):
    """Bound = k (f_calm + (f - f_calm) g), g the energy margin's gust scale: 0.7 k in calm air (the
    estimator's still-air RMS), 0.5 k in turbulence, linear in between; after a jam, 0.5 of what is
    left whatever the air."""
    s = ReplanSettings(authority_fraction=0.5, authority_fraction_calm=0.7, margin_gust_floor=0.4 / 6.8,
                       margin_gust_reference=0.8 / 6.8)
    r = Replanner(s)
    r.set_vehicle(SCALES)
    r.airspeed = 6.8
    r.wind_estimator._ms = rms ** 2
    assert r.derived()["max_turn_rate_rps"] == pytest.approx(expected_fraction * 0.5, rel=1e-12)
    r.set_turn_authority(-0.3, 0.4)
    assert r.turn_bounds[1] == pytest.approx(min(0.5 * 0.4, expected_fraction * 0.5), rel=1e-12)
    assert r.turn_bounds[0] == pytest.approx(max(0.5 * -0.3, -expected_fraction * 0.5), rel=1e-12)


def test_no_margin_in_the_last_seconds():
    r = Replanner(ReplanSettings(time_margin=0.2, time_margin_floor_turns=4.0))
    r.set_vehicle(SCALES)
    r.sink, r.airspeed = 3.0, 6.8
    r.wind_estimator._ms = 4.0
    assert r._planning_sink(20.0, r.derived()) == 3.0     # 6.7 s to go: below the floor


def _misaligned_on_final(capped):
    """A heavy canopy (k 0.115 rad/s, 17 m/s) 15 s from touchdown, heading 40 deg left of the landing
    heading (east), where only a right turn of 40 deg reaches the target: the path flown backwards from
    the target at 0.05 rad/s (87 % of the planning bound 0.5 k) puts the start. The final approach's
    bound (0.2 k) allows 20 deg in those 15 s, the planning bound 49 deg."""
    k, v, sink, z = 0.115, 17.0, 7.7, 115.0
    scales = VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.8, speed_mps=v,
                           sink_rate_mps=sink, identified_at_s=-100.0)
    # capped: the old behaviour, with no release either (test_a_plan_the_final_approach_bound_leaves_long...)
    r = Replanner(ReplanSettings(target_heading_rad=0.0, final_approach_replan_cap=capped,
                                 final_approach_release_radii=None if capped else 0.2))
    r.set_vehicle(scales)
    t_go = float(DescentModel(z, 1.0, sink).time_at_altitude_s(0.0))
    assert t_go < r.derived()["final_approach_s"]          # the whole rest is final approach
    dt = 0.01
    ts = np.arange(0.0, t_go, dt)
    psi = np.maximum(math.radians(40.0) - 0.05 * ts, 0.0)   # the feasible heading history, start to end
    start = -np.array([np.sum(v * np.cos(psi) * dt), np.sum(v * np.sin(psi) * dt)])
    h0 = float(psi[0])
    vel = (v * math.cos(h0), v * math.sin(h0), -sink)
    for i in range(int(r.derived()["filter_tau_s"] / 0.1) + 1):   # the filter settles on the measured glide
        r.update(0.1 * i, (start[0], start[1], z), vel, h0, WindProfile.calm())
    return r.plan


def test_replans_inside_the_final_approach_steer_with_the_planning_bound():
    """Inside the final approach a replan keeps the full planning bound: the misaligned canopy still
    reaches the target and lands on its heading; with the final approach's bound kept (the old
    behaviour) the same plan turns 20 deg and misses by 50 m."""
    free = _misaligned_on_final(capped=False)
    capped = _misaligned_on_final(capped=True)
    assert free.terminal_miss_m < 1.0
    assert abs(math.degrees(free.heading[-1])) < 3.0
    assert capped.terminal_miss_m > 10.0


def _surplus_ahead(release_radii):
    """A heavy canopy (k 0.115 rad/s, 17 m/s, 7.7 m/s sink) at 300 m, 39 s from touchdown: the target
    600 m ahead, 11 deg right of its heading, the landing heading east. It has ~60 m of air path to
    burn, which only S-turns can do; S-turns within the planning bound (0.5 k) over ~40 s burn at
    most ~10 % of the path (a triangle wave of heading: <1 - cos psi> ~ (w T / 4)^2 / 6)."""
    k, v, sink, z, h0 = 0.115, 17.0, 7.7, 300.0, 0.2
    scales = VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.8, speed_mps=v,
                           sink_rate_mps=sink, identified_at_s=-100.0)
    # the 0.5 k bound in calm air too; the authority recovery off: the release alone is under test
    r = Replanner(ReplanSettings(target_heading_rad=0.0, final_approach_release_radii=release_radii,
                                 authority_fraction_calm=0.5, authority_fraction_recovery=None))
    r.set_vehicle(scales)
    vel = (v * math.cos(h0), v * math.sin(h0), -sink)
    for i in range(int(r.derived()["filter_tau_s"] / 0.1) + 1):
        r.update(0.1 * i, (-600.0, 0.0, z), vel, h0, WindProfile.calm())
    return r


def test_a_plan_the_final_approach_bound_leaves_long_is_released():
    """The final approach's bound (0.2 k over the last 2 / k) leaves the S-turns too little time: that
    plan ends more than 0.2 turn radii (29.6 m) past the target. Released, the replan burns the
    surplus with the planning bound to the ground: it lands at least 10 m closer, still on the
    landing heading, and its last 2 / k turn faster than the final approach's bound allows."""
    capped = _surplus_ahead(None)
    released = _surplus_ahead(0.2)
    d = released.derived()
    assert d["final_approach_release_m"] == pytest.approx(0.2 * 17.0 / 0.115, rel=1e-12)
    assert capped.plan.terminal_miss_m > d["final_approach_release_m"]
    assert not capped.final_approach_released
    assert released.final_approach_released
    assert released.plan.terminal_miss_m < capped.plan.terminal_miss_m - 10.0
    assert abs(math.degrees(released.plan.heading[-1])) < 3.0
    p = released.plan
    last = p.t[1:] > p.t[-1] - d["final_approach_s"]
    assert np.max(np.abs(p.turn_rate[1:][last])) > 1.5 * d["final_approach_turn_rate_rps"]
    assert np.max(np.abs(p.turn_rate)) <= d["max_turn_rate_rps"] * (1.0 + 1e-3)


@pytest.mark.parametrize("speed, gain", [(6.8, 0.5), (17.0, 0.115)])
def test_heading_weight_is_stated_in_turn_radii(speed, gain):
    """A radian of final heading error weighs heading_weight_radii turn radii of miss on any
    vehicle: 0.75 x 13.6 m = 10.2 m on a small canopy, 0.75 x 148 m = 111 m on a heavy one."""
    r = Replanner(ReplanSettings(miss_weight=100.0, heading_weight_radii=0.75))
    r.set_vehicle(VehicleScales(turn_gain_rps=gain, turn_bias_rps=0.0, turn_time_constant_s=0.5,
                                speed_mps=speed, sink_rate_mps=3.0))
    d = r.derived()
    assert d["heading_weight"] / 100.0 == pytest.approx(0.75 * speed / gain, rel=1e-12)


def _glide(r, t0, z0, seconds, sink_at, dt=0.1):
    """Feed the replanner's airspeed / sink filter a descent: sink_at(t, z) (m/s); returns (t, z) at
    the end and the sea-level-normalized sinks fed (the paper's density law, an independent copy)."""
    rho = lambda z: 1.225 * (1.0 - 2.256e-5 * z) ** 4.2559     # noqa: E731 - paper Sec. 2 (independent copy)
    t, z, fed = t0, z0, []
    for _ in range(int(round(seconds / dt))):
        s = sink_at(t, z)
        r._filter(t, 6.8, s, z)
        fed.append(s * math.sqrt(rho(z) / rho(0.0)))
        t, z = t + dt, z - s * dt
    return t, z, fed


def test_a_steady_glide_forecasts_its_own_sink_and_a_departure_decays_over_the_gust_time():
    """The forecast is the flight's mean sink (density-normalized) plus the filtered sink's departure
    from it times its expected average over the time to go T, (1 / T) integral_0^T exp(-t / tau) dt
    with tau the wind estimator's gust time (here by quadrature). A glide that follows the density
    law has a mean equal to the law at every altitude; after a +10 % departure (a gust's) the
    forecast lies between the mean and the filtered sink."""
    r = Replanner(ReplanSettings())
    r.set_vehicle(SCALES)
    s0 = 2.8
    law = lambda t, z: s0 * math.sqrt(1.0 / (1.0 - 2.256e-5 * z) ** 4.2559)  # noqa: E731 - paper Sec. 2

    def expected(fed, z):
        mean = float(np.mean(fed)) * math.sqrt(1.0 / (1.0 - 2.256e-5 * z) ** 4.2559)
        go = float(DescentModel(z, 1.0, mean).time_at_altitude_s(0.0))
        tt = np.linspace(0.0, go, 20001)
        decayed = float(np.trapezoid(np.exp(-tt / r.wind_estimator.gust_tau_s), tt)) / go
        return mean, mean + (r.sink - mean) * decayed

    t, z, fed = _glide(r, 0.0, 1000.0, 120.0, law)
    mean, forecast = expected(fed, z)
    assert mean == pytest.approx(law(t, z), rel=1e-12)
    assert r._forecast_sink(z) == pytest.approx(forecast, rel=1e-6)
    assert r._forecast_sink(z) == pytest.approx(law(t, z), rel=1e-3)   # the filter's lag, decayed
    t, z, more = _glide(r, t, z, 20.0, lambda t, z: 1.1 * law(t, z))
    mean, forecast = expected(fed + more, z)
    assert r._forecast_sink(z) == pytest.approx(forecast, rel=1e-6)
    assert mean < r._forecast_sink(z) < r.sink
    r.s.sink_from_flight_mean = False
    assert r._forecast_sink(z) == r.sink


def _surplus_near(recovery):
    """A 200-kg class canopy (k 0.152 rad/s, 11.1 m/s, 5.1 m/s sink) 255 m up, ~50 s from touchdown,
    156 m from the target and flying away from it: ~550 m of air path to spend that close. A loop at the
    planning bound (0.5 k) is 2 pi V / (0.5 k) = 918 m of path, longer than what is left; at 0.9 k it
    is 510 m."""
    k, v, sink, z, h0 = 0.152, 11.1, 5.1, 255.0, math.pi
    scales = VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.6, speed_mps=v,
                           sink_rate_mps=sink, identified_at_s=-100.0)
    r = Replanner(ReplanSettings(target_heading_rad=0.0, authority_fraction_calm=0.5,
                                 authority_fraction_recovery=recovery))
    r.set_vehicle(scales)
    vel = (v * math.cos(h0), v * math.sin(h0), -sink)
    for i in range(int(r.derived()["filter_tau_s"] / 0.1) + 1):
        r.update(0.1 * i, (-100.0, -120.0, z), vel, h0, WindProfile.calm())
    return r


def test_a_target_out_of_reach_is_planned_once():
    """Out of reach (calm air, 2 km away, 100 m up) the best plan flies straight at the target and
    misses by the distance less the air path, the reachable-set bound. No plan of other turn
    rates can end nearer, so neither the final-approach release nor the authority recovery is
    solved, though the miss is far beyond both thresholds."""
    k, v, sink, z = 0.152, 11.1, 5.1, 100.0
    scales = VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.6, speed_mps=v,
                           sink_rate_mps=sink, identified_at_s=-100.0)
    r = Replanner(ReplanSettings(target_heading_rad=0.0, time_margin=0.0))
    r.set_vehicle(scales)
    calls = []
    solve = r.planner.solve
    r.planner.solve = lambda *a, **kw: calls.append(1) or solve(*a, **kw)
    r.update(0.0, (-2000.0, 0.0, z), (v, 0.0, -sink), 0.0, WindProfile.calm())
    p, d = r.plan, r.derived()
    assert p is not None and p.status == "unreachable" and len(calls) == 1
    air_path = v * float(DescentModel(z, 1.0, sink).time_at_altitude_s(0.0))
    assert p.reachable_miss_lower_bound_m == pytest.approx(2000.0 - air_path, rel=0.02)
    assert p.terminal_miss_m < p.reachable_miss_lower_bound_m + r.planner.settings.reach_m
    assert p.terminal_miss_m > max(d["recovery_m"], d["final_approach_release_m"])
    assert not (r.final_approach_released or r.authority_recovered)


def test_a_surplus_the_planning_bound_cannot_burn_is_planned_with_more_turn_authority():
    """The planning bound keeps half the turn gain for the feedback, and then no path of the air
    path left ends on the target: that plan misses by more than 2 turn radii. Solved again at up to
    0.9 k before the final approach, the plan reaches it, turning beyond the planning bound and
    within 0.9 k, and flies its final approach within that approach's bound."""
    bound, recovered = _surplus_near(None), _surplus_near(0.9)
    k, v = 0.152, 11.1
    d = recovered.derived()
    path = v * DescentModel(255.0, 1.0, 5.1).time_at_altitude_s(0.0)
    assert 2 * math.pi * v / d["max_turn_rate_rps"] > path > 2 * math.pi * v / d["recovery_turn_rate_rps"]
    assert d["recovery_turn_rate_rps"] == pytest.approx(0.9 * k, rel=1e-12)
    assert d["recovery_m"] == pytest.approx(recovered.s.recovery_radii * v / k, rel=1e-12)
    assert bound.plan.terminal_miss_m > 2.0 * v / k > d["recovery_m"]
    assert not bound.authority_recovered and recovered.authority_recovered
    assert recovered.plan.terminal_miss_m < d["final_approach_release_m"]
    p = recovered.plan
    rates = np.abs(np.asarray(p.turn_rate))
    assert rates.max() > 1.05 * d["max_turn_rate_rps"] and rates.max() <= 0.9 * k * (1 + 1e-6)
    final = np.asarray(p.t) >= p.t[-1] - d["final_approach_s"] + 1e-9          # (one turn rate per node)
    assert final.any() and rates[final].max() <= d["final_approach_turn_rate_rps"] * (1 + 1e-6)


@pytest.mark.parametrize("headings", [True, False])
def test_a_replan_glides_in_the_gradient_at_the_previous_plans_headings(headings):
    """shear_glide_headings: every replan's problem carries the previous plan's (altitudes,
    headings), for the glide in the gradient above the final approach (core/model.py ShearGlide);
    the first plan has none to carry."""
    k, v, sink = 0.115, 17.0, 7.7
    r = Replanner(ReplanSettings(target_heading_rad=0.0, shear_glide_headings=headings))
    r.set_vehicle(VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.8, speed_mps=v,
                                sink_rate_mps=sink, identified_at_s=-100.0))
    wind = WindProfile(np.array([0.0, 1000.0, 2000.0]), np.array([-2.0, -10.0, -10.0]), np.zeros(3))
    problems, solve = [], r._solve
    r._solve = lambda p: problems.append(p) or solve(p)
    t, dt, x, z = 0.0, 0.1, -1500.0, 600.0
    plans = []
    while len(plans) < 3:
        plan = r.update(t, (x, 0.0, z), (v - 6.0, 0.0, -sink), 0.0, wind)
        if plan is not None:
            plans.append(plan)
        t, x, z = t + dt, x + (v - 6.0) * dt, z - sink * dt
    firsts = [p for p in problems if p.t0_s == plans[0].t[0]]
    assert firsts and all(p.glide_headings is None for p in firsts)
    for before, after in zip(plans, plans[1:]):
        for p in (p for p in problems if p.t0_s == after.t[0]):
            if headings:
                assert p.glide_headings[0] is before.z and p.glide_headings[1] is before.heading
            else:
                assert p.glide_headings is None
