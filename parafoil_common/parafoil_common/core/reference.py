"""The reference trajectory a guidance hands to the controller (a plan, or one received over ROS)."""
import math
from bisect import bisect_right
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


def _lerp(t, t0, dt, y0, y1):
    """numpy.interp between two nodes, bit for bit: slope (y1 - y0) / dt, then slope (t - t0) + y0."""
    slope = (y1 - y0) / dt
    return slope * (t - t0) + y0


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
        """Reference at time t (clamped to the trajectory). numpy.interp's formula in Python floats:
        the controller samples at every step, and numpy's per-call overhead on scalars was ~12 %
        of a closed-loop run."""
        ts, xs, ys, hs, rs = self._lists()
        t = min(max(float(t_s), ts[0]), ts[-1])
        k = min(max(bisect_right(ts, t) - 1, 0), len(ts) - 2)
        if t >= ts[-1]:
            return ReferenceSample(xs[-1], ys[-1], hs[-1], rs[k])
        dt = ts[k + 1] - ts[k]
        return ReferenceSample(_lerp(t, ts[k], dt, xs[k], xs[k + 1]), _lerp(t, ts[k], dt, ys[k], ys[k + 1]),
                               _lerp(t, ts[k], dt, hs[k], hs[k + 1]), rs[k])

    def ground_velocity(self, t_s):
        """(east, north) ground velocity (m/s) at time t: the slope of the segment holding t (positions are
        linear between nodes), the first segment's before it, the last one's after the end; NaN without a
        segment of positive duration (one node, repeated stamps: a malformed message)."""
        ts, xs, ys = self._lists()[:3]
        k = min(max(bisect_right(ts, float(t_s)) - 1, 0), len(ts) - 2)
        dt = ts[k + 1] - ts[k] if k >= 0 else 0.0
        if not dt > 0.0:
            return math.nan, math.nan
        return (xs[k + 1] - xs[k]) / dt, (ys[k + 1] - ys[k]) / dt

    def _lists(self):
        """The node arrays as Python lists, made once: the controller samples at every step."""
        c = self.__dict__.get("_lists_cache")
        if c is None:
            c = self.__dict__["_lists_cache"] = (self.t.tolist(), self.x.tolist(), self.y.tolist(),
                                                 self.heading.tolist(), self.turn_rate.tolist())
        return c


@dataclass
class HeadingCommand:
    """A heading to hold (energy-management guidance): made from the navigation sample at t."""

    t: float
    heading_rad: float
    phase: str = "heading"
