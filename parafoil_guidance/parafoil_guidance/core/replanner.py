"""In-flight replanning around the SCP planner (ROS-free; used by the closed-loop runner and the
guidance node): period and deviation triggers, warm start, time of flight recomputed from the
measured sink rate and density at every replan, and safe behaviour on bad navigation input."""
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import NavState, landing_heading_rad
from parafoil_common.core.timebase import TIME_TOLERANCE_S

from .model import DescentModel
from .problem import GuidanceProblem, ProblemError, Weights
from .scp import Plan, ScpGuidance, ScpSettings
from .wind_estimator import WindEstimator, WindEstimatorSettings


@dataclass
class ReplanSettings:
    period_s: float = 2.0            # replan period
    deviation_m: float = 12.0        # replan when this far from the reference
    min_altitude_m: float = 5.0      # below this, keep tracking the last plan (~1.5 s to touchdown)
    max_turn_rate_rps: float = 0.25  # planning bound (the vehicle can do more: margin for feedback)
    nodes: int = 40
    # real-time iteration: a warm replan stops after this many SCP iterations (the best feasible
    # iterate is returned and the next replan, 2 s later, continues from it); 58 % of the in-flight
    # solve time went into the replans that ran to the 35-iteration cap
    warm_max_iterations: int = 12
    final_approach_s: float = 4.0    # straight-ish final leg (GuidanceProblem.final_approach_s)
    final_approach_turn_rate_rps: float = 0.1
    filter_tau_s: float = 3.0        # low-pass of the measured airspeed and sink rate
    target_x_m: float = 0.0
    target_y_m: float = 0.0
    target_heading_rad: float | None = None  # None: into the ground wind (or `fallback_heading_rad`)
    fallback_heading_rad: float = 0.0
    miss_weight: float = 100.0       # Weights.miss (per m)
    # Weights.heading (per unit of ||u_N/v_N - e_f||, ~per rad of final heading error); the paper's
    # 10 leaves the final heading to chance under gusts. With miss_weight 100/m, 1000 prices 10 deg
    # of touchdown heading like 1.7 m of miss: on 40 campaign seeds (100-139) the median heading
    # error went 22 -> 5 deg (weight 100 -> 1000) with the median miss unchanged (13.0 / 13.9 m)
    heading_weight: float = 1000.0
    # SCP weight of the integrated turn acceleration, plans starting from the turn being flown
    # (0: the paper's cost). Seeds 0-99, light turbulence: median / p95 miss 10.4 / 36.5 m at 0,
    # 11.4 / 32.0 (30), 11.8 / 31.5 (300), 11.1 / 30.8 m (3000): within noise, so off by default
    turn_accel_weight: float = 0.0
    # energy margin: plans use this fraction less than the time left (the plan's sink rate is
    # raised to match), so a headwind gust that costs distance is recoverable; the excess shrinks
    # with the time to go (m x T) and each replan removes it
    time_margin: float = 0.2
    # the margin is scaled by the estimated gust RMS: m * clip((rms - floor) / (reference - floor),
    # 0, 1). Gusts are what eat the margin, and a surplus is spent in S-turns near the ground that
    # cost cross-track accuracy. The floor is the RMS the estimator reports in still air
    # (navigation noise and the 4-DOF model's errors: 0.27-0.46 m/s median by altitude band on 20
    # calm flights; light turbulence 1.0-1.4 m/s). Campaign seeds 0-99: calm air (turbulence none,
    # navigation noise on) median / p95 miss 4.8 / 9.5 m with (0, 0.5) -> 1.2 / 4.0 m with
    # (0.4, 0.8); light turbulence 10.4 / 36.5 -> 10.3 / 37.9 m (unchanged: the margin stays full).
    # reference None = always the full margin
    margin_gust_reference_mps: float | None = 0.8
    margin_gust_floor_mps: float = 0.4
    # no margin on the last this-many seconds: a surplus still held when the plan can no longer
    # spend it (final approach, heading weight) lands long; on seeds 0-39 / 100-139 the median
    # miss went 14.9 / 13.9 m -> 9.5 / 11.3 m (p95 36.6 / 25.3 -> 34.5 / 23.0) with 8 s
    time_margin_floor_s: float = 8.0
    # plan with profile + in-flight gust estimate (decaying over the plan, wind_estimator.py) and
    # the filter's airspeed. The gust is a property of the air (earth-fixed axes in the plant) and
    # stays correlated for L_u / V ~ 15-40 s below 100 m: on 100 campaign seeds (100-199) it cut
    # the p95 miss from 46.6 to 31.0 m with the median unchanged (14.4 / 14.3 m).
    estimate_gust: bool = True
    # plan with profile + the estimator's slow bias (60 s average of the gust estimate), held
    # constant over altitude: corrects a forecast error (with estimate_gust, only the rest of the
    # gust decays)
    estimate_wind_bias: bool = False


class Replanner:
    def __init__(self, settings: ReplanSettings | None = None, scp_settings: ScpSettings | None = None,
                 wind_settings: WindEstimatorSettings | None = None):
        self.s = settings or ReplanSettings()
        self.wind_estimator = WindEstimator(wind_settings)
        self.planner = ScpGuidance(scp_settings)
        self.plan: Plan | None = None
        self.t_last = -math.inf
        self.airspeed = None
        self.sink = None
        self.t_filter = None
        self.history = []   # plans' diagnostics (iterations, solve time, status)
        self.last_error = ""

    @property
    def output(self) -> Plan | None:
        """What the controller tracks: the newest plan (None before the first)."""
        return self.plan

    def landing_heading(self, wind):
        if self.s.target_heading_rad is not None:
            return self.s.target_heading_rad
        return landing_heading_rad(wind, self.s.fallback_heading_rad)

    def set_target(self, x_m, y_m):
        """New target: replan at the next sample."""
        self.s.target_x_m, self.s.target_y_m = float(x_m), float(y_m)
        self.t_last = -math.inf

    def step(self, nav: NavState, wind) -> Plan | None:
        """Feed one navigation sample (the interface shared with the EM guidance)."""
        return self.update(nav.t, nav.position_m, nav.velocity_mps, nav.heading_rad, wind)

    def _filter(self, t, airspeed, sink):
        if self.t_filter is None:
            self.airspeed, self.sink = airspeed, sink
        else:
            a = 1.0 - math.exp(-max(t - self.t_filter, 0.0) / self.s.filter_tau_s)
            self.airspeed += a * (airspeed - self.airspeed)
            self.sink += a * (sink - self.sink)
        self.t_filter = t

    def planning_wind(self, wind, z):
        """Known profile + optional in-flight corrections (the wind the plan is made for)."""
        if not (self.s.estimate_gust or self.s.estimate_wind_bias):
            return wind
        return self.wind_estimator.planning_wind(wind, z, self.sink, gust=self.s.estimate_gust,
                                                 bias=self.s.estimate_wind_bias)

    def _planning_sink(self, z):
        m, t_floor = self.s.time_margin, self.s.time_margin_floor_s
        if self.s.margin_gust_reference_mps:
            lo = self.s.margin_gust_floor_mps
            m *= min(1.0, max(0.0, (self.wind_estimator.gust_rms_mps - lo) /
                                   max(self.s.margin_gust_reference_mps - lo, 1e-6)))
        if m <= 0.0:
            return self.sink
        t_rem = float(DescentModel(z, 1.0, self.sink).time_at_altitude_s(0.0))
        if t_rem <= t_floor:
            return self.sink
        # t(z) scales as 1 / sink_rate exactly (closed form), so this sets the planned time to go
        return self.sink * t_rem / (t_floor + (t_rem - t_floor) * (1.0 - m))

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
        self.wind_estimator.update(t, velocity[:2], float(heading), w, air if self.airspeed is None else self.airspeed)
        if self.s.estimate_gust:
            air = self.wind_estimator.airspeed_mps
        if air > 0.5 and sink > 0.1:
            self._filter(t, air, sink)
        if self.airspeed is None or z < self.s.min_altitude_m:
            return None
        due = t - self.t_last >= self.s.period_s - TIME_TOLERANCE_S
        if self.plan is not None and not due and not force:
            ref = self.plan.sample(t)
            xr, yr = ref.x_m, ref.y_m
            if math.hypot(x - xr, y - yr) < self.s.deviation_m:
                return None
        try:
            problem = GuidanceProblem(
                x_m=x, y_m=y, z_m=z, heading_rad=float(heading), target_x_m=self.s.target_x_m,
                target_y_m=self.s.target_y_m, target_heading_rad=self.landing_heading(wind),
                airspeed_mps=self.airspeed, sink_rate_mps=self._planning_sink(z),
                max_turn_rate_rps=self.s.max_turn_rate_rps,
                wind=self.planning_wind(wind, z),
                weights=Weights(miss=self.s.miss_weight, heading=self.s.heading_weight,
                                turn_accel=self.s.turn_accel_weight),
                turn_rate_rps=self.plan.sample(t).turn_rate_rps if self.plan is not None else None,
                nodes=self.s.nodes, t0_s=float(t), final_approach_s=self.s.final_approach_s,
                final_approach_turn_rate_rps=self.s.final_approach_turn_rate_rps)
        except ProblemError as e:
            self.last_error = f"problem rejected: {e}"
            return None
        plan = self.planner.solve(problem, warm_start=self.plan,
                                  max_iterations=self.s.warm_max_iterations if self.plan is not None else None)
        self.t_last = t
        self.history.append((t, plan.iterations, plan.solve_time_s, plan.status, plan.terminal_miss_m))
        if np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.turn_rate)):
            self.plan = plan
            return plan
        self.last_error = f"plan discarded (status {plan.status})"
        return None
