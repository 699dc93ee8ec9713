"""Monte-Carlo campaign on the 6-DOF plant: `ros2 run parafoil_bringup montecarlo --runs N ...`.

Both guidances fly the same dispersed scenarios (run k uses seed S + k for both). Every finished
run is appended at once to DIR/runs.jsonl (fsynced; DIR/campaign.json says what the campaign is),
so a killed campaign loses at most the runs in flight and ``--resume`` continues it. From
runs.jsonl alone (``--summarize DIR`` redoes it): DIR/summary.json ({"runs": [...], "stats":
{...}}; with both guidances, "stats" holds one block per guidance plus the EM/SCP ratio, and
DIR/<guidance>/summary.json the single-guidance layout), DIR/dispersion_cdf.png,
DIR/trajectories.png. ``--compare A B``: two campaigns flown on the same seeds, paired seed by
seed (B - A with bootstrap intervals, core/comparison.py). Backends: ``local`` (this machine's
processes) or ``dask`` (a LocalCluster, or ``--scheduler tcp://host:8786``). The last line
printed is the figures as JSON.
"""
import argparse
import json
import math
import os
import signal
import sys
import time

from .core.campaign import CampaignError, campaign_cases, load_campaign, scenario, statistics
from .core.closed_loop import run
from .core.comparison import KEYS, comparison_line, paired_difference
from .core.executors import BACKENDS
from .core.run_log import CAMPAIGN_FILE, RUNS_FILE, RunLog, campaign_key, read_runs

KEEP_TRAJECTORIES = 5   # per guidance, for the trajectory plot (the rest would only cost disk)
RUN_KEYS = ("seed", "guidance", "miss_m", "heading_error_deg", "touchdown_vertical_mps", "touchdown_horizontal_mps",
            "touchdown_x_m", "touchdown_y_m", "touchdown_along_m", "touchdown_across_m", "flight_time_s", "wall_time_s",
            "scp_iterations_max", "solve_time_ms_median", "replans", "flags")
FIGURES = ("median_miss_m", "p95_miss_m", "max_miss_m", "median_heading_error_deg", "std_along_m", "std_across_m")


def campaign_jobs(cfg, guidance, seeds, keep_trajectories=0):
    """The jobs of one guidance's runs: (campaign, seed, guidance, keep trajectory?, campaign key)."""
    key = campaign_key(cfg, guidance)
    return [(cfg, s, guidance, k < keep_trajectories, key) for k, s in enumerate(seeds)]


def failed_run(job, reason):
    """The record of a run that produced no flight (it raised, or its worker died)."""
    cfg, seed, guidance, keep, key = job
    return {"seed": seed, "guidance": guidance, "miss_m": float("nan"), "heading_error_deg": float("nan"),
            "touchdown_vertical_mps": float("nan"), "touchdown_horizontal_mps": float("nan"),
            "touchdown_x_m": float("nan"), "touchdown_y_m": float("nan"), "touchdown_along_m": float("nan"),
            "touchdown_across_m": float("nan"), "flight_time_s": 0.0,
            "wall_time_s": 0.0, "scp_iterations_max": 0, "solve_time_ms_median": 0.0, "replans": 0,
            "flags": [reason], "campaign_key": key}


def _one(job):
    """One run (the function every backend executes): the job carries the campaign, not files."""
    cfg, seed, guidance, keep, key = job
    try:
        r = run(scenario(cfg, seed, guidance))
    except Exception as e:  # a crashed run is a result (flagged), never a lost campaign
        return failed_run(job, f"exception: {type(e).__name__}: {e}")
    out = {k: r[k] for k in RUN_KEYS}
    out["campaign_key"] = key
    if keep:
        out["trajectory"] = r["trajectory"]
    return out


def _progress(total, initial):
    try:
        from tqdm import tqdm
        return tqdm(total=total, initial=initial, unit="run", smoothing=0.05, file=sys.stderr)
    except ImportError:  # pragma: no cover - tqdm is a declared dependency
        return None


def summarize(out_dir, wall_time_s=None):
    """summary.json, per-guidance summaries and plots from DIR/campaign.json + DIR/runs.jsonl alone.
    Returns (stats, flat figures, crashed_everything)."""
    with open(os.path.join(out_dir, CAMPAIGN_FILE)) as f:
        meta = json.load(f)
    records, warnings = read_runs(os.path.join(out_dir, RUNS_FILE))
    for w in warnings:
        print(f"montecarlo: warning: {w}", file=sys.stderr)
    guidances, keys = meta["guidances"], meta["keys"]
    wanted = {(g, meta["seed"] + k) for g in guidances for k in range(meta["runs"])}
    latest = {}
    for r in records:   # the campaign's runs, once each (a resumed run's last record wins)
        if r.get("campaign_key") == keys.get(r.get("guidance")) and (r["guidance"], r["seed"]) in wanted:
            latest[(r["guidance"], r["seed"])] = r
    by_g = {g: sorted((r for (gg, _), r in latest.items() if gg == g), key=lambda r: r["seed"]) for g in guidances}
    stats = {}
    for g, runs in by_g.items():
        ok = [r for r in runs if r["miss_m"] == r["miss_m"]]  # NaN = crashed run, counted in flags
        st = statistics(ok)
        st.update(crashed_runs=len(runs) - len(ok), missing_runs=meta["runs"] - len(runs),
                  wall_time_s=sum(r["wall_time_s"] for r in runs) / meta["jobs"])
        stats[g] = st
        os.makedirs(os.path.join(out_dir, g), exist_ok=True)
        with open(os.path.join(out_dir, g, "summary.json"), "w") as f:
            json.dump({"runs": [_public(r) for r in runs], "stats": st}, f, indent=1)
    if len(guidances) == 2 and stats["scp"].get("median_miss_m"):
        stats["em_over_scp_median_miss"] = stats["em"]["median_miss_m"] / stats["scp"]["median_miss_m"]
    if wall_time_s is not None:
        stats["campaign_wall_time_s"] = wall_time_s
    summary = {"campaign": meta["campaign"], "runs": [_public(r) for g in guidances for r in by_g[g]],
               "stats": stats if len(guidances) == 2 else {**stats[guidances[0]],
                                                             **({"campaign_wall_time_s": wall_time_s}
                                                                if wall_time_s is not None else {})}}
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    from .core.plots import campaign_plots, convergence_plots
    campaign_plots(by_g, out_dir)
    convergence_plots(by_g, out_dir)
    nan = float("nan")
    for g in guidances:
        s = dict.fromkeys(FIGURES, nan) | {"runs_with_flags": 0} | stats[g]
        if s["crashed_runs"] == meta["runs"]:
            print(f"montecarlo: {g}: every run raised (see flags in {out_dir}/{g}/summary.json)", file=sys.stderr)
        split = "" if not math.isfinite(s["std_along_m"]) else (   # runs logged before the split: none
            f", along {s['mean_along_m']:+.1f} +- {s['std_along_m']:.1f} m, across {s['mean_across_m']:+.1f} +- "
            f"{s['std_across_m']:.1f} m")
        print(f"montecarlo: {g}: median miss (CEP50) {s['median_miss_m']:.1f} m, p95 {s['p95_miss_m']:.1f} m, max "
              f"{s['max_miss_m']:.1f} m, median heading error {s['median_heading_error_deg']:.1f} deg{split}, flagged "
              f"{s['runs_with_flags']}, crashed {s['crashed_runs']}, missing {s['missing_runs']}", file=sys.stderr)
    flat = {} if wall_time_s is None else {"wall_time_s": round(wall_time_s, 1)}
    for g in guidances:
        for k in FIGURES:
            flat[f"{g}_{k}"] = round(stats[g].get(k, nan), 2)
        flat[f"{g}_crashed_runs"] = stats[g]["crashed_runs"]
    if "em_over_scp_median_miss" in stats:
        flat["em_over_scp_median_miss"] = round(stats["em_over_scp_median_miss"], 2)
    return stats, flat, any(stats[g]["crashed_runs"] == meta["runs"] for g in guidances)


def _public(r):
    return {k: v for k, v in r.items() if k not in ("trajectory", "campaign_key")}


def _stop_on_signals():
    def handler(signum, frame):
        raise KeyboardInterrupt(signal.Signals(signum).name)
    signal.signal(signal.SIGTERM, handler)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="montecarlo", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=600)
    ap.add_argument("--guidance", choices=("scp", "em", "both"), default="both")
    ap.add_argument("--seed", type=int, default=0, help="first seed; run k uses seed + k")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="worker processes")
    ap.add_argument("--backend", choices=sorted(BACKENDS), default="local")
    ap.add_argument("--scheduler", default=None, help="dask scheduler address (default: a LocalCluster of --jobs)")
    ap.add_argument("--campaign", default=None, help="YAML campaign file: what it changes from "
                                                      "parafoil_bringup/config/campaign_default.yaml")
    ap.add_argument("--out", default=os.path.join(os.environ.get("PARAFOIL_ROOT", "."), "runs", "campaign"))
    ap.add_argument("--resume", action="store_true", help="skip the runs DIR/runs.jsonl already holds for this "
                                                          "campaign and guidance")
    ap.add_argument("--summarize", metavar="DIR", default=None, help="only recompute summary and plots of DIR")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--compare", nargs=2, metavar=("A", "B"), default=None,
                    help="only compare two campaign directories flown on the same seeds (B - A, paired per seed)")
    args = ap.parse_args(argv)
    if args.compare:
        return compare(*args.compare)
    if args.summarize:
        try:
            _, flat, crashed = summarize(args.summarize)
        except (OSError, ValueError, KeyError) as e:
            print(f"montecarlo: cannot summarize {args.summarize}: {type(e).__name__}: {e}", file=sys.stderr)
            return 2
        print(json.dumps(flat))
        return 1 if crashed else 0
    if args.runs < 1 or args.jobs < 1:
        print("montecarlo: --runs and --jobs must be >= 1", file=sys.stderr)
        return 2
    if args.scheduler and args.backend != "dask":
        print("montecarlo: --scheduler goes with --backend dask", file=sys.stderr)
        return 2
    try:
        cases = campaign_cases(args.campaign)
        cfgs = ({name: load_campaign(args.campaign, overrides) for name, overrides in cases.items()} if cases
                else {None: load_campaign(args.campaign)})
    except CampaignError as e:
        print(f"montecarlo: {e}", file=sys.stderr)
        return 2
    _stop_on_signals()
    results = {}
    for name, cfg in cfgs.items():
        out = args.out if name is None else os.path.join(args.out, name)
        results[name] = _campaign(cfg, args, out, name)
        if results[name][3]:   # interrupted
            break
    if cases:
        flat = _cases_table(results, args.out)
    else:
        flat = results[None][1]
    print(json.dumps(flat))
    if any(r[3] for r in results.values()):
        return 130
    return 1 if any(r[2] for r in results.values()) else 0


def compare(dir_a, dir_b):
    """Paired comparison of two campaign directories (their runs.jsonl): one line per guidance and
    figure on stderr, the figures as JSON last on stdout. Exit 2 if a directory holds no runs or
    the two share no seed."""
    runs = []
    for d in (dir_a, dir_b):
        path = os.path.join(d, RUNS_FILE)
        if not os.path.isfile(path):
            print(f"montecarlo: cannot compare: {path} does not exist", file=sys.stderr)
            return 2
        records, warnings = read_runs(path)
        for w in warnings:
            print(f"montecarlo: warning: {w}", file=sys.stderr)
        runs.append(records)
    flat = {}
    for g in sorted({r.get("guidance") for r in runs[0]} & {r.get("guidance") for r in runs[1]} - {None}):
        for key in KEYS:
            c = paired_difference(runs[0], runs[1], guidance=g, key=key)
            if c is not None:
                print("montecarlo: " + comparison_line(c), file=sys.stderr)
                flat[f"{g}_{key}"] = {k: (round(v, 3) if isinstance(v, float) else [round(x, 3) for x in v]
                                          if isinstance(v, list) else v)
                                      for k, v in c.items() if k not in ("guidance", "key")}
    if not flat:
        print(f"montecarlo: cannot compare: {dir_a} and {dir_b} share no seed of any guidance", file=sys.stderr)
        return 2
    print(json.dumps(flat))
    return 0


def _cases_table(results, out_dir):
    """DIR/cases.md and DIR/cases.json: per case and guidance, the figures against the first case
    (the baseline), crashes, and how many runs were flagged with a fault."""
    names = list(results)
    base = names[0]
    rows, flat, nan = [], {}, float("nan")
    for name in names:
        for g, st in results[name][0].items():
            if not isinstance(st, dict):     # (the EM/SCP ratio)
                continue
            b = results[base][0].get(g, {})
            ratio = st.get("median_miss_m", nan) / b["median_miss_m"] if b.get("median_miss_m") else nan
            rows.append(f"| {name} | {g} | {st.get('runs', 0)} | {st.get('median_miss_m', nan):.2f} | "
                        f"{st.get('p95_miss_m', nan):.2f} | {st.get('max_miss_m', nan):.2f} | "
                        f"{ratio:.2f} | {st.get('runs_with_flags', 0)} | {st.get('crashed_runs', 0)} |")
            for k in ("median_miss_m", "p95_miss_m", "max_miss_m"):
                flat[f"{name}_{g}_{k}"] = round(st.get(k, nan), 2)
            flat[f"{name}_{g}_median_over_{base}"] = round(ratio, 3)
            flat[f"{name}_{g}_crashed_runs"] = st.get("crashed_runs", 0)
            flat[f"{name}_{g}_flagged_runs"] = st.get("runs_with_flags", 0)
    table = ["| case | guidance | runs | median miss (m) | p95 (m) | max (m) | median / " + base +
             " | runs flagged | crashed |", "|---|---|---|---|---|---|---|---|---|"] + rows
    with open(os.path.join(out_dir, "cases.md"), "w") as f:
        f.write("\n".join(table) + "\n")
    with open(os.path.join(out_dir, "cases.json"), "w") as f:
        json.dump(flat, f, indent=1)
    print("\n".join(table), file=sys.stderr)
    return flat


def _campaign(cfg, args, out_dir, name=None):
    """One campaign (one case of a multi-case file) into out_dir: (stats, flat figures, crashed, interrupted)."""
    guidances = ("scp", "em") if args.guidance == "both" else (args.guidance,)
    keys = {g: campaign_key(cfg, g) for g in guidances}
    os.makedirs(out_dir, exist_ok=True)
    runs_path = os.path.join(out_dir, RUNS_FILE)
    done = set()
    if args.resume:
        records, warnings = read_runs(runs_path)
        for w in warnings:
            print(f"montecarlo: warning: {w}", file=sys.stderr)
        done = {(r["guidance"], r["seed"]) for r in records if r.get("campaign_key") == keys.get(r.get("guidance"))}
    with open(os.path.join(out_dir, CAMPAIGN_FILE), "w") as f:
        json.dump({"campaign": cfg, "guidances": list(guidances), "seed": args.seed, "runs": args.runs,
                   "jobs": args.jobs, "keys": keys}, f, indent=1)
    jobs = [j for g in guidances for j in campaign_jobs(cfg, g, range(args.seed, args.seed + args.runs),
                                                          KEEP_TRAJECTORIES) if (g, j[1]) not in done]
    label = (args.campaign or "default") + (f" case {name}" if name else "")
    print(f"montecarlo: {args.runs} runs x {', '.join(guidances)} on {args.jobs} {args.backend} workers, campaign "
          f"{label}, out {out_dir}" + (f"; resuming: {len(done)} runs already done"
                                       if args.resume else ""), file=sys.stderr, flush=True)
    log = RunLog(runs_path, resume=args.resume)
    t0 = time.perf_counter()
    bar = None if args.no_progress else _progress(len(guidances) * args.runs, len(done))
    backend = BACKENDS[args.backend]
    extra = {"scheduler": args.scheduler} if args.backend == "dask" else {}
    interrupted = False
    try:
        for r in backend(_one, jobs, args.jobs, failed_run, **extra):
            log.append(r)
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"{r['guidance']} seed {r['seed']}: {r['miss_m']:.1f} m")
    except KeyboardInterrupt as e:
        interrupted = True
        print(f"montecarlo: interrupted ({e or 'SIGINT'}): finished runs are in {runs_path}; continue with "
              f"--resume", file=sys.stderr)
    finally:
        log.close()
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - t0
    stats, flat, crashed = summarize(out_dir, wall)   # stats: one block per guidance
    print(f"montecarlo: wall {wall:.0f} s; {runs_path}, summary.json, dispersion_cdf.png, convergence.png, "
          "solver.png, trajectories.png", file=sys.stderr)
    return stats, flat, crashed, interrupted


if __name__ == "__main__":
    sys.exit(main())
