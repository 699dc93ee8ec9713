#!/usr/bin/env python3
"""Accuracy and cost of the SCP against its node count N (issue 17: "measure the accuracy
against N").

Every plan is flown exactly by construction (the defect correction makes the convex model equal
the flight with the heading linear in time between nodes), so N does not change whether a plan
reaches the target; it changes how good the plan can be: fewer nodes, fewer heading changes to
spend the height with. Each case is solved at each N and its flown cost (terminal miss, landing
heading and the smoothness integral, all N-consistent) is compared with the same case at the
finest N. Cases: random_problem(default_rng(seed)), the bench_scp.py envelope.
Prints one line per N and ends with one JSON line.
Usage: python parafoil_guidance/benchmarks/node_count.py [--cases 60] [--nodes 20 30 40 60 120]
"""
import argparse
import dataclasses
import json
import os
import sys

import numpy as np

_here = os.path.dirname(__file__)
sys.path[:0] = [os.path.join(_here, ".."), os.path.join(_here, "..", "..", "parafoil_common")]
from parafoil_guidance.core import ScpGuidance  # noqa: E402
from parafoil_guidance.core.cases import random_problem  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=60)
    ap.add_argument("--nodes", type=int, nargs="+", default=[20, 30, 40, 60, 120])
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    nodes = sorted(args.nodes)
    ref_n = nodes[-1]
    g = ScpGuidance()
    cost, miss, ms, it, conv = ({n: [] for n in nodes} for _ in range(5))
    rng = np.random.default_rng(args.seed)
    base = [random_problem(rng, nodes=ref_n) for _ in range(args.cases)]
    for n in nodes:
        g.solve(dataclasses.replace(base[0], nodes=n))      # solver set-up (one-off, excluded)
        for p in base:
            plan = g.solve(dataclasses.replace(p, nodes=n))
            cost[n].append(plan.cost)
            miss[n].append(plan.terminal_miss_m)
            ms[n].append(plan.solve_time_s * 1e3)
            it[n].append(plan.iterations)
            conv[n].append(plan.converged)
    ref = np.array(cost[ref_n])
    res = {"cases": args.cases, "reference_nodes": ref_n, "by_nodes": {}}
    for n in nodes:
        ratio = np.array(cost[n]) / ref
        extra_miss = np.array(miss[n]) - np.array(miss[ref_n])
        row = {"cost_ratio_median": float(np.median(ratio)), "cost_ratio_p90": float(np.percentile(ratio, 90)),
               "extra_miss_m_p90": float(np.percentile(extra_miss, 90)),
               "solve_ms_median": float(np.median(ms[n])), "iterations_median": float(np.median(it[n])),
               "converged_fraction": float(np.mean(conv[n]))}
        res["by_nodes"][str(n)] = row
        print(f"N = {n:3d}: cost / N={ref_n} median {row['cost_ratio_median']:.4f}, p90 {row['cost_ratio_p90']:.4f}; "
              f"extra miss p90 {row['extra_miss_m_p90']:.3f} m; solve median {row['solve_ms_median']:.1f} ms, "
              f"{row['iterations_median']:.1f} iterations, {row['converged_fraction']:.0%} converged")
    print(json.dumps(res))


if __name__ == "__main__":
    main()
