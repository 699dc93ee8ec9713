"""Paired comparison of two campaigns flown on the same seeds: did a change help?

Two campaigns on the same seeds meet the same releases, winds and gusts run for run. The miss
difference taken seed by seed therefore scatters far less than either campaign does: a change of
a few tenths of a metre shows in ~100 runs, where comparing two medians would need thousands.
The intervals are percentile bootstraps over the seeds (Efron & Tibshirani, "An Introduction to
the Bootstrap", 1993, ch. 13). Differences are B - A: negative means B misses less.
"""
import math

import numpy as np

KEYS = ("miss_m", "heading_error_deg")


def _by_seed(runs, guidance):
    """{seed: run} of one guidance; a seed flown twice (a resumed campaign) keeps its last run."""
    return {r["seed"]: r for r in runs if r.get("guidance") == guidance}


def paired_runs(runs_a, runs_b, guidance="scp", key="miss_m"):
    """(seeds, values of A, values of B, dropped): the seeds both campaigns flew with this guidance
    and a finite value of key; dropped counts the seeds of either that are not in a pair."""
    a, b = _by_seed(runs_a, guidance), _by_seed(runs_b, guidance)
    seeds = sorted(s for s in set(a) & set(b)
                   if math.isfinite(float(a[s].get(key, math.nan))) and math.isfinite(float(b[s].get(key, math.nan))))
    dropped = len(set(a) | set(b)) - len(seeds)
    va = np.array([float(a[s][key]) for s in seeds])
    vb = np.array([float(b[s][key]) for s in seeds])
    return seeds, va, vb, dropped


def paired_difference(runs_a, runs_b, guidance="scp", key="miss_m", resamples=4000, level=0.9, rng_seed=0):
    """B against A on their common seeds: medians and p95 of each, the mean and the median
    difference (B - A) with their bootstrap intervals at `level`, and how many seeds B improved.
    None when no seed pairs."""
    seeds, va, vb, dropped = paired_runs(runs_a, runs_b, guidance, key)
    n = len(seeds)
    if n == 0:
        return None
    d, ma, mb = vb - va, float(np.median(va)), float(np.median(vb))
    idx = np.random.default_rng(rng_seed).integers(0, n, (resamples, n))
    tails = [50.0 * (1.0 - level), 50.0 * (1.0 + level)]
    mean_ci = np.percentile(d[idx].mean(axis=1), tails)
    median_ci = np.percentile(np.median(vb[idx], axis=1) - np.median(va[idx], axis=1), tails)
    return {
        "guidance": guidance, "key": key, "pairs": n, "dropped": dropped, "level": level,
        "a_median": ma, "a_p95": float(np.percentile(va, 95)),
        "b_median": mb, "b_p95": float(np.percentile(vb, 95)),
        "mean_difference": float(d.mean()), "mean_difference_interval": [float(x) for x in mean_ci],
        "median_difference": mb - ma,
        "median_difference_interval": [float(x) for x in median_ci],
        "b_better": int(np.sum(d < 0.0)), "b_worse": int(np.sum(d > 0.0)),
    }


def comparison_line(c):
    """One human line of a paired_difference result."""
    lo, hi = c["mean_difference_interval"]
    mlo, mhi = c["median_difference_interval"]
    pct = int(round(100 * c["level"]))
    return (f"{c['guidance']} {c['key']}: A {c['a_median']:.2f} / {c['a_p95']:.2f}, B {c['b_median']:.2f} / "
            f"{c['b_p95']:.2f} (median / p95) over {c['pairs']} paired seeds; B - A mean {c['mean_difference']:+.2f} "
            f"({pct} %: {lo:+.2f} to {hi:+.2f}), median {c['median_difference']:+.2f} ({mlo:+.2f} to {mhi:+.2f}); "
            f"B better on {c['b_better']}, worse on {c['b_worse']}"
            + (f"; {c['dropped']} seeds not in a pair" if c["dropped"] else ""))
