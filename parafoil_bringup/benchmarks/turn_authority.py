#!/usr/bin/env python3
"""Miss against turn authority: one airframe flown with its asymmetric-brake coefficients scaled.

A trade study of the kind a GNC engineer runs before choosing a canopy or a winch: how much of a
campaign's miss the vehicle's turn authority sets. The campaign's vehicle (default: the heavy
canopy of campaign_paper.yaml) is written to --out once per factor with its yaw and roll control
derivatives (aero Cnda and Clda) multiplied by the factor, everything else unchanged, and flown
over the same --runs seeds with the same defaults (the guidance and control settings follow the
turn gain and time constant they identify in flight). Per factor: the identified turn gain k, the
miss, and the touchdown split along / across the landing heading (along > 0 = long); the same
against k in DIR/turn_authority.png.
Usage: python parafoil_bringup/benchmarks/turn_authority.py [--campaign FILE] [--factors 1 1.5 2 3]
       [--runs 120] [--jobs 2] [--out DIR]
Prints a table, last line JSON.
"""
import argparse
import copy
import json
import math
import os
from multiprocessing import Pool

import numpy as np
import yaml
from parafoil_bringup.core.campaign import CampaignError, config_path, load_campaign, scenario
from parafoil_bringup.core.closed_loop import run
from parafoil_sim.core.vehicle import VehicleError, read_vehicle_file

DEFAULT_CAMPAIGN = "campaign_paper.yaml"


def scaled_vehicle(base: dict, factor: float) -> dict:
    """The vehicle dict with its asymmetric-brake control derivatives times factor."""
    v = copy.deepcopy(base)
    v["name"] = f"{base['name']}_authority_x{factor:g}"
    v["aero"]["Cnda"] = factor * base["aero"]["Cnda"]
    v["aero"]["Clda"] = factor * base["aero"]["Clda"]
    return v


def plot(out, path_png):
    """Miss and touchdown scatter against the identified turn gain, one point per factor."""
    from parafoil_bringup.core import plots  # matplotlib with the Agg backend, as the campaign plots
    plt = plots.plt
    rows = list(out["factors"].items())
    k = [r["identified_k_rps"] for _, r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].plot(k, [r["median_miss_m"] for _, r in rows], "o-", label="median")
    ax[0].plot(k, [r["p95_miss_m"] for _, r in rows], "s--", label="p95")
    ax[0].set_ylabel("SCP miss [m]")
    ax[1].plot(k, [r["along_std_m"] for _, r in rows], "o-", label="along the landing heading")
    ax[1].plot(k, [r["across_std_m"] for _, r in rows], "s--", label="across")
    ax[1].set_ylabel("touchdown std [m]")
    for a in ax:
        for (f, r), kk in zip(rows, k):
            a.annotate(f"x{f}", (kk, 0), textcoords="offset points", xytext=(0, 4), ha="center", fontsize=8,
                       xycoords=("data", "axes fraction"))
        a.set_xlabel("identified turn gain k [rad/s]")
        a.set_ylim(bottom=0)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"{out['vehicle']} with its asymmetric-brake derivatives scaled, {out['campaign']}, "
                 f"{out['runs']} runs per factor")
    fig.tight_layout()
    fig.savefig(path_png, dpi=90)
    plt.close(fig)


def _one(job):
    factor, cfg, seed = job
    r = run(scenario(cfg, seed, "scp"))
    return (factor, r["miss_m"], r["touchdown_along_m"], r["touchdown_across_m"], r["heading_error_deg"],
            bool(r["flags"]), r["vehicle_scales"])


def main(argv=None):
    ap = argparse.ArgumentParser(prog="turn_authority", description=__doc__.splitlines()[0])
    ap.add_argument("--campaign", default=config_path(DEFAULT_CAMPAIGN), help="campaign YAML (its vehicle is scaled)")
    ap.add_argument("--factors", type=float, nargs="+", default=[1.0, 1.5, 2.0, 3.0])
    ap.add_argument("--runs", type=int, default=120)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=os.path.join("runs", "turn_authority"), help="where the vehicle files go")
    a = ap.parse_args(argv)
    if not all(f > 0.0 and math.isfinite(f) for f in a.factors):
        ap.error("--factors must be positive")
    try:   # a bad campaign or vehicle file is one line and exit code 2, as for montecarlo
        base = read_vehicle_file(load_campaign(a.campaign)["vehicle"])
    except (CampaignError, VehicleError) as e:
        ap.exit(2, f"turn_authority: {e}\n")
    os.makedirs(a.out, exist_ok=True)
    jobs = []
    for f in a.factors:
        v = scaled_vehicle(base, f)
        path = os.path.abspath(os.path.join(a.out, f"{v['name']}.yaml"))
        with open(path, "w") as fh:
            yaml.safe_dump(v, fh)
        cfg = load_campaign(a.campaign, overrides={"vehicle": path})   # read and checked once per factor
        jobs += [(f, cfg, s) for s in range(a.seed, a.seed + a.runs)]
    with Pool(a.jobs) as pool:
        res = pool.map(_one, jobs, chunksize=1)
    out = {"campaign": os.path.basename(a.campaign), "vehicle": base["name"], "runs": a.runs, "factors": {}}
    print(f"{base['name']}, {os.path.basename(a.campaign)}, {a.runs} runs per factor")
    print("factor | identified k rad/s (median) | SCP median / p95 m | along mean +- std m | across mean +- std m "
          "| heading median deg | flagged runs")
    for f in a.factors:
        rs = [r for r in res if r[0] == f]
        m, al, ac, h = (np.array([r[i] for r in rs]) for i in (1, 2, 3, 4))
        k = float(np.median([r[6][0] for r in rs if r[6]]))
        row = {"identified_k_rps": k, "median_miss_m": float(np.median(m)), "p95_miss_m": float(np.percentile(m, 95)),
               "along_mean_m": float(al.mean()), "along_std_m": float(al.std()), "across_mean_m": float(ac.mean()),
               "across_std_m": float(ac.std()), "median_heading_error_deg": float(np.median(h)),
               "flagged_runs": sum(r[5] for r in rs)}
        out["factors"][f"{f:g}"] = row
        print(f"x{f:g} | {k:.3f} | {row['median_miss_m']:.2f} / {row['p95_miss_m']:.2f} | {row['along_mean_m']:+.2f} "
              f"+- {row['along_std_m']:.2f} | {row['across_mean_m']:+.2f} +- {row['across_std_m']:.2f} | "
              f"{row['median_heading_error_deg']:.1f} | {row['flagged_runs']}")
    plot(out, os.path.join(a.out, "turn_authority.png"))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
