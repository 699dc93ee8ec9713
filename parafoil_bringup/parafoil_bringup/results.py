"""`make results`: the figures page, regenerated. Runs each benchmark and campaign below, keeps the
JSON line it prints last (with the date, commit and command), and writes results.json and
results.md from them. Nothing on the page is typed by hand.

    python -m parafoil_bringup.results                 # full: 600-run campaigns, into docs/
    python -m parafoil_bringup.results --quick         # minutes: small campaigns, into runs/results_quick/
    python -m parafoil_bringup.results --only land     # one figure again, merged into the existing file

`--quick` never writes docs/ (its small samples are not the published figures) unless --out says so.
"""
import argparse
import datetime
import json
import os
import shlex
import subprocess
import sys
import time

import numpy as np

ROOT = os.environ.get("PARAFOIL_ROOT", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DOCS = os.path.join(ROOT, "docs")
RESULTS_JSON = "results.json"
MC = ["ros2", "run", "parafoil_bringup", "montecarlo", "--guidance", "both", "--jobs", "2", "--no-progress"]
CAMPAIGNS = {   # figure id -> (campaign file or None for the default, title)
    "campaign_snowflake": (None, "Snowflake (2.4 kg), default campaign: 500 m, sheared veering wind, light turbulence"),
    "campaign_heavy_wind_known": ("parafoil_bringup/config/campaign_paper_wind_known.yaml",
                                  "Heavy (1555 kg), the paper's experiment, wind known"),
    "campaign_heavy_forecast": ("parafoil_bringup/config/campaign_paper.yaml",
                                "Heavy (1555 kg), the paper's experiment, forecast wind, gusts unknown"),
}


def _figures(quick):
    """id -> (title, command). The command prints one JSON line last."""
    py = sys.executable
    runs = "8" if quick else "600"
    figs = {
        "land": ("`make land`: the default mission through the four ROS processes, seed 1",
                 ["ros2", "run", "parafoil_bringup", "land", "--seed", "1"]),
        "bench_scp": ("SCP guidance benchmark (N = 35)",
                      [py, "parafoil_guidance/benchmarks/bench_scp.py"] +
                      (["--cases", "20", "--naive-cases", "2", "--keep-out-cases", "5", "--fresh-cases", "2"]
                       if quick else [])),
        "bench_plant": ("6-DOF plant, 200 s at 100 Hz, light turbulence",
                        [py, "parafoil_sim/benchmarks/bench_plant.py"]),
        "derived_settings": ("Settings derived from the identified vehicle (seed 0)",
                             [py, "parafoil_bringup/benchmarks/derived_settings.py"]),
    }
    for fid, (campaign, title) in CAMPAIGNS.items():
        out = os.path.join("runs", "results_quick" if quick else "results", fid)
        figs[fid] = (title, MC + ["--runs", runs, "--out", out] + (["--campaign", campaign] if campaign else []))
    return figs


def commit():
    def git(*a):
        return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    c = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return c + ("-dirty" if dirty else "")


def last_json_line(text):
    for line in reversed(text.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    return None


def miss_percentiles(out_dir, guidance="scp"):
    """p1..p99 of a campaign's miss (m), from its runs.jsonl: where a single flight stands."""
    from .core.run_log import RUNS_FILE, read_runs
    records, _ = read_runs(os.path.join(out_dir, RUNS_FILE))
    miss = np.array([r["miss_m"] for r in records if r.get("guidance") == guidance], dtype=float)
    miss = miss[np.isfinite(miss)]
    return ([round(float(v), 3) for v in np.percentile(miss, np.arange(1, 100))] if miss.size else []), int(miss.size)


def percentile_of(value, percentiles):
    """The percentile (0-100) of value among a campaign whose p1..p99 are given."""
    p = np.asarray(percentiles, dtype=float)
    if p.size != 99 or not np.isfinite(value):
        return None
    return float(np.interp(value, p, np.arange(1, 100), left=0.0, right=100.0))


def run_figure(fid, title, cmd):
    t0 = time.monotonic()
    if "--out" in cmd:   # a campaign's directory is this page's: flown afresh, never resumed
        import shutil
        shutil.rmtree(os.path.join(ROOT, cmd[cmd.index("--out") + 1]), ignore_errors=True)
    print(f"results: {fid}: {shlex.join(cmd)}", file=sys.stderr, flush=True)
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    figures = last_json_line(proc.stdout)
    if figures is None:
        raise RuntimeError(f"{fid}: no JSON line (exit {proc.returncode}): {proc.stderr.strip()[-500:]}")
    shown = ["python" if c == sys.executable else c for c in cmd]
    entry = {"title": title, "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
             "commit": commit(), "command": shlex.join(shown), "wall_s": round(time.monotonic() - t0, 1),
             "exit_code": proc.returncode, "figures": figures}
    if fid.startswith("campaign_"):
        out_dir = os.path.join(ROOT, cmd[cmd.index("--out") + 1])
        entry["scp_miss_percentiles_m"], entry["scp_runs"] = miss_percentiles(out_dir)
    return entry


# ------------------------------------------------------------------ rendering
def _f(v, nd=1):
    return "n/a" if v is None else f"{v:.{nd}f}" if isinstance(v, float) else str(v)


def _campaign_rows(fig):
    rows = ["| guidance | median miss | p95 | max | heading median | touchdown std along / across |",
            "|---|---|---|---|---|---|"]
    for g in ("scp", "em"):
        if f"{g}_median_miss_m" in fig:
            rows.append(f"| {g.upper()} | {_f(fig[f'{g}_median_miss_m'], 2)} m | {_f(fig[f'{g}_p95_miss_m'], 2)} m | "
                        f"{_f(fig[f'{g}_max_miss_m'], 1)} m | {_f(fig[f'{g}_median_heading_error_deg'], 1)} deg | "
                        f"{_f(fig.get(f'{g}_std_along_m'), 1)} / {_f(fig.get(f'{g}_std_across_m'), 1)} m |")
    if "em_over_scp_median_miss" in fig:
        rows.append(f"\nEM median miss / SCP median miss: {_f(fig['em_over_scp_median_miss'], 2)}; "
                    f"campaign wall time {_f(fig.get('wall_time_s'), 0)} s (`--jobs 2`).")
    return rows


def _kv_rows(fig, keys):
    rows = ["| figure | value |", "|---|---|"]
    for k in keys:
        if k in fig:
            rows.append(f"| `{k}` | {_f(fig[k], 3) if isinstance(fig[k], float) else fig[k]} |")
    return rows


RENDER_KEYS = {
    "land": ["miss_m", "heading_error_deg", "flight_time_s", "wall_time_s", "real_time_factor", "total_wall_time_s",
             "cpu_s", "bag_size_bytes"],
    "bench_scp": ["cases", "per_iteration_ms_median", "cold_ms_median", "cold_ms_p99", "warm_ms_median",
                  "iterations_median", "converged_fraction", "multi_start_fraction", "in_flight_warm_cost_ratio_median",
                  "naive_over_fast_ratio", "keep_out_ms_median", "keep_out_stays_out", "fresh_process_cold_ms_median"],
    "bench_plant": ["compiled_real_time_factor", "reference_real_time_factor", "speedup"],
}


def render(results, mode):
    flag = " --quick" if mode == "quick" else ""
    out = ["# Measured results", "",
           f"The current figures, written by `python -m parafoil_bringup.results{flag}`"
           " from the JSON line each command prints last (`make results`; `make results-quick` for a "
           "minutes-long check). Do not edit by hand: run it again. How each figure came to be, and the "
           "studies behind the defaults: [history.md](history.md) and git.", ""]
    if mode == "quick":
        out += ["**Quick mode: small samples (8-run campaigns), a check that the page regenerates; "
                "not the published figures.**", ""]
    for fid, e in results.items():
        fig = e["figures"]
        out += [f"## {e['title']}", "", f"{e['date']}, commit `{e['commit']}`, {e['wall_s']:.0f} s wall:", "",
                f"    {e['command']}", ""]
        if fid.startswith("campaign_"):
            out += _campaign_rows(fig)
        elif fid == "derived_settings":
            out += _derived_rows(fig)
        else:
            keys = RENDER_KEYS.get(fid) or [k for k, v in fig.items() if isinstance(v, (int, float))][:12]
            out += _kv_rows(fig, keys)
        out.append("")
    return "\n".join(out)


DERIVED_COLUMNS = [   # (header, section, key, scale, digits)
    ("k (rad/s)", "scales", "turn_gain_rps", 1, 3), ("tau (s)", "scales", "turn_time_constant_s", 1, 2),
    ("V (m/s)", "scales", "speed_mps", 1, 1), ("sink (m/s)", "scales", "sink_rate_mps", 1, 2),
    ("plan turn rate (rad/s)", "guidance", "max_turn_rate_rps", 1, 3), ("replan every (s)", "guidance",
     "replan_period_s", 1, 1), ("k_heading (1/s)", "control", "k_heading", 1, 2),
    ("flare (m)", "control", "flare_altitude_m", 1, 1), ("EM loiter (m)", "em", "loiter_radius_m", 1, 0),
]


def _derived_rows(fig):
    rows = ["| vehicle | R = V / k (m) | " + " | ".join(h for h, *_ in DERIVED_COLUMNS) + " |",
            "|---" * (len(DERIVED_COLUMNS) + 2) + "|"]
    for name, v in fig.items():
        if not isinstance(v, dict) or "scales" not in v:
            continue
        sc = v["scales"]
        radius = sc["speed_mps"] / sc["turn_gain_rps"]
        cells = [f"{v.get(sec, {}).get(key, float('nan')) * scale:.{nd}f}"
                 for _, sec, key, scale, nd in DERIVED_COLUMNS]
        rows.append(f"| {name} | {radius:.0f} | " + " | ".join(cells) + " |")
    return rows


README_BEGIN = "<!-- figures: written by `python -m parafoil_bringup.results`; do not edit -->"
README_END = "<!-- /figures -->"


def readme_block(results):
    """The README's figures table, from results.json's figures (the test checks the README holds it)."""
    rows = ["| figure (runs) | SCP | EM baseline | measured |", "|---|---|---|---|"]
    for fid, label in (("campaign_snowflake", "Snowflake, default campaign"),
                       ("campaign_heavy_wind_known", "Heavy, paper experiment, wind known"),
                       ("campaign_heavy_forecast", "Heavy, paper experiment, forecast wind")):
        e = results.get(fid)
        if not e:
            continue
        fig = e["figures"]
        cell = {g: (f"{fig[g + '_median_miss_m']:.1f} / {fig[g + '_p95_miss_m']:.1f} m"
                    if g + "_median_miss_m" in fig else "n/a") for g in ("scp", "em")}
        rows.append(f"| {label}: median / p95 miss ({e.get('scp_runs', '?')}) | {cell['scp']} | {cell['em']} | "
                    f"{e['date']}, `{e['commit']}` |")
    e = results.get("bench_scp")
    if e:
        fig = e["figures"]
        rows.append(f"| SCP solve, N = 35: per iteration / cold plan / warm replan (median, {fig.get('cases')}"
                    " cases) | "
                    f"{fig['per_iteration_ms_median']:.2f} / {fig['cold_ms_median']:.1f} / "
                    f"{fig['warm_ms_median']:.1f} ms | | {e['date']}, `{e['commit']}` |")
    e = results.get("land")
    if e:
        fig = e["figures"]
        rows.append(f"| `make land`: miss; flight wall time for {fig['flight_time_s']:.0f} s (x real time) | "
                    f"{fig['miss_m']:.1f} m; {fig['wall_time_s']:.1f} s (x{fig['real_time_factor']:.1f}) | | "
                    f"{e['date']}, `{e['commit']}` |")
    return "\n".join(rows)


def update_readme(results, path=None):
    path = path or os.path.join(ROOT, "README.md")
    with open(path) as f:
        text = f.read()
    i, j = text.index(README_BEGIN) + len(README_BEGIN), text.index(README_END)
    with open(path, "w") as f:
        f.write(text[:i] + "\n" + readme_block(results) + "\n" + text[j:])


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError):
        return {}


def campaign_context(miss_m, results_path=None, fid="campaign_snowflake"):
    """One line placing a flight's miss in the default campaign, from the figures page (docs/
    results.json unless given); None when the page has no such campaign."""
    e = load(results_path or os.path.join(DOCS, RESULTS_JSON)).get("figures", {}).get(fid)
    if not e:
        return None
    fig = e["figures"]
    pct = percentile_of(miss_m, e.get("scp_miss_percentiles_m", []))
    where = f", this run is at the {pct:.0f}th percentile" if pct is not None else ""
    return (f"{miss_m:.1f} m; default campaign ({e.get('scp_runs', '?')} runs at {e['commit']}) median "
            f"{fig['scp_median_miss_m']:.1f} m, p95 {fig['scp_p95_miss_m']:.1f} m{where}")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="results", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small samples, minutes (default output runs/results_quick)")
    ap.add_argument("--only", nargs="+", default=None, help="figure ids to run again (the others are kept)")
    ap.add_argument("--out", default=None, help="directory for results.json and results.md")
    ap.add_argument("--list", action="store_true", help="print the figure ids and commands")
    args = ap.parse_args(argv)
    figs = _figures(args.quick)
    if args.list:
        for fid, (_, cmd) in figs.items():
            print(f"{fid}: {shlex.join(cmd)}")
        return 0
    unknown = set(args.only or ()) - set(figs)
    if unknown:
        print(f"results: unknown figure ids {sorted(unknown)} (known: {sorted(figs)})", file=sys.stderr)
        return 2
    out = args.out or (os.path.join(ROOT, "runs", "results_quick") if args.quick else DOCS)
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, RESULTS_JSON)
    results = load(path).get("figures", {}) if args.only else {}
    failed = []
    for fid, (title, cmd) in figs.items():
        if args.only and fid not in args.only:
            continue
        try:
            results[fid] = run_figure(fid, title, cmd)
        except RuntimeError as e:
            print(f"results: {e}", file=sys.stderr)
            failed.append(fid)
    ordered = {fid: results[fid] for fid in figs if fid in results}
    mode = "quick" if args.quick else "full"
    with open(path, "w") as f:
        json.dump({"mode": mode, "figures": ordered}, f, indent=1)
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write(render(ordered, mode))
    if os.path.abspath(out) == os.path.abspath(DOCS):
        update_readme(ordered)
    summary = {"mode": mode, "out": out, "figures": len(ordered), "failed": failed,
               "words": len(open(os.path.join(out, "results.md")).read().split())}
    print(json.dumps(summary))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
