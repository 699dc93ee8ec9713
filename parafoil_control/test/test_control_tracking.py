"""Tracking controllers: saturation, anti-windup, NaN safety, brake mixing."""
import pytest
from parafoil_common.core import ReferenceSample
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_control.core import ControllerGains, TrackingController, mix_brakes

SNOWFLAKE_LIKE = VehicleScales(turn_gain_rps=0.48, turn_bias_rps=0.0, turn_time_constant_s=0.25, speed_mps=6.8,
                               sink_rate_mps=3.0)
HEAVY_LIKE = VehicleScales(turn_gain_rps=0.12, turn_bias_rps=0.0, turn_time_constant_s=0.9, speed_mps=17.0,
                           sink_rate_mps=7.5)
REF0 = ReferenceSample(0.0, 0.0, 0.0, 0.0)


def test_controller_never_emits_nan_and_saturates_cleanly():
    c = TrackingController(ControllerGains(), SNOWFLAKE_LIKE)
    cmd = c.track(0.0, 0.0, 0.0, 100.0, 0.0, 0.0, REF0)
    assert cmd.mode == "track"
    bad = c.track(0.1, float("nan"), 0.0, 100.0, 0.0, 0.0, REF0)
    assert bad.mode == "invalid_input" and (bad.left, bad.right) == (cmd.left, cmd.right)
    # a huge heading error saturates the turn-rate command and the brake
    big = c.track(0.2, 0.0, 0.0, 100.0, 0.0, 0.0, ReferenceSample(0.0, 0.0, 3.0, 5.0))
    assert big.turn_rate_cmd_rps == c.d.max_turn_rate_rps
    assert 0.0 <= big.left <= 1.0 and 0.0 <= big.right <= 1.0
    # anti-windup: while the symmetric brake is saturated by a large along-track error, the
    # integrator does not grow (clamping), so the brake leaves saturation as soon as the error goes
    c.track(0.3, 500.0, 0.0, 100.0, 0.0, 0.0, REF0)
    i0 = c.i_along
    for k in range(200):
        cmd = c.track(0.4 + 0.1 * k, 500.0, 0.0, 100.0, 0.0, 0.0, REF0)
        assert cmd.sym == c.g.ds_max
    assert c.i_along == i0


def test_brake_mixing_keeps_asymmetry_and_bounds():
    for sym in (0.0, 0.3, 0.9, 1.0):
        for asym in (-1.0, -0.4, 0.0, 0.5, 1.0):
            l, r = mix_brakes(sym, asym)
            assert 0.0 <= l <= 1.0 and 0.0 <= r <= 1.0
            assert abs((r - l) - asym) < 1e-12


def test_turn_map_is_unbiased_under_closed_loop_noise():
    """The gust-driven yaw rate is fed back into da; plain least squares is biased towards k = 0 by
    that correlation, the instrumental-variable estimate (instrument = planned turn rate) is not."""
    import numpy as np
    from parafoil_control.core.tracking import TurnRateMap
    k_true, b_true, dt = 0.53, 0.01, 0.1
    ks, ls = [], []
    for seed in range(6):
        rng = np.random.default_rng(seed)
        m = TurnRateMap(VehicleScales(0.3, 0.0, 0.25, 7.0, 3.0))   # delay 2.4 tau = 0.6 s
        da, noise, applied, pairs = 0.0, 0.0, [0.0] * 6, []     # 0.6 s roll/yaw response delay
        for i in range(6000):
            t = i * dt
            ff = 0.15 * np.sign(np.sin(2 * np.pi * t / 40.0))   # planned turns, left and right
            noise = 0.9 * noise + 0.1 * rng.normal(0.0, 0.6)    # coloured gust yaw disturbance
            applied = applied[1:] + [da]
            yaw_rate = -k_true * applied[0] + b_true + noise    # response to the da of 0.6 s ago
            m.update(t, da, yaw_rate, ff)
            pairs.append((applied[0], yaw_rate - b_true))
            # feedback that reacts to the disturbance (the source of the bias) + feedforward
            da = float(np.clip(m.brake_for(ff) + 1.5 * noise, -1.0, 1.0))
        ks.append(m.k)
        d, y = np.array(pairs).T
        ls.append(float(-(d @ y) / (d @ d)))
    assert np.mean(ks) == pytest.approx(k_true, rel=0.08)
    assert all(abs(k - k_true) < 0.3 * k_true for k in ks)
    assert np.mean(ls) < 0.85 * k_true          # plain least squares on the same data: ~0.77 k_true


def test_turn_map_does_not_depend_on_timestamp_rounding():
    """The identification delay is a whole number of control periods: timestamps off by 1e-12 s
    (float accumulation vs. ROS's ns stamps) must pick the same delayed sample."""
    import math

    from parafoil_control.core.tracking import TurnRateMap
    a, b = TurnRateMap(SNOWFLAKE_LIKE), TurnRateMap(SNOWFLAKE_LIKE)
    for k in range(200):
        t = 0.1 * k
        da = 0.3 * math.sin(0.2 * t)
        yaw = -0.5 * da + 0.01
        ff = 0.15 * math.sin(0.2 * t + 0.3)
        a.update(t, da, yaw, ff)
        b.update(round(t, 9) + (1e-12 if k % 2 else -1e-12), da, yaw, ff)
    assert a.k == pytest.approx(b.k, abs=1e-9) and a.b == pytest.approx(b.b, abs=1e-9)


def test_an_unknown_crosswind_leaves_the_closed_form_standing_cross_track_error():
    """Independent expectation: C1 in a steady crosswind dw the plan did not know settles where the
    turn-rate command is zero while the vehicle crabs asin(dw / V) against it: k_heading asin(dw / V)
    / k_cross = 4 zeta^2 asin(dw / V) V / k_heading off the path. A kinematic canopy (first-order
    turn lag) flying a straight plan due east in a 0.5 m/s north wind, at two damping ratios."""
    import math

    import numpy as np
    from parafoil_common.core import NavState, ReferenceTrajectory
    v = VehicleScales(turn_gain_rps=0.12, turn_bias_rps=0.0, turn_time_constant_s=0.9, speed_mps=17.0,
                      sink_rate_mps=7.6)
    t = np.linspace(0.0, 250.0, 41)
    ref = ReferenceTrajectory(t=t, x=17.0 * t, y=0 * t, z=2000.0 - 7.6 * t, heading=0 * t, turn_rate=0 * t[:-1],
                              airspeed=17.0 + 0 * t)
    for zeta in (1.25, 0.7):
        c = TrackingController(ControllerGains(cross_track_damping=zeta), v)
        x = y = psi = rate = 0.0
        dt = 0.05
        for k in range(int(240.0 / dt)):
            vel = np.array([17.0 * math.cos(psi), 17.0 * math.sin(psi) + 0.5, -7.6])
            cmd = c.follow(NavState(k * dt, np.array([x, y, 1900.0]), vel, psi, rate), ref)
            rate += (cmd.turn_rate_cmd_rps - rate) * dt / v.turn_time_constant_s
            psi += rate * dt
            x, y = x + vel[0] * dt, y + vel[1] * dt
        k_heading = 0.32 / 0.9
        assert y == pytest.approx(4.0 * zeta ** 2 * math.asin(0.5 / 17.0) * 17.0 / k_heading, rel=0.02)


def test_the_feedforward_lead_puts_a_lagged_turn_on_the_reference_heading():
    """Independent expectation: a first-order turn lag tau fed a turn-rate step dr ends dr tau of
    heading behind the command (the lag's delay on the ramp that follows); fed the same step tau
    early it ends on it. Feedforward alone (no heading or cross-track feedback), a kinematic canopy
    whose lag is the identified one, a plan that starts turning at 0.04 rad/s after 30 s. The lag
    is stepped by explicit Euler, whose delay is tau - dt exactly (sum of dr dt (1 - dt / tau)^n)."""
    import math

    import numpy as np
    from parafoil_common.core import NavState, ReferenceTrajectory
    tau, dr = 0.9, 0.04
    v = VehicleScales(turn_gain_rps=0.12, turn_bias_rps=0.0, turn_time_constant_s=tau, speed_mps=17.0,
                      sink_rate_mps=7.6)
    t = np.linspace(0.0, 60.0, 61)
    rate_ref = np.where(t[:-1] >= 30.0, dr, 0.0)
    heading = np.concatenate([[0.0], np.cumsum(rate_ref * np.diff(t))])
    ref = ReferenceTrajectory(t=t, x=17.0 * t, y=0 * t, z=2000.0 - 7.6 * t, heading=heading, turn_rate=rate_ref,
                              airspeed=17.0 + 0 * t)
    dt = 0.01
    for lead, behind in ((0.0, dr * (tau - dt)), (1.0, -dr * dt)):
        c = TrackingController(ControllerGains(heading_gain_tau=0.0, feedforward_lead_lags=lead), v)
        assert c.d.k_heading == 0.0 and c.d.k_cross == 0.0 and c.d.feedforward_lead_s == pytest.approx(lead * tau)
        x = y = psi = rate = 0.0
        steps = 5000                          # to t = 50 s: 20 s (22 lags) after the step
        for k in range(steps):
            vel = np.array([17.0 * math.cos(psi), 17.0 * math.sin(psi), -7.6])
            cmd = c.follow(NavState(k * dt, np.array([x, y, 1900.0]), vel, psi, rate), ref)
            rate += (cmd.turn_rate_cmd_rps - rate) * dt / tau
            psi += rate * dt
            x, y = x + vel[0] * dt, y + vel[1] * dt
        psi_ref = dr * (steps * dt - 30.0)
        assert psi_ref - psi == pytest.approx(behind, abs=1e-3 * dr * tau), lead


def test_a_new_plans_first_turn_is_fed_forward_despite_the_lead():
    """Independent expectation: a first-order turn lag ends turned by the integral of the turn rate it
    was commanded (settled, its rate is the command's). Feedforward alone (no heading or cross-track
    feedback), the lead one lag tau: a plan straight at heading 0 is replaced at 20 s by one that turns
    at dr for 0.5 s (less than the lead window) and then flies straight. The lead already samples the
    new plan 0.5 s past its turn, so without the catch-up no command ever asks for it and the canopy
    stays on heading 0; with it, the canopy ends on the new plan's heading dr 0.5 s."""

    import numpy as np
    from parafoil_common.core import NavState, ReferenceTrajectory
    tau, dr, t_switch, turn_s = 0.9, 0.04, 20.0, 0.5
    v = VehicleScales(turn_gain_rps=0.12, turn_bias_rps=0.0, turn_time_constant_s=tau, speed_mps=17.0,
                      sink_rate_mps=7.6)

    def plan(t, rate):
        heading = np.concatenate([[0.0], np.cumsum(rate * np.diff(t))])
        return ReferenceTrajectory(t=t, x=17.0 * t, y=0 * t, z=2000.0 - 7.6 * t, heading=heading, turn_rate=rate,
                                   airspeed=17.0 + 0 * t)

    old = plan(np.linspace(0.0, 60.0, 61), np.zeros(60))
    t_new = np.concatenate([[t_switch, t_switch + turn_s], np.linspace(t_switch + 1.0, 60.0, 40)])
    new = plan(t_new, np.where(t_new[:-1] < t_switch + turn_s, dr, 0.0))
    dt = 0.01
    for catch_up, expected in ((False, 0.0), (True, dr * turn_s)):
        c = TrackingController(ControllerGains(heading_gain_tau=0.0, feedforward_lead_lags=1.0,
                                               switch_catch_up=catch_up), v)
        psi = rate = 0.0
        for k in range(4000):                  # to t = 40 s: 20 s (22 lags) after the switch
            t = k * dt
            nav = NavState(t, np.array([17.0 * t, 0.0, 1900.0]), np.array([17.0, 0.0, -7.6]), psi, rate)
            cmd = c.follow(nav, old if t < t_switch - 1e-9 else new)
            rate += (cmd.turn_rate_cmd_rps - rate) * dt / tau
            psi += rate * dt
        assert psi == pytest.approx(expected, abs=1e-3 * dr * turn_s), catch_up


def test_the_flare_holds_a_time_to_go_and_eases_instead_of_toggling():
    """Independent expectations. (1) The flare line is the height whose time to go at the measured
    sink is flare_time_constants turn lags: a canopy sinking faster flares higher, in proportion.
    (2) Below it the brake ramps linearly to flare_brake over flare_ramp_fraction of the flare
    height. (3) A canopy whose sink follows its brake (a first-order lag from 7.5 m/s at the
    tracking brake to 3 m/s at full brake) descends without the brake ever stepping back and forth:
    while the brake is between its ends, z / sink stays near the flare's time to go (the exponential
    flare's descent), until the height asks for less sink than full brake gives. (4) A sample
    without a usable sink flares at the identified height."""
    import numpy as np
    from parafoil_common.core import NavState, ReferenceTrajectory
    v = HEAVY_LIKE
    c = TrackingController(ControllerGains(), v)
    d = c.d
    lag = c.g.flare_time_constants * 0.9
    assert d.flare_lag_s == pytest.approx(lag) and d.flare_altitude_m == pytest.approx(lag * 7.5)
    assert d.flare_ramp_m == pytest.approx(c.g.flare_ramp_fraction * lag * 7.5)
    for sink in (6.0, 7.5, 9.0):
        line = lag * sink
        assert c.flare_fraction(line + 0.01, sink, d) == 0.0
        assert c.flare_fraction(line - 0.5 * d.flare_ramp_m, sink, d) == pytest.approx(0.5)
        assert c.flare_fraction(line - d.flare_ramp_m, sink, d) == pytest.approx(1.0)
    for bad in (float("nan"), -1.0, None):
        assert c.flare_fraction(d.flare_altitude_m - 0.5 * d.flare_ramp_m, bad, d) == pytest.approx(0.5)
    off = TrackingController(ControllerGains(flare_time_constants=0.0), v)     # a setting's low end: no flare
    assert off.flare_fraction(0.1, 7.5, off.d) == 0.0

    t = np.linspace(0.0, 100.0, 101)
    ref = ReferenceTrajectory(t=t, x=17.0 * t, y=0 * t, z=60.0 - 7.5 * t, heading=0 * t, turn_rate=np.zeros(100),
                              airspeed=17.0 + 0 * t)
    dt, z, sink, brakes, ratios = 0.1, 40.0, 7.5, [], []
    for k in range(400):
        nav = NavState(k * dt, np.array([17.0 * k * dt, 0.0, z]), np.array([17.0, 0.0, -sink]), 0.0, 0.0)
        cmd = c.follow(nav, ref)
        brakes.append(cmd.sym)
        target = 7.5 - 4.5 * (cmd.sym - c.g.ds_trim) / (1.0 - c.g.ds_trim)
        sink += (target - sink) * dt / 0.9
        z -= sink * dt
        if c.g.ds_trim + 0.05 < cmd.sym < c.g.flare_brake - 0.05:     # on the ramp: the sink follows the height
            ratios.append(z / sink)
        if z <= 0.5:
            break
    assert np.all(np.diff(brakes) >= -0.02), "the flare's brake stepped back"
    assert len(ratios) >= 10 and brakes[-1] == pytest.approx(c.g.flare_brake)   # 3 m/s is this canopy's least sink
    assert np.median(ratios) == pytest.approx(lag, rel=0.35)


@pytest.mark.parametrize("hold", [True, False])
def test_the_flare_holds_the_reference_heading_instead_of_taking_out_the_cross_track_error(hold):
    """Closed form of the lateral law, C1: rate = ff + k_heading (psi_ref - psi) - k_cross cross, with
    k_heading = heading_gain_tau / tau and k_cross = k_heading^2 / (4 zeta^2 V). A vehicle 5 m right of
    the path and 2 deg left of its heading gets that rate above the flare line. Below it, with
    flare_heading_hold, the cross-track term is gone: a turn begun there would not end before
    touchdown, and the canopy would land off the landing heading."""
    import math
    v = HEAVY_LIKE
    g = ControllerGains(flare_heading_hold=hold)
    k_heading = g.heading_gain_tau / 0.9
    k_cross = k_heading ** 2 / (4.0 * g.cross_track_damping ** 2 * 17.0)
    ff, psi, cross = 0.01, math.radians(2.0), -5.0
    ref = ReferenceSample(0.0, 0.0, 0.0, ff)
    c = TrackingController(g, v)
    flare_line = g.flare_time_constants * 0.9 * 7.5
    above = c.track(0.0, 0.0, cross, flare_line + 10.0, psi, 0.0, ref, sink_mps=7.5)
    assert above.mode == "track"
    assert above.turn_rate_cmd_rps == pytest.approx(ff - k_heading * psi - k_cross * cross, rel=1e-12)
    below = c.track(0.1, 0.0, cross, 0.5 * flare_line, psi, 0.0, ref, sink_mps=7.5)
    assert below.mode == "flare"
    expected = ff - k_heading * psi - (0.0 if hold else k_cross * cross)
    assert below.turn_rate_cmd_rps == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("n_gain", [0.0, 2.0])
def test_the_terminal_law_is_proportional_navigation_on_the_zero_effort_miss(n_gain):
    """Closed form of C1' (ControllerGains.terminal_nav_gain N): below N / k_heading s to go and above
    the flare, rate = ff - N zem / (V T^2), zem = cross + (ground velocity - the reference's) across x T,
    T the time to go at the measured sink floored at the flare's time to go. Above the window, in the
    flare, without a velocity error, and with N = 0, the tracking law C1 as before."""
    import math
    v = HEAVY_LIKE
    g = ControllerGains(terminal_nav_gain=n_gain)
    c = TrackingController(g, v)
    d = c.d
    k_heading = g.heading_gain_tau / 0.9
    k_cross = k_heading ** 2 / (4.0 * g.cross_track_damping ** 2 * 17.0)
    assert d.terminal_time_s == pytest.approx(n_gain / k_heading)
    h_ref = 0.3
    ff, psi, cross = 0.01, h_ref + math.radians(2.0), -5.0
    verr = (0.4, 1.1)                               # east, north (m/s)
    across = -math.sin(h_ref) * verr[0] + math.cos(h_ref) * verr[1]
    ref = ReferenceSample(-5.0 * math.sin(h_ref), 5.0 * math.cos(h_ref), h_ref, ff)   # the vehicle 5 m right
    pd = ff + k_heading * (h_ref - psi) - k_cross * cross
    t_window = 0.5 * (d.terminal_floor_s + d.terminal_time_s) if n_gain else 4.0
    inside = c.track(0.0, 0.0, 0.0, 7.5 * t_window, psi, 0.0, ref, sink_mps=7.5, velocity_error=verr)
    expected = ff - n_gain * (cross + across * t_window) / (17.0 * t_window ** 2) if n_gain else pd
    assert inside.mode == "track" and inside.turn_rate_cmd_rps == pytest.approx(expected, rel=1e-9)
    z_above = 7.5 * (max(d.terminal_time_s, d.terminal_floor_s) + 1.0)
    above = c.track(0.1, 0.0, 0.0, z_above, psi, 0.0, ref, sink_mps=7.5, velocity_error=verr)
    assert above.turn_rate_cmd_rps == pytest.approx(pd, rel=1e-9)
    none = c.track(0.2, 0.0, 0.0, 7.5 * t_window, psi, 0.0, ref, sink_mps=7.5)
    assert none.turn_rate_cmd_rps == pytest.approx(pd, rel=1e-9)
    flare = c.track(0.3, 0.0, 0.0, 0.5 * 7.5 * d.flare_lag_s, psi, 0.0, ref, sink_mps=7.5, velocity_error=verr)
    assert flare.mode == "flare" and flare.turn_rate_cmd_rps == pytest.approx(ff + k_heading * (h_ref - psi),
                                                                             rel=1e-9)


@pytest.mark.parametrize("n_gain", [2.0, 3.0])
def test_the_terminal_law_takes_out_a_crosswind_the_reference_did_not_know_as_t_go_to_the_n(n_gain):
    """Independent expectation: a lateral acceleration a = N zem / T^2 on zem = y + y' T gives
    d zem / dt = -a T = -N zem / T, so zem(T) = zem(T0) (T / T0)^N (proportional navigation's closed
    form for a plant without lag). A canopy that turns at the commanded rate flies a straight
    reference into a 6 m/s headwind with a 1 m/s crosswind the reference does not know; from the
    window's start to the flare its zero-effort miss shrinks by (T_flare / T0)^N."""
    import math

    import numpy as np
    from parafoil_common.core import NavState, ReferenceTrajectory
    V, w, vc, sink = 17.0, 6.0, 1.0, 7.5
    scales = VehicleScales(turn_gain_rps=0.12, turn_bias_rps=0.0, turn_time_constant_s=0.9, speed_mps=V,
                           sink_rate_mps=sink)
    c = TrackingController(ControllerGains(terminal_nav_gain=n_gain), scales)
    z0, dt = 90.0, 0.01
    t = np.linspace(0.0, z0 / sink, 61)
    ref = ReferenceTrajectory(t=t, x=(V - w) * t, y=0 * t, z=z0 - sink * t, heading=0 * t, turn_rate=np.zeros(60),
                              airspeed=V + 0 * t)
    x = y = psi = rate = 0.0
    zem = {}
    for k in range(int(z0 / sink / dt)):
        tk, z = k * dt, z0 - sink * k * dt
        vel = np.array([V * math.cos(psi) - w, V * math.sin(psi) + vc, -sink])
        cmd = c.follow(NavState(tk, np.array([x, y, z]), vel, psi, rate), ref)
        t_go = z / sink
        if cmd.mode == "track" and t_go < c.d.terminal_time_s:
            zem.setdefault("start", (t_go, y + vel[1] * t_go))
        if cmd.mode == "flare":
            zem["flare"] = (t_go, y + vel[1] * t_go)
            break
        rate = cmd.turn_rate_cmd_rps
        psi += rate * dt
        x, y = x + vel[0] * dt, y + vel[1] * dt
    (t0, m0), (tf, mf) = zem["start"], zem["flare"]
    assert abs(m0) > 3.0                     # the crosswind's drift over the window, before the law acts
    assert mf / m0 == pytest.approx((tf / t0) ** n_gain, rel=0.03)


def test_the_terminal_law_falls_back_to_the_tracking_law_on_a_reference_without_a_velocity():
    """A one-node reference (a malformed message) inside the terminal window: the tracking law C1's
    command, finite, never an exception or NaN."""
    import numpy as np
    from parafoil_common.core import NavState, ReferenceTrajectory
    v = HEAVY_LIKE
    one = ReferenceTrajectory(t=np.array([0.0]), x=np.array([0.0]), y=np.array([5.0]), z=np.zeros(1),
                              heading=np.zeros(1), turn_rate=np.zeros(1), airspeed=np.zeros(1))
    cmds = []
    for n_gain in (2.0, 0.0):
        c = TrackingController(ControllerGains(terminal_nav_gain=n_gain), v)
        z = 7.5 * 0.5 * (c.d.terminal_time_s + c.d.terminal_floor_s) if n_gain else cmds[0][1]
        cmds.append((c.follow(NavState(0.0, np.array([0.0, 0.0, z]), np.array([11.0, 1.0, -7.5]), 0.0, 0.0), one), z))
    assert cmds[0][0].mode == "track" and np.isfinite(cmds[0][0].turn_rate_cmd_rps)
    assert cmds[0][0].turn_rate_cmd_rps == pytest.approx(cmds[1][0].turn_rate_cmd_rps, rel=1e-12)
