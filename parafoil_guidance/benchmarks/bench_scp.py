#!/usr/bin/env python3
"""SCP guidance benchmark (issue 3): N = 40, >= 100 seeded cases over the benchmark envelope.

Prints per-route timings and ends with one JSON line. Routes, all on the same cases:
  fast  : Clarabel built once per node count, data updated in place (the product)
  warm  : replan 2 s later along the cold plan, warm-started from it
  naive : CVXPY problem rebuilt every SCP iteration (same formulation), Clarabel
The naive route is timed on a subset (it is ~20x slower) with the same cases and iteration
counts as the fast route, so the ratio compares like with like.
Usage: python parafoil_guidance/benchmarks/bench_scp.py [--cases 120] [--naive-cases 15]
"""
import argparse
import json
import os
import sys
import time

import numpy as np

_here = os.path.dirname(__file__)
sys.path[:0] = [os.path.join(_here, ".."), os.path.join(_here, "..", "..", "parafoil_common")]
from parafoil_guidance.core import ScpGuidance  # noqa: E402
from parafoil_guidance.core.cases import random_problem, replan_problem  # noqa: E402
from parafoil_guidance.core.scp import _Discretization  # noqa: E402


def naive_solve(problem, iterations):
    """Same subproblem written in CVXPY and re-canonicalized every iteration (the naive route)."""
    import cvxpy as cp

    g = ScpGuidance()
    disc = _Discretization(problem)
    cs = g._structure(problem.nodes)
    d = g._plan_data(problem, disc, cs)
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
        psi = g._rate_limited(np.arctan2(ubar[:, 1], ubar[:, 0]), problem.heading_rad, disc.max_dpsi)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=120)
    ap.add_argument("--naive-cases", type=int, default=15)
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    problems = [random_problem(rng) for _ in range(args.cases)]
    g = ScpGuidance()
    g.solve(problems[0])  # set-up of the cached solver (one-off, excluded)
    cold, warm, per_iter, iters, warm_iters, conv = [], [], [], [], [], 0
    for p in problems:
        plan = g.solve(p)
        cold.append(plan.solve_time_s)
        per_iter.extend(plan.iteration_times_s)
        iters.append(plan.iterations)
        conv += plan.converged
        # warm replan 2 s later from the plan's own state
        w = g.solve(replan_problem(p, plan, 2.0), warm_start=plan)
        warm.append(w.solve_time_s)
        warm_iters.append(w.iterations)
    nsub = min(args.naive_cases, len(problems))
    naive_t, fast_t = [], []
    for p, k in zip(problems[:nsub], iters[:nsub]):
        naive_t.append(naive_solve(p, k))
        fast_t.append(g.solve(p).solve_time_s)
    ms = lambda a, q=50: float(np.percentile(np.asarray(a) * 1e3, q))  # noqa: E731
    res = {
        "cases": len(problems), "nodes": problems[0].nodes,
        "per_iteration_ms_median": ms(per_iter), "cold_ms_median": ms(cold), "cold_ms_p99": ms(cold, 99),
        "warm_ms_median": ms(warm), "iterations_median": float(np.median(iters)), "iterations_max": int(max(iters)),
        "warm_iterations_median": float(np.median(warm_iters)), "converged_fraction": conv / len(problems),
        "naive_cases": nsub, "naive_ms_median": ms(naive_t), "fast_ms_median_same_cases": ms(fast_t),
        "naive_over_fast_ratio": float(np.median(np.asarray(naive_t) / np.asarray(fast_t))),
    }
    print(f"per convex iteration: median {res['per_iteration_ms_median']:.2f} ms (target <= 1 ms)")
    print(f"cold plan: median {res['cold_ms_median']:.1f} ms, p99 {res['cold_ms_p99']:.1f} ms (targets 15 / 60 ms)")
    print(f"warm replan: median {res['warm_ms_median']:.1f} ms (target <= 5 ms), iterations "
          f"median {res['warm_iterations_median']}")
    print(f"iterations: median {res['iterations_median']}, max {res['iterations_max']} (target <= 35)")
    print(f"naive (CVXPY rebuilt each iteration) / fast: {res['naive_over_fast_ratio']:.1f}x on {nsub} cases")
    print(json.dumps(res))


if __name__ == "__main__":
    main()
