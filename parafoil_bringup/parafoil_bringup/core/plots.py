"""PNG plots (matplotlib, Agg backend): flights and campaigns."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def flight_plots(result, path_png, title=""):
    tr = np.asarray(result["trajectory"], dtype=float)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    ax[0].plot(tr[:, 1], tr[:, 2], label="flown")
    if tr.shape[1] > 8 and np.any(np.isfinite(tr[:, 7])):
        ax[0].plot(tr[:, 7], tr[:, 8], "--", label="reference (newest plan)")
    ax[0].plot([0], [0], "r+", ms=14, label="target")
    ax[0].plot([result["touchdown_x_m"]], [result["touchdown_y_m"]], "kx", label="touchdown")
    ax[0].set_aspect("equal", "datalim")
    ax[0].set_xlabel("east [m]")
    ax[0].set_ylabel("north [m]")
    ax[0].legend(fontsize=8)
    ax[0].set_title(f"ground track, miss {result['miss_m']:.1f} m")
    ax[1].plot(tr[:, 0], tr[:, 3])
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("altitude [m]")
    ax[1].set_title("altitude")
    ax[2].plot(tr[:, 0], tr[:, 5], label="left")
    ax[2].plot(tr[:, 0], tr[:, 6], label="right")
    ax[2].set_xlabel("t [s]")
    ax[2].set_ylabel("brake command [0..1]")
    ax[2].legend(fontsize=8)
    ax[2].set_title("brakes")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path_png, dpi=90)
    plt.close(fig)


def campaign_plots(results_by_guidance, out_dir, trajectories=True):
    """Landing dispersion with CEP circles, miss CDFs, a few trajectories (trajectories.png).
    results_by_guidance: label -> runs (touchdown_x_m, touchdown_y_m, miss_m, trajectory)."""
    colors = {"scp": "tab:blue", "em": "tab:orange"}
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.5))
    drawn = False
    for i, (g, runs) in enumerate(results_by_guidance.items()):
        colors.setdefault(g, f"C{i + 2}")
        runs = [r for r in runs if math.isfinite(r["miss_m"])]   # a run that raised has no touchdown
        if not runs:
            continue
        drawn = True
        xy = np.array([[r["touchdown_x_m"], r["touchdown_y_m"]] for r in runs])
        miss = np.array([r["miss_m"] for r in runs])
        ax[0].scatter(xy[:, 0], xy[:, 1], s=6, alpha=0.5, color=colors.get(g), label=f"{g} ({len(runs)} runs)")
        cep = float(np.median(miss))
        th = np.linspace(0, 2 * math.pi, 200)
        ax[0].plot(cep * np.cos(th), cep * np.sin(th), color=colors.get(g), lw=1.5, label=f"{g} CEP50 {cep:.1f} m")
        s = np.sort(miss)
        ax[1].plot(s, np.arange(1, len(s) + 1) / len(s), color=colors.get(g), label=g)
    ax[0].plot([0], [0], "r+", ms=14)
    ax[0].set_aspect("equal", "datalim")
    ax[0].set_xlabel("east [m]")
    ax[0].set_ylabel("north [m]")
    if drawn:
        ax[0].legend(fontsize=8)
    ax[0].set_title("landing dispersion")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("miss distance [m]")
    ax[1].set_ylabel("CDF")
    ax[1].grid(True, which="both", alpha=0.3)
    if drawn:
        ax[1].legend()
    ax[1].set_title("miss-distance CDF")
    fig.tight_layout()
    fig.savefig(f"{out_dir}/dispersion_cdf.png", dpi=90)
    plt.close(fig)
    if not trajectories:
        return
    fig, ax = plt.subplots(figsize=(7, 7))
    for g, runs in results_by_guidance.items():
        for r in [r for r in runs if r.get("trajectory")][:5]:
            tr = np.asarray(r["trajectory"], dtype=float)
            if len(tr):
                ax.plot(tr[:, 1], tr[:, 2], color=colors.get(g), lw=0.8, alpha=0.8)
    ax.plot([0], [0], "r+", ms=14)
    ax.set_aspect("equal", "datalim")
    ax.set_title("sample trajectories (blue: SCP, orange: EM)")
    fig.savefig(f"{out_dir}/trajectories.png", dpi=90)
    plt.close(fig)


def convergence_plots(results_by_guidance, out_dir):
    """The paper's Monte-Carlo figures: the running mean and standard deviation of the miss and of
    the touchdown heading error against the number of runs (seed order: does the campaign settle,
    are there outliers), and the SCP's iterations and solve time per plan (convergence.png,
    solver.png)."""
    colors = {"scp": "tab:blue", "em": "tab:orange"}
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for i, (g, runs) in enumerate(results_by_guidance.items()):
        runs = sorted((r for r in runs if math.isfinite(r["miss_m"])), key=lambda r: r["seed"])
        if not runs:
            continue
        n = np.arange(1, len(runs) + 1)
        for a, key, unit in ((ax[0], "miss_m", "m"), (ax[1], "heading_error_deg", "deg")):
            v = np.array([r[key] for r in runs], dtype=float)
            mean = np.cumsum(v) / n
            std = np.sqrt(np.maximum(np.cumsum(v ** 2) / n - mean ** 2, 0.0))
            c = colors.get(g, f"C{i + 2}")
            a.plot(n, mean, color=c, label=f"{g} mean ({mean[-1]:.1f} {unit})")
            a.plot(n, std, color=c, ls="--", label=f"{g} std ({std[-1]:.1f} {unit})")
    for a, what in zip(ax, ("miss distance [m]", "touchdown heading error [deg]")):
        a.set_xlabel("runs")
        a.set_ylabel(what)
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8)
    ax[0].set_title("running mean and std of the miss")
    ax[1].set_title("running mean and std of the heading error")
    fig.tight_layout()
    fig.savefig(f"{out_dir}/convergence.png", dpi=90)
    plt.close(fig)
    scp = [r for r in results_by_guidance.get("scp", []) if r.get("replans")]
    if not scp:
        return
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    it = [r["scp_iterations_max"] for r in scp]
    ms = [r["solve_time_ms_median"] for r in scp]
    ax[0].hist(it, bins=range(0, max(it) + 2), color="tab:blue")
    ax[0].set_xlabel("SCP iterations (most in the flight's plans)")
    ax[0].set_ylabel("runs")
    ax[0].set_title(f"iterations per plan: max {max(it)}")
    ax[1].hist(ms, bins=40, color="tab:blue")
    ax[1].set_xlabel("solve time per plan (median of the flight's plans) [ms]")
    ax[1].set_title(f"solve time: median {np.median(ms):.1f} ms")
    fig.tight_layout()
    fig.savefig(f"{out_dir}/solver.png", dpi=90)
    plt.close(fig)
