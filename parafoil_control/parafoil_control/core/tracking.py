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

from parafoil_common.core import HeadingCommand, NavFilter, NavState, wrap_pi
from parafoil_common.core.settings import setting


def finite(*xs):
    return all(isinstance(x, (int, float)) and math.isfinite(x) for x in xs)


@dataclass
class ControllerGains:
    k_heading: float = setting(0.8, "turn-rate command per rad of heading error (1/s)", 0.0, 10.0, in_flight=True)
    k_cross: float = setting(0.015, "turn-rate command per m of cross-track error (rad/s/m)", 0.0, 1.0,
                             in_flight=True)
    cross_sat_m: float = setting(25.0, "cross-track error clip: larger errors are the replanner's job (m)",
                                 0.1, 1000.0, in_flight=True)
    max_turn_rate_rps: float = setting(0.45, "feedback turn-rate authority; the guidance plans with less (rad/s)",
                                       0.01, 3.0, in_flight=True)
    k_along: float = setting(0.02, "symmetric brake per m of along-track error, ahead -> brake (1/m)", 0.0, 1.0,
                             in_flight=True)
    k_along_i: float = setting(0.002, "along-track integral gain (1/m/s)", 0.0, 1.0, in_flight=True)
    ds_trim: float = setting(0.2, "nominal symmetric brake: authority both ways", 0.0, 1.0, in_flight=True)
    ds_max: float = setting(0.6, "max symmetric brake while tracking", 0.0, 1.0, in_flight=True)
    flare_altitude_m: float = setting(4.0, "flare: full symmetric brake below this height (m)", 0.0, 100.0,
                                      in_flight=True)
    flare_brake: float = setting(1.0, "flare symmetric brake", 0.0, 1.0, in_flight=True)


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


def path_errors(x, y, x_ref, y_ref, heading_ref):
    """(along, cross): along > 0 = ahead of the reference point, cross > 0 = left of the path."""
    dx, dy = x - x_ref, y - y_ref
    c, s = math.cos(heading_ref), math.sin(heading_ref)
    return dx * c + dy * s, -dx * s + dy * c


class TurnRateMap:
    """psi_dot = -k da + b; k (rad/s per unit brake) and the trim turn rate b identified online.

    Instrumental-variable RLS: in closed loop the feedback makes da correlated with the
    gust-driven yaw rate, and plain least squares then drives k towards zero (measured: k fell from
    0.3 to the 0.05 clamp under light turbulence, true 0.53, and the brakes went bang-bang).
    The instrument is the planned turn rate (the feedforward): it excites the turns but does not
    depend on the gusts, so E[instrument x residual] = 0 and the estimate is unbiased. Updates
    only while the plan asks for a turn; both signals are delayed by the roll/yaw response time.
    """

    def __init__(self, k_prior=0.3, forgetting=0.998, delay_s=0.6, k_min=0.1, k_max=3.0, min_excitation_rps=0.03):
        self.k = k_prior
        self.b = 0.0
        self._theta = [k_prior, 0.0]
        self._P = [[0.1, 0.0], [0.0, 0.001]]
        self.lam = forgetting
        self.delay_s = delay_s
        self.k_min, self.k_max = k_min, k_max
        self.min_excitation = min_excitation_rps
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
        th[1] = min(max(th[1], -0.1), 0.1)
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

    def __init__(self, gains: ControllerGains | None = None, turn_map: TurnRateMap | None = None):
        self.g = gains or ControllerGains()
        self.map = turn_map or TurnRateMap()
        self.nav_filter = NavFilter()     # dead reckoning through GNSS outages, outlier gate
        self.jam = JamDetector()
        self.jam_new = None               # the side that jammed on the last sample (None: no news)
        self.i_along = 0.0
        self.last = BrakeCommand(0.0, 0.0, 0.0, 0.0, 0.0, "init")
        self._t_prev = None

    def turn_authority(self):
        """(min, max) turn rate (rad/s, + left) the brakes can still give, by the identified map:
        the full range without a jam; after one, what the free brake reaches."""
        lo, hi = self.jam.asym_range()
        rates = (-self.map.k * lo + self.map.b, -self.map.k * hi + self.map.b)
        return min(rates), max(rates)

    def _finish(self, t, sym, turn_rate_cmd, mode):
        g = self.g
        turn_rate_cmd = min(max(turn_rate_cmd, -g.max_turn_rate_rps), g.max_turn_rate_rps)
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

    def follow(self, nav: NavState, output, target_xy=(0.0, 0.0), brakes=None):
        """Brake command for a guidance output: a reference trajectory is tracked, a HeadingCommand
        is held, None (no usable guidance) homes on the target. The sample goes through the
        navigation filter first: through a GNSS outage the controller flies on dead reckoning.
        brakes: the actuators' positions (left, right), when they are measured: a brake that
        stops following its command is detected as jammed and the other one steers alone."""
        nav = self.nav_filter.update(nav)
        self.jam_new = None if brakes is None else self.jam.update(nav.t, (self.last.left, self.last.right), brakes)
        x, y, z = nav.position_m
        if isinstance(output, HeadingCommand):
            return self.steer_heading(nav.t, z, nav.heading_rad, nav.yaw_rate_rps, output.heading_rad,
                                      mode=output.phase)
        if output is not None:
            return self.track(nav.t, x, y, z, nav.heading_rad, nav.yaw_rate_rps, output.sample(nav.t))
        bearing = math.atan2(target_xy[1] - y, target_xy[0] - x) if finite(x, y) else nav.heading_rad
        return self.steer_heading(nav.t, z, nav.heading_rad, nav.yaw_rate_rps, bearing, mode="homing")

    def track(self, t, x, y, z, heading, yaw_rate, ref):
        """ref: ReferenceSample (x, y, heading, turn-rate feedforward) at time t. Returns BrakeCommand."""
        g = self.g
        if not finite(t, x, y, z, heading, yaw_rate) or ref is None or not finite(*ref):
            return self.hold("invalid_input")
        self.map.update(t, self.last.asym, yaw_rate, ref.turn_rate_rps)
        dt = 0.0 if self._t_prev is None else min(max(t - self._t_prev, 0.0), 1.0)
        self._t_prev = t
        x_ref, y_ref, h_ref, ff = ref
        along, cross = path_errors(x, y, x_ref, y_ref, h_ref)
        cross = min(max(cross, -g.cross_sat_m), g.cross_sat_m)
        # C1: right of the path (cross < 0) -> turn left (positive rate)
        rate = ff + g.k_heading * wrap_pi(h_ref - heading) - g.k_cross * cross
        # C2: ahead (along > 0) -> more symmetric brake; integral with clamping anti-windup
        sym_unsat = g.ds_trim + g.k_along * along + g.k_along_i * self.i_along
        sym = min(max(sym_unsat, 0.0), g.ds_max)
        if sym == sym_unsat or (sym_unsat > g.ds_max) != (along > 0):
            self.i_along += along * dt
        if z < g.flare_altitude_m:
            return self._finish(t, g.flare_brake, rate, "flare")
        return self._finish(t, sym, rate, "track")

    def steer_heading(self, t, z, heading, yaw_rate, heading_des, ff=0.0, mode="heading"):
        """Heading hold (baseline guidance, homing fallback)."""
        g = self.g
        if not finite(t, z, heading, yaw_rate, heading_des, ff):
            return self.hold("invalid_input")
        self.map.update(t, self.last.asym, yaw_rate)
        rate = ff + g.k_heading * wrap_pi(heading_des - heading)
        sym = g.flare_brake if z < g.flare_altitude_m else g.ds_trim
        return self._finish(t, sym, rate, "flare" if z < g.flare_altitude_m else mode)

    def hold(self, mode):
        """Bad input: keep the last finite command (never emit NaN)."""
        c = self.last
        self.last = BrakeCommand(c.left, c.right, c.asym, c.sym, c.turn_rate_cmd_rps, mode)
        return self.last
