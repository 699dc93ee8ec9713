#!/usr/bin/env python3
"""Where the SCP miss forms: at altitude gates, what the newest plan predicts against the touchdown.

For each run of a campaign (default: the default campaign), at each gate altitude the newest plan's
predicted miss, and the touchdown relative to that plan's end point split along / across the
landing heading (along > 0 = long), the target at the ENU origin. A plan that already predicts a miss at 40 m is out of
energy or turn; a touchdown far from a plan that predicted none is a tracking or model error.
Usage: python parafoil_bringup/benchmarks/miss_budget.py [--runs 60] [--campaign FILE] [--jobs 2]
Prints a table, last line JSON.
"""
import argparse
import json
import math
from multiprocessing import Pool

import numpy as np
from parafoil_bringup.core.campaign import load_campaign, scenario
from parafoil_bringup.core.closed_loop import run

GATES_M = (300.0, 200.0, 150.0, 80.0, 40.0, 20.0, 10.0, 5.0)
SHORT_LONG_M = 5.0     # a plan that ends this far short of (long past) the target, along the landing heading


def one(args):
    path, seed = args
    gates, out = list(GATES_M), {}

    def observe(t, nav, replanner, sim):
        z = float(nav.position_m[2])
        while gates and z <= gates[0] and replanner is not None and replanner.plan is not None:
            p = replanner.plan
            out[gates.pop(0)] = (float(p.x[-1]), float(p.y[-1]), float(p.heading[-1]), p.terminal_miss_m)

    res = run(scenario(load_campaign(path), seed, "scp"), observer=observe)
    rows = {}
    for g, (xe, ye, he, pred) in out.items():
        dx, dy = res["touchdown_x_m"] - xe, res["touchdown_y_m"] - ye
        rows[g] = (pred, dx * math.cos(he) + dy * math.sin(he), -dx * math.sin(he) + dy * math.cos(he),
                   xe * math.cos(he) + ye * math.sin(he))   # plan end along the landing heading (target: origin)
    return res["miss_m"], rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--campaign", default=None, help="campaign YAML (default: the built-in default)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    with Pool(a.jobs) as pool:
        res = pool.map(one, [(a.campaign, s) for s in range(a.seed, a.seed + a.runs)])
    miss = np.array([r[0] for r in res])
    out = {"runs": a.runs, "median_miss_m": float(np.median(miss)), "p95_miss_m": float(np.percentile(miss, 95))}
    print(f"{a.runs} runs: median miss {out['median_miss_m']:.1f} m, p95 {out['p95_miss_m']:.1f} m")
    print(f"gate | plan-predicted miss median / p95, its along mean (< 0 short) | plans ending > {SHORT_LONG_M:g} m "
          "short / long | touchdown vs plan end: along mean +- std, cross mean +- std")
    for g in GATES_M:
        r = np.array([x[1][g] for x in res if g in x[1]])
        if not len(r):
            continue
        out[f"z{int(g)}"] = {"predicted_miss_median_m": float(np.median(r[:, 0])),
                             "predicted_miss_p95_m": float(np.percentile(r[:, 0], 95)),
                             "predicted_along_mean_m": float(r[:, 3].mean()),
                             "predicted_along_median_m": float(np.median(r[:, 3])),
                             "plans_short_fraction": float(np.mean(r[:, 3] < -SHORT_LONG_M)),
                             "plans_long_fraction": float(np.mean(r[:, 3] > SHORT_LONG_M)),
                             "along_mean_m": float(r[:, 1].mean()), "along_std_m": float(r[:, 1].std()),
                             "cross_mean_m": float(r[:, 2].mean()), "cross_std_m": float(r[:, 2].std())}
        o = out[f"z{int(g)}"]
        print(f"{int(g):4d} m | {o['predicted_miss_median_m']:5.1f} / {o['predicted_miss_p95_m']:5.1f} m, "
              f"{o['predicted_along_mean_m']:+5.1f} m | "
              f"{100 * o['plans_short_fraction']:3.0f} / {100 * o['plans_long_fraction']:3.0f} % | "
              f"{o['along_mean_m']:+5.1f} +- {o['along_std_m']:4.1f}, "
              f"{o['cross_mean_m']:+5.1f} +- {o['cross_std_m']:4.1f} m")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
