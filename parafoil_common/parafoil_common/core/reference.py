"""The reference trajectory a guidance hands to the controller (a plan, or one received over ROS)."""
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


class ReferenceSample(NamedTuple):
    """The reference at one time: position (ENU m), heading (rad, unwrapped), turn-rate feedforward (rad/s)."""

    x_m: float
    y_m: float
    heading_rad: float
    turn_rate_rps: float


@dataclass
class ReferenceTrajectory:
    """Time-stamped reference; arrays over the N nodes. Heading is continuous (unwrapped);
    turn_rate (N - 1, or N with an unused last value) is piecewise constant on [t_k, t_k+1);
    airspeed (N) is for display."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    heading: np.ndarray
    turn_rate: np.ndarray
    airspeed: np.ndarray

    def sample(self, t_s) -> ReferenceSample:
        """Reference at time t (clamped to the trajectory)."""
        t = float(np.clip(t_s, self.t[0], self.t[-1]))
        k = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        return ReferenceSample(float(np.interp(t, self.t, self.x)), float(np.interp(t, self.t, self.y)),
                               float(np.interp(t, self.t, self.heading)), float(self.turn_rate[k]))


@dataclass
class HeadingCommand:
    """A heading to hold (energy-management guidance): made from the navigation sample at t."""

    t: float
    heading_rad: float
    phase: str = "heading"
