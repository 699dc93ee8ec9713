"""The navigation solution every node consumes (what a GNSS/INS reports)."""
import math
from dataclasses import dataclass

import numpy as np


@dataclass
class NavState:
    """Navigation sample, ENU world frame, SI. heading: CCW from east (yaw); yaw_rate: d heading/dt."""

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
