"""SCP guidance: constraints, independent re-propagation, reachability, graceful minimum miss."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from parafoil_guidance.core import DescentModel, GuidanceProblem, ScpGuidance, ScpSettings, WindProfile
from parafoil_guidance.core.cases import random_problem, replan_problem
from scipy.integrate import solve_ivp

PLANNER = ScpGuidance()


def repropagate(problem, plan, t_eval=None):
    """Fine RK integration of heading (piecewise-constant turn rate) + wind, altitude by its ODE,
    sampled at the plan's nodes (or at t_eval)."""
    m = DescentModel(problem.z_m, problem.airspeed_mps, problem.sink_rate_mps, problem.t0_s)

    def rhs(t, s):
        x, y, psi, z = s
        k = min(max(np.searchsorted(plan.t, t, side="right") - 1, 0), len(plan.t) - 2)
        w = problem.wind(z)
        v = m.airspeed_mps(z)
        return [v * math.cos(psi) + w[0], v * math.sin(psi) + w[1], plan.turn_rate[k], -m.sink_rate_mps(z)]

    sol = solve_ivp(rhs, (plan.t[0], plan.t[-1]), [problem.x_m, problem.y_m, problem.heading_rad, problem.z_m],
                    t_eval=plan.t if t_eval is None else t_eval, rtol=1e-9, atol=1e-6, max_step=0.25)
    return sol.y


def check_plan(problem, plan):
    assert np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.turn_rate))
    # turn-rate bound at every node
    assert np.all(np.abs(plan.turn_rate) <= problem.max_turn_rate_rps * (1 + 1e-9))
    # initial state fixed
    assert plan.x[0] == pytest.approx(problem.x_m) and plan.heading[0] == pytest.approx(problem.heading_rad)
    # independent re-propagation ends within 0.5 % of the flown distance
    y = repropagate(problem, plan)
    flown = float(np.sum(np.hypot(np.diff(y[0]), np.diff(y[1]))))
    end_err = math.hypot(y[0, -1] - plan.x[-1], y[1, -1] - plan.y[-1])
    assert end_err <= 0.005 * flown, (end_err, flown)
    assert abs(y[3, -1] - problem.final_altitude_m) < 1e-3
    return y


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2 ** 31 - 1))
@example(seed=422)   # a multi-start plan (3 starts, 48 iterations in all): found by CI on 2026-12-25
def test_random_problems_respect_constraints(seed):
    problem = random_problem(np.random.default_rng(seed))
    plan = PLANNER.solve(problem)
    check_plan(problem, plan)
    # the cap (35, the paper's bound) holds per SCP start; a multi-start plan reports the sum
    assert plan.iterations <= PLANNER.settings.max_iterations * plan.starts
    assert plan.starts <= 1 + PLANNER.settings.extra_starts
    # speed magnitude: the flown speed is v(z) exactly; ||u|| within eps_h is enforced in the
    # conic problem and checked in test_speed_slack_is_removed.


def test_speed_slack_is_removed():
    """Phase 2 penalises eps_h: the last conic solution has ||u_k|| within eps_h of v(z_k)."""
    from parafoil_guidance.core import scp

    captured = {}
    orig = scp.ScpGuidance._solve_conic

    def spy(self, *a):
        sol, s = orig(self, *a)
        if sol is not None:
            captured["x"] = np.array(sol.x)
        return sol, s

    scp.ScpGuidance._solve_conic = spy
    try:
        for seed in range(5):
            problem = random_problem(np.random.default_rng(100 + seed))
            plan = ScpGuidance().solve(problem)
            x = captured["x"]
            M = problem.nodes - 1
            u = x[:2 * M].reshape(M, 2)
            eps = x[-1]
            speed = np.linalg.norm(u, axis=1)
            assert np.all(np.abs(speed - plan.airspeed[1:]) <= eps + problem.speed_slack_mps * 1e-3 + 1e-6)
            if plan.converged:
                assert eps <= 1e-3 * problem.speed_slack_mps + 1e-6
    finally:
        scp.ScpGuidance._solve_conic = orig


def reachable_problem(rng):
    """Targets well inside the reachable set: distance <= 45 % of the still-air glide distance."""
    z0 = rng.uniform(400, 1500)
    m = DescentModel(z0, 18.5, 7.9)
    reach = 18.5 * float(m.time_at_altitude_s(0.0))
    wspd = rng.uniform(0, 5)
    d = rng.uniform(0.15, 0.45) * reach
    b = rng.uniform(-np.pi, np.pi)
    wdir = rng.uniform(-np.pi, np.pi)
    return GuidanceProblem(x_m=d * math.cos(b), y_m=d * math.sin(b), z_m=z0, heading_rad=rng.uniform(-np.pi, np.pi),
                           target_x_m=0, target_y_m=0, target_heading_rad=wdir + np.pi, airspeed_mps=18.5,
                           sink_rate_mps=7.9, max_turn_rate_rps=0.2187,
                           wind=WindProfile.constant(wspd * math.cos(wdir), wspd * math.sin(wdir)))


@pytest.mark.parametrize("seed", range(12))
def test_reachable_targets_are_reached(seed):
    problem = reachable_problem(np.random.default_rng(seed))
    plan = PLANNER.solve(problem)
    check_plan(problem, plan)
    assert plan.terminal_miss_m < 1.0
    assert math.degrees(plan.terminal_heading_error_rad) < 2.0


def test_far_upwind_target_gives_minimum_miss_plan():
    # 6 km upwind of a 600 m drop into an 8 m/s headwind: unreachable. Best achievable is flying
    # straight into the wind: ground distance = (v - w) * tf along the wind line.
    problem = GuidanceProblem(x_m=0, y_m=0, z_m=600, heading_rad=math.pi / 2, target_x_m=6000, target_y_m=0,
                              target_heading_rad=None, airspeed_mps=18.5, sink_rate_mps=7.9,
                              max_turn_rate_rps=0.2187, wind=WindProfile.constant(-8.0, 0.0))
    plan = PLANNER.solve(problem)
    check_plan(problem, plan)
    # Reference (time-optimal in the along-wind distance): turn east at the maximum rate, then
    # fly straight into the wind, integrated finely here.
    m = DescentModel(600, 18.5, 7.9)
    t = np.linspace(0, float(m.time_at_altitude_s(0.0)), 20001)
    v = m.airspeed_mps(m.altitude_at_time_m(t))
    psi = np.maximum(math.pi / 2 - 0.2187 * t, 0.0)
    best_x = np.trapezoid(v * np.cos(psi) - 8.0, t)
    assert plan.status == "unreachable"
    # the reachable-set bound: 6000 m minus the straight flight into the wind without the turn
    straight = np.trapezoid(v - 8.0, t)
    assert plan.reachable_miss_lower_bound_m == pytest.approx(6000 - straight, rel=1e-6)
    assert plan.terminal_miss_m == pytest.approx(6000 - plan.x[-1], rel=1e-3, abs=1.0)
    assert 6000 - plan.terminal_miss_m > 0.995 * best_x


def test_no_plan_beats_the_reachable_set_bound_and_reachable_targets_have_none():
    """Invariant: a flown (feasible) plan ends in the reachable set, so its miss is >= the bound;
    wind above the airspeed makes a target downwind-but-near unreachable, said by the status."""
    rng = np.random.default_rng(21)
    for _ in range(30):
        problem = random_problem(rng)
        plan = PLANNER.solve(problem)
        assert plan.terminal_miss_m >= plan.reachable_miss_lower_bound_m - 1e-6
        assert (plan.status == "unreachable") == (plan.reachable_miss_lower_bound_m > 1.0 and
                                                 plan.terminal_miss_m > 1.0)
    plan = PLANNER.solve(reachable_problem(np.random.default_rng(4)))
    assert plan.reachable_miss_lower_bound_m == 0.0 and plan.status == "converged"
    # 30 m/s wind, 18.5 m/s airspeed, released 100 m upwind... of a target it is blown past
    storm = GuidanceProblem(x_m=-100.0, y_m=0.0, z_m=1000.0, heading_rad=0.0, target_x_m=0.0, target_y_m=0.0,
                            target_heading_rad=math.pi, airspeed_mps=18.5, sink_rate_mps=7.9, max_turn_rate_rps=0.3,
                            wind=WindProfile.constant(30.0, 0.0))
    plan = PLANNER.solve(storm)
    m = DescentModel(1000.0, 18.5, 7.9)
    t = np.linspace(0, float(m.time_at_altitude_s(0.0)), 20001)
    path = np.trapezoid(m.airspeed_mps(m.altitude_at_time_m(t)), t)
    assert plan.status == "unreachable"
    assert plan.reachable_miss_lower_bound_m == pytest.approx(-100.0 + 30.0 * t[-1] - path, rel=1e-4)
    assert plan.terminal_miss_m >= plan.reachable_miss_lower_bound_m


def test_warm_start_replan_is_a_good_plan_within_a_few_iterations():
    """The replanner caps warm replans (real-time iteration: the next replan continues). Replanned
    2 s later from the plan's own state, three warm iterations reach the target and cost a fraction
    of what three cold iterations reach. (Run to convergence, a warm replan can take more
    iterations than a cold solve: with the slack penalized, phase 2 polishes the smoothness term,
    worth well under a millimetre of miss, slowly.)"""
    rng = np.random.default_rng(7)
    warm_cost, cold_cost = [], []
    for _ in range(12):
        problem = reachable_problem(rng)
        plan = PLANNER.solve(problem)
        p2 = replan_problem(problem, plan, 2.0)
        warm = PLANNER.solve(p2, warm_start=plan, max_iterations=3)
        cold = PLANNER.solve(p2, max_iterations=3)
        check_plan(p2, warm)
        assert warm.terminal_miss_m < 0.01
        warm_cost.append(warm.cost)
        cold_cost.append(cold.cost)
        assert PLANNER.solve(p2, warm_start=plan).terminal_miss_m < 1.0
    assert np.median(warm_cost) < 0.5 * np.median(cold_cost), (warm_cost, cold_cost)


def test_the_plan_is_the_cheapest_flight_the_iterations_found():
    """Every iterate is flown (the feasible trajectory); the plan returned is the cheapest of
    them, in either SCP phase, cold or warm."""
    rng = np.random.default_rng(9)
    g = ScpGuidance()
    flown = []
    orig = g._true_cost

    def spy(*a, **k):
        r = orig(*a, **k)
        flown.append(r[0])
        return r

    g._true_cost = spy
    for _ in range(6):
        problem = random_problem(rng)
        for warm_start in (None, "previous"):
            flown.clear()
            if warm_start is None:
                plan = g.solve(problem, max_iterations=35)
            else:
                plan = g.solve(replan_problem(problem, plan, 2.0), warm_start=plan, max_iterations=12)
            if plan.starts == 1:
                assert plan.cost == min(flown)


def test_reused_solver_gives_the_plans_of_fresh_solvers():
    """The planner keeps one Clarabel solver and sends it only the data entries that changed; a
    fresh planner per problem (full data) must give the same plans, bit for bit."""
    rng = np.random.default_rng(5)
    problems = [random_problem(rng) for _ in range(4)]
    reused = ScpGuidance()
    for p in problems + problems[:2]:
        a, b = reused.solve(p), ScpGuidance().solve(p)
        assert a.iterations == b.iterations and a.status == b.status
        assert np.array_equal(a.heading, b.heading) and a.cost == b.cost


def test_unreachable_cold_plan_keeps_the_better_turn_direction():
    """Target behind the vehicle and out of reach: turning left and right are two local optima
    (29 m vs 52 m, found by IPOPT first: benchmarks/optimality.py); the multi-start plan is at
    least as good as the better of the two single-direction solves."""
    rng = np.random.default_rng(11)
    problem = [random_problem(rng) for _ in range(22)][21]
    g = ScpGuidance()
    left = g._solve(problem, None, None, turn_sign=1.0)
    right = g._solve(problem, None, None, turn_sign=-1.0)
    plan = g.solve(problem)
    check_plan(problem, plan)
    assert left.heading[-1] - left.heading[0] > math.pi / 2 > -math.pi / 2 > right.heading[-1] - right.heading[0]
    assert plan.cost <= min(left.cost, right.cost)
    assert plan.terminal_miss_m < 30.0 < 50.0 < right.terminal_miss_m
    assert plan.starts > 1 and len(plan.iteration_times_s) == plan.iterations
    # single start: the plan is the first solve's
    single = ScpGuidance(ScpSettings(extra_starts=0)).solve(problem)
    assert single.starts == 1 and single.terminal_miss_m > 50.0


def test_invalid_weights_are_a_clear_error():
    from parafoil_guidance.core.problem import ProblemError, Weights
    for bad in (dict(miss=0.0), dict(miss=-1.0), dict(miss=float("nan")), dict(heading=-1.0),
                dict(eps_h=0.0), dict(heading=float("inf"))):
        with pytest.raises(ProblemError, match="weights"):
            Weights(**bad)


def test_invalid_glide_headings_are_a_clear_error():
    import dataclasses

    from parafoil_guidance.core.problem import ProblemError
    base = GuidanceProblem(x_m=-800.0, y_m=0.0, z_m=400.0, heading_rad=0.0, target_x_m=0.0, target_y_m=0.0,
                           target_heading_rad=0.0, airspeed_mps=17.0, sink_rate_mps=7.6, max_turn_rate_rps=0.08,
                           final_approach_turn_rate_rps=0.02)
    for bad in ((np.zeros(3), np.zeros(2)), (np.zeros(1), np.zeros(1)), (np.array([1.0, np.nan]), np.zeros(2)),
                (np.zeros((2, 2)), np.zeros((2, 2))), ("up", "down"), (None, None)):
        with pytest.raises(ProblemError, match="glide_headings"):
            dataclasses.replace(base, glide_headings=bad)
    ok = dataclasses.replace(base, glide_headings=(np.array([400.0, 0.0]), np.array([0.0, 0.1])))
    assert ScpGuidance().solve(ok).status


def test_turn_acceleration_penalty_of_a_steady_turn_matches_its_closed_form():
    """w * integral ||u_ddot||^2 / v^2 dt = w * integral (psi_ddot^2 + psi_dot^4) dt: a steady turn at
    r that starts at the turn rate being flown costs w r^4 T (speed varies ~1 % here: 2 % tolerance)."""
    import dataclasses

    from parafoil_guidance.core.discretization import Discretization
    from parafoil_guidance.core.problem import Weights
    from parafoil_guidance.core.subproblem_data import plan_data
    base = GuidanceProblem(x_m=0, y_m=0, z_m=300, heading_rad=0.3, target_x_m=0, target_y_m=0,
                           target_heading_rad=None, airspeed_mps=7.0, sink_rate_mps=3.0,
                           max_turn_rate_rps=0.3, nodes=160)   # fine grid: chord error r dt / 12 ~ 0.3 %
    r, w = 0.2, 50.0
    g = ScpGuidance()
    costs = {}
    for wa in (0.0, w):
        p = dataclasses.replace(base, weights=Weights(turn_accel=wa), turn_rate_rps=r)
        disc = Discretization(p)
        cs = g._structure(p.nodes, 2 if wa > 0 else 1)
        d = plan_data(p, disc, cs)
        psi = p.heading_rad + r * (disc.t - disc.t[0])
        costs[wa] = g._true_cost(p, disc, d, psi, np.zeros(2))[0]
    # the penalty's quadrature covers the interior nodes: T less half of the first and last steps
    T = float(disc.t[-1] - disc.t[0]) - 0.5 * float(disc.dt[0] + disc.dt[-1])
    assert costs[w] - costs[0.0] == pytest.approx(w * r ** 4 * T, rel=0.02)


def test_plans_start_from_the_turn_being_flown_with_a_turn_acceleration_weight():
    import dataclasses

    from parafoil_guidance.core.problem import Weights
    problem = dataclasses.replace(reachable_problem(np.random.default_rng(1)), turn_rate_rps=0.1)
    gaps = []
    for wa in (0.0, 10.0, 100.0, 1000.0):
        plan = PLANNER.solve(dataclasses.replace(problem, weights=Weights(turn_accel=wa)))
        check_plan(problem, plan)
        assert plan.terminal_miss_m < 1.0
        gaps.append(abs(plan.turn_rate[0] - 0.1))
    # every weight brings the plan's first turn rate closer to the turn being flown, and a heavy
    # weight starts the plan from it (a light weight may trade part of the gap for a cheaper plan:
    # at 40 nodes and weight 10 the plan turning the other way costs 0.32 against 1.30)
    assert all(gap < gaps[0] for gap in gaps[1:]), gaps
    assert gaps[-1] < 0.3 * gaps[0], gaps


def test_trust_region_rows_are_left_out_only_where_they_cannot_bind():
    """With the default slack (0.02 v) the lower bound and the speed cone hold each step within
    sqrt(4 v eps + 4 eps^2) = 0.29 v of its linearization point, inside the 0.35 v trust region, so
    its rows are left out. Checked against the iterates: with the rows forced in, no step moves
    further than that bound. A smaller trust region keeps its rows, and they bind."""
    import dataclasses

    from parafoil_guidance.core.discretization import Discretization
    rng = np.random.default_rng(21)
    for trust_fraction in (None, 0.1):
        for _ in range(4):
            p = random_problem(rng)
            if trust_fraction is not None:
                p = dataclasses.replace(p, eps_u_mps=trust_fraction * p.airspeed_mps)
            disc = Discretization(p)
            g = ScpGuidance()
            assert g._trust_region_redundant(p, disc) == (trust_fraction is None)
            g._trust_region_redundant = lambda *_: False          # rows in: measure the steps
            ubars, moved = [], []
            b_iteration, solve_conic = g._b_iteration, g._solve_conic

            def b_iter(cs, b_plan, miss_const, defect, ubar, nhat, _f=b_iteration, ubars=ubars):
                ubars.append(ubar[1:].copy())
                return _f(cs, b_plan, miss_const, defect, ubar, nhat)

            def conic(key, cs, *args, _f=solve_conic, ubars=ubars, moved=moved):
                sol, s = _f(key, cs, *args)
                u = np.asarray(sol.x)[:2 * cs.M].reshape(cs.M, 2)
                moved.append(float(np.linalg.norm(u - ubars[-1], axis=1).max()))
                return sol, s

            g._b_iteration, g._solve_conic = b_iter, conic
            check_plan(p, g.solve(p))
            eps = p.speed_slack_mps
            bound = math.sqrt(4.0 * float(disc.v.max()) * eps + 4.0 * eps * eps)
            if trust_fraction is None:
                assert max(moved) <= bound + 1e-6 < p.trust_region_mps
            else:
                assert bound > p.trust_region_mps
                assert p.trust_region_mps * 0.9 <= max(moved) <= bound + 1e-6
