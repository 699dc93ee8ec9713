"""The range forecast's spread (core/range_forecast.py) against closed forms, and the reach margin
the replanner takes from it."""
import math

import pytest
from parafoil_common.core import WindProfile
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_guidance.core import DescentModel
from parafoil_guidance.core.atmosphere import density_kgpm3
from parafoil_guidance.core.range_forecast import RangeForecastSpread
from parafoil_guidance.core.replanner import Replanner, ReplanSettings


def _steady_descent(z0=1000.0, v0=17.0, w0=7.7, period=8.7, n=12):
    """Forecasts along a still-air glide of the paper's density law: (t, z, V(z), time to go)."""
    model = DescentModel(z0, v0, w0)
    for i in range(n):
        t = i * period
        z = float(model.altitude_at_time_m(t))
        yield t, z, float(model.airspeed_mps(z)), float(model.time_at_altitude_s(0.0)) - t


def test_a_steady_glide_has_no_spread():
    """Airspeed and sink both fall with density on the way down; the forecasts agree exactly."""
    s = RangeForecastSpread()
    jumps = [s.update(t, z, v, go, 4.0) for t, z, v, go in _steady_descent()]
    assert jumps[0] is None
    assert max(abs(j) for j in jumps[1:]) < 1e-9
    assert s.samples == 11 and s.rms < 1e-9


def test_the_spread_is_the_path_weighted_rms_of_the_log_jumps_with_a_two_sample_prior():
    """Time to go 3 % longer, then shorter, than the last forecast left, with the jumps growing
    towards the ground: every jump is ln(f), weighed by the path it forecast (V x time left), and
    RMS^2 = sum(w j^2) / (sum(w) (1 + 2 / n))."""
    s = RangeForecastSpread()
    t, z, v, go = 0.0, 500.0, 17.0, 60.0
    s.update(t, z, v, go, 4.0)
    factors = [1.03, 0.97, 1.03, 0.96, 1.05, 0.9]
    wj2, w = 0.0, 0.0
    for f in factors:
        left = go - 8.0
        t, go = t + 8.0, left * f
        z_new = z - 60.0
        v = v * math.sqrt(float(density_kgpm3(z)) / float(density_kgpm3(z_new)))   # no airspeed jump
        z = z_new
        assert s.update(t, z, v, go, 4.0) == pytest.approx(math.log(f), abs=1e-12)
        wj2, w = wj2 + v * left * math.log(f) ** 2, w + v * left
    assert s.rms == pytest.approx(math.sqrt(wj2 / (w * (1.0 + 2.0 / len(factors)))), rel=1e-12)
    # the last, largest jumps forecast the shortest paths: the unweighted RMS would be larger
    assert s.rms < math.sqrt(sum(math.log(f) ** 2 for f in factors) / (len(factors) + 2))


def test_a_forced_replan_is_not_a_sample_and_does_not_replace_the_forecast():
    s = RangeForecastSpread()
    s.update(0.0, 500.0, 17.0, 60.0, 4.0)
    assert s.update(1.0, 492.0, 20.0, 10.0, 4.0) is None       # 1 s later: a forced replan
    jump = s.update(8.0, 440.0, 17.0 * math.sqrt(float(density_kgpm3(500.0)) / float(density_kgpm3(440.0))),
                    52.0 * 1.02, 4.0)
    assert jump == pytest.approx(math.log(1.02), abs=1e-12)    # against the forecast at t = 0
    assert s.samples == 1


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_forecasts_are_ignored(bad):
    s = RangeForecastSpread()
    s.update(0.0, 500.0, 17.0, 60.0, 4.0)
    assert s.update(8.0, bad, 17.0, 52.0, 4.0) is None
    assert s.update(8.0, 440.0, bad, 52.0, 4.0) is None
    assert s.samples == 0 and s.rms == 0.0


def test_the_replanner_plans_the_airspeed_less_the_measured_spread():
    """A canopy whose sink steps by 6 % after the first plan: the replan one period later sees its
    time to go jump, and plans the filtered airspeed less reach_margin_sigmas times the RMS, which
    is recomputed here from the closed-form time to go at the forecast sink."""
    k, v, z0 = 0.5, 6.8, 300.0
    scales = VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.25, speed_mps=v,
                           sink_rate_mps=3.0, identified_at_s=-100.0)
    r = Replanner(ReplanSettings(reach_margin_sigmas=1.0, target_heading_rad=0.0))
    r.set_vehicle(scales)
    period = r.derived()["replan_period_s"]
    dt, t, x, z = 0.05, 0.0, -400.0, z0
    forecasts, plans = [], []
    while t < 2.2 * period:
        sink = 3.0 if t < 0.5 * period else 3.18
        plan = r.update(t, (x, 0.0, z), (v, 0.0, -sink), 0.0, WindProfile.calm())
        if plan is not None:
            plans.append(plan)
            forecasts.append((t, z, r.airspeed, r._time_to_go_s(z)))
        t, x, z = t + dt, x + v * dt, z - sink * dt
    assert len(plans) >= 3
    (t0, z0_, v0, go0), (t1, z1, v1, go1) = forecasts[0], forecasts[1]
    v_pred = v0 * math.sqrt(float(density_kgpm3(z0_)) / float(density_kgpm3(z1)))
    jump = math.log(v1 / v_pred) + math.log(go1 / (go0 - (t1 - t0)))
    assert jump < -0.005                                        # the sink rose: less time, less range
    assert plans[0].airspeed[0] == pytest.approx(v0, rel=1e-9)  # no sample yet: the measured airspeed
    margin = abs(jump) / math.sqrt(1 + RangeForecastSpread.PRIOR_SAMPLES)
    assert plans[1].airspeed[0] == pytest.approx(v1 * (1.0 - margin), rel=1e-9)


@pytest.mark.parametrize("turns", [1.0, 2.5])
@pytest.mark.parametrize("speed, gain", [(6.8, 0.5), (17.0, 0.115)])
def test_the_replan_period_is_stated_in_turns(speed, gain, turns):
    """One replan per 1 / k (the time to turn a radian at full deflection): 2 s on a small canopy,
    8.7 s on a heavy one; a period in seconds would replan the heavy canopy 4 times per radian."""
    r = Replanner(ReplanSettings(replan_period_turns=turns))
    r.set_vehicle(VehicleScales(turn_gain_rps=gain, turn_bias_rps=0.0, turn_time_constant_s=0.5,
                                speed_mps=speed, sink_rate_mps=3.0))
    assert r.derived()["replan_period_s"] == pytest.approx(turns / gain, rel=1e-12)


@pytest.mark.parametrize("below_floor", [False, True])
def test_the_reach_margin_ends_at_the_energy_floor(below_floor):
    """The reach margin keeps a surplus for later replans to spend. Below the energy floor
    (time_margin_floor_turns / k of time to go) no replan can spend it any more, so there the plans
    fly the filtered airspeed, as the time margin ends there too; reach_margin_below_floor keeps it."""
    k, v = 0.5, 6.8
    scales = VehicleScales(turn_gain_rps=k, turn_bias_rps=0.0, turn_time_constant_s=0.25, speed_mps=v,
                           sink_rate_mps=3.0, identified_at_s=-100.0)
    r = Replanner(ReplanSettings(reach_margin_sigmas=1.0, target_heading_rad=0.0, min_replan_time_constants=0.5,
                                 reach_margin_below_floor=below_floor))
    r.set_vehicle(scales)
    period, floor_s = r.derived()["replan_period_s"], r.derived()["time_margin_floor_s"]
    dt, t, x, z = 0.05, 0.0, -200.0, 60.0
    seen = []       # (time to go at the forecast sink, planned airspeed, filtered airspeed)
    while z > 2.0:
        sink = 3.0 if t < 0.5 * period else 3.18
        go = r._time_to_go_s(z) if r.airspeed is not None else math.inf
        plan = r.update(t, (x, 0.0, z), (v, 0.0, -sink), 0.0, WindProfile.calm())
        if plan is not None:
            seen.append((go, float(plan.airspeed[0]), r.airspeed, r.range_spread.rms))
        t, x, z = t + dt, x + v * dt, z - sink * dt
    above = [s for s in seen[1:] if s[0] > floor_s + dt]
    below = [s for s in seen if s[0] < floor_s - dt]
    assert above and below and all(s[3] > 0.0 for s in below)     # a spread was measured before the floor
    assert all(s[1] == pytest.approx(s[2] * (1.0 - s[3]), rel=1e-6) for s in above)
    for _, planned, filtered, rms in below:
        assert planned == pytest.approx(filtered * (1.0 - rms) if below_floor else filtered, rel=1e-6)
