#!/usr/bin/env python3
"""Vehicles nobody tuned for: the same defaults fly parafoils the project has never flown.

Four vehicle files are written (to --out) from the Snowflake by the geometric scaling the bundled
heavy.yaml and medium.yaml state (parafoil_sim.core.vehicle.geometric_scaling), each with other
turn and glide coefficients and another actuator, so that no bundled vehicle's numbers carry over:

  small_40kg      k 2.5, 40 kg; a 0.15 s / 1.0 per s winch                    default campaign
  slow_winch      the Snowflake with a 0.4 s / 0.5 per s winch, CLds 0.3       default campaign
  glider_200kg    k 5.48, 200 kg; CD0 0.15 (L/D ~3.2), Cnda and Clda x 1.5     campaign_paper.yaml
  sluggish_800kg  k 8.5, 800 kg; Cnda and Clda x 0.6 (k ~0.08 rad/s), payload
                  drag 0.3 m^2, a 0.5 s / 0.3 per s winch                      campaign_paper.yaml

(the two small ones fly the default campaign: the paper's 3-6 m/s at 10 m, sheared to ~15 m/s at
1200 m, is stronger than their airspeed). Each is flown over --runs seeds with the SCP and with the
EM baseline; a table per vehicle, last line JSON.
Usage: python parafoil_bringup/benchmarks/unseen_vehicles.py [--runs 20] [--jobs 2] [--out DIR]
"""
import argparse
import json
import os
from multiprocessing import Pool

import numpy as np
import yaml
from parafoil_bringup.core.campaign import config_path, load_campaign, scenario
from parafoil_bringup.core.closed_loop import run
from parafoil_sim.core.vehicle import geometric_scaling, read_vehicle_file

PAPER = "campaign_paper.yaml"


def variants():
    """(name, vehicle dict, campaign file or None for the default)."""
    snow = read_vehicle_file("snowflake")
    out = []
    v = geometric_scaling(snow, 2.5, 40.0, "small_40kg")
    v["actuator"] = {"time_constant_s": 0.15, "rate_limit_per_s": 1.0}
    out.append((v["name"], v, None))
    v = geometric_scaling(snow, 1.0, snow["mass_kg"], "slow_winch")
    v["actuator"] = {"time_constant_s": 0.4, "rate_limit_per_s": 0.5}
    v["aero"]["CLds"] = 0.3
    out.append((v["name"], v, None))
    v = geometric_scaling(snow, 5.48, 200.0, "glider_200kg")
    v["aero"].update(CD0=0.15, Cnda=1.5 * v["aero"]["Cnda"], Clda=1.5 * v["aero"]["Clda"])
    v["actuator"] = {"time_constant_s": 0.2, "rate_limit_per_s": 0.8}
    out.append((v["name"], v, PAPER))
    v = geometric_scaling(snow, 8.5, 800.0, "sluggish_800kg")
    v["aero"].update(Cnda=0.6 * v["aero"]["Cnda"], Clda=0.6 * v["aero"]["Clda"])
    v["payload"] = {"drag_area_m2": 0.3}
    v["actuator"] = {"time_constant_s": 0.5, "rate_limit_per_s": 0.3}
    out.append((v["name"], v, PAPER))
    return out


def _one(job):
    name, path, camp, seed, guidance = job
    r = run(scenario(load_campaign(camp, overrides={"vehicle": path}), seed, guidance))
    return name, guidance, r["miss_m"], r["heading_error_deg"], r["flags"], r["vehicle_scales"]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="unseen_vehicles", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=os.path.join("runs", "unseen_vehicles"), help="where the vehicle files go")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    jobs, flown = [], variants()
    for name, v, camp in flown:
        path = os.path.abspath(os.path.join(a.out, f"{name}.yaml"))
        with open(path, "w") as f:
            yaml.safe_dump(v, f)
        camp = None if camp is None else config_path(camp)
        jobs += [(name, path, camp, s, g) for g in ("scp", "em") for s in range(a.seed, a.seed + a.runs)]
    with Pool(a.jobs) as pool:
        res = pool.map(_one, jobs, chunksize=1)
    out = {"runs": a.runs, "vehicles": {}}
    print("vehicle | identified k rad/s, tau s, V m/s | SCP median / p90 / max, heading median | EM median | EM / SCP "
          "| flagged runs")
    for name, _, camp in flown:
        row = {"campaign": camp or "default"}
        for g in ("scp", "em"):
            rs = [r for r in res if r[0] == name and r[1] == g]
            m, h = np.array([r[2] for r in rs]), np.array([r[3] for r in rs])
            row[g] = {"median_miss_m": float(np.median(m)), "p90_miss_m": float(np.percentile(m, 90)),
                      "max_miss_m": float(m.max()), "median_heading_error_deg": float(np.median(h)),
                      "flagged_runs": sum(bool(r[4]) for r in rs)}
        scales = next(r[5] for r in res if r[0] == name and r[1] == "scp")
        row["identified_k_rps"], row["identified_tau_s"], row["identified_speed_mps"] = scales[0], scales[2], scales[3]
        row["em_over_scp"] = row["em"]["median_miss_m"] / max(row["scp"]["median_miss_m"], 1e-9)
        out["vehicles"][name] = row
        s, e = row["scp"], row["em"]
        print(f"{name} | {scales[0]:.3f}, {scales[2]:.2f}, {scales[3]:.1f} | {s['median_miss_m']:.2f} / "
              f"{s['p90_miss_m']:.2f} / {s['max_miss_m']:.2f} m, {s['median_heading_error_deg']:.1f} deg | "
              f"{e['median_miss_m']:.2f} m | {row['em_over_scp']:.2f}x | {s['flagged_runs'] + e['flagged_runs']}")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
