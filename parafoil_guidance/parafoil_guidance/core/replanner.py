"""In-flight replanning around the SCP planner (ROS-free; used by the closed-loop runner and the
guidance node): period and deviation triggers, warm start, time of flight recomputed from the
measured sink rate and density at every replan, and safe behaviour on bad navigation input."""
import math
from dataclasses import dataclass

import numpy as np

from .problem import GuidanceProblem, ProblemError
from .scp import Plan, ScpGuidance, ScpSettings


@dataclass
class ReplanSettings:
    period_s: float = 4.0            # replan period
    deviation_m: float = 12.0        # replan when this far from the reference
    min_altitude_m: float = 25.0     # below this, keep tracking the last plan (plans degenerate)
    max_turn_rate_rps: float = 0.25  # planning bound (the vehicle can do more: margin for feedback)
    nodes: int = 40
    filter_tau_s: float = 3.0        # low-pass of the measured airspeed and sink rate
    target_x_m: float = 0.0
    target_y_m: float = 0.0
    target_heading_rad: float | None = None  # None: into the ground wind (or `fallback_heading_rad`)
    fallback_heading_rad: float = 0.0


class Replanner:
    def __init__(self, settings: ReplanSettings | None = None, scp_settings: ScpSettings | None = None):
        self.s = settings or ReplanSettings()
        self.planner = ScpGuidance(scp_settings)
        self.plan: Plan | None = None
        self.t_last = -math.inf
        self.airspeed = None
        self.sink = None
        self.t_filter = None
        self.history = []   # plans' diagnostics (iterations, solve time, status)
        self.last_error = ""

    def target_heading(self, wind):
        if self.s.target_heading_rad is not None:
            return self.s.target_heading_rad
        w0 = wind(0.0)
        if math.hypot(w0[0], w0[1]) < 0.5:
            return self.s.fallback_heading_rad
        return math.atan2(-w0[1], -w0[0])

    def _filter(self, t, airspeed, sink):
        if self.t_filter is None:
            self.airspeed, self.sink = airspeed, sink
        else:
            a = 1.0 - math.exp(-max(t - self.t_filter, 0.0) / self.s.filter_tau_s)
            self.airspeed += a * (airspeed - self.airspeed)
            self.sink += a * (sink - self.sink)
        self.t_filter = t

    def update(self, t, position, velocity, heading, wind, force=False):
        """Feed one navigation sample; returns a new Plan when one was made, else None."""
        vals = [t, *position, *velocity, heading]
        if not all(math.isfinite(float(v)) for v in vals):
            self.last_error = "non-finite navigation sample ignored"
            return None
        x, y, z = (float(v) for v in position)
        w = wind(z)
        air = math.hypot(velocity[0] - w[0], velocity[1] - w[1])
        sink = -float(velocity[2])
        if air > 0.5 and sink > 0.1:
            self._filter(t, air, sink)
        if self.airspeed is None or z < self.s.min_altitude_m:
            return None
        due = t - self.t_last >= self.s.period_s
        if self.plan is not None and not due and not force:
            xr, yr, _, _ = self.plan.sample(t)
            if math.hypot(x - xr, y - yr) < self.s.deviation_m:
                return None
        try:
            problem = GuidanceProblem(
                x_m=x, y_m=y, z_m=z, heading_rad=float(heading), target_x_m=self.s.target_x_m,
                target_y_m=self.s.target_y_m, target_heading_rad=self.target_heading(wind),
                airspeed_mps=self.airspeed, sink_rate_mps=self.sink, max_turn_rate_rps=self.s.max_turn_rate_rps,
                wind=wind, nodes=self.s.nodes, t0_s=float(t))
        except ProblemError as e:
            self.last_error = f"problem rejected: {e}"
            return None
        plan = self.planner.solve(problem, warm_start=self.plan)
        self.t_last = t
        self.history.append((t, plan.iterations, plan.solve_time_s, plan.status, plan.terminal_miss_m))
        if np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.turn_rate)):
            self.plan = plan
            return plan
        self.last_error = f"plan discarded (status {plan.status})"
        return None
