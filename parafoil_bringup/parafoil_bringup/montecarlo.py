"""Monte-Carlo campaign on the 6-DOF plant: `ros2 run parafoil_bringup montecarlo --runs N ...`.

Both guidances fly the same dispersed scenarios (run k uses seed S + k for both). Writes
DIR/summary.json ({"runs": [...], "stats": {...}}; with --guidance both, "stats" holds one block
per guidance plus the EM/SCP ratios, and DIR/<guidance>/summary.json has the single-guidance
layout), DIR/dispersion_cdf.png, DIR/trajectories.png. The last line printed is the stats as JSON.
"""
import argparse
import json
import os
import sys
import time
from multiprocessing import get_context

from .core.campaign import CampaignError, load_campaign, scenario, statistics
from .core.closed_loop import run

KEEP_TRAJECTORIES = 5   # per guidance, for the trajectory plot (the rest would only cost memory)
RUN_KEYS = ("seed", "guidance", "miss_m", "heading_error_deg", "touchdown_vertical_mps", "touchdown_horizontal_mps",
            "touchdown_x_m", "touchdown_y_m", "flight_time_s", "wall_time_s", "scp_iterations_max",
            "solve_time_ms_median", "replans", "flags")


def _one(job):
    cfg, seed, guidance, keep = job
    try:
        r = run(scenario(cfg, seed, guidance))
    except Exception as e:  # a crashed run is a result (flagged), never a lost campaign
        return {"seed": seed, "guidance": guidance, "miss_m": float("nan"), "heading_error_deg": float("nan"),
                "touchdown_vertical_mps": float("nan"), "touchdown_horizontal_mps": float("nan"),
                "touchdown_x_m": float("nan"), "touchdown_y_m": float("nan"), "flight_time_s": 0.0,
                "wall_time_s": 0.0, "scp_iterations_max": 0, "solve_time_ms_median": 0.0, "replans": 0,
                "flags": [f"exception: {type(e).__name__}: {e}"], "trajectory": []}
    out = {k: r[k] for k in RUN_KEYS}
    out["trajectory"] = r["trajectory"] if keep else []
    return out


def _progress(total):
    try:
        from tqdm import tqdm
        return tqdm(total=total, unit="run", smoothing=0.05, file=sys.stderr)
    except ImportError:  # pragma: no cover - tqdm is a declared dependency
        return None


def main(argv=None):
    ap = argparse.ArgumentParser(prog="montecarlo", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=600)
    ap.add_argument("--guidance", choices=("scp", "em", "both"), default="both")
    ap.add_argument("--seed", type=int, default=0, help="first seed; run k uses seed + k")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--campaign", default=None, help="YAML campaign file: what it changes from "
                                                      "parafoil_bringup/config/campaign_default.yaml")
    ap.add_argument("--out", default=os.path.join(os.environ.get("PARAFOIL_ROOT", "."), "runs", "campaign"))
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.runs < 1 or args.jobs < 1:
        print("montecarlo: --runs and --jobs must be >= 1", file=sys.stderr)
        return 2
    try:
        cfg = load_campaign(args.campaign)
    except CampaignError as e:
        print(f"montecarlo: {e}", file=sys.stderr)
        return 2
    guidances = ("scp", "em") if args.guidance == "both" else (args.guidance,)
    os.makedirs(args.out, exist_ok=True)
    jobs = [(cfg, args.seed + k, g, k < KEEP_TRAJECTORIES) for g in guidances for k in range(args.runs)]
    print(f"montecarlo: {args.runs} runs x {', '.join(guidances)} on {args.jobs} processes, campaign "
          f"{args.campaign or 'default'}, out {args.out}", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    results, done = [], dict.fromkeys(guidances, 0)
    bar = None if args.no_progress else _progress(len(jobs))
    ctx = get_context("fork" if sys.platform.startswith("linux") else "spawn")
    with ctx.Pool(args.jobs) as pool:
        for r in pool.imap_unordered(_one, jobs, chunksize=1):
            results.append(r)
            done[r["guidance"]] += 1
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"{r['guidance']} last {r['miss_m']:.1f} m, n={done[r['guidance']]}")
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - t0
    by_g = {g: sorted((r for r in results if r["guidance"] == g), key=lambda r: r["seed"]) for g in guidances}
    stats = {}
    for g, runs in by_g.items():
        ok = [r for r in runs if r["miss_m"] == r["miss_m"]]  # NaN = crashed run, counted in flags
        st = statistics(ok)
        st["crashed_runs"] = len(runs) - len(ok)
        st["wall_time_s"] = sum(r["wall_time_s"] for r in runs) / args.jobs
        stats[g] = st
        os.makedirs(os.path.join(args.out, g), exist_ok=True)
        with open(os.path.join(args.out, g, "summary.json"), "w") as f:
            json.dump({"runs": [{k: v for k, v in r.items() if k != "trajectory"} for r in runs], "stats": st}, f,
                      indent=1)
    if len(guidances) == 2 and stats["scp"].get("median_miss_m"):
        stats["em_over_scp_median_miss"] = stats["em"]["median_miss_m"] / stats["scp"]["median_miss_m"]
    stats["campaign_wall_time_s"] = wall
    summary = {"campaign": cfg, "runs": [{k: v for k, v in r.items() if k != "trajectory"} for g in guidances
                                         for r in by_g[g]],
               "stats": stats if len(guidances) == 2 else {**stats[guidances[0]], "campaign_wall_time_s": wall}}
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    from .core.plots import campaign_plots
    campaign_plots(by_g, args.out)
    nan = float("nan")
    for g in guidances:
        s = {k: nan for k in ("median_miss_m", "p95_miss_m", "max_miss_m", "median_heading_error_deg")} | stats[g]
        s.setdefault("runs_with_flags", 0)
        if s["crashed_runs"] == args.runs:
            print(f"montecarlo: {g}: every run raised (see flags in {args.out}/{g}/summary.json)", file=sys.stderr)
        print(f"montecarlo: {g}: median miss (CEP50) {s['median_miss_m']:.1f} m, p95 "
              f"{s['p95_miss_m']:.1f} m, max {s['max_miss_m']:.1f} m, median heading error "
              f"{s['median_heading_error_deg']:.1f} deg, flagged {s['runs_with_flags']}, crashed {s['crashed_runs']}",
              file=sys.stderr)
    print(f"montecarlo: wall {wall:.0f} s; summary {os.path.join(args.out, 'summary.json')}, plots "
          f"dispersion_cdf.png trajectories.png", file=sys.stderr)
    flat = {"wall_time_s": round(wall, 1)}
    for g in guidances:
        for k in ("median_miss_m", "p95_miss_m", "max_miss_m", "median_heading_error_deg"):
            flat[f"{g}_{k}"] = round(stats[g].get(k, nan), 2)
        flat[f"{g}_crashed_runs"] = stats[g]["crashed_runs"]
    if "em_over_scp_median_miss" in stats:
        flat["em_over_scp_median_miss"] = round(stats["em_over_scp_median_miss"], 2)
    print(json.dumps(flat))
    return 1 if any(stats[g]["crashed_runs"] == args.runs for g in guidances) else 0


if __name__ == "__main__":
    sys.exit(main())
