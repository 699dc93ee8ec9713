"""Tracking controllers of the paper (Sec. 3.3): u_lat = u* + C1(x_hat, x*), u_long = C2(x_hat, x*).

Frame: ENU, heading CCW from east. Asymmetric brake da in [-1, 1], positive = right brake =
right turn (heading decreases); symmetric brake ds in [0, 1].

The turn-rate -> asymmetric-brake map needs no aerodynamic coefficient: the steady turn rate
of a parafoil is close to proportional to asymmetric deflection (e.g. Yakimenko 2015 Ch. 5), so
psi_dot ~ -k da + b, with the gain k and a trim turn rate b identified in flight by
instrumental-variable recursive least squares on the measured yaw rate against the applied
deflection (TurnRateMap). Until a planned turn excites it, k keeps its prior (a conservative guess).
"""
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import HeadingCommand, NavFilter, NavState, path_errors, wrap_pi
from parafoil_common.core.settings import setting
from parafoil_common.core.vehicle_scales import VehicleScales

from .identification import TurnIdentification


def finite(*xs):
    for x in xs:   # (a loop, not all() over a generator: called ~20 times per control step)
        if not (isinstance(x, (int, float)) and math.isfinite(x)):
            return False
    return True


@dataclass
class ControllerGains:
    """The control law's settings, stated relative to the identified vehicle (VehicleScales): turn
    time constant tau, turn gain k (the full-deflection turn rate), speed V and sink rate during the
    identification, minimum turn radius R = V / k. ``derive`` turns them into the gains flown; the
    numbers follow from the loop shapes below, so one set of defaults flies any parafoil."""

    heading_gain_tau: float = setting(0.32, "heading gain x turn lag: k_heading = this / tau; 0.32 damps the "
                                           "heading loop (a first-order turn lag) at ~0.9", 0.0, 5.0,
                                      in_flight=True)
    cross_track_damping: float = setting(0.55, "damping ratio of the cross-track loop: k_cross = k_heading^2 / "
                                             "(4 zeta^2 V); a wind the plan did not know holds the vehicle "
                                             "4 zeta^2 V / k_heading off the path per rad of crab", 0.1, 10.0,
                                         in_flight=True)
    cross_sat_radii: float = setting(1.7, "cross-track error clip, in min turn radii: larger errors are the "
                                          "replanner's job", 0.01, 100.0, in_flight=True)
    feedback_authority: float = setting(0.95, "feedback turn-rate limit, fraction of the identified turn gain; "
                                             "the guidance plans with less", 0.05, 1.5, in_flight=True)
    along_gain_radii: float = setting(0.3, "symmetric brake per min turn radius of along-track error, ahead -> "
                                           "brake: k_along = this / R", 0.0, 100.0, in_flight=True)
    along_integral_turns: float = setting(5.0, "along-track integral time in 1 / k (the time to turn 1 rad at "
                                               "full deflection): k_along_i = k_along k / this", 0.1, 1000.0,
                                          in_flight=True)
    feedforward_lead_lags: float = setting(1.0, "the reference's turn rate is fed forward this many turn lags "
                                                "early: a first-order turn lag tau ends a step of turn rate dr "
                                                "dr tau of heading behind, a command tau early ends it on the "
                                                "reference's heading; 0 = the rate at the reference's own time",
                                           0.0, 10.0, in_flight=True)
    switch_catch_up: bool = setting(True, "on a new reference, the turn its first lead window asks for beyond the "
                                          "old one's (which the lead skips: those commands were due before the "
                                          "plan existed) is fed forward over that window; false = left to the "
                                          "heading feedback", in_flight=True)
    ds_trim: float = setting(0.2, "nominal symmetric brake: authority both ways", 0.0, 1.0, in_flight=True)
    ds_max: float = setting(0.6, "max symmetric brake while tracking", 0.0, 1.0, in_flight=True)
    sink_damping: float = setting(1.0, "symmetric brake per unit of the measured sink rate's fractional departure "
                                       "from its low-pass (sink_filter_time_constants): a sink 10 % above its "
                                       "mean adds 0.1 of brake. It damps the canopy's pitch oscillation, which a "
                                       "turn's brake mix excites and the plans' constant sink does not know; 0 = "
                                       "off", 0.0, 10.0, in_flight=True)
    sink_filter_time_constants: float = setting(7.5, "that low-pass's time constant, in turn lags (the guidance's "
                                                     "airspeed and sink filter's: ReplanSettings."
                                                     "filter_time_constants)", 0.1, 1000.0, in_flight=True)
    flare_time_constants: float = setting(3.3, "flare: the symmetric brake goes to flare_brake over the last "
                                               "this-many turn lags of the descent (the actuator and canopy "
                                               "response), the time to go taken at the measured sink rate (the "
                                               "identified one when the sample has none)", 0.0, 100.0,
                                          in_flight=True)
    flare_ramp_fraction: float = setting(0.3, "the flare's brake ramps from the tracking brake to flare_brake as the "
                                              "height falls below the flare line (flare_time_constants x tau x the "
                                              "measured sink) by up to this fraction of the flare height at the "
                                              "identified sink: the sink is held near height / (3.3 tau), an "
                                              "exponential flare, and a brake that slows the sink eases off instead "
                                              "of toggling", 0.01, 10.0, in_flight=True)
    flare_brake: float = setting(1.0, "flare symmetric brake", 0.0, 1.0, in_flight=True)
    flare_heading_hold: bool = setting(True, "in the flare the lateral loop holds the reference's heading (feedforward "
                                             "+ heading feedback, no cross-track term): a turn begun in the flare's "
                                             "flare_time_constants lags is not finished before touchdown, and the "
                                             "canopy lands off the landing heading for the little cross-track "
                                             "error it would take out (docs/history.md, session 29); false = track "
                                             "to the ground",
                                       in_flight=True)
    terminal_nav_gain: float = setting(2.0, "N of the terminal law: over the last N / k_heading s before the flare "
                                            "the lateral loop nulls the zero-effort miss against the reference, "
                                            "cross + (ground velocity - the reference's) across x T_go, with the "
                                            "proportional-navigation gain N / (V T_go^2). The heading term compares "
                                            "headings, so a crosswind gust the plan did not know holds the canopy "
                                            "off the path; the ground velocity shows it. At the window's start "
                                            "the law's heading gain N / T_go is k_heading. 0 = off",
                                       0.0, 10.0, in_flight=True)

    def derive(self, v: VehicleScales) -> "DerivedGains":
        k_heading = self.heading_gain_tau / v.turn_time_constant_s
        k_along = self.along_gain_radii / v.turn_radius_m
        flare_lag_s = self.flare_time_constants * v.turn_time_constant_s
        flare_altitude_m = flare_lag_s * v.sink_rate_mps
        return DerivedGains(
            k_heading=k_heading, k_cross=k_heading ** 2 / (4.0 * self.cross_track_damping ** 2 * v.speed_mps),
            cross_sat_m=self.cross_sat_radii * v.turn_radius_m, max_turn_rate_rps=self.feedback_authority *
            v.turn_gain_rps, k_along=k_along, k_along_i=k_along * v.turn_gain_rps / self.along_integral_turns,
            flare_altitude_m=flare_altitude_m, flare_ramp_m=self.flare_ramp_fraction * flare_altitude_m,
            flare_lag_s=flare_lag_s, sink_filter_tau_s=self.sink_filter_time_constants * v.turn_time_constant_s,
            feedforward_lead_s=self.feedforward_lead_lags * v.turn_time_constant_s,
            terminal_time_s=self.terminal_nav_gain / k_heading if k_heading > 0.0 else 0.0,
            terminal_floor_s=max(flare_lag_s, v.turn_time_constant_s), speed_mps=v.speed_mps)


@dataclass(frozen=True)
class DerivedGains:
    """The gains flown, from ControllerGains.derive (SI units)."""

    k_heading: float            # turn-rate command per rad of heading error (1/s)
    k_cross: float              # turn-rate command per m of cross-track error (rad/s/m)
    cross_sat_m: float          # cross-track error clip (m)
    max_turn_rate_rps: float    # feedback turn-rate limit (rad/s)
    k_along: float              # symmetric brake per m of along-track error (1/m)
    k_along_i: float            # along-track integral gain (1/m/s)
    flare_altitude_m: float     # the flare starts below this height at the identified sink (m)
    flare_ramp_m: float         # ... and reaches flare_brake this much lower (m)
    flare_lag_s: float          # the flare line: this time to go at the measured sink (s)
    sink_filter_tau_s: float    # the sink damper's low-pass time constant (s)
    feedforward_lead_s: float   # the turn-rate feedforward is the reference's this much later (s)
    terminal_time_s: float      # the terminal law flies below this time to go (s; 0 = never)
    terminal_floor_s: float     # ... with its time to go floored here (s: the flare's, at least one turn lag)
    speed_mps: float            # the identified airspeed, the terminal law's turn rate per lateral acceleration

    def describe(self) -> str:
        return (f"k_heading {self.k_heading:.3f} 1/s, k_cross {self.k_cross:.5f} rad/s/m, cross clip "
                f"{self.cross_sat_m:.1f} m, feedback limit {self.max_turn_rate_rps:.3f} rad/s, k_along "
                f"{self.k_along:.4f} 1/m, k_along_i {self.k_along_i:.5f} 1/m/s, flare {self.flare_altitude_m:.1f} m "
                f"(time to go {self.flare_lag_s:.2f} s, ramp {self.flare_ramp_m:.1f} m), "
                f"sink low-pass {self.sink_filter_tau_s:.2f} s, feedforward lead {self.feedforward_lead_s:.2f} s, "
                f"terminal law below {self.terminal_time_s:.2f} s to go")


@dataclass
class BrakeCommand:
    left: float
    right: float
    asym: float
    sym: float
    turn_rate_cmd_rps: float
    mode: str


def mix_brakes(sym, asym):
    """(left, right) in [0, 1] from ds and da, lateral priority: da is kept exactly when possible."""
    asym = min(max(asym, -1.0), 1.0)
    right, left = sym + 0.5 * asym, sym - 0.5 * asym
    lo, hi = min(left, right), max(left, right)
    if lo < 0.0:
        left, right = left - lo, right - lo
    elif hi > 1.0:
        left, right = left - (hi - 1.0), right - (hi - 1.0)
    return min(max(left, 0.0), 1.0), min(max(right, 0.0), 1.0)


class TurnRateMap:
    """psi_dot = -k da + b; k (rad/s per unit brake) and the trim turn rate b identified online.

    Instrumental-variable RLS, started from the identification manoeuvre's fit. In closed loop
    the feedback makes da correlated with the gust-driven yaw rate, and plain least squares then
    drives k towards zero (measured: k fell from 0.3 to the 0.05 clamp under light turbulence,
    true 0.53, and the brakes went bang-bang). The instrument is the planned turn rate (the
    feedforward): it excites the turns but does not depend on the gusts, so E[instrument x
    residual] = 0 and the estimate is unbiased. Updates only while the plan asks for a turn;
    both signals are delayed by the roll/yaw response time.
    """

    DELAY_TIME_CONSTANTS = 1.5     # both signals are compared this many turn lags late
    K_RANGE = (0.25, 4.0)          # k stays within these multiples of the identified gain
    B_LIMIT = 0.2                  # |b| within this fraction of the identified gain
    MIN_EXCITATION = 0.06          # the plan asks for at least this fraction of the gain: a deliberate turn

    def __init__(self, scales: VehicleScales, forgetting=0.998):
        """Starts from the identification manoeuvre's k and b (its uncertainty: half of k for the
        gain, 5 % of k for the bias); every bound is relative to that gain."""
        k0 = scales.turn_gain_rps
        self.k, self.b = k0, scales.turn_bias_rps
        self._theta = [self.k, self.b]
        self._P = [[(0.5 * k0) ** 2, 0.0], [0.0, (0.05 * k0) ** 2]]
        self.lam = forgetting
        self.delay_s = self.DELAY_TIME_CONSTANTS * scales.turn_time_constant_s
        self.k_min, self.k_max = self.K_RANGE[0] * k0, self.K_RANGE[1] * k0
        self.b_max = self.B_LIMIT * k0
        self.min_excitation = self.MIN_EXCITATION * k0
        self._hist = []  # (t, da, instrument)

    def brake_for(self, turn_rate_rps):
        return -(turn_rate_rps - self.b) / self.k

    def update(self, t, da_applied, yaw_rate_meas, instrument_rps=0.0):
        if not finite(t, da_applied, yaw_rate_meas, instrument_rps):
            return
        self._hist.append((t, da_applied, instrument_rps))
        # the delay is a whole number of control periods: compare with a tolerance (ROS stamps round
        # to ns), or float noise in t picks which sample is "delay_s ago"
        tol = 1e-6
        while len(self._hist) > 2 and self._hist[1][0] <= t - self.delay_s + tol:
            self._hist.pop(0)
        t0, da, zeta = self._hist[0]
        if t - t0 < 0.5 * self.delay_s - tol or abs(zeta) < self.min_excitation:
            return  # no deliberate turn: keep the estimate
        phi, z, P, th = (-da, 1.0), (zeta, 1.0), self._P, self._theta
        Pz = (P[0][0] * z[0] + P[0][1] * z[1], P[1][0] * z[0] + P[1][1] * z[1])
        den = self.lam + phi[0] * Pz[0] + phi[1] * Pz[1]
        if abs(den) < 1e-9:
            return
        K = (Pz[0] / den, Pz[1] / den)
        e = yaw_rate_meas - (phi[0] * th[0] + phi[1] * th[1])
        th = [th[0] + K[0] * e, th[1] + K[1] * e]
        phiP = (phi[0] * P[0][0] + phi[1] * P[1][0], phi[0] * P[0][1] + phi[1] * P[1][1])
        self._P = [[(P[i][j] - K[i] * phiP[j]) / self.lam for j in range(2)] for i in range(2)]
        th[0] = min(max(th[0], self.k_min), self.k_max)
        th[1] = min(max(th[1], -self.b_max), self.b_max)
        self._theta = th
        self.k, self.b = th


class JamDetector:
    """A brake that does not move while commanded elsewhere is jammed (issue 16): a working
    actuator, however slow its lag or rate limit, moves towards its command within one control
    period; a jammed line or a stalled winch does not move at all. Needs the actuators' position
    feedback (a winch encoder; the sim's brake state)."""

    MISMATCH = 0.05       # normalized deflection between command and position
    STILL_S = 0.5         # no motion at all for this long (five control periods at 10 Hz)
    MOTION = 1e-4         # less than this change is "not moving"

    def __init__(self):
        self.jammed = [None, None]        # per side (left, right): the frozen position, once detected
        self._still = [0.0, 0.0]
        self._prev = None                 # (t, actual left, actual right)

    def update(self, t, commanded, actual):
        """commanded: the last command sent (left, right); actual: the positions now. Returns the
        side index that became jammed on this sample, else None."""
        if not finite(t, *commanded, *actual):
            return None
        new = None
        if self._prev is not None:
            dt = t - self._prev[0]
            for i in range(2):
                if self.jammed[i] is not None:
                    continue
                still = abs(actual[i] - self._prev[1 + i]) < self.MOTION
                if still and abs(commanded[i] - actual[i]) > self.MISMATCH and dt > 0.0:
                    self._still[i] += dt
                else:
                    self._still[i] = 0.0
                if self._still[i] >= self.STILL_S - 1e-9:
                    self.jammed[i] = float(actual[i])
                    new = i
        self._prev = (t, float(actual[0]), float(actual[1]))
        return new

    @property
    def any(self):
        return self.jammed[0] is not None or self.jammed[1] is not None

    def asym_range(self):
        """(da_min, da_max) left with the jammed brake(s) where they are (da = right - left)."""
        jl, jr = self.jammed
        lo_l, hi_l = (jl, jl) if jl is not None else (0.0, 1.0)
        lo_r, hi_r = (jr, jr) if jr is not None else (0.0, 1.0)
        return lo_r - hi_l, hi_r - lo_l


class TrackingController:
    """Lateral + longitudinal tracking of a time-indexed reference, with flare and fallbacks."""

    def __init__(self, gains: ControllerGains | None = None, scales: VehicleScales | None = None):
        """scales: the vehicle, when it is known; None: the first samples fly the identification
        manoeuvre (TurnIdentification) and the gains are derived from what it measured."""
        self.g = gains or ControllerGains()
        self.identification = None if scales is not None else TurnIdentification()
        self.scales = None
        self.map = None
        self.nav_filter = NavFilter()     # dead reckoning through GNSS outages, outlier gate
        self.jam = JamDetector()
        self.jam_new = None               # the side that jammed on the last sample (None: no news)
        self.identified_new = False       # the identification ended on the last sample
        self.i_along = 0.0
        self._reference = None            # the reference trajectory followed on the last sample
        self._catch_up = None             # (from t, until t, extra turn rate rad/s): _switch_catch_up
        self._sink_low_pass = None        # (t, low-passed sink m/s): _sink_departure
        self.last = BrakeCommand(0.0, 0.0, 0.0, 0.0, 0.0, "init")
        self._t_prev = None
        if scales is not None:
            self.set_scales(scales)

    def set_scales(self, scales: VehicleScales):
        """The vehicle the gains are derived from; the turn map starts from its gain and bias."""
        self.scales = scales
        self.map = TurnRateMap(scales)

    @property
    def d(self) -> DerivedGains:
        """The gains flown now (ControllerGains may change in flight, so derived at each use)."""
        return self.g.derive(self.scales)

    def turn_authority(self):
        """(min, max) turn rate (rad/s, + left) the brakes can still give, by the identified map:
        the full range without a jam; after one, what the free brake reaches."""
        lo, hi = self.jam.asym_range()
        rates = (-self.map.k * lo + self.map.b, -self.map.k * hi + self.map.b)
        return min(rates), max(rates)

    def _finish(self, t, sym, turn_rate_cmd, mode, d=None):
        """d: the gains the caller derived for this sample (derived once per sample)."""
        lim = (d or self.d).max_turn_rate_rps
        turn_rate_cmd = min(max(turn_rate_cmd, -lim), lim)
        asym = min(max(self.map.brake_for(turn_rate_cmd), -1.0), 1.0)
        if self.jam.any:
            left, right = self._mix_jammed(sym, asym)
        else:
            left, right = mix_brakes(sym, asym)
        self.last = BrakeCommand(left, right, right - left, 0.5 * (left + right), turn_rate_cmd, mode)
        return self.last

    def _mix_jammed(self, sym, asym):
        """One brake frozen at p: the other one gives the asymmetric deflection (lateral priority:
        the symmetric brake is whatever that leaves)."""
        jl, jr = self.jam.jammed
        if jl is not None and jr is not None:
            return jl, jr
        if jl is not None:
            return jl, min(max(jl + asym, 0.0), 1.0)
        return min(max(jr - asym, 0.0), 1.0), jr

    def follow(self, nav: NavState, output, target_xy=(0.0, 0.0), brakes=None, wind=None):
        """Brake command for a guidance output: a reference trajectory is tracked, a HeadingCommand
        is held, None (no usable guidance) homes on the target. The sample goes through the
        navigation filter first: through a GNSS outage the controller flies on dead reckoning.
        brakes: the actuators' positions (left, right), when they are measured: a brake that
        stops following its command is detected as jammed and the other one steers alone.
        wind: the known wind profile w(z) -> (east, north), for the airspeed the identification
        reports (without one, the ground speed)."""
        nav = self.nav_filter.update(nav)
        self.jam_new = None if brakes is None else self.jam.update(nav.t, (self.last.left, self.last.right), brakes)
        self.identified_new = False
        if self.scales is None:
            cmd = self._identify(nav, wind, target_xy)
            # a jam found during the manoeuvre is reported once there is a turn map to say what is left
            self.jam_new = next((i for i, p in enumerate(self.jam.jammed) if p is not None), None) \
                if self.identified_new else None
            return cmd
        x, y, z = nav.position_m
        d = self.d
        sink = -float(nav.velocity_mps[2])     # the flare's time to go, the sink damper's input
        departure = self._sink_departure(nav.t, sink, d.sink_filter_tau_s)
        if isinstance(output, HeadingCommand):
            self._reference = None
            return self.steer_heading(nav.t, z, nav.heading_rad, nav.yaw_rate_rps, output.heading_rad,
                                      mode=output.phase, sink_mps=sink, sink_departure=departure, d=d)
        if output is not None:
            ref = self._led_sample(output, nav.t, d.feedforward_lead_s)
            if output is not self._reference:
                self._switch_catch_up(nav.t, self._reference, output, d.feedforward_lead_s)
                self._reference = output
            c = self._catch_up
            if c is not None and ref is not None and c[0] <= nav.t < c[1]:
                ref = ref._replace(turn_rate_rps=ref.turn_rate_rps + c[2])
            return self.track(nav.t, x, y, z, nav.heading_rad, nav.yaw_rate_rps, ref, d,
                              sink_mps=sink, sink_departure=departure,
                              velocity_error=self._velocity_error(nav, output)
                              if self._terminal_time_to_go(z, sink, d) is not None else None)
        self._reference = None
        bearing = math.atan2(target_xy[1] - y, target_xy[0] - x) if finite(x, y) else nav.heading_rad
        return self.steer_heading(nav.t, z, nav.heading_rad, nav.yaw_rate_rps, bearing, mode="homing",
                                  sink_mps=sink, sink_departure=departure, d=d)

    @staticmethod
    def _terminal_time_to_go(z, sink_mps, d):
        """The time to go at the measured sink (s) when it is inside the terminal law's window, else None."""
        if not (d.terminal_time_s > 0.0 and finite(z, sink_mps) and sink_mps > 0.0):
            return None
        t_go = z / sink_mps
        return t_go if t_go < d.terminal_time_s else None

    @staticmethod
    def _velocity_error(nav, output):
        """Ground velocity minus the reference's at nav.t, (east, north) m/s: the terminal law's input
        (made inside its window only: the segment lookup is one more per sample)."""
        ve, vn = output.ground_velocity(nav.t)
        return float(nav.velocity_mps[0]) - ve, float(nav.velocity_mps[1]) - vn

    def _sink_departure(self, t, sink_mps, tau_s):
        """The measured sink rate's fractional departure from its low-pass (time constant tau_s:
        DerivedGains.sink_filter_tau_s), the sink damper's input. The canopy's pitch oscillation
        (pendulum and phugoid, ~10 turn lags long on the heavy canopy) swings the sink by +-10 % after
        a turn: the plans, made at a constant sink, then start metres above or below the path the
        previous one flew. Braking while the sink is fast opposes that swing. 0 on the first sample
        and on one without a finite, positive sink."""
        if not (finite(t, sink_mps) and sink_mps > 0.0):
            return 0.0
        if self._sink_low_pass is None:
            self._sink_low_pass = (t, sink_mps)
            return 0.0
        t0, mean = self._sink_low_pass
        mean += (1.0 - math.exp(-max(t - t0, 0.0) / tau_s)) * (sink_mps - mean)
        self._sink_low_pass = (t, mean)
        return (sink_mps - mean) / mean

    def _switch_catch_up(self, t, old, new, lead_s):
        """A new reference at t: the lead has already commanded the old one's turn rates up to t + lead_s,
        and the new one's turn over [t, t + lead_s] (a plan often turns hardest at its start) would never
        be commanded: the heading feedback alone would make it up, over its own time constant. The
        difference between the two turns is fed forward over the lead window instead (its integral is
        that heading exactly), so a lagged turn ends on the new reference's heading. Not from a homing
        or heading-hold output (old None): no turn of the old output is in the pipe to compare with."""
        self._catch_up = None
        if old is None or not (self.g.switch_catch_up and lead_s > 0.0 and finite(t)):
            return
        turn_new = new.sample(t + lead_s).heading_rad - new.sample(t).heading_rad
        turn_old = old.sample(t + lead_s).heading_rad - old.sample(t).heading_rad
        if finite(turn_new, turn_old):
            self._catch_up = (t, t + lead_s, (turn_new - turn_old) / lead_s)

    @staticmethod
    def _led_sample(output, t, lead_s):
        """The reference at t, its turn-rate feedforward taken lead_s later (the turn lag's delay
        made up; ControllerGains.feedforward_lead_lags)."""
        ref = output.sample(t)
        if not (lead_s > 0.0 and finite(t)) or ref is None:
            return ref
        return ref._replace(turn_rate_rps=output.sample(t + lead_s).turn_rate_rps)

    @staticmethod
    def _air_offset(x, y, z, sink_mps, wind, target_xy):
        """Where the target is in the air mass (ENU m): target - position - the drift the wind gives
        on the way down (integral of w(z) dz / sink). Flying it spends the least reach; in a
        strong wind the ground bearing turns with the vehicle's drift, and a turn towards it may
        never get there."""
        dx, dy = target_xy[0] - x, target_xy[1] - y
        if wind is not None and z > 0.0 and sink_mps > 0.1:
            zs = np.linspace(0.0, z, 21)
            w = np.asarray(wind(zs), dtype=float)
            drift = np.trapezoid(w, zs, axis=0) / sink_mps
            dx, dy = dx - drift[0], dy - drift[1]
        return float(dx), float(dy)

    def _identify(self, nav: NavState, wind=None, target_xy=(0.0, 0.0)):
        """One sample of the identification manoeuvre (guidance outputs wait until it is over)."""
        v, (x, y, z) = nav.velocity_mps, nav.position_m
        w = (0.0, 0.0) if wind is None or not finite(float(z)) else wind(z)
        bearing_error, distance = math.nan, math.nan
        if finite(float(x), float(y), float(z), nav.heading_rad):
            dx, dy = self._air_offset(x, y, z, -float(v[2]), wind, target_xy)
            bearing_error, distance = wrap_pi(math.atan2(dy, dx) - nav.heading_rad), math.hypot(dx, dy)
        da = self.identification.command(nav.t, nav.yaw_rate_rps, math.hypot(v[0] - w[0], v[1] - w[1]), -v[2],
                                         bearing_error, distance)
        if da is None:
            self.set_scales(self.identification.result)
            self.identified_new = True
            da = 0.0
        left, right = mix_brakes(self.g.ds_trim, da)
        self.last = BrakeCommand(left, right, right - left, 0.5 * (left + right), 0.0, "identification")
        return self.last

    def flare_fraction(self, z, sink_mps, d) -> float:
        """How far into the flare (0 = none, 1 = flare_brake) at height z (m) and measured sink rate (m/s).
        The flare line is the height the time to go at that sink is flare_lag_s; the brake ramps over
        flare_ramp_m below it. A flare slows the sink, which lowers the line: the brake eases, and the
        descent settles near height / flare_lag_s (the exponential flare of autoland laws), so the
        float no longer depends on the sink the flare starts at. Without a finite, positive sink, the
        line is the identified flare height."""
        line = d.flare_lag_s * sink_mps if finite(sink_mps) and sink_mps > 0.0 else d.flare_altitude_m
        if not d.flare_ramp_m > 0.0:            # flare_time_constants 0: no flare
            return 0.0
        return min(max((line - z) / d.flare_ramp_m, 0.0), 1.0)

    def track(self, t, x, y, z, heading, yaw_rate, ref, d=None, sink_mps=None, sink_departure=0.0,
              velocity_error=None):
        """ref: ReferenceSample (x, y, heading, turn-rate feedforward) at time t. Returns BrakeCommand.
        d: the gains the caller derived for this sample (derived once per sample); sink_mps: the
        measured sink rate (m/s, for the flare; None = the identified one); sink_departure: the sink
        damper's input (_sink_departure); velocity_error: ground velocity minus the reference's
        (east, north, m/s), for the terminal law (None = the tracking law to the flare)."""
        g, d = self.g, d or self.d
        if not finite(t, x, y, z, heading, yaw_rate) or ref is None or not finite(*ref):
            return self.hold("invalid_input")
        self.map.update(t, self.last.asym, yaw_rate, ref.turn_rate_rps)
        dt = 0.0 if self._t_prev is None else min(max(t - self._t_prev, 0.0), 1.0)
        self._t_prev = t
        x_ref, y_ref, h_ref, ff = ref
        along, cross = path_errors(x, y, x_ref, y_ref, h_ref)
        cross = min(max(cross, -d.cross_sat_m), d.cross_sat_m)
        f = self.flare_fraction(z, sink_mps, d)
        # C1: right of the path (cross < 0) -> turn left (positive rate); in the flare, with
        # flare_heading_hold, the reference's heading only
        cross_term = 0.0 if f > 0.0 and g.flare_heading_hold else d.k_cross * cross
        rate = ff + d.k_heading * wrap_pi(h_ref - heading) - cross_term
        t_go = self._terminal_time_to_go(z, sink_mps, d) \
            if f == 0.0 and velocity_error is not None and finite(*velocity_error) else None
        if t_go is not None:
            # C1': the zero-effort miss across the reference (left > 0) and its proportional navigation
            t_go = max(t_go, d.terminal_floor_s)
            zem = cross + (-math.sin(h_ref) * velocity_error[0] + math.cos(h_ref) * velocity_error[1]) * t_go
            rate = ff - g.terminal_nav_gain * zem / (d.speed_mps * t_go * t_go)
        # C2: ahead (along > 0) -> more symmetric brake; integral with clamping anti-windup
        sym_unsat = g.ds_trim + d.k_along * along + d.k_along_i * self.i_along + g.sink_damping * sink_departure
        sym = min(max(sym_unsat, 0.0), g.ds_max)
        if sym == sym_unsat or (sym_unsat > g.ds_max) != (along > 0):
            self.i_along += along * dt
        if f > 0.0:
            return self._finish(t, sym + (g.flare_brake - sym) * f, rate, "flare", d)
        return self._finish(t, sym, rate, "track", d)

    def steer_heading(self, t, z, heading, yaw_rate, heading_des, ff=0.0, mode="heading", sink_mps=None,
                      sink_departure=0.0, d=None):
        """Heading hold (baseline guidance, homing fallback); sink_mps, sink_departure and d as in track()."""
        g, d = self.g, d or self.d
        if not finite(t, z, heading, yaw_rate, heading_des, ff):
            return self.hold("invalid_input")
        self.map.update(t, self.last.asym, yaw_rate)
        rate = ff + d.k_heading * wrap_pi(heading_des - heading)
        f = self.flare_fraction(z, sink_mps, d)
        sym = min(max(g.ds_trim + g.sink_damping * sink_departure, 0.0), g.ds_max)
        sym += (g.flare_brake - sym) * f
        return self._finish(t, sym, rate, "flare" if f > 0.0 else mode, d)

    def hold(self, mode):
        """Bad input: keep the last finite command (never emit NaN)."""
        c = self.last
        self.last = BrakeCommand(c.left, c.right, c.asym, c.sym, c.turn_rate_cmd_rps, mode)
        return self.last
