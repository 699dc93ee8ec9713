"""The navigation solution every node consumes (what a GNSS/INS reports)."""
import math
from dataclasses import dataclass

import numpy as np


@dataclass
class NavState:
    """Navigation sample, ENU world frame, SI. heading: CCW from east (yaw); yaw_rate: the body z rate
    (the gyro's; nav_msgs/Odometry's twist is in base_link, REP-105), which is d heading/dt in level
    flight and d heading/dt x cos(roll) cos(pitch) in a steady banked turn."""

    t: float
    position_m: np.ndarray
    velocity_mps: np.ndarray
    heading_rad: float
    yaw_rate_rps: float
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    valid: bool = True

    def is_finite(self):
        """True when time, position, velocity and heading are all finite (a usable sample)."""
        vals = (self.t, *self.position_m, *self.velocity_mps, self.heading_rad)
        return all(math.isfinite(float(v)) for v in vals)


class StampGate:
    """Accepts navigation samples in time order. Refuses a sample older than the last one accepted
    (a replayed message, a clock jump back) or stamped more than future_tolerance_s ahead of the
    receiver's clock (a jump forward), so no node acts on it. A repeated stamp is accepted: a
    navigation latency can hand out the same sample twice."""

    def __init__(self, future_tolerance_s=1.0, past_tolerance_s=1e-6):
        self.future_tolerance_s, self.past_tolerance_s = future_tolerance_s, past_tolerance_s
        self.last_t = -math.inf
        self.rejected = 0
        self.reason = ""

    def accept(self, t, now_s=None) -> bool:
        if not math.isfinite(t):
            self.reason = f"stamp {t} is not finite"
        elif t < self.last_t - self.past_tolerance_s:
            self.reason = f"stamp {t:.3f} s is older than the last sample's {self.last_t:.3f} s"
        elif now_s is not None and t > now_s + self.future_tolerance_s:
            self.reason = f"stamp {t:.3f} s is ahead of the clock ({now_s:.3f} s)"
        else:
            self.last_t = max(self.last_t, t)
            return True
        self.rejected += 1
        return False


# Innovation gates of the fix, relative to the navigation sensor and the 0.1-s prediction, not to a
# vehicle: a GNSS fix is good to ~0.3 m (1 sigma) and a sample predicted from the last one with its
# velocity is off by well under a metre at parafoil accelerations, so 5 m is > 10 sigma of a good
# fix and below the smallest multipath jump the fault model draws (10 m); the heading (AHRS,
# ~1 deg) predicted with the gyro's yaw rate is gated at 8 deg (outliers: 10-40 deg).
POSITION_GATE_M = 5.0
HEADING_GATE_RAD = math.radians(8.0)
MAX_CONSECUTIVE_REJECTS = 5        # then the fix is believed: it is the prediction that drifted
VELOCITY_FORGETTING = 0.99         # per sample: the air-velocity fit remembers ~10 s at 10 Hz
P0_TRACE = 12.0                    # (m/s)^2: the fit's prior covariance, and its cap


class NavFilter:
    """What the guidance and the controller fly on when the fix is missing or wrong (issue 16).

    * GNSS outage (position and velocity NaN, heading and yaw rate still there): dead reckoning on
      the heading, an airspeed and wind fitted to the last fixes, and the last sink rate.
    * Outliers: the fix is compared with its prediction from the last sample (innovation gate);
      a rejected position or heading is replaced by the prediction and counted.
    * ``mode`` says which of gnss / dead_reckoning / outlier_rejected the last sample was;
      ``fix_returned`` is True on the first fix after dead reckoning (a replan is due).

    The air velocity fit: v_ground = V_air [cos psi, sin psi] + w, three unknowns (V_air, w_e,
    w_n) by recursive least squares with forgetting. Turns make them observable; on a straight
    leg only their sum along the heading is, which is all a straight leg's dead reckoning needs.
    """

    def __init__(self):
        self.mode = "init"
        self.outliers = 0
        self.dead_reckoned = 0
        self.fix_returned = False
        self._last = None          # the last sample handed out (measured or predicted)
        self._rejects = 0
        self._theta = None         # [V_air, w_e, w_n]
        self._P = None
        self._sink = 0.0

    def _fit(self, vel, psi):
        if self._theta is None:
            self._theta = np.array([math.hypot(vel[0], vel[1]), 0.0, 0.0])
            self._P = np.diag([P0_TRACE / 3.0] * 3)
        c, s = math.cos(psi), math.sin(psi)
        for phi, y in ((np.array([c, 1.0, 0.0]), vel[0]), (np.array([s, 0.0, 1.0]), vel[1])):
            Pphi = self._P @ phi
            k = Pphi / (VELOCITY_FORGETTING + phi @ Pphi)
            self._theta = self._theta + k * (y - phi @ self._theta)
            self._P = (self._P - k[:, None] * Pphi[None, :]) / VELOCITY_FORGETTING   # (np.outer's product)
        # no covariance wind-up: on a long straight leg forgetting inflates P along the direction
        # the data do not excite, and the next small heading change then throws the split of
        # V_air and w far off; P is kept within its initial size
        tr = float(np.trace(self._P))
        if tr > P0_TRACE:
            self._P *= P0_TRACE / tr
        self._sink = -float(vel[2])

    @property
    def last(self) -> NavState | None:
        """The last sample handed out (measured, or predicted through an outage or an outlier)."""
        return self._last

    def _predict(self, t, heading):
        """The last sample carried forward to t on the given heading."""
        last = self._last
        dt = max(t - last.t, 0.0)
        va, we, wn = self._theta
        vel = np.array([va * math.cos(heading) + we, va * math.sin(heading) + wn, -self._sink])
        pos = last.position_m + 0.5 * (last.velocity_mps + vel) * dt
        return pos, vel

    def update(self, nav: NavState) -> NavState:
        """The sample to fly on (the measured one, or a prediction), never NaN once a fix was had."""
        self.fix_returned = False
        heading_ok = math.isfinite(nav.heading_rad) and math.isfinite(nav.yaw_rate_rps)
        fix_ok = bool(np.all(np.isfinite(nav.position_m)) and np.all(np.isfinite(nav.velocity_mps)))
        if self._last is None or not math.isfinite(nav.t):
            if fix_ok and heading_ok and math.isfinite(nav.t):
                self._accept(nav)
            return nav
        heading = nav.heading_rad
        predicted_heading = self._last.heading_rad + self._last.yaw_rate_rps * max(nav.t - self._last.t, 0.0)
        if not heading_ok:
            heading = predicted_heading
        if not fix_ok:                                   # GNSS outage: dead reckoning
            pos, vel = self._predict(nav.t, heading)
            self.mode = "dead_reckoning"
            self.dead_reckoned += 1
            return self._hand_out(nav, pos, vel, heading)
        if self.mode == "dead_reckoning":                # the fix is back: believe it, replan
            self.fix_returned = True
            self._rejects = 0
            return self._accept(nav)
        bad_head = abs(math.remainder(heading - predicted_heading, 2.0 * math.pi)) > HEADING_GATE_RAD
        # the gate's prediction: the last sample carried on with its own velocity (0.1 s)
        dt = max(nav.t - self._last.t, 0.0)
        pos_pred = self._last.position_m + self._last.velocity_mps * dt
        vel_pred = self._last.velocity_mps
        bad_pos = math.hypot(*(nav.position_m[:2] - pos_pred[:2])) > POSITION_GATE_M
        if (bad_pos or bad_head) and self._rejects < MAX_CONSECUTIVE_REJECTS:
            self._rejects += 1
            self.outliers += 1
            self.mode = "outlier_rejected"
            if bad_head:
                heading = predicted_heading
            pos, vel = (pos_pred, vel_pred) if bad_pos else (nav.position_m, nav.velocity_mps)
            return self._hand_out(nav, pos, vel, heading)
        self._rejects = 0
        return self._accept(nav)

    def _accept(self, nav):
        self.mode = "gnss"
        self._fit(nav.velocity_mps, nav.heading_rad)
        self._last = nav
        return nav

    def _hand_out(self, nav, pos, vel, heading):
        out = NavState(nav.t, np.asarray(pos, dtype=float), np.asarray(vel, dtype=float), float(heading),
                       nav.yaw_rate_rps if math.isfinite(nav.yaw_rate_rps) else self._last.yaw_rate_rps,
                       nav.roll_rad, nav.pitch_rad)
        self._last = out
        return out


class SharedNavFilter(NavFilter):
    """One NavFilter for the guidance and the controller of one process (the closed loop). In ROS
    each node runs its own on the same odometry, and two filters fed the same samples are the same
    filter: a sample handed in again is answered from its first update, so each consumer sees
    exactly what its own filter would, at the cost of one."""

    def __init__(self):
        super().__init__()
        self._seen = None          # the last sample updated on (held: identity is the test)
        self._answer = None

    def update(self, nav: NavState) -> NavState:
        if nav is self._seen:
            return self._answer
        self._seen, self._answer = nav, super().update(nav)
        return self._answer
