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
