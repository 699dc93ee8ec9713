"""What the G&C know of the vehicle: the scales identified in flight, from which every
vehicle-dependent setting is derived (issue 14: one set of defaults flies any parafoil).

Four quantities, all measured by the system itself after canopy opening:

- ``turn_gain_rps``: steady turn rate per unit asymmetric brake, i.e. the turn authority at full
  deflection (psi_dot ~ -k da + b: steady turn rate near proportional to deflection, Yakimenko
  2015 Ch. 5);
- ``turn_bias_rps``: the trim turn rate b (rigging asymmetry);
- ``turn_time_constant_s``: the mean lag of the turn rate's response to a brake step: the
  first-order time constant plus the dead time (actuator lag and rate limit, navigation
  latency), what any feedback on heading must respect;
- ``speed_mps``: the mean horizontal airspeed during the identification (ground velocity minus
  the known wind);
- ``sink_rate_mps``: the mean sink rate during the identification;
- ``identified_at_s``: when the manoeuvre ended (a stamp, not a property of the vehicle: the
  guidance lets the glide settle after it before its first plan).

Derived lengths are stated in minimum turn radii ``R = speed / turn_gain`` and derived times in
turn time constants or in ``1 / turn_gain`` (the time to turn one radian at full authority).
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import lfilter


@dataclass(frozen=True)
class VehicleScales:
    turn_gain_rps: float
    turn_bias_rps: float
    turn_time_constant_s: float
    speed_mps: float
    sink_rate_mps: float
    identified_at_s: float = math.nan   # when the manoeuvre ended (sim or ROS time s; NaN: not measured)

    def __post_init__(self):
        for name in ("turn_gain_rps", "turn_time_constant_s", "speed_mps", "sink_rate_mps"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"VehicleScales.{name} must be finite and > 0 (got {v!r})")
        if not math.isfinite(self.turn_bias_rps):
            raise ValueError(f"VehicleScales.turn_bias_rps must be finite (got {self.turn_bias_rps!r})")

    @property
    def turn_radius_m(self) -> float:
        """Minimum turn radius: the speed over the full-deflection turn rate (m)."""
        return self.speed_mps / self.turn_gain_rps

    def as_list(self) -> list:
        """The wire form (std_msgs/Float64MultiArray data), in field order."""
        return [float(self.turn_gain_rps), float(self.turn_bias_rps), float(self.turn_time_constant_s),
                float(self.speed_mps), float(self.sink_rate_mps), float(self.identified_at_s)]

    @classmethod
    def from_list(cls, data) -> "VehicleScales":
        if len(data) != 6:
            raise ValueError(f"vehicle scales: expected [turn_gain_rps, turn_bias_rps, turn_time_constant_s, "
                             f"speed_mps, sink_rate_mps, identified_at_s], got {list(data)}")
        return cls(*(float(v) for v in data))

    def describe(self) -> str:
        return (f"turn gain {self.turn_gain_rps:.3f} rad/s per unit brake, bias {self.turn_bias_rps:+.4f} rad/s, "
                f"turn lag {self.turn_time_constant_s:.2f} s, speed {self.speed_mps:.2f} m/s, "
                f"sink {self.sink_rate_mps:.2f} m/s, min turn radius {self.turn_radius_m:.1f} m")


TAU_GRID_S = np.geomspace(0.05, 20.0, 80)   # time constants tried by fit_turn_response (s)


def first_order(u, dt, tau):
    """y' = (u - y) / tau from y = 0, exact zero-order-hold discretization:
    y[n] = a y[n-1] + (1 - a) u[n-1], a = exp(-dt / tau)."""
    a = math.exp(-dt / tau)
    return lfilter([0.0, 1.0 - a], [1.0, -a], np.asarray(u, dtype=float))


MAX_DELAY_SAMPLES = 10                      # dead times tried by fit_turn_response: 0 .. this many samples


def fit_turn_response(t, da, yaw_rate):
    """(k, b, mean lag, rms residual) of psi_dot = first-order lag tau of (-k da + b), delayed
    by a dead time d, from samples of the applied asymmetric brake and the measured yaw rate on a
    uniform time grid; the mean lag is tau + d.

    Separable least squares: for each (d, tau) of a grid, (k, b, initial turn rate) enter linearly
    and are solved exactly; the pair with the least squared residual wins. The dead time matters:
    navigation latency alone (0.1 s) fitted as a pure first-order lag doubled a 0.23-s time
    constant. Turbulence makes the residual coloured but zero-mean, so an integral fit like this
    stays unbiased where differencing the yaw rate would amplify the noise."""
    t, da, r = (np.asarray(v, dtype=float) for v in (t, da, yaw_rate))
    if t.size < 10 or not (np.all(np.isfinite(t)) and np.all(np.isfinite(da)) and np.all(np.isfinite(r))):
        raise ValueError("fit_turn_response: needs at least 10 finite samples")
    dt = float(np.median(np.diff(t)))
    best = None
    # the trim and initial-rate columns do not depend on the dead time: made once per tau
    fixed = [(first_order(np.ones_like(da), dt, tau), np.exp(-(t - t[0]) / tau)) for tau in TAU_GRID_S]
    for d in range(min(MAX_DELAY_SAMPLES, t.size // 4) + 1):
        u = np.concatenate([np.zeros(d), da[:t.size - d]])
        for tau, (trim, start) in zip(TAU_GRID_S, fixed):
            phi = np.column_stack([first_order(-u, dt, tau), trim, start])
            theta, *_ = np.linalg.lstsq(phi, r, rcond=None)
            sse = float(np.sum((phi @ theta - r) ** 2))
            if best is None or sse < best[0]:
                best = (sse, float(theta[0]), float(theta[1]), float(tau) + d * dt)
    sse, k, b, lag = best
    return k, b, lag, math.sqrt(sse / t.size)
