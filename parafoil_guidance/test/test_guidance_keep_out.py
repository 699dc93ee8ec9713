"""Keep-out zones (issue 17): the re-flown path stays out of every zone, or the plan says it cannot."""
import math

import numpy as np
import pytest
from parafoil_guidance.core import GuidanceProblem, ProblemError, ScpGuidance, WindProfile
from parafoil_guidance.core.problem import KeepOutZone
from test_guidance_scp import check_plan, repropagate


def problem_with(zones, x=-1500.0, y=0.0, heading=0.0, z=1000.0, wind=(0.0, 0.0)):
    return GuidanceProblem(x_m=x, y_m=y, z_m=z, heading_rad=heading, target_x_m=0.0, target_y_m=0.0,
                           target_heading_rad=0.0, airspeed_mps=18.5, sink_rate_mps=7.9, max_turn_rate_rps=0.3,
                           wind=WindProfile(np.array([0.0, 3000.0]), np.full(2, wind[0]), np.full(2, wind[1])),
                           keep_out=tuple(KeepOutZone(*zone) for zone in zones))


def reflown_path(problem, plan, samples=4000):
    """Independent dense re-flight (test_guidance_scp.repropagate), sampled every ~0.05 s, not
    only at the nodes."""
    y = repropagate(problem, plan, np.linspace(plan.t[0], plan.t[-1], samples))
    return y[0], y[1]


def deepest_m(problem, x, y):
    return max(z.radius_m - float(np.hypot(x - z.x_m, y - z.y_m).min()) for z in problem.keep_out)


@pytest.mark.parametrize("zones,x,z,wind", [
    # zones as (fraction of the free plan's flight, radius): centred on the path the plan flies without them
    ([(0.5, 150.0)], -1500.0, 1000.0, (0.0, 0.0)),
    ([(0.5, 60.0)], -1250.0, 600.0, (0.0, 0.0)),                  # low: 155 m of path to spare
    ([(0.4, 150.0), (0.8, 80.0)], -1500.0, 1000.0, (0.0, 0.0)),
    ([(0.5, 150.0)], -1500.0, 1000.0, (-5.0, 2.0)),                # in wind
])
def test_zone_on_the_free_path_is_avoided(zones, x, z, wind):
    free = ScpGuidance().solve(problem_with([], x=x, z=z, wind=wind))
    zones = [(float(free.x[k]), float(free.y[k]), r) for f, r in zones for k in [int(f * (len(free.t) - 1))]]
    problem = problem_with(zones, x=x, z=z, wind=wind)
    plan = ScpGuidance().solve(problem)
    check_plan(problem, plan)
    x, y = reflown_path(problem, plan)
    assert math.hypot(x[-1], y[-1]) <= 1.0
    assert deepest_m(problem, x, y) < 0.0, "a re-flown sample lies inside a zone"
    assert plan.status in ("converged", "max_iterations") and plan.keep_out_intrusion_m == 0.0


def test_zone_over_the_target_is_a_keep_out_violation_with_the_least_intrusion():
    """The target inside a zone: the plan stays out and ends at the zone's edge (the least miss
    that keeps out, with the node radius inflation of the last step), status keep_out_violation."""
    problem = problem_with([(0.0, 0.0, 100.0)])
    plan = ScpGuidance().solve(problem)
    check_plan(problem, plan)
    x, y = reflown_path(problem, plan)
    assert plan.status == "keep_out_violation"
    assert deepest_m(problem, x, y) < 0.0 and plan.keep_out_intrusion_m == 0.0
    assert 100.0 <= plan.terminal_miss_m <= 100.0 + 0.2 * 100.0


def test_start_inside_a_zone_leaves_it_by_the_shortest_way():
    problem = problem_with([(-1500.0, 0.0, 100.0)])
    plan = ScpGuidance().solve(problem)
    x, y = reflown_path(problem, plan)
    assert plan.status == "keep_out_violation" and plan.keep_out_intrusion_m == pytest.approx(100.0)
    inside = np.hypot(x + 1500.0, y) < 100.0
    t_out = np.linspace(plan.t[0], plan.t[-1], x.size)[np.argmin(inside)]
    assert not inside[np.argmin(inside):].any()                      # once out, it stays out
    assert t_out <= 1.3 * 100.0 / 18.5                               # out within 30 % of the radius over airspeed
    assert math.hypot(x[-1], y[-1]) <= 1.0


def test_keep_out_from_json_and_bad_zones():
    base = {"initial": {"x": -1500, "y": 0, "z": 1000, "heading": 0}, "target": {"x": 0, "y": 0, "heading": 0},
            "airspeed_mps": 18.5, "sink_rate_mps": 7.9, "max_turn_rate_rps": 0.3}
    p = GuidanceProblem.from_dict({**base, "keep_out": [{"x": -750, "y": 0, "radius_m": 150}]})
    assert p.keep_out == (KeepOutZone(-750.0, 0.0, 150.0),)
    for bad, match in (([{"x": 0, "y": 0}], "radius_m"), ([{"x": 0, "y": 0, "radius_m": -1}], "positive"),
                       ([{"x": float("nan"), "y": 0, "radius_m": 5}], "finite"), ({"x": 0}, "list"),
                       ([{"x": 0, "y": 0, "radius_m": 5}] * 33, "at most")):
        with pytest.raises(ProblemError, match=match):
            GuidanceProblem.from_dict({**base, "keep_out": bad})
