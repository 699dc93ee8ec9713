#!/usr/bin/env python3
"""SCP guidance benchmark (issues 3, 17): >= 100 seeded cases over the benchmark envelope, every
feature on (multi-start after a poor first plan, keep-out support, input checks).

Prints per-route timings and ends with one JSON line. Routes, all on the same cases:
  fast     : Clarabel built once per node count, data updated in place (the product)
  warm     : replan 2 s later along the cold plan, warm-started from it
  naive    : CVXPY problem rebuilt every SCP iteration (same formulation), Clarabel
  keep_out : the same cases with one zone centred on the free plan's path (radius 15 % of the
             start distance, at most half the centre's distance to the start and to the target):
             time, and how many plans stay out and still reach the target
  fresh    : the `plan` command's cold solve, the first plan in a fresh process (solver set-up
             included), on the first --fresh-cases cases
  in-flight: the warm replan capped as in flight (ReplanSettings.warm_max_iterations), on the
             cases whose cold plan reaches the target: its cost against the cold plan's (the tail
             of an optimal plan is optimal for what is left, so about 1 or less is right)
The naive route is timed on a subset (it is ~20x slower) with the same cases and iteration
counts as the fast route, so the ratio compares like with like. The shared machine is noisy:
the cold and warm routes run --repeat times and each figure is the best repeat's (timeit's rule:
the fastest repeat is the least disturbed; plans are identical in every repeat).
Usage: python parafoil_guidance/benchmarks/bench_scp.py [--cases 120] [--nodes N] [--naive-cases 15]
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np

_here = os.path.dirname(__file__)
sys.path[:0] = [os.path.join(_here, ".."), os.path.join(_here, "..", "..", "parafoil_common")]
from parafoil_guidance.core import ScpGuidance  # noqa: E402
from parafoil_guidance.core.cases import random_problem, replan_problem  # noqa: E402
from parafoil_guidance.core.discretization import Discretization, rate_limited  # noqa: E402
from parafoil_guidance.core.subproblem_data import plan_data  # noqa: E402


def naive_solve(problem, iterations):
    """Same subproblem written in CVXPY and re-canonicalized every iteration (the naive route)."""
    import cvxpy as cp

    g = ScpGuidance()
    disc = Discretization(problem)
    cs = g._structure(problem.nodes)
    d = plan_data(problem, disc, cs)
    psi = np.full(problem.nodes, problem.heading_rad)
    u0 = disc.v[0] * np.array([np.cos(problem.heading_rad), np.sin(problem.heading_rad)])
    e_f = np.array([np.cos(problem.target_heading_rad), np.sin(problem.target_heading_rad)])
    ubar = disc.v[:, None] * disc.unit(psi)
    t0 = time.perf_counter()
    M = cs.M
    for it in range(iterations):
        U = cp.Variable((M, 2))
        eps = cp.Variable()
        Uall = cp.vstack([u0[None, :], U])
        defect = disc.air_displacement(psi) - 0.5 * disc.dt[:, None] * (ubar[:-1] + ubar[1:])
        pN = disc.x0 + disc.W.sum(0) + defect.sum(0) + d["beta"] @ Uall
        nrm = np.linalg.norm(ubar[1:], axis=1)
        nhat = ubar[1:] / nrm[:, None]
        cons = [cp.sum(cp.multiply(nhat, U), axis=1) >= disc.v[1:] - eps, eps >= 0,
                eps <= problem.speed_slack_mps,
                cp.norm(U, axis=1) <= disc.v[1:] + eps,
                cp.norm(Uall[1:] - Uall[:-1], axis=1) <= d["rho"],
                cp.norm(U - ubar[1:], axis=1) <= problem.trust_region_mps]
        cost = (problem.weights.miss * cp.norm(pN - disc.target) +
                problem.weights.heading * cp.norm(U[-1] / disc.v[-1] - e_f) +
                cp.sum(cp.multiply(d["c"], cp.sum_squares(Uall[1:] - Uall[:-1], axis=1))))
        cp.Problem(cp.Minimize(cost), cons).solve(solver=cp.CLARABEL)
        if U.value is None:
            break
        ubar = np.vstack([u0, U.value])
        psi = rate_limited(np.arctan2(ubar[:, 1], ubar[:, 0]), problem.heading_rad, disc.max_dpsi)
    return time.perf_counter() - t0


def fresh_process_solve_ms(problem):
    """Solve time of the `plan` command (python -m parafoil_guidance.plan_cli) in a new process."""
    import subprocess
    import tempfile
    w = problem.wind
    doc = {"initial": {"x": problem.x_m, "y": problem.y_m, "z": problem.z_m, "heading": problem.heading_rad},
           "target": {"x": problem.target_x_m, "y": problem.target_y_m, "heading": problem.target_heading_rad},
           "airspeed_mps": problem.airspeed_mps, "sink_rate_mps": problem.sink_rate_mps,
           "max_turn_rate_rps": problem.max_turn_rate_rps, "nodes": problem.nodes,
           "wind": {"altitude_m": w.altitude_m.tolist(), "east_mps": w.east_mps.tolist(),
                    "north_mps": w.north_mps.tolist()}}
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(doc, f)
    try:
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(_here, ".."),
                                                            os.path.join(_here, "..", "..", "parafoil_common"),
                                                            os.environ.get("PYTHONPATH", "")]))
        r = subprocess.run([sys.executable, "-m", "parafoil_guidance.plan_cli", "--problem", f.name],
                           capture_output=True, text=True, check=True, env=env)
        return json.loads(r.stdout)["solve_time_s"] * 1e3
    finally:
        os.unlink(f.name)


def keep_out_case(problem, free_plan):
    import dataclasses

    from parafoil_guidance.core.problem import KeepOutZone
    k = len(free_plan.t) // 2
    c = np.array([free_plan.x[k], free_plan.y[k]])
    clear = min(np.hypot(*(c - [problem.x_m, problem.y_m])), np.hypot(*(c - [problem.target_x_m, problem.target_y_m])))
    r = min(0.15 * float(np.hypot(problem.x_m - problem.target_x_m, problem.y_m - problem.target_y_m)), 0.5 * clear)
    return dataclasses.replace(problem, keep_out=(KeepOutZone(float(c[0]), float(c[1]), max(r, 1.0)),))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=120)
    ap.add_argument("--nodes", type=int, default=None, help="SCP nodes (default: the replanner's)")
    ap.add_argument("--naive-cases", type=int, default=15)
    ap.add_argument("--keep-out-cases", type=int, default=40)
    ap.add_argument("--fresh-cases", type=int, default=12)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    from parafoil_guidance.core import ReplanSettings
    nodes = args.nodes or ReplanSettings().nodes
    rng = np.random.default_rng(args.seed)
    problems = [random_problem(rng, nodes=nodes) for _ in range(args.cases)]
    g = ScpGuidance()
    g.solve(problems[0])  # set-up of the cached solver (one-off, excluded)
    best = None
    for _ in range(max(1, args.repeat)):
        cold, warm, per_iter, iters, warm_iters, conv, starts, plans = [], [], [], [], [], 0, [], []
        for p in problems:
            plan = g.solve(p)
            plans.append(plan)
            cold.append(plan.solve_time_s)
            per_iter.extend(plan.iteration_times_s)
            iters.append(plan.iterations)
            starts.append(plan.starts)
            conv += plan.converged
            # warm replan 2 s later from the plan's own state
            w = g.solve(replan_problem(p, plan, 2.0), warm_start=plan)
            warm.append(w.solve_time_s)
            warm_iters.append(w.iterations)
        if best is None or np.median(cold) < np.median(best[0]):
            best = (cold, warm, per_iter)
    cold, warm, per_iter = best
    nsub = min(args.naive_cases, len(problems))
    naive_t, fast_t = [], []
    for p, k in zip(problems[:nsub], iters[:nsub]):
        naive_t.append(naive_solve(p, k))
        fast_t.append(g.solve(p).solve_time_s)
    from parafoil_guidance.core.initial_guess import excess_path_m
    ko_t, ko_ok, ko_affordable, ko_reach = [], 0, 0, 0
    for p, free in list(zip(problems, plans))[:args.keep_out_cases]:
        q = keep_out_case(p, free)
        plan = g.solve(q)
        ko_t.append(plan.solve_time_s)
        ko_ok += plan.keep_out_intrusion_m == 0.0
        # going round a zone centred on the path costs about (pi - 2) R of path: affordable when
        # the height to burn exceeds it (and the free plan reached the target)
        if free.terminal_miss_m <= 1.0 and excess_path_m(Discretization(p)) > (math.pi - 2.0) * q.keep_out[0].radius_m:
            ko_affordable += 1
            ko_reach += plan.keep_out_intrusion_m == 0.0 and plan.terminal_miss_m <= 1.0
    cap = ReplanSettings().warm_max_iterations
    capped = [g.solve(replan_problem(p, plan, 2.0), warm_start=plan, max_iterations=cap).cost / plan.cost
              for p, plan in zip(problems, plans) if plan.terminal_miss_m <= 1.0]
    fresh = [fresh_process_solve_ms(p) for p in problems[:args.fresh_cases]]
    ms = lambda a, q=50: float(np.percentile(np.asarray(a) * 1e3, q)) if len(a) else float("nan")  # noqa: E731
    res = {
        "cases": len(problems), "nodes": nodes, "repeat": args.repeat,
        "per_iteration_ms_median": ms(per_iter), "cold_ms_median": ms(cold), "cold_ms_p99": ms(cold, 99),
        "warm_ms_median": ms(warm), "iterations_median": float(np.median(iters)), "iterations_max": int(max(iters)),
        "warm_iterations_median": float(np.median(warm_iters)),
        "warm_iterations_p90": float(np.percentile(warm_iters, 90)), "converged_fraction": conv / len(problems),
        "in_flight_warm_cap": cap, "in_flight_reaching_cases": len(capped),
        "in_flight_warm_cost_ratio_median": float(np.median(capped)) if capped else None,
        "in_flight_warm_cost_ratio_p90": float(np.percentile(capped, 90)) if capped else None,
        "multi_start_fraction": float(np.mean(np.asarray(starts) > 1)),
        "naive_cases": nsub, "naive_ms_median": ms(naive_t), "fast_ms_median_same_cases": ms(fast_t),
        "naive_over_fast_ratio": float(np.median(np.asarray(naive_t) / np.asarray(fast_t))) if nsub else float("nan"),
        "keep_out_cases": len(ko_t), "keep_out_ms_median": ms(ko_t), "keep_out_stays_out": ko_ok,
        "keep_out_detour_affordable": ko_affordable, "keep_out_affordable_stays_out_and_reaches": ko_reach,
        "fresh_process_cases": len(fresh), "fresh_process_cold_ms_median": float(np.median(fresh)) if fresh else None,
    }
    print(f"nodes {nodes}; best of {args.repeat} repeats")
    print(f"per convex iteration: median {res['per_iteration_ms_median']:.2f} ms (target <= 0.7 ms)")
    print(f"cold plan: median {res['cold_ms_median']:.1f} ms, p99 {res['cold_ms_p99']:.1f} ms (targets 10 / 40 ms); "
          f"multi-start on {res['multi_start_fraction']:.0%} of the cases")
    print(f"warm replan: median {res['warm_ms_median']:.1f} ms (target <= 3 ms), iterations "
          f"median {res['warm_iterations_median']}, p90 {res['warm_iterations_p90']:.1f}")
    if capped:
        print(f"in-flight warm replan (<= {cap} iterations), {len(capped)} reaching cases: cost / cold plan "
              f"median {res['in_flight_warm_cost_ratio_median']:.4f}, p90 {res['in_flight_warm_cost_ratio_p90']:.4f}")
    print(f"iterations: median {res['iterations_median']}, max {res['iterations_max']}")
    print(f"naive (CVXPY rebuilt each iteration) / fast: {res['naive_over_fast_ratio']:.1f}x on {nsub} cases")
    print(f"keep-out: {ko_ok}/{len(ko_t)} plans stay out; where the detour is affordable, {ko_reach}/{ko_affordable} "
          f"stay out and reach the target; median {res['keep_out_ms_median']:.1f} ms")
    print(f"plan command, fresh process: cold solve median {res['fresh_process_cold_ms_median']:.1f} ms "
          f"(target <= 15 ms)")
    print(json.dumps(res))


if __name__ == "__main__":
    main()
