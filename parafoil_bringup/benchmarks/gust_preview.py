#!/usr/bin/env python3
"""How much of the turbulent miss is the gusts' unpredictability: the SCP guidance given a preview
of the gusts it will meet, against the same guidance as flown (no preview).

The Dryden filters are driven by white noise indexed by time, and their parameters depend on
the altitude and airspeed only, both nearly the same whatever the horizontal path. So the gust
met at an altitude is nearly the same from one flight of a seed to the next. Pass 1 flies the
scenario as usual and records the gust (the plant's `gust_enu`) against altitude. Pass k + 1
plans with the known mean profile plus the gust recorded in pass k as a wind profile over
altitude: a preview of the whole future gust field, from the horizontal gust only (the
vertical gust is left to the measured sink rate, as in flight). The in-flight gust estimate is
off on the preview passes, since its job is what the preview now does. The landing heading is
the scenario's (into the mean ground wind).

A second, causal reference replaces the in-flight gust estimate by the true current gust (the
future still unknown): the gap between it and the flown miss is the estimator's share.

The preview is a non-causal reference, not a guidance: the gap between its miss and the flown miss is what
knowing the future gusts would be worth, and what no causal guidance can fully close.

--known-above Z1,Z2,... (m): for each height, one more flight whose guidance knows the gusts of pass 1
above it (the preview) and only the mean profile below, with the in-flight gust estimate on (above,
it sees the preview's error only). It asks how late the gusts must be known for a target: the miss
that stays when only the gusts of the last Z / sink seconds are unknown is what the guidance and
control leave to those seconds, whatever the estimator.
Usage: python parafoil_bringup/benchmarks/gust_preview.py [--runs 100] [--passes 2] [--campaign FILE]
[--known-above Z1,Z2,...] [--out DIR]. Prints a table, writes DIR/dispersion_cdf.png (landings and miss
CDFs of the flown, current-gust and first preview runs), last line JSON.
"""
import argparse
import json
import os
from multiprocessing import Pool

import numpy as np
from parafoil_bringup.core.campaign import load_campaign, scenario
from parafoil_bringup.core.closed_loop import known_wind, run, truth_wind
from parafoil_bringup.core.plots import campaign_plots
from parafoil_common.core import WindProfile


def preview_profile(scn, record):
    """Known mean profile + the gust a flight met, as a wind profile over altitude. record:
    (altitude, gust east, gust north) samples (gust_recorder). The Dryden filters are driven by
    white noise indexed by time and their parameters depend on altitude and airspeed only, so the
    gust met at an altitude is nearly the same from one flight of a seed to the next."""
    z, ge, gn = (np.array(c) for c in zip(*record))
    order = np.argsort(z)
    z, ge, gn = z[order], ge[order], gn[order]
    keep = np.concatenate([[True], np.diff(z) > 1e-3])
    z, ge, gn = z[keep], ge[keep], gn[keep]
    mean = known_wind(scn, truth_wind(scn))
    w = np.array([mean(h) for h in z])
    top = max(float(mean.altitude_m[-1]), float(z[-1]) + 1.0)
    w_top = mean(top)
    return WindProfile(np.append(z, top), np.append(w[:, 0] + ge, w_top[0]), np.append(w[:, 1] + gn, w_top[1]))


def known_above(preview: WindProfile, scn, z_m: float) -> WindProfile:
    """The preview above z_m (m), the scenario's known mean profile below it: a guidance that knew
    every gust met above z_m and none below."""
    z = preview.altitude_m
    mean = known_wind(scn, truth_wind(scn))(z)
    keep = z >= z_m
    return WindProfile(z, np.where(keep, preview.east_mps, mean[:, 0]), np.where(keep, preview.north_mps, mean[:, 1]))


def gust_recorder(record):
    """Observer appending (truth altitude, gust east, gust north) at every control step."""
    def observe(t, nav, guidance, sim):
        record.append((float(sim.truth()["position_m"][2]), *map(float, sim.wind.gust_enu[:2])))
    return observe


def current_gust_run(scn):
    """Causal reference: the estimator's gust state is replaced by the true current horizontal
    gust at every control step (known now, predicted to decay as the estimator predicts)."""
    def observe(t, nav, replanner, sim):
        est = replanner.wind_estimator
        if est.x is not None:
            est.x[2:] = sim.wind.gust_enu[:2]

    return run(scn, observer=observe)


# the Snowflake's trim, the default campaign's vehicle: airspeed as published (Yakimenko 2015, Table 5.3,
# snowflake.yaml), sink as the campaigns identify it; used when no run identified a vehicle
SNOWFLAKE_AIRSPEED_MPS, SNOWFLAKE_SINK_MPS = 7.3, 3.1


def unpredictable_displacement(seeds=1000, last_s=8.0, start_m=100.0, sink_mps=SNOWFLAKE_SINK_MPS,
                               airspeed_mps=SNOWFLAKE_AIRSPEED_MPS,
                               tau_s=None, level="light"):
    """(std along, std across the mean wind, median magnitude), m: the touchdown displacement the
    gust innovation over the last `last_s` seconds causes, integral of g(t) - g(t0) exp(-(t - t0)
    / tau_s): the part of the gust a guidance that knows the present gust (and predicts the
    estimator's decay; tau_s None = the estimator's: its correlation length over the airspeed)
    cannot know. The plant's own
    two-band Dryden field, descending at the sink rate."""
    from parafoil_guidance.core.wind_estimator import WindEstimatorSettings
    from parafoil_sim.core.environment.wind import TurbulenceSettings, WindField, power_law_profile
    tau_s = WindEstimatorSettings().gust_length_m / airspeed_mps if tau_s is None else tau_s
    steady = power_law_profile(2.0, 0.0)
    dt = 0.05
    out = []
    for seed in range(seeds):
        wf = WindField(steady, TurbulenceSettings(level=level), seed=seed)
        h, t0_h = start_m, sink_mps * last_s
        while h > t0_h:
            wf.step(dt, h, airspeed_mps)
            h -= sink_mps * dt
        g0, d, t = wf.gust_enu[:2].copy(), np.zeros(2), 0.0
        while h > 0.0:
            wf.step(dt, h, airspeed_mps)
            t += dt
            d += (wf.gust_enu[:2] - g0 * np.exp(-t / tau_s)) * dt
            h -= sink_mps * dt
        out.append(d)
    d = np.array(out)
    # the wind blows from east (ENU angle 0 = from the east): along = -east, across = north
    return float(np.std(d[:, 0])), float(np.std(d[:, 1])), float(np.median(np.hypot(d[:, 0], d[:, 1])))


def _row(res):
    """What the tables and plots need of a run (no trajectory: keeps the pool's results small)."""
    return {k: res[k] for k in ("miss_m", "heading_error_deg", "flags", "touchdown_x_m", "touchdown_y_m",
                                "touchdown_along_m", "touchdown_across_m", "vehicle_scales")}


def one(args):
    """[current gust known, flown, preview 1..passes, known above each of heights]."""
    path, seed, passes, heights = args
    cfg = load_campaign(path)
    res = current_gust_run(scenario(cfg, seed, "scp"))
    out, wind, first = [_row(res)], None, None
    for k in range(passes + 1):
        scn = scenario(cfg, seed, "scp")
        if k > 0:
            scn.replan = {**scn.replan, "estimate_gust": False}
        record = []
        res = run(scn, observer=gust_recorder(record), guidance_wind=wind)
        out.append(_row(res))
        if k < passes:   # the next pass plans with the gusts this one met
            wind = preview_profile(scn, record)
        first = wind if k == 0 else first
    for z_m in heights:
        scn = scenario(cfg, seed, "scp")
        out.append(_row(run(scn, guidance_wind=known_above(first, scn, z_m))))
    return out


def known_above_plot(out, heights, path_png, campaign):
    """Miss (median, p95) and touchdown std against the seconds of gusts left unknown, with the
    flown and the full-preview runs as the two ends."""
    from parafoil_bringup.core.plots import plt
    rows = [out[f"known_above_{z:g}m"] for z in heights]
    t = [r["unknown_last_s"] for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].plot(t, [r["median_miss_m"] for r in rows], "o-", label="median")
    ax[0].plot(t, [r["p95_miss_m"] for r in rows], "s--", label="p95")
    for name, style in (("flown", ":"), ("current_gust_known", "-.")):
        ax[0].axhline(out[name]["median_miss_m"], ls=style, color="grey", lw=1,
                      label=f"{name.replace('_', ' ')}, median")
    ax[0].set_ylabel("SCP miss [m]")
    ax[1].plot(t, [r["std_along_m"] for r in rows], "o-", label="along the landing heading")
    ax[1].plot(t, [r["std_across_m"] for r in rows], "s--", label="across")
    ax[1].set_ylabel("touchdown std [m]")
    for a in ax:
        a.set_xlabel("last seconds of descent whose gusts the guidance did not know")
        a.set_ylim(bottom=0)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"gusts known above a height only, {os.path.basename(campaign or 'default')}, {out['runs']} runs")
    fig.tight_layout()
    fig.savefig(path_png, dpi=90)
    plt.close(fig)


def _heights(text):
    """--known-above: comma-separated heights (m), each >= 0."""
    try:
        heights = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of heights: {text!r}") from None
    if not all(h >= 0.0 for h in heights):      # also NaN
        raise argparse.ArgumentTypeError(f"heights must be >= 0 m: {text!r}")
    return heights


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--passes", type=int, default=2, help="preview passes after the flown pass")
    ap.add_argument("--campaign", default=None, help="campaign YAML (default: the built-in default)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--known-above", type=_heights, default=[], metavar="Z1,Z2,...",
                    help="heights (m): a flight each whose guidance knows the gusts above it only")
    ap.add_argument("--out", default="runs/gust_preview", help="directory for dispersion_cdf.png")
    a = ap.parse_args(argv)
    if a.passes < 1:
        ap.error("--passes must be >= 1")
    with Pool(a.jobs) as pool:
        res = pool.map(one, [(a.campaign, s, a.passes, a.known_above) for s in range(a.seed, a.seed + a.runs)])
    out = {"runs": a.runs, "seed": a.seed}
    print(f"{a.runs} runs (seeds {a.seed}-{a.seed + a.runs - 1}), campaign {a.campaign or 'default'}")
    # the innovation at the flown vehicle's identified airspeed and sink (VehicleScales.as_list order)
    scales = np.array([r[1]["vehicle_scales"] for r in res if r[1]["vehicle_scales"]])
    air, sink = (float(np.median(scales[:, 3])), float(np.median(scales[:, 4]))) if scales.size else (
        SNOWFLAKE_AIRSPEED_MPS, SNOWFLAKE_SINK_MPS)
    print("run | miss median / p95 / max | touchdown std along / across | heading median | flagged runs")
    by_run = {}
    names = ["current_gust_known", "flown"] + [f"preview{k}" for k in range(1, a.passes + 1)] + [
        f"known_above_{z:g}m" for z in a.known_above]
    for k, name in enumerate(names):
        miss = np.array([r[k]["miss_m"] for r in res])
        head = np.array([r[k]["heading_error_deg"] for r in res])
        by_run[name] = [r[k] for r in res]
        out[name] = {"median_miss_m": float(np.median(miss)), "p95_miss_m": float(np.percentile(miss, 95)),
                     "max_miss_m": float(miss.max()), "median_heading_error_deg": float(np.median(head)),
                     "flagged": int(sum(1 for r in res if r[k]["flags"])),
                     "std_along_m": float(np.std([r[k]["touchdown_along_m"] for r in res])),
                     "std_across_m": float(np.std([r[k]["touchdown_across_m"] for r in res]))}
        o = out[name]
        unknown = ""
        if k >= a.passes + 2:     # a known-above flight: the seconds of descent whose gusts it did not know
            o["unknown_last_s"] = a.known_above[k - a.passes - 2] / sink
            unknown = f" | the last {o['unknown_last_s']:.1f} s of gusts unknown"
        print(f"{name:20s} | {o['median_miss_m']:5.1f} / {o['p95_miss_m']:5.1f} / {o['max_miss_m']:6.1f} m | "
              f"{o['std_along_m']:5.1f} / {o['std_across_m']:4.1f} m | {o['median_heading_error_deg']:4.1f} deg | "
              f"{o['flagged']}{unknown}")
    os.makedirs(a.out, exist_ok=True)
    campaign_plots({"flown": by_run["flown"], "current gust known": by_run["current_gust_known"],
                    "gust preview": by_run["preview1"]}, a.out, trajectories=False)
    print(f"plot: {os.path.join(a.out, 'dispersion_cdf.png')}")
    if a.known_above:
        known_above_plot(out, a.known_above, os.path.join(a.out, "known_above.png"), a.campaign)
        print(f"plot: {os.path.join(a.out, 'known_above.png')}")
    for last_s in (4.0, 8.0, 12.0):
        along, across, med = unpredictable_displacement(last_s=last_s, start_m=max(100.0, sink * last_s + 20.0),
                                                        sink_mps=sink, airspeed_mps=air)
        out[f"innovation_last_{int(last_s)}s"] = {"along_std_m": along, "across_std_m": across, "median_m": med,
                                                  "airspeed_mps": air, "sink_mps": sink}
        print(f"gust innovation over the last {last_s:.0f} s at {air:.1f} m/s airspeed, {sink:.1f} m/s sink (1000 "
              f"draws, the plant's Dryden field): std along {along:.1f} m, across {across:.1f} m, median "
              f"|displacement| {med:.1f} m")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
