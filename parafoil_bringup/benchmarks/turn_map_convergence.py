#!/usr/bin/env python3
"""How fast the online turn map absorbs a rigging asymmetry or a turn-response error (issue 16).

The controller's map psi_dot = -k da + b (parafoil_control TurnRateMap) is identified in flight.
A rigging asymmetry delta is a trim turn rate b = -k_true delta; a turn-response scale s makes
k_true = s k_nominal. For each default-campaign seed, the same flight is flown without the fault
and with it; reported: the identified b (or k / k without the fault) at touchdown, the time after
release at which the estimate first comes within 20 % (b) or 10 % (k) of its touchdown value, and
the time from which it stays there (the forgetting RLS keeps moving with the turns it sees).
Usage: python parafoil_bringup/benchmarks/turn_map_convergence.py [--runs 20] [--jobs 2]
Prints a table, last line JSON.
"""
import argparse
import json
from multiprocessing import Pool

import numpy as np
from parafoil_bringup.core import closed_loop
from parafoil_bringup.core.campaign import load_campaign, scenario

CASES = {"rigging +0.1": {"rigging_asymmetry": 0.1}, "rigging -0.1": {"rigging_asymmetry": -0.1},
         "turn scale 0.7": {"turn_rate_scale": 0.7}, "turn scale 1.3": {"turn_rate_scale": 1.3}}


def fly(seed, fault):
    import dataclasses

    from parafoil_control.core import ControllerGains, TrackingController
    scn = dataclasses.replace(scenario(load_campaign(), seed, "scp"), **fault)
    ctrl = TrackingController(ControllerGains(**scn.gains))
    trace = []
    res = closed_loop.run(scn, controller=ctrl, observer=lambda t, nav, g, sim: ctrl.map and trace.append(
        (t, ctrl.map.k, ctrl.map.b)))
    return res["miss_m"], np.array(trace)


def settle_time(trace, col, rel, first=False):
    """Time after which the estimate stays within rel of its final value (first=True: the first
    time it comes within rel of it)."""
    final = trace[-1, col]
    off = np.abs(trace[:, col] - final) > rel * max(abs(final), 1e-6)
    if first:
        return float(trace[np.argmin(off), 0])
    return float(trace[np.flatnonzero(off)[-1] + 1, 0]) if off.any() else float(trace[0, 0])


def one(args):
    seed, name = args
    miss0, base = fly(seed, {})
    miss, tr = fly(seed, CASES[name])
    col, rel = (2, 0.2) if name.startswith("rigging") else (1, 0.1)
    est = float(tr[-1, 2]) if col == 2 else float(tr[-1, 1] / base[-1, 1])
    return (name, seed, miss0, miss, est, settle_time(tr, col, rel), float(tr[-1, 0]),
            settle_time(tr, col, rel, first=True))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    jobs = [(s, c) for c in CASES for s in range(args.runs)]
    with Pool(args.jobs) as pool:
        rows = pool.map(one, jobs)
    out = {}
    print("| case | runs | identified at touchdown (median) | first within, median (s) | stays within after, "
          "median / p90 (s) | flight (s) | miss without / with the fault (median, m) |")
    print("|---|---|---|---|---|---|---|")
    for c in CASES:
        r = [x for x in rows if x[0] == c]
        est, settle, flight, first = (np.array([x[i] for x in r]) for i in (4, 5, 6, 7))
        m0, m1 = np.median([x[2] for x in r]), np.median([x[3] for x in r])
        what = "b (rad/s)" if c.startswith("rigging") else "k / k without the fault"
        print(f"| {c} | {len(r)} | {what} {np.median(est):+.3f} | {np.median(first):.0f} | {np.median(settle):.0f} / "
              f"{np.percentile(settle, 90):.0f} | {np.median(flight):.0f} | {m0:.2f} / {m1:.2f} |")
        key = c.replace(" ", "_").replace("+", "p").replace("-", "m").replace(".", "")
        out.update({f"{key}_identified_median": round(float(np.median(est)), 4),
                    f"{key}_settle_s_median": round(float(np.median(settle)), 1),
                    f"{key}_settle_s_p90": round(float(np.percentile(settle, 90)), 1),
                    f"{key}_first_within_s_median": round(float(np.median(first)), 1),
                    f"{key}_miss_ratio": round(float(m1 / m0), 3)})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
