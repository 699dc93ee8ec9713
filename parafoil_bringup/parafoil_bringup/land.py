"""`make land` / `ros2 run parafoil_bringup land`: fly the default mission through the ROS node set.

Starts the recorder, guidance, control and sim nodes as separate `ros2 run` processes on sim
time (the sim owns /clock), flies to touchdown, stops them cleanly (SIGINT, then SIGTERM/SIGKILL
if they hang), and writes runs/<run id>/: bag/ (rosbag2 MCAP), summary.json, report.png and one
log per node; runs/latest points to it. The last line printed is the summary as JSON.
``--in-process`` flies the ROS-free closed loop instead (no ROS, same plant and cores).
"""
import argparse
import datetime
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time


def _share(pkg):
    from ament_index_python.packages import get_package_share_directory
    return get_package_share_directory(pkg)


def _ros2():
    exe = shutil.which("ros2")
    if exe is None:
        raise SystemExit("land: no `ros2` on PATH (source env.sh first)")
    return exe


def _latest(runs_dir, run_id):
    latest = os.path.join(runs_dir, "latest")
    if os.path.islink(latest) or os.path.exists(latest):
        os.remove(latest)
    os.symlink(run_id, latest)


GUIDANCE_EXECUTABLES = {"scp": ("guidance_node", "guidance.yaml"), "em": ("em_node", "em.yaml")}


def fly_ros(out, seed, timeout_s, extra_sim=(), guidance="scp", vehicle=None, kill_guidance_at_s=None, live_port=None):
    env = dict(os.environ)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env["ROS_DOMAIN_ID"] = str(random.Random(os.getpid() ^ int(time.time())).randint(1, 101))
    env["PYTHONUNBUFFERED"] = "1"
    ros2 = _ros2()
    procs = {}

    def start(name, pkg, exe, *ros_args):
        log = open(os.path.join(out, f"{name}.log"), "w")
        procs[name] = (subprocess.Popen([ros2, "run", pkg, exe, "--ros-args", *ros_args], env=env, stdout=log,
                                        stderr=subprocess.STDOUT, start_new_session=True), log)

    sim_time = ("-p", "use_sim_time:=true")
    start("recorder", "parafoil_bringup", "recorder", "-p", f"output:={os.path.join(out, 'bag')}", *sim_time)
    exe, params = GUIDANCE_EXECUTABLES[guidance]
    start("guidance", "parafoil_guidance", exe, "--params-file",
          os.path.join(_share("parafoil_guidance"), "config", params), *sim_time)
    start("control", "parafoil_control", "control_node", "--params-file",
          os.path.join(_share("parafoil_control"), "config", "control.yaml"), *sim_time)
    listeners = 3   # odometry subscribers the sim waits for: guidance, control, recorder (and the live view)
    if live_port is not None:
        start("live", "parafoil_foxglove", "live_node", "-p", f"port:={live_port}", *sim_time)
        listeners = 4
    # all four start together: the sim loads its plant while the others come up, and flies once
    # guidance, control and recorder listen (start_when_subscribers)
    t0 = time.monotonic()
    sim_yaml = os.path.join(_share("parafoil_sim"), "config", "sim.yaml")
    start("sim", "parafoil_sim", "sim_node", "--params-file", sim_yaml,
          "-p", f"seed:={seed}", "-p", "exit_on_touchdown:=true", "-p", f"start_when_subscribers:={listeners}",
          *(("-p", f"vehicle:={vehicle}") if vehicle else ()), *extra_sim)
    rc = None
    clock = _SimClock(env) if kill_guidance_at_s is not None else None
    restarted = None
    try:
        while time.monotonic() - t0 < timeout_s:
            rc = procs["sim"][0].poll()
            if rc is not None:
                break
            dead = [n for n, (p, _) in procs.items() if p.poll() is not None and n not in ("sim", "guidance_killed")]
            if dead:
                print(f"land: {', '.join(dead)} exited early (see {out}/<node>.log)", file=sys.stderr)
                break
            if clock is not None:
                clock.spin(0.05)
                if restarted is None and clock.t >= kill_guidance_at_s:
                    # the fault: SIGKILL (no clean shutdown), then the same node started again, cold
                    os.killpg(procs["guidance"][0].pid, signal.SIGKILL)   # the whole process group:
                    procs["guidance"][0].wait()                           # ros2 run and the node
                    procs["guidance"][1].close()
                    os.replace(os.path.join(out, "guidance.log"), os.path.join(out, "guidance_killed.log"))
                    procs["guidance_killed"] = procs.pop("guidance")
                    start("guidance", "parafoil_guidance", exe, "--params-file",
                          os.path.join(_share("parafoil_guidance"), "config", params), *sim_time)
                    restarted = clock.t
                    print(f"land: guidance killed at t={clock.t:.1f} s sim time and started again", flush=True)
            else:
                time.sleep(0.05)
    except KeyboardInterrupt:
        print("land: interrupted, stopping the nodes", file=sys.stderr)
    finally:
        if clock is not None:
            clock.close()
    flight_wall = time.monotonic() - t0
    time.sleep(0.3)  # the recorder receives the latched touchdown
    cpu = {name: _cpu_s(p.pid) for name, (p, _) in procs.items() if p.poll() is None}
    for name in ("sim", "control", "guidance", "live", "recorder"):
        if name in procs:
            _stop(procs[name][0])
    for p, log in procs.values():
        log.close()
    return rc, flight_wall, {n: p.returncode for n, (p, _) in procs.items()}, cpu


def _cpu_s(pid):
    """CPU seconds (user + system) of a process and its descendants so far, from /proc (Linux);
    None where /proc cannot tell."""
    tick = os.sysconf("SC_CLK_TCK")
    total, todo = 0.0, [pid]
    try:
        while todo:
            p = todo.pop()
            with open(f"/proc/{p}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / tick      # utime, stime
            with open(f"/proc/{p}/task/{p}/children") as f:
                todo += [int(c) for c in f.read().split()]
    except (OSError, ValueError, IndexError):
        return None
    return round(total, 2)


class _SimClock:
    """The sim's /clock, read by land itself (only to place a fault at a sim time)."""

    def __init__(self, env):
        import rclpy
        from rclpy.context import Context
        from rosgraph_msgs.msg import Clock
        self.t = 0.0
        self._ctx = Context()
        rclpy.init(context=self._ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
        self._node = rclpy.create_node("land_clock", context=self._ctx)
        self._node.create_subscription(Clock, "/clock", self._on, 10)
        from rclpy.executors import SingleThreadedExecutor
        self._ex = SingleThreadedExecutor(context=self._ctx)
        self._ex.add_node(self._node)

    def _on(self, msg):
        self.t = msg.clock.sec + msg.clock.nanosec * 1e-9

    def spin(self, timeout_s):
        self._ex.spin_once(timeout_sec=timeout_s)

    def close(self):
        self._node.destroy_node()
        self._ctx.try_shutdown()


def _stop(p, grace_s=5.0):
    if p.poll() is not None:
        return
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(p.pid, sig)
        except ProcessLookupError:
            return
        try:
            p.wait(timeout=grace_s)
            return
        except subprocess.TimeoutExpired:
            continue


def main(argv=None):
    ap = argparse.ArgumentParser(prog="land", description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runs-dir", default=os.path.join(os.environ.get("PARAFOIL_ROOT", "."), "runs"))
    ap.add_argument("--timeout", type=float, default=300.0, help="wall-time limit of the flight (s)")
    ap.add_argument("--guidance", choices=sorted(GUIDANCE_EXECUTABLES), default="scp",
                    help="scp (guidance_node) or em (em_node, the energy-management baseline)")
    ap.add_argument("--vehicle", default=None, help="bundled vehicle name or vehicle YAML file (default: sim.yaml's)")
    ap.add_argument("--in-process", action="store_true", help="ROS-free closed loop instead of the node set")
    ap.add_argument("--kill-guidance-at", type=float, default=None, metavar="T",
                    help="fault: SIGKILL the guidance node at sim time T (s) and start it again")
    ap.add_argument("--live", action="store_true",
                    help="serve the flight to Foxglove while it flies (parafoil_foxglove live_node)")
    ap.add_argument("--live-port", type=int, default=8765, help="WebSocket port of --live (default 8765)")
    ap.add_argument("--rate-factor", type=float, default=None, metavar="X",
                    help="sim speed, x real time (default: as fast as the nodes answer). A restart takes wall "
                         "time: at x1 it costs the flight what it would cost a real one")
    args = ap.parse_args(argv)
    if args.vehicle:
        from parafoil_sim.core.vehicle import VehicleError, resolve_vehicle
        try:
            args.vehicle = resolve_vehicle(args.vehicle)
        except VehicleError as e:
            print(f"land: {e}", file=sys.stderr)
            return 2
    run_id = (datetime.datetime.now().strftime("%Y%m%d-%H%M%S") + f"-s{args.seed}" +
              ("" if args.guidance == "scp" else f"-{args.guidance}") + ("-noros" if args.in_process else ""))
    out = os.path.join(args.runs_dir, run_id)
    os.makedirs(out, exist_ok=True)
    if args.in_process:
        return _land_in_process(args, out, run_id)
    print(f"land: flying the default mission (parafoil_sim/config/sim.yaml, seed {args.seed}, {args.guidance} "
          f"guidance) through {5 if args.live else 4} ROS processes; logs and bag in {out}", flush=True)
    if args.live:
        print(f"land: live view on ws://127.0.0.1:{args.live_port} (Foxglove: Open connection -> Foxglove "
              "WebSocket; layout docs/foxglove_layout.json)", flush=True)
    w0 = time.monotonic()
    extra_sim = ("-p", f"rate_factor:={args.rate_factor}") if args.rate_factor is not None else ()
    rc, launch_wall, codes, cpu = fly_ros(out, args.seed, args.timeout, extra_sim=extra_sim, guidance=args.guidance,
                                     vehicle=args.vehicle, kill_guidance_at_s=args.kill_guidance_at,
                                     live_port=args.live_port if args.live else None)
    from .core.bag import BagError
    from .report import report
    try:
        summary, _ = report(os.path.join(out, "bag"), out)
    except BagError as e:
        print(f"land: no usable bag: {e}", file=sys.stderr)
        return 1
    # the flight's wall time as the sim measured it (first step to touchdown); else from the launch
    flight_wall = summary.get("flight_wall_s") or launch_wall
    if "sim_cpu_s" in summary:    # the sim has exited by now: it reported its own
        cpu["sim"] = round(summary.pop("sim_cpu_s"), 2)
    bag_bytes = sum(os.path.getsize(os.path.join(out, "bag", f)) for f in os.listdir(os.path.join(out, "bag")))
    summary.update(run_id=run_id, wall_time_s=round(flight_wall, 3), total_wall_time_s=round(time.monotonic() - w0, 3),
                   real_time_factor=round(summary["flight_time_s"] / flight_wall, 2) if flight_wall > 0 else None,
                   bag_size_bytes=bag_bytes, exit_codes=codes, seed=args.seed, guidance=args.guidance,
                   cpu_s=cpu)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    _latest(args.runs_dir, run_id)
    ok = rc == 0 and "miss_m" in summary and summary.get("touchdown") == "touchdown"
    print(f"land: {summary.get('touchdown')} after {summary['flight_time_s']:.1f} s sim in {flight_wall:.1f} s wall "
          f"(x{summary['real_time_factor']}): miss {summary.get('miss_m', float('nan')):.2f} m, heading error "
          f"{summary.get('heading_error_deg', float('nan')):.1f} deg, vertical "
          f"{summary.get('touchdown_vertical_mps', float('nan')):.2f} m/s; {summary['plans']} plans, median solve "
          f"{summary.get('solve_time_ms_median', float('nan')):.1f} ms; bag {bag_bytes / 1e6:.1f} MB")
    print(f"land: CPU s per process: {', '.join(f'{n} {c}' for n, c in cpu.items())}; "
          f"total wall {summary['total_wall_time_s']:.1f} s (start-up, flight, report)")
    from .results import campaign_context
    # the default campaign flies the default vehicle with SCP: another vehicle or guidance has no peer there
    context = (campaign_context(summary["miss_m"]) if "miss_m" in summary and args.guidance == "scp"
               and not args.vehicle else None)
    if context:
        print(f"land: miss {context} (docs/results.md)")
    print(f"land: {out}/ (bag/, summary.json, report.png, *.log); runs/latest -> {run_id}; replay with "
          f"`ros2 run parafoil_bringup replay {out}/bag`")
    print(json.dumps({k: summary.get(k) for k in ("miss_m", "heading_error_deg", "flight_time_s", "wall_time_s",
                                                   "real_time_factor", "total_wall_time_s", "cpu_s",
                                                   "bag_size_bytes")}))
    return 0 if ok else 1


def _land_in_process(args, out, run_id):
    from .core.closed_loop import run, scenario_from_sim_yaml
    from .core.plots import flight_plots
    scn = scenario_from_sim_yaml(os.path.join(_share("parafoil_sim"), "config", "sim.yaml"), seed=args.seed,
                                 guidance=args.guidance, **({"vehicle": args.vehicle} if args.vehicle else {}))
    res = run(scn)
    flight_plots(res, os.path.join(out, "flight.png"), title=f"ROS-free closed loop, seed {args.seed}")
    summary = {k: v for k, v in res.items() if k != "trajectory"}
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    _latest(args.runs_dir, run_id)
    print(f"land: ROS-free closed loop: miss {res['miss_m']:.2f} m, heading error {res['heading_error_deg']:.1f} deg, "
          f"flight {res['flight_time_s']:.1f} s in {res['wall_time_s']:.1f} s wall; {out}")
    print(json.dumps({k: summary[k] for k in ("miss_m", "heading_error_deg", "flight_time_s", "wall_time_s")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
