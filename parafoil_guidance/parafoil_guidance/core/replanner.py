"""In-flight replanning around the SCP planner (ROS-free; used by the closed-loop runner and the
guidance node): period and deviation triggers, warm start, time of flight recomputed from the
measured sink rate and density at every replan, and safe behaviour on bad navigation input."""
import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import NavFilter, NavState, landing_heading_rad
from parafoil_common.core.settings import setting
from parafoil_common.core.timebase import TIME_TOLERANCE_S
from parafoil_common.core.vehicle_scales import VehicleScales

from .atmosphere import speed_scale
from .model import G_MPS2, DescentModel, shear_denominator
from .problem import DEFAULT_NODES, NODES_RANGE, GuidanceProblem, KeepOutZone, ProblemError, Weights
from .range_forecast import RangeForecastSpread
from .scp import Plan, ScpGuidance, ScpSettings
from .wind_estimator import WindEstimator, WindEstimatorSettings


@dataclass
class ReplanSettings:
    """In-flight replanning. The measured effect of each choice is in docs/history.md."""

    replan_period_turns: float = setting(1.0, "replan period, in 1 / k (the time to turn 1 rad at full deflection): "
                                              "replanning faster than the vehicle turns only re-chooses among plans "
                                              "of equal cost, and the flown path zig-zags between them",
                                         0.01, 100.0)
    replan_deviation_radii: float = setting(0.85, "replan when this far off the reference, in min turn radii "
                                                  "(airspeed / identified turn gain)", 0.01, 100.0)
    min_replan_time_constants: float = setting(4.2, "below this height, in turn time constants of descent at the "
                                                    "measured sink rate, keep tracking the last plan", 0.0, 1000.0)
    authority_fraction: float = setting(0.5, "plans turn at most this fraction of the identified turn gain (the "
                                             "rest is the controller's feedback room) in turbulence (estimated "
                                             "gust RMS at or above margin_gust_reference); after a brake jam, of "
                                             "the authority the controller reports left", 0.05, 1.0)
    authority_fraction_calm: float = setting(0.7, "the same in calm air (estimated gust RMS at or below "
                                                  "margin_gust_floor), linear in between: the feedback's room is "
                                                  "for the gusts", 0.05, 1.0)
    nodes: int = setting(DEFAULT_NODES, "SCP nodes N (the paper: no gain beyond 40; fewer plan as well "
                                        "open loop but land worse: docs/history.md)", *NODES_RANGE)
    warm_max_iterations: int = setting(12, "a warm replan stops after this many SCP iterations; the next replan "
                                           "continues from it (real-time iteration)", 1, 200)
    final_approach_turns: float = setting(2.0, "final approach: the last this-many 1 / k of a plan (the time to "
                                               "turn 1 rad at full deflection) fly at the lower turn-rate bound "
                                               "below, so plans line up into the wind", 0.0, 100.0)
    final_approach_turn_fraction: float = setting(0.2, "turn-rate bound on the final approach, fraction of the "
                                                       "identified turn gain", 0.001, 1.0)
    final_approach_release_radii: float | None = setting(0.2, "a plan that the final approach's bound leaves "
                                                              "missing the target by more than this many min "
                                                              "turn radii (V / k) is solved again with the "
                                                              "planning bound to the ground, and that plan is "
                                                              "flown if it misses by at least 1 m less; NaN = "
                                                              "always keep the bound", none_as_nan=True, low=0.0,
                                                        high=100.0)
    authority_fraction_recovery: float | None = setting(0.9, "a plan that still misses by more than "
                                                             "recovery_radii is solved again turning at up to this "
                                                             "fraction of the identified turn gain before its final "
                                                             "approach, and flown if it misses by at least 1 m less; "
                                                             "NaN = never", none_as_nan=True, low=0.0, high=1.0)
    recovery_radii: float = setting(0.1, "... the miss, in min turn radii (V / k), beyond which that is tried: a "
                                         "surplus the planning bound cannot loop away misses by up to a turn "
                                         "radius, a gust's surplus met late by a fraction of one; the second "
                                         "solve is kept only when it lands nearer (docs/history.md)", 0.0, 100.0)
    final_approach_replan_cap: bool = setting(False, "replans made inside the final approach keep its turn-rate "
                                                     "bound too (false: they steer with the full planning bound; "
                                                     "the plans before it made the vehicle line up)")
    sink_from_flight_mean: bool = setting(True, "the time to go from the flight's mean sink rate (density-"
                                                "normalized) plus the filtered sink's departure from it, decaying "
                                                "over the gust correlation time; false: the filtered sink alone")
    filter_time_constants: float = setting(7.5, "low-pass time constant of the measured airspeed and sink rate, "
                                                 "in turn time constants", 0.01, 1000.0)
    target_x_m: float = setting(0.0, "target east (m, map)", -1e5, 1e5, in_flight=True)
    target_y_m: float = setting(0.0, "target north (m, map)", -1e5, 1e5, in_flight=True)
    target_heading_rad: float | None = setting(None, "landing heading (ENU rad); NaN = into the surface wind",
                                               in_flight=True, none_as_nan=True)
    fallback_heading_rad: float = setting(0.0, "landing heading in calm air when target_heading_rad is NaN (rad)",
                                          -10.0, 10.0)
    miss_weight: float = setting(100.0, "SCP cost per m of terminal miss (Weights.miss)", 1e-3, 1e6, in_flight=True)
    heading_weight_radii: float = setting(0.75, "SCP cost of the final heading error: one radian of it weighs as "
                                                "much as this many min turn radii (airspeed / identified turn "
                                                "gain) of miss (Weights.heading = miss_weight x this x V / k)",
                                          0.0, 1e4, in_flight=True)
    turn_accel_weight: float = setting(0.0, "SCP weight of the integrated turn acceleration; > 0 starts plans "
                                            "from the turn being flown (0 = the paper's cost)", 0.0, 1e7)
    time_margin: float = setting(0.2, "energy margin: plans use this fraction less than the time left, so a "
                                      "headwind gust stays recoverable", 0.0, 0.6)
    margin_gust_reference: float | None = setting(0.12, "estimated gust RMS, fraction of the airspeed, at which the "
                                                        "full margin is kept; NaN = always the full margin",
                                                  none_as_nan=True, low=0.001, high=5.0)
    margin_gust_floor: float = setting(0.06, "estimated gust RMS, fraction of the airspeed, below which no margin "
                                             "is kept: what the estimator reports in still air", 0.0, 5.0)
    time_margin_floor_turns: float = setting(4.0, "no energy margin on the last this-many 1 / k of the descent, "
                                                  "where a surplus can no longer be spent", 0.0, 1000.0)
    reach_margin_sigmas: float = setting(1.0, "plans fly the measured airspeed less this many RMS of the range "
                                              "forecast's jumps between replans (core/range_forecast.py): a "
                                              "surplus seen once is spent, a deficit cannot be recovered; 0 = "
                                              "the measured airspeed", 0.0, 10.0)
    reach_margin_max: float = setting(0.1, "that reach margin is at most this fraction of the airspeed", 0.0, 0.5)
    reach_margin_below_floor: bool = setting(False, "keep the reach margin below the energy floor "
                                                    "(time_margin_floor_turns) too; false: it ends there, as the "
                                                    "time margin does, since no replan below can spend the "
                                                    "surplus it keeps and it would only land the vehicle long")
    estimate_gust: bool = setting(True, "plan with the in-flight gust estimate, decaying over the plan, and the "
                                        "filter's airspeed")
    keep_out_margin_radii: float = setting(0.2, "plans keep this far outside every keep-out zone, in min turn "
                                                "radii: the room for the tracking error of the flown path", 0.0, 10.0)
    estimate_wind_bias: bool = setting(False, "plan with the in-flight estimate of the forecast error (the "
                                              "estimator's slow average), held constant over altitude")
    shear_glide: bool = setting(True, "plan the final approach's glide in the known wind's gradient (a headwind "
                                      "that weakens towards the ground steepens it); false = the paper's sink")
    shear_glide_headings: bool = setting(True, "with shear_glide, a replan plans the glide above the final approach "
                                                "in the gradient too, at the heading the previous plan flies at "
                                                "each height (the new plan mostly flies it again); false = the "
                                                "still-air sink there")
    wind_lag_lengths: float = setting(0.5, "the known wind is flown lagged over this many lengths V^2 / (2 g) of "
                                           "descent (V the identified airspeed): the drag time constant "
                                           "T = V / (2 g sin gamma) of a point mass is what a canopy's ground "
                                           "velocity takes to follow a change of wind, and the 6-DOF plant loses "
                                           "0.4-0.55 T of ground per unit of wind step (tests/test_wind_lag.py); "
                                           "0 = the paper's instant response", 0.0, 10.0)


@dataclass(frozen=True)
class PlanRecord:
    """One plan made in flight, for diagnostics and campaign statistics."""

    t_s: float
    iterations: int
    solve_time_s: float
    status: str
    terminal_miss_m: float


def _flyable(plan: Plan) -> bool:
    """A plan the controller can track: finite positions and turn rates."""
    return bool(np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.turn_rate)))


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
        self._restart_sink_mean()
        self.t_filter = None
        self.history: list[PlanRecord] = []
        self.last_error = ""
        self.keep_out: tuple = ()          # KeepOutZone, ...: every plan keeps out of them
        self.nav_filter = NavFilter()      # GNSS outages and outliers: no plan from a sample that is not a fix
        self.turn_bounds = None            # (min, max) turn rate after a jam (set_turn_authority); None: symmetric
        self.scales: VehicleScales | None = None   # the identified vehicle (set_vehicle): no plan before it
        self.range_spread = RangeForecastSpread()
        self.reach_margin = 0.0            # the airspeed fraction the newest problem was planned without
        self.final_approach_released = False   # the newest plan flies its final approach at the planning bound
        self.authority_recovered = False       # the newest plan turns beyond the planning bound (_solve_recovered)
        self._lagged = (None, None)            # (known profile, that profile lagged by wind_lag_m)

    def set_vehicle(self, scales: VehicleScales):
        """The vehicle the control identified: every vehicle-relative setting is derived from it and
        the airspeed and sink rate measured here. The airspeed and sink filter restarts (the
        manoeuvre's turns raised the sink) and, right after the manoeuvre, the first plan waits
        one filter time constant of straight flight; a guidance started later plans at once."""
        self.scales = scales
        self.t_last = -math.inf
        self.t_filter, self.airspeed, self.sink = None, None, None
        self._restart_sink_mean()
        self.range_spread.reset()

    @property
    def wind_lag_m(self) -> float:
        """The wind lag's length of descent (m): wind_lag_lengths speed-response lengths V^2 / (2 g), V the
        identified airspeed (the drag time constant V / (2 g sin gamma) times the sink V sin gamma)."""
        return self.s.wind_lag_lengths * self.scales.speed_mps ** 2 / (2.0 * G_MPS2)

    def flown_wind(self, wind):
        """The known profile as the canopy flies it: lagged over wind_lag_m of descent (one profile per
        known profile: computed once from far above, it holds for the whole descent). Before the
        vehicle is identified, the profile itself."""
        if self.scales is None or not self.wind_lag_m > 0.0:
            return wind
        if self._lagged[0] is not wind:
            self._lagged = (wind, wind.lagged_in_descent(self.wind_lag_m, float(wind.altitude_m[-1])))
        return self._lagged[1]

    @property
    def max_turn_rate_rps(self):
        """Planning turn-rate bound (rad/s): authority_fraction_calm of the identified turn gain in calm
        air, authority_fraction in turbulence (gust_scale)."""
        f0, f1 = self.s.authority_fraction_calm, self.s.authority_fraction
        return (f0 + (f1 - f0) * self.gust_scale()) * self.scales.turn_gain_rps

    def _airspeed_now(self):
        """The filtered airspeed, or the identified one before the filter starts (m/s)."""
        return self.airspeed if self.airspeed is not None else self.scales.speed_mps

    def gust_scale(self) -> float:
        """How turbulent the air is, 0 (calm) to 1: the estimated gust RMS between margin_gust_floor and
        margin_gust_reference, both fractions of the airspeed (1 when the reference is None)."""
        if self.s.margin_gust_reference is None:
            return 1.0
        air = self._airspeed_now()
        lo, ref = self.s.margin_gust_floor * air, self.s.margin_gust_reference * air
        return min(1.0, max(0.0, (self.wind_estimator.gust_rms_mps - lo) / max(ref - lo, 1e-6)))

    def derived(self) -> dict:
        """The settings flown, in SI units, from the identified vehicle and the filtered airspeed."""
        k, tau = self.scales.turn_gain_rps, self.scales.turn_time_constant_s
        air = self._airspeed_now()
        sink = self.sink if self.sink is not None else self.scales.sink_rate_mps
        return {"max_turn_rate_rps": self.max_turn_rate_rps,
                "replan_period_s": self.s.replan_period_turns / k,
                "replan_deviation_m": self.s.replan_deviation_radii * air / k,
                "min_replan_altitude_m": self.s.min_replan_time_constants * tau * sink,
                "final_approach_s": self.s.final_approach_turns / k,
                "final_approach_turn_rate_rps": self.s.final_approach_turn_fraction * k,
                "final_approach_release_m": None if self.s.final_approach_release_radii is None
                else self.s.final_approach_release_radii * air / k,
                "recovery_turn_rate_rps": None if self.s.authority_fraction_recovery is None
                else self.s.authority_fraction_recovery * k,
                "recovery_m": self.s.recovery_radii * air / k,
                "filter_tau_s": self.s.filter_time_constants * tau,
                "margin_gust_reference_mps": None if self.s.margin_gust_reference is None
                else self.s.margin_gust_reference * air,
                "margin_gust_floor_mps": self.s.margin_gust_floor * air,
                "time_margin_floor_s": self.s.time_margin_floor_turns / k,
                "keep_out_margin_m": self.s.keep_out_margin_radii * air / k,
                "heading_weight": self.s.miss_weight * self.s.heading_weight_radii * air / k,
                "wind_lag_m": self.wind_lag_m}

    def describe_derived(self) -> str:
        return ", ".join(f"{n} {v:.4g}" if v is not None else f"{n} none" for n, v in self.derived().items())

    def set_turn_authority(self, min_rps, max_rps):
        """The turn rates the brakes can still give (rad/s, + left; after a jam, from the controller):
        plans keep authority_fraction of each side, within max_turn_rate_rps, and replan now. A
        side with no authority left keeps a sliver (0.002 rad/s): the plan can fly straight. The
        energy margin goes: it is spent by symmetric braking, which a jammed brake no longer allows."""
        f, cap, sliver = self.s.authority_fraction, self.max_turn_rate_rps, 0.002
        self._restart_sink_mean()    # the jammed brake sets a new glide: its own mean
        self.turn_bounds = (max(-cap, min(f * min_rps, -sliver)), min(cap, max(f * max_rps, sliver)))
        self.t_last = -math.inf

    def set_keep_out(self, zones):
        """New keep-out zones (a tuple of KeepOutZone): replan at the next sample."""
        self.keep_out = tuple(zones)
        self.t_last = -math.inf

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
        """Feed one navigation sample (the interface shared with the EM guidance). Through a GNSS
        outage, and on an outlier, there is no replanning (the controller flies the last plan on
        dead reckoning); the first fix after an outage replans at once."""
        self.nav_filter.update(nav)
        mode = self.nav_filter.mode
        if mode in ("dead_reckoning", "outlier_rejected"):
            self.last_error = f"no replanning: {mode.replace('_', ' ')}"
            return None
        return self.update(nav.t, nav.position_m, nav.velocity_mps, nav.heading_rad, wind,
                           force=self.nav_filter.fix_returned, yaw_rate_rps=nav.yaw_rate_rps)

    def _filter(self, t, airspeed, sink, z):
        """Low-pass of the measured airspeed and sink rate, at the identified vehicle's lag (it
        starts when the identification ends: set_vehicle)."""
        if self.t_filter is None:
            self.airspeed, self.sink = airspeed, sink
        else:
            a = 1.0 - math.exp(-max(t - self.t_filter, 0.0) / (self.s.filter_time_constants *
                                                             self.scales.turn_time_constant_s))
            self.airspeed += a * (airspeed - self.airspeed)
            self.sink += a * (sink - self.sink)
        self.t_filter = t
        self._sink_sum += sink / float(speed_scale(0.0, z))     # the sink at sea-level density
        self._sink_n += 1

    def _restart_sink_mean(self):
        """The flight's mean sink (_forecast_sink) starts again from the next sample."""
        self._sink_sum, self._sink_n = 0.0, 0   # sum of sea-level sinks (m/s), samples

    def _forecast_sink(self, z):
        """The sink rate the rest of the descent will fly on average (m/s, at altitude z). The
        filtered sink follows the gusts' effect on the glide for a filter time constant, and a
        plan made with it flies that departure all the way down: the time to go then jumps from
        one replan to the next, and a surplus seen once is spent while the deficit seen next
        cannot be recovered. The departure from the flight's mean (density-normalized, since the
        identification or a jam) is a gust's; its expected average over the time to go T decays
        as (tau / T) (1 - exp(-T / tau)), tau the gust correlation time the wind estimator uses."""
        if not self.s.sink_from_flight_mean or self._sink_n == 0:
            return self.sink
        mean = self._sink_sum / self._sink_n * float(speed_scale(0.0, z))
        t_go = float(DescentModel(z, 1.0, mean).time_at_altitude_s(0.0))
        if not t_go > 0.0:
            return self.sink
        tau = self.wind_estimator.gust_tau_s
        return mean + (self.sink - mean) * tau / t_go * (1.0 - math.exp(-t_go / tau))

    def planning_wind(self, wind, z):
        """Known profile + optional in-flight corrections (the wind the plan is made for)."""
        if not (self.s.estimate_gust or self.s.estimate_wind_bias):
            return wind
        return self.wind_estimator.planning_wind(wind, z, self.sink, gust=self.s.estimate_gust,
                                                 bias=self.s.estimate_wind_bias)

    def _time_to_go_s(self, z):
        """Time to touchdown at the forecast sink rate (_forecast_sink) (s)."""
        return float(DescentModel(z, 1.0, self._forecast_sink(z)).time_at_altitude_s(0.0))

    def _planning_sink(self, z, d, t_rem=None):
        """t_rem: the time to go at the forecast sink (s), when the caller has it."""
        m, t_floor = self.s.time_margin, d["time_margin_floor_s"]
        if self.turn_bounds is not None:
            m = 0.0   # after a jam the symmetric brake cannot burn a surplus: plan with the time there is
        m *= self.gust_scale()
        sink = self._forecast_sink(z)
        if m <= 0.0:
            return sink
        if t_rem is None:
            t_rem = self._time_to_go_s(z)
        if t_rem <= t_floor:
            return sink
        # t(z) scales as 1 / sink_rate exactly (closed form), so this sets the planned time to go
        return sink * t_rem / (t_floor + (t_rem - t_floor) * (1.0 - m))

    def _solve(self, problem):
        return self.planner.solve(problem, warm_start=self.plan,
                                  max_iterations=self.s.warm_max_iterations if self.plan is not None else None)

    def _solve_released(self, problem, plan, max_rate, release_m):
        """The final approach's bound lines plans up into the wind early; with little turn authority
        (a heavy canopy) it also leaves too little time to burn a surplus before it, and a target that
        the planning bound still reaches is missed long (docs/history.md). Such a plan (missing by
        more than release_m) is solved again with the planning bound to the ground, and that plan
        is flown when it misses by at least the planner's reach_m (1 m) less. Both solves count in the
        plan's effort."""
        self.final_approach_released = False
        if (release_m is None or problem.final_approach_s <= 0.0
                or problem.final_approach_turn_rate_rps >= max_rate or not plan.terminal_miss_m > release_m):
            return plan
        plan, self.final_approach_released = self._solve_again(problem, plan, final_approach_turn_rate_rps=max_rate)
        return plan

    def _solve_recovered(self, problem, plan, rate, recovery_m):
        """A plan that still misses at the planning bound may be one the bound itself makes: the
        authority_fraction of k it keeps for the feedback can leave a canopy with a surplus no room
        to burn it (a loop at the bound is 2 pi V / (f k) of path; a 200-kg canopy released near the
        target at low height, docs/history.md). Such a plan, missing by more than recovery_m
        (recovery_radii turn radii: a loop that does not fit leaves up to one), is solved again turning at up to rate
        (derived(): authority_fraction_recovery of k) before its final approach (whose bound keeps
        the landing heading), and that plan is flown when it misses by at least the planner's reach_m
        less: the feedback's room is traded for a target the canopy can still reach. Not after a jam
        (the bounds are what the brakes have)."""
        self.authority_recovered = False
        if rate is None or self.turn_bounds is not None or not plan.terminal_miss_m > recovery_m \
                or rate <= problem.max_turn_rate_rps:
            return plan
        plan, self.authority_recovered = self._solve_again(problem, plan, max_turn_rate_rps=rate)
        return plan

    def _solve_again(self, problem, plan, **changes):
        """(the plan to fly, whether it is the new one): the problem solved again with the changes;
        the new plan is kept when it misses by at least the planner's reach_m (1 m) less. Both solves
        count in the plan's effort. Not solved when the plan already ends within reach_m of the
        reachable-set bound: no plan of these changes (turn rates only: the same air path and drift)
        can end nearer than that bound, so none would be kept."""
        if not plan.terminal_miss_m >= plan.reachable_miss_lower_bound_m + self.planner.settings.reach_m:
            return plan, False
        other = self._solve(dataclasses.replace(problem, **changes))
        better = other.terminal_miss_m < plan.terminal_miss_m - self.planner.settings.reach_m and _flyable(other)
        kept, spent = (other, plan) if better else (plan, other)
        kept.iterations += spent.iterations
        kept.solve_time_s += spent.solve_time_s
        kept.iteration_times_s = list(plan.iteration_times_s) + list(other.iteration_times_s)
        return kept, bool(better)

    def update(self, t, position, velocity, heading, wind, force=False, yaw_rate_rps=None):
        """Feed one navigation sample; returns a new Plan when one was made, else None. yaw_rate_rps:
        the measured yaw rate (the gust estimator's crab term, once the turn gain is identified)."""
        vals = [t, *position, *velocity, heading]
        if not all(math.isfinite(float(v)) for v in vals):
            self.last_error = "non-finite navigation sample ignored"
            return None
        x, y, z = (float(v) for v in position)
        known, wind = wind, self.flown_wind(wind)   # the airspeed, the gust estimate and the plans: the flown wind
        w = wind(z)
        va = (velocity[0] - w[0], velocity[1] - w[1])      # horizontal air velocity (known wind)
        air = math.hypot(*va)
        # the still-air sink: what this sample would sink without the wind gradient it flies in
        # (the plans add the gradient's effect where they know the heading: core/model.py)
        sink = -float(velocity[2])
        if self.s.shear_glide:
            sink *= float(shear_denominator(np.array(va), wind, z))
        turn_fraction = None
        if self.scales is not None and yaw_rate_rps is not None:
            turn_fraction = float(yaw_rate_rps) / self.scales.turn_gain_rps
        self.wind_estimator.update(t, velocity[:2], float(heading), w, air if self.airspeed is None else self.airspeed,
                                   z_m=z, turn_fraction=turn_fraction)
        if self.s.estimate_gust:
            air = self.wind_estimator.airspeed_mps
        if air > 0.5 and sink > 0.1 and self.scales is not None:
            self._filter(t, air, sink, z)
        if self.scales is None:
            self.last_error = "waiting for the vehicle identification"
            return None
        d = self.derived()
        settled_at = self.scales.identified_at_s + d["filter_tau_s"]
        if self.plan is None and t < settled_at - TIME_TOLERANCE_S:      # False for a NaN stamp
            self.last_error = "measuring the glide after the identification"
            return None
        if self.airspeed is None or z < d["min_replan_altitude_m"]:
            return None
        due = t - self.t_last >= d["replan_period_s"] - TIME_TOLERANCE_S
        if self.plan is not None and not due and not force:
            ref = self.plan.sample(t)
            xr, yr = ref.x_m, ref.y_m
            if math.hypot(x - xr, y - yr) < d["replan_deviation_m"]:
                return None
        max_rate = d["max_turn_rate_rps"] if self.turn_bounds is None else self.turn_bounds[1]
        fa_rate = min(d["final_approach_turn_rate_rps"], max_rate)
        t_go = self._time_to_go_s(z)
        if not self.s.final_approach_replan_cap and t_go <= d["final_approach_s"]:
            # inside the final approach the bound would cap every remaining step: a vehicle a gust or
            # the tracking lag left misaligned could no longer reach the target (docs/history.md)
            fa_rate = max_rate
        self.range_spread.update(t, z, self.airspeed, t_go, 0.5 * d["replan_period_s"])
        self.reach_margin = min(self.s.reach_margin_sigmas * self.range_spread.rms, self.s.reach_margin_max)
        if not self.s.reach_margin_below_floor and t_go <= d["time_margin_floor_s"]:
            self.reach_margin = 0.0
        try:
            problem = GuidanceProblem(
                x_m=x, y_m=y, z_m=z, heading_rad=float(heading), target_x_m=self.s.target_x_m,
                target_y_m=self.s.target_y_m, target_heading_rad=self.landing_heading(known),
                airspeed_mps=self.airspeed * (1.0 - self.reach_margin), sink_rate_mps=self._planning_sink(z, d, t_go),
                max_turn_rate_rps=max_rate,
                min_turn_rate_rps=None if self.turn_bounds is None else self.turn_bounds[0],
                wind=self.planning_wind(wind, z),
                weights=Weights(miss=self.s.miss_weight, heading=d["heading_weight"],
                                turn_accel=self.s.turn_accel_weight),
                turn_rate_rps=self.plan.sample(t).turn_rate_rps if self.plan is not None else None,
                nodes=self.s.nodes, t0_s=float(t), final_approach_s=d["final_approach_s"],
                final_approach_turn_rate_rps=fa_rate,
                shear_glide=self.s.shear_glide,
                glide_headings=(self.plan.z, self.plan.heading) if self.s.shear_glide_headings
                and self.plan is not None else None,
                keep_out=tuple(KeepOutZone(ko.x_m, ko.y_m, ko.radius_m + d["keep_out_margin_m"])
                               for ko in self.keep_out))
        except ProblemError as e:
            self.last_error = f"problem rejected: {e}"
            return None
        plan = self._solve_released(problem, self._solve(problem), max_rate, d["final_approach_release_m"])
        plan = self._solve_recovered(problem, plan, d["recovery_turn_rate_rps"], d["recovery_m"])
        self.t_last = t
        self.history.append(PlanRecord(t, plan.iterations, plan.solve_time_s, plan.status, plan.terminal_miss_m))
        if _flyable(plan):
            self.plan = plan
            return plan
        self.last_error = f"plan discarded (status {plan.status})"
        return None
