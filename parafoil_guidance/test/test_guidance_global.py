"""Global robustness (issue 17): symmetric and degenerate geometries, every wind direction.

Independent reference: multi-start IPOPT (CasADi) on the same flown model, as a feasibility
problem (the terminal miss an equality constraint, |psi_k+1 - psi_k| <= max_dpsi_k), started
from constant-turn-rate circles of several rates both ways and from straight flight: no guess of
the planner's. Whenever it reaches the target, the SCP plan's re-flown miss (fine RK integration
of the plan's turn rates, test_guidance_scp.repropagate) must be <= 1 m. When the reachable-set
bound says the target is out of reach, the plan must end within 2 % of that bound plus one half
turn's loss (pi turn radii).
"""
import math

import numpy as np
import pytest
from parafoil_guidance.core import GuidanceProblem, ScpGuidance, WindProfile
from parafoil_guidance.core.discretization import Discretization
from parafoil_guidance.core.model import GL_NODES
from test_guidance_scp import check_plan, repropagate

casadi = pytest.importorskip("casadi")

AIRSPEED, SINK, RATE = 18.5, 7.9, 0.3          # the cases (the public notebook's vehicle)


def reference_reaches(problem):
    """True if IPOPT finds a turn-rate feasible heading history that ends on the target."""
    ca = casadi
    disc = Discretization(problem)
    M = problem.nodes - 1
    X = ca.SX.sym("psi", M)
    psi = ca.vertcat(problem.heading_rad, X)
    pos = ca.DM(disc.x0 + disc.W.sum(0))
    dpsi = psi[1:] - psi[:-1]
    for k in range(M):
        for q in range(len(GL_NODES)):
            ang = psi[k] + dpsi[k] * GL_NODES[q]
            pos = pos + disc.vq_w[k, q] * ca.vertcat(ca.cos(ang), ca.sin(ang))
    miss = pos - ca.DM(disc.target)
    solver = ca.nlpsol("s", "ipopt", {"x": X, "f": ca.sumsqr(dpsi), "g": ca.vertcat(dpsi, miss)},
                       {"ipopt.print_level": 0, "print_time": 0, "ipopt.tol": 1e-8, "ipopt.max_iter": 500})
    lbg = np.concatenate([-disc.max_dpsi, [0.0, 0.0]])
    ubg = np.concatenate([disc.max_dpsi, [0.0, 0.0]])
    t = disc.t - disc.t[0]
    for frac in (0.0, 0.25, -0.25, 0.5, -0.5, 0.9, -0.9):
        guess = problem.heading_rad + frac * problem.max_turn_rate_rps * t
        sol = solver(x0=guess[1:], lbg=lbg, ubg=ubg)
        x = np.concatenate([[problem.heading_rad], np.asarray(sol["x"]).ravel()])
        end = disc.propagate(x)[-1]
        if np.hypot(*(end - disc.target)) < 1e-3 and np.all(np.abs(np.diff(x)) <= disc.max_dpsi * (1 + 1e-6)):
            return True
    return False


def problem_at(x, y, heading, target_heading=0.0, z=1000.0, wind=(0.0, 0.0), target=(0.0, 0.0)):
    alt = np.array([0.0, 3000.0])
    wind_profile = WindProfile(alt, np.full(2, wind[0]), np.full(2, wind[1]))
    return GuidanceProblem(x_m=x, y_m=y, z_m=z, heading_rad=heading, target_x_m=target[0], target_y_m=target[1],
                           target_heading_rad=target_heading, airspeed_mps=AIRSPEED, sink_rate_mps=SINK,
                           max_turn_rate_rps=RATE, wind=wind_profile)


def geometries():
    """Overhead, aligned on final, aligned away, abeam, and random starts, in calm air and in
    6 m/s wind from each of 8 directions (the landing heading into the wind)."""
    cases = {
        "overhead": problem_at(0, 0, 0.0),
        "overhead_crossing": problem_at(0, 0, math.pi / 2),
        "overhead_opposite": problem_at(0, 0, math.pi),
        "on_final_200m": problem_at(-200, 0, 0.0),
        "on_final_1km": problem_at(-1000, 0, 0.0),
        "aligned_away": problem_at(200, 0, 0.0),
        "abeam": problem_at(0, 300, 0.0),
        "low_overhead": problem_at(0, 0, 0.0, z=300.0),
    }
    rng = np.random.default_rng(17)
    for i, wdir in enumerate(np.arange(8) * math.pi / 4):
        w = 6.0 * np.array([math.cos(wdir), math.sin(wdir)])
        land = math.atan2(-w[1], -w[0])
        d, b = rng.uniform(0, 1500), rng.uniform(-math.pi, math.pi)
        cases[f"wind_{i * 45:03d}_overhead"] = problem_at(0, 0, rng.uniform(-math.pi, math.pi), land, wind=w)
        cases[f"wind_{i * 45:03d}_random"] = problem_at(d * math.cos(b), d * math.sin(b),
                                                        rng.uniform(-math.pi, math.pi), land, wind=w)
    return cases


CASES = geometries()


@pytest.mark.parametrize("name", sorted(CASES))
def test_plan_reaches_the_target_whenever_a_reference_does(name):
    problem = CASES[name]
    plan = ScpGuidance().solve(problem)
    check_plan(problem, plan)
    y = repropagate(problem, plan)
    reflown_miss = math.hypot(y[0, -1] - problem.target_x_m, y[1, -1] - problem.target_y_m)
    if reflown_miss <= 1.0:
        return
    assert not reference_reaches(problem), f"{name}: the reference reaches the target, the plan misses by " \
        f"{reflown_miss:.1f} m ({plan.status}, {plan.starts} starts)"


@pytest.mark.parametrize("wind_mps,target_east_m", [(30.0, 100.0), (25.0, 0.0), (19.0, -500.0)])
@pytest.mark.parametrize("heading", [0.0, math.pi / 2, math.pi])
def test_unreachable_plan_ends_within_a_turn_of_the_reachable_set_bound(wind_mps, target_east_m, heading):
    """Wind at or above the airspeed from the west: the target cannot be reached; the plan must
    fly into the wind and end within 2 % of bound + pi turn radii, with status `unreachable`."""
    problem = problem_at(0, 0, heading, wind=(wind_mps, 0.0), target=(target_east_m, 0.0))
    plan = ScpGuidance().solve(problem)
    check_plan(problem, plan)
    bound = plan.reachable_miss_lower_bound_m
    turn_loss = math.pi * AIRSPEED / RATE
    assert bound > 100.0 and plan.status == "unreachable"
    assert bound - 1e-6 <= plan.terminal_miss_m <= 1.02 * (bound + turn_loss), (plan.terminal_miss_m, bound)


def test_the_reference_tells_reachable_from_unreachable():
    """The reference itself: released overhead with 2.3 km of path to burn is reachable (a loop);
    30 m/s of wind above the 18.5 m/s airspeed is not."""
    assert reference_reaches(CASES["overhead"])
    assert not reference_reaches(problem_at(0, 0, 0.0, wind=(30.0, 0.0), target=(100.0, 0.0)))


def test_a_poor_warm_plan_is_judged_on_the_turn_rate_envelope():
    """After a brake jam one side keeps a 0.002 rad/s sliver: the warm-replan allowance is the
    turn radius of the envelope max(|min|, max) (V / 0.25 = 74 m here), not V / 0.002 = 9.25 km,
    so a warm plan 500 m off a reachable target is poor and gets the extra starts."""
    from types import SimpleNamespace
    p = GuidanceProblem(x_m=-600.0, y_m=0.0, z_m=1000.0, heading_rad=0.0, target_x_m=0.0, target_y_m=0.0,
                        target_heading_rad=0.0, airspeed_mps=18.5, sink_rate_mps=7.9, max_turn_rate_rps=0.002,
                        min_turn_rate_rps=-0.25, final_approach_turn_rate_rps=0.002)
    plan = SimpleNamespace(keep_out_intrusion_m=0.0, reachable_miss_lower_bound_m=0.0, terminal_miss_m=500.0)
    planner = ScpGuidance()
    assert planner._poor(p, plan, warm=True)
    plan.terminal_miss_m = 0.5 * 18.5 / 0.25        # within one envelope radius: still converging
    assert not planner._poor(p, plan, warm=True)
