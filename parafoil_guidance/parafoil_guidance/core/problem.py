"""The guidance problem: current state, target, vehicle speeds, known wind, discretization.

JSON layout (the `plan` command's --problem file), ENU metres, radians, heading CCW from east:
{"initial": {"x","y","z","heading"}, "target": {"x","y","heading"}, "airspeed_mps", "sink_rate_mps",
 "max_turn_rate_rps", "wind": {"altitude_m", "east_mps", "north_mps"}, "nodes" (35),
 "final_altitude_m" (0), optional "weights": {"miss","heading","eps_h","turn_accel","keep_out"}, "eps_h",
 "eps_u", "keep_out": [{"x", "y", "radius_m"}, ...] (circular keep-out zones, ENU m)}.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from parafoil_common.core import WindProfile

# turn-rate bound on the final approach (rad/s), when final_approach_s > 0; ReplanSettings uses it too
FINAL_APPROACH_TURN_RATE_RPS = 0.1


# Sanity bounds of a problem (physical plausibility and solver size, not tuning): a value outside
# them is an input error, not a plan. Nodes: the replanner's parameter range.
NODES_RANGE = (3, 200)
# Default node count N. With the exact discretization every plan is flown as planned at any N;
# N only limits how finely the heading can change. The paper found no gain beyond 40 nodes. Open
# loop fewer nodes already plan as well (benchmarks/node_count.py), but the closed loop lands
# measurably worse with 30 (why is not known: not the warm replans' iteration cap); 35 land as 40
# do and stay within the speed targets of bench_scp.py (the campaigns: docs/history.md).
DEFAULT_NODES = 35
MAX_AIRSPEED_MPS = 100.0
MAX_SINK_RATE_MPS = 50.0
MAX_TURN_RATE_RPS = 3.0
MAX_ALTITUDE_M = 11000.0       # the troposphere: the density law (1 - c_rho z)^c_e holds (US-1976 tropopause)
MAX_DISTANCE_M = 1e6           # |x|, |y| of the vehicle and the target (ENU m)
MIN_SPEED_MPS = 0.01           # airspeed and sink rate: below, times of flight overflow the ns grid
MIN_DESCENT_M = 0.1            # z_m above final_altitude_m: less leaves no step to plan
MAX_ABS_TIME_S = 1e9           # |t0_s|: within the int64 ns grid of ROS stamps
MAX_KEEP_OUT_ZONES = 32        # each zone adds N - 1 dense rows to every SCP subproblem


class ProblemError(ValueError):
    """Invalid guidance problem (bad or missing input)."""


def _is_real(v):
    """A finite int or float (a bool is not a number here)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


@dataclass(frozen=True)
class Weights:
    """Cost weights, alpha1 >> alpha2 >> 1 (paper Sec. 2.2); the smoothness term has weight 1.

    miss: per metre of terminal miss; heading: per unit of ||u_N/v_N - e_f|| (about per radian);
    eps_h: per m/s of speed slack in the second SCP phase; default (None) 2 * miss * horizon_s,
    which exceeds the most a m/s of slack can buy in terminal miss (horizon_s metres), so the
    slack is always driven out. miss/heading follow the public MATLAB implementation's 100 / 10
    (docs/reference.md).
    """

    miss: float = 100.0
    heading: float = 10.0
    eps_h: float | None = None
    turn_accel: float = 0.0        # per rad^2 s^-3 of integrated psi_ddot^2 (beyond the paper; 0: off)
    # per metre of keep-out intrusion: 10x the miss weight, so the plan misses the target rather
    # than enter a zone (an exact penalty: the intrusion slack is zero whenever a plan can stay out)
    keep_out: float = 1000.0

    def __post_init__(self):
        if not _is_real(self.miss) or self.miss <= 0:
            raise ProblemError(f"weights.miss must be a positive number (got {self.miss!r})")
        if not _is_real(self.heading) or self.heading < 0:
            raise ProblemError(f"weights.heading must be a number >= 0 (got {self.heading!r})")
        if not _is_real(self.turn_accel) or self.turn_accel < 0:
            raise ProblemError(f"weights.turn_accel must be a number >= 0 (got {self.turn_accel!r})")
        if not _is_real(self.keep_out) or self.keep_out <= 0:
            raise ProblemError(f"weights.keep_out must be a positive number (got {self.keep_out!r})")
        if self.eps_h is not None and (not _is_real(self.eps_h) or self.eps_h <= 0):
            raise ProblemError(f"weights.eps_h must be a positive number (got {self.eps_h!r})")


@dataclass(frozen=True)
class KeepOutZone:
    """A disc the flown path must stay out of (trees, roads, buildings, crowds), ENU m."""

    x_m: float
    y_m: float
    radius_m: float

    def __post_init__(self):
        for name in ("x_m", "y_m", "radius_m"):
            if not _is_real(getattr(self, name)):
                raise ProblemError(f"keep-out zone {name} must be a finite number (got {getattr(self, name)!r})")
        if self.radius_m <= 0:
            raise ProblemError(f"keep-out zone radius_m must be positive (got {self.radius_m})")
        if max(abs(self.x_m), abs(self.y_m), self.radius_m) > MAX_DISTANCE_M:
            raise ProblemError(f"keep-out zones must be within {MAX_DISTANCE_M:.0f} m of the origin")

    def contains(self, x_m, y_m):
        return math.hypot(x_m - self.x_m, y_m - self.y_m) < self.radius_m


def keep_out_from_triples(values) -> tuple:
    """Zones from a flat [x1, y1, r1, x2, y2, r2, ...] (ENU m): the layout of the guidance node's
    keep_out parameter and topic (std_msgs/Float64MultiArray). ProblemError says why not."""
    values = [] if values is None else list(values)
    if len(values) % 3:
        raise ProblemError(f"keep_out needs x, y, radius_m triples (got {len(values)} numbers)")
    if len(values) // 3 > MAX_KEEP_OUT_ZONES:
        raise ProblemError(f"at most {MAX_KEEP_OUT_ZONES} keep-out zones (got {len(values) // 3})")
    return tuple(KeepOutZone(*(float(v) if _is_real(v) else v for v in values[i:i + 3]))
                 for i in range(0, len(values), 3))


def keep_out_to_triples(zones) -> list:
    return [v for z in zones for v in (z.x_m, z.y_m, z.radius_m)]


@dataclass(frozen=True)
class GuidanceProblem:
    x_m: float
    y_m: float
    z_m: float
    heading_rad: float
    target_x_m: float
    target_y_m: float
    target_heading_rad: float | None
    airspeed_mps: float
    sink_rate_mps: float
    max_turn_rate_rps: float
    wind: WindProfile = field(default_factory=WindProfile.calm)
    nodes: int = DEFAULT_NODES
    final_altitude_m: float = 0.0
    t0_s: float = 0.0
    weights: Weights = field(default_factory=Weights)
    eps_h_mps: float | None = None   # speed slack of SCP phase 1; default 0.02 * airspeed
    eps_u_mps: float | None = None   # trust region; default 0.35 * airspeed
    # final approach (beyond the paper): over the last final_approach_s of the plan the turn-rate
    # bound drops to final_approach_turn_rate_rps, so the plan lines up on its final heading early
    # (a straight final into the wind, as flown in practice) instead of turning until touchdown
    final_approach_s: float = 0.0
    final_approach_turn_rate_rps: float = FINAL_APPROACH_TURN_RATE_RPS
    # turn rate being flown now (rad/s): with weights.turn_accel > 0 the plan starts from it
    turn_rate_rps: float | None = None
    keep_out: tuple = ()             # KeepOutZone, ...: the flown path stays out (beyond the paper)
    # lower bound of the turn rate (rad/s, + left); None: -max_turn_rate_rps. After a brake jam
    # the turn authority left can be one-sided (issue 16): plan within [min, max]
    min_turn_rate_rps: float | None = None
    # the final approach's glide in the wind gradient (core/model.py ShearGlide; beyond the paper):
    # sink_rate_mps is then the still-air sink, and the plan's sink below the final approach's
    # start follows the known wind's gradient along target_heading_rad
    shear_glide: bool = True
    # with shear_glide, the headings expected above the final approach: (altitudes m, headings rad)
    # of a path (a replan's previous plan), so the glide there follows the gradient too; None: the
    # still-air sink above the final approach (as the paper, which has no gradient at all)
    glide_headings: tuple | None = None

    def __post_init__(self):
        def finite(name, value):
            if value is None or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ProblemError(f"{name} must be a finite number (got {value!r})")

        for name in ("x_m", "y_m", "z_m", "heading_rad", "target_x_m", "target_y_m", "airspeed_mps",
                     "sink_rate_mps", "max_turn_rate_rps", "final_altitude_m", "t0_s", "final_approach_s",
                     "final_approach_turn_rate_rps"):
            finite(name, getattr(self, name))
        if self.target_heading_rad is not None:
            finite("target_heading_rad", self.target_heading_rad)
        if self.turn_rate_rps is not None:
            finite("turn_rate_rps", self.turn_rate_rps)
        if self.airspeed_mps <= 0:
            raise ProblemError("airspeed_mps must be positive")
        if 0 < self.airspeed_mps < MIN_SPEED_MPS or 0 < self.sink_rate_mps < MIN_SPEED_MPS:
            raise ProblemError(f"airspeed_mps and sink_rate_mps must be >= {MIN_SPEED_MPS} m/s (got "
                               f"{self.airspeed_mps}, {self.sink_rate_mps})")
        if abs(self.t0_s) > MAX_ABS_TIME_S:
            raise ProblemError(f"t0_s must be within {MAX_ABS_TIME_S:.0e} s (got {self.t0_s})")
        if self.z_m - self.final_altitude_m < MIN_DESCENT_M and self.z_m > self.final_altitude_m:
            raise ProblemError(f"initial altitude {self.z_m} m must be at least {MIN_DESCENT_M} m above the final "
                               f"altitude {self.final_altitude_m} m")
        if not (self.z_m <= MAX_ALTITUDE_M and self.final_altitude_m >= -500.0):
            raise ProblemError(f"altitudes must be in [-500, {MAX_ALTITUDE_M}] m, where the density law holds "
                               f"(got z_m {self.z_m}, final_altitude_m {self.final_altitude_m})")
        if max(abs(self.x_m), abs(self.y_m), abs(self.target_x_m), abs(self.target_y_m)) > MAX_DISTANCE_M:
            raise ProblemError(f"positions must be within {MAX_DISTANCE_M:.0f} m of the origin")
        if self.airspeed_mps > MAX_AIRSPEED_MPS or self.sink_rate_mps > MAX_SINK_RATE_MPS or \
                self.max_turn_rate_rps > MAX_TURN_RATE_RPS:
            raise ProblemError(f"implausible vehicle: airspeed_mps must be <= {MAX_AIRSPEED_MPS}, sink_rate_mps <= "
                               f"{MAX_SINK_RATE_MPS}, max_turn_rate_rps <= {MAX_TURN_RATE_RPS} (got "
                               f"{self.airspeed_mps}, {self.sink_rate_mps}, {self.max_turn_rate_rps})")
        if self.sink_rate_mps <= 0:
            raise ProblemError("sink_rate_mps must be positive (sink rate is positive down)")
        if self.max_turn_rate_rps <= 0:
            raise ProblemError("max_turn_rate_rps must be positive")
        if self.final_approach_s < 0 or not 0 < self.final_approach_turn_rate_rps <= self.max_turn_rate_rps:
            raise ProblemError("final_approach_s must be >= 0 and final_approach_turn_rate_rps in "
                               "(0, max_turn_rate_rps]")
        if not isinstance(self.nodes, int) or isinstance(self.nodes, bool) or not \
                NODES_RANGE[0] <= self.nodes <= NODES_RANGE[1]:
            raise ProblemError(f"nodes must be an integer >= {NODES_RANGE[0]} and <= {NODES_RANGE[1]} "
                               f"(got {self.nodes!r})")
        if self.z_m <= self.final_altitude_m:
            raise ProblemError(f"initial altitude {self.z_m} m must be above final altitude "
                               f"{self.final_altitude_m} m")
        if self.min_turn_rate_rps is not None:
            finite("min_turn_rate_rps", self.min_turn_rate_rps)
            if not -MAX_TURN_RATE_RPS <= self.min_turn_rate_rps < self.max_turn_rate_rps:
                raise ProblemError(f"min_turn_rate_rps must be in [-{MAX_TURN_RATE_RPS}, max_turn_rate_rps) (got "
                                   f"{self.min_turn_rate_rps})")
        if self.glide_headings is not None:
            try:
                gz, gh = (np.asarray(a, dtype=float) for a in self.glide_headings)
            except (TypeError, ValueError):
                raise ProblemError("glide_headings must be (altitudes, headings)") from None
            if gz.ndim != 1 or gz.shape != gh.shape or gz.size < 2 or not np.all(np.isfinite(gz)) \
                    or not np.all(np.isfinite(gh)):
                raise ProblemError("glide_headings must be two finite 1-D arrays of one length >= 2")
        if not isinstance(self.keep_out, tuple) or not all(isinstance(z, KeepOutZone) for z in self.keep_out):
            raise ProblemError("keep_out must be a tuple of KeepOutZone")
        if len(self.keep_out) > MAX_KEEP_OUT_ZONES:
            raise ProblemError(f"at most {MAX_KEEP_OUT_ZONES} keep-out zones (got {len(self.keep_out)})")
        if self.eps_h_mps is not None:
            finite("eps_h_mps", self.eps_h_mps)
            if self.eps_h_mps < 0 or self.eps_h_mps >= 0.5 * self.airspeed_mps:
                raise ProblemError("eps_h must be in [0, airspeed/2)")
        if self.eps_u_mps is not None:
            finite("eps_u_mps", self.eps_u_mps)
            if self.eps_u_mps <= 0:
                raise ProblemError("eps_u must be positive")

    @property
    def turn_rate_bounds_rps(self):
        """(lower, upper) turn rate, rad/s, + left."""
        lo = -self.max_turn_rate_rps if self.min_turn_rate_rps is None else self.min_turn_rate_rps
        return lo, self.max_turn_rate_rps

    @property
    def trust_region_mps(self):
        return self.eps_u_mps if self.eps_u_mps is not None else 0.35 * self.airspeed_mps

    @property
    def speed_slack_mps(self):
        """Phase-1 eps_h. Larger settles the convex model's cost in fewer iterations (the
        lower-bound half-plane and the ||u|| <= v + eps_h disc bound each step to about
        2 sqrt(v eps_h)), but the flown trajectory (|u| = v) then converges only linearly to it;
        phase 2 removes the slack. 0.02 v trades the two (docs/history.md, design decisions)."""
        return self.eps_h_mps if self.eps_h_mps is not None else 0.02 * self.airspeed_mps

    @classmethod
    def from_dict(cls, d):
        """Parse the JSON layout above; raises ProblemError with a clear message."""
        if not isinstance(d, dict):
            raise ProblemError("problem must be a JSON object")

        def get(obj, key, where):
            if not isinstance(obj, dict) or key not in obj:
                raise ProblemError(f"missing field '{where}{key}'")
            return num(obj[key], where + key)

        def num(v, name):
            if not _is_real(v):
                raise ProblemError(f"field '{name}' must be a finite number (got {v!r})")
            return float(v)

        ini, tgt = d.get("initial"), d.get("target")
        if ini is None:
            raise ProblemError("missing field 'initial'")
        if tgt is None:
            raise ProblemError("missing field 'target'")
        for key in ("airspeed_mps", "sink_rate_mps", "max_turn_rate_rps"):
            if key not in d:
                raise ProblemError(f"missing field '{key}'")
        final_alt = num(d.get("final_altitude_m", 0.0), "final_altitude_m")
        if isinstance(tgt, dict) and "z" in tgt and abs(num(tgt["z"], "target.z") - final_alt) > 1e-6:
            raise ProblemError(f"target.z = {tgt['z']} differs from final_altitude_m = {final_alt}")
        wind_d = d.get("wind")
        if wind_d is None:
            wind = WindProfile.calm()
        else:
            try:
                wind = WindProfile(np.asarray(wind_d["altitude_m"], dtype=float),
                                   np.asarray(wind_d["east_mps"], dtype=float),
                                   np.asarray(wind_d["north_mps"], dtype=float))
            except KeyError as e:
                raise ProblemError(f"missing field 'wind.{e.args[0]}'") from None
            except (TypeError, ValueError) as e:
                raise ProblemError(str(e)) from None
        nodes = d.get("nodes", DEFAULT_NODES)
        if isinstance(nodes, bool) or not isinstance(nodes, int):
            raise ProblemError(f"field 'nodes' must be an integer (got {nodes!r})")
        w = d.get("weights") or {}
        if not isinstance(w, dict):
            raise ProblemError(f"field 'weights' must be an object (got {w!r})")
        weights = Weights(**{k: num(w[k], "weights." + k) for k in ("miss", "heading", "eps_h", "turn_accel",
                                                                     "keep_out") if k in w})
        zones = d.get("keep_out") or []
        if not isinstance(zones, list) or not all(isinstance(z, dict) for z in zones):
            raise ProblemError("field 'keep_out' must be a list of {\"x\", \"y\", \"radius_m\"} objects")
        keep_out = tuple(KeepOutZone(get(z, "x", f"keep_out[{i}]."), get(z, "y", f"keep_out[{i}]."),
                                     get(z, "radius_m", f"keep_out[{i}].")) for i, z in enumerate(zones))
        target_heading = tgt.get("heading") if isinstance(tgt, dict) else None
        return cls(
            x_m=get(ini, "x", "initial."), y_m=get(ini, "y", "initial."), z_m=get(ini, "z", "initial."),
            heading_rad=get(ini, "heading", "initial."),
            target_x_m=get(tgt, "x", "target."), target_y_m=get(tgt, "y", "target."),
            target_heading_rad=None if target_heading is None else num(target_heading, "target.heading"),
            airspeed_mps=num(d["airspeed_mps"], "airspeed_mps"),
            sink_rate_mps=num(d["sink_rate_mps"], "sink_rate_mps"),
            max_turn_rate_rps=num(d["max_turn_rate_rps"], "max_turn_rate_rps"),
            wind=wind, nodes=nodes, final_altitude_m=final_alt,
            t0_s=num(d.get("t0_s", 0.0), "t0_s"), weights=weights,
            eps_h_mps=None if d.get("eps_h") is None else num(d["eps_h"], "eps_h"),
            eps_u_mps=None if d.get("eps_u") is None else num(d["eps_u"], "eps_u"), keep_out=keep_out,
        )
