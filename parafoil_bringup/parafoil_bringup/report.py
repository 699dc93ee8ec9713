"""`ros2 run parafoil_bringup report BAG [--out DIR]`: landing summary and plots from a bag alone.

Writes DIR/summary.json (miss, heading error, touchdown speeds, flight time, plan statistics)
and DIR/report.png (ground track vs plans, altitude, brakes, SCP solve times). DIR defaults to
the bag's parent directory. A missing, truncated or corrupt bag: one-line error, exit code 2.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

from .core.bag import BagError, read_bag

TOPICS = ("/parafoil/odom", "/parafoil/brake_cmd", "/parafoil/guidance/trajectory", "/parafoil/guidance/diagnostics",
          "/parafoil/touchdown")


def decode(messages):
    """{topic: [(log_time_s, msg), ...]} for the topics the report needs (rclpy deserialization)."""
    from parafoil_common.ros_interface import message_class
    from rclpy.serialization import deserialize_message
    out = {t: [] for t in TOPICS}
    for topic, type_name, log_ns, data in messages:
        if topic in out:
            out[topic].append((log_ns * 1e-9, deserialize_message(data, message_class(type_name))))
    return out


def analyse(dec):
    from parafoil_common.ros_interface import diagnostic_values, odometry_state, plan_from_trajectory, to_sec
    odom = [odometry_state(m) for _, m in dec["/parafoil/odom"]]
    if not odom:
        raise BagError("the bag holds no /parafoil/odom messages: nothing to report")
    t = np.array([o.t for o in odom])
    pos = np.array([o.position_m for o in odom])
    cmd = np.array([[to_sec(m.header.stamp), *m.position[:2]]
                    for _, m in dec["/parafoil/brake_cmd"] if len(m.position) >= 2]).reshape(-1, 3)
    plans = [p for p in (plan_from_trajectory(m) for _, m in dec["/parafoil/guidance/trajectory"]) if p is not None]
    solves, restarts, last_count, last_instance = [], [], 0, None
    for _, m in dec["/parafoil/guidance/diagnostics"]:
        v, stamp = diagnostic_values(m), to_sec(m.header.stamp)
        # a restarted guidance node has a new instance id; in bags from before the id, it counts
        # its plans from 1 again
        instance, count = v.get("instance"), v.get("plans")
        if instance is not None:
            if last_instance is not None and instance != last_instance:
                restarts.append(stamp)
            last_instance = instance
        elif isinstance(count, int) and count < last_count:
            restarts.append(stamp)
        if isinstance(count, int):
            last_count = count
        if v.get("new_plan") is True and "solve_time_ms" in v:
            solves.append((stamp, v["solve_time_ms"], v.get("iterations", 0), v.get("status", "")))
    summary = {"flight_time_s": float(t[-1] - t[0]), "odometry_samples": len(t), "plans": len(plans),
               "guidance_restarts_at_s": restarts}
    if dec["/parafoil/touchdown"]:
        td = diagnostic_values(dec["/parafoil/touchdown"][-1][1])
        for k in ("miss_m", "heading_error_deg", "touchdown_vertical_mps", "touchdown_horizontal_mps",
                  "touchdown_along_m", "touchdown_across_m", "x_m", "y_m", "t_s", "flight_wall_s", "sim_cpu_s"):
            if k in td:
                summary[k] = td[k]
        summary["touchdown"] = dec["/parafoil/touchdown"][-1][1].status[0].message
        summary["flight_time_s"] = summary.get("t_s", summary["flight_time_s"])
    else:
        summary["touchdown"] = "none recorded (run stopped before touchdown)"
        summary["miss_m"] = float(math.hypot(*pos[-1, :2]))
    if solves:
        st = np.array([s[1] for s in solves])
        summary.update(solve_time_ms_median=float(np.median(st)), solve_time_ms_max=float(st.max()),
                       scp_iterations_max=int(max(s[2] for s in solves)),
                       plan_status_counts={k: sum(1 for s in solves if s[3] == k)
                                           for k in sorted({s[3] for s in solves})})
    return summary, t, pos, cmd, plans, solves


def plot(path_png, summary, t, pos, cmd, plans, solves, title=""):
    from .core.plots import plt
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    a = ax[0, 0]
    for p in plans[:-1]:
        a.plot(p.x, p.y, color="0.8", lw=0.6)
    if plans:
        a.plot(plans[-1].x, plans[-1].y, "r--", lw=1.2, label=f"newest plan ({len(plans)} plans, older grey)")
    a.plot(pos[:, 0], pos[:, 1], "b-", lw=1.2, label="flown (navigation)")
    a.plot([0], [0], "k+", ms=14, label="target")
    if "x_m" in summary:
        a.plot([summary["x_m"]], [summary["y_m"]], "kx", ms=9, label=f"touchdown, miss {summary['miss_m']:.1f} m")
    a.set_aspect("equal", "datalim")
    a.set_xlabel("east [m]")
    a.set_ylabel("north [m]")
    a.legend(fontsize=8)
    a.set_title("ground track vs plan")
    ax[0, 1].plot(t, pos[:, 2])
    ax[0, 1].set_xlabel("t [s]")
    ax[0, 1].set_ylabel("altitude [m]")
    ax[0, 1].set_title("altitude")
    if len(cmd):
        ax[1, 0].plot(cmd[:, 0], cmd[:, 1], label="left")
        ax[1, 0].plot(cmd[:, 0], cmd[:, 2], label="right")
        ax[1, 0].legend(fontsize=8)
    ax[1, 0].set_xlabel("t [s]")
    ax[1, 0].set_ylabel("brake command [0..1]")
    ax[1, 0].set_title("brakes")
    if solves:
        s = np.array([[x[0], x[1], x[2]] for x in solves])
        ax[1, 1].plot(s[:, 0], s[:, 1], "o", ms=3, label="solve time [ms]")
        ax[1, 1].plot(s[:, 0], s[:, 2], "x", ms=3, label="SCP iterations")
        ax[1, 1].legend(fontsize=8)
    ax[1, 1].set_xlabel("t [s]")
    ax[1, 1].set_title("SCP replans")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path_png, dpi=90)
    plt.close(fig)


def report(bag, out_dir=None):
    dec = decode(read_bag(bag))
    summary, *rest = analyse(dec)
    out_dir = out_dir or os.path.dirname(os.path.abspath(os.path.normpath(bag)))
    os.makedirs(out_dir, exist_ok=True)
    # title: the run id (runs/<run id>/bag -> <run id>) and the headline figures
    path = os.path.abspath(bag)   # normalised, no trailing separator
    name = os.path.basename(path)
    if name == "bag":
        name = os.path.basename(os.path.dirname(path))
    title = (f"{name}: miss {summary['miss_m']:.1f} m, heading error "
             f"{summary.get('heading_error_deg', float('nan')):.1f} deg, flight {summary['flight_time_s']:.1f} s")
    plot(os.path.join(out_dir, "report.png"), summary, *rest, title=title)
    return summary, out_dir


def main(argv=None):
    ap = argparse.ArgumentParser(prog="report", description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("--out", default=None, help="output directory (default: the bag's parent)")
    args = ap.parse_args(argv)
    try:
        summary, out = report(args.bag, args.out)
    except BagError as e:
        print(f"report: {e}", file=sys.stderr)
        return 2
    existing = {}
    p = os.path.join(out, "summary.json")
    if os.path.exists(p):
        try:
            existing = json.load(open(p))
        except ValueError:
            existing = {}
    existing.update(summary)
    with open(p, "w") as f:
        json.dump(existing, f, indent=1)
    print(f"report: {summary.get('touchdown')}: miss {summary.get('miss_m', float('nan')):.2f} m, heading error "
          f"{summary.get('heading_error_deg', float('nan')):.1f} deg, flight {summary['flight_time_s']:.1f} s, "
          f"{summary['plans']} plans; wrote {p} and {os.path.join(out, 'report.png')}")
    print(json.dumps({k: v for k, v in summary.items() if isinstance(v, (int, float))}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
