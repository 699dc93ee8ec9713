"""`ros2 run parafoil_sim vehicle_tables [--vehicles NAME|PATH ...] [--out DIR]`: turn rate vs
asymmetric brake and the glide polar (symmetric brake sweep) of each vehicle (bundled names or
vehicle YAML files), measured on the 6-DOF plant in still air at 300 m; printed as tables and
plotted to DIR/vehicle_<name>.png (<name>: the file's `name`, else its stem). A bad vehicle file
is one line and exit code 2. Last line: JSON."""
import argparse
import json
import math
import os
import re
import sys

from .core.scenario import steady_flight
from .core.vehicle import VehicleError, bundled_vehicles, load_vehicle


def steady(vehicle, left, right, settle_s=40.0):
    """(turn rate rad/s, + right; horizontal speed; sink) settled at fixed brakes, still air, ~300 m."""
    return steady_flight(vehicle, left, right, settle_s)[:3]


def main(argv=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ap = argparse.ArgumentParser(prog="vehicle_tables", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="runs/vehicles", help="directory for the PNGs (default runs/vehicles)")
    ap.add_argument("--vehicles", nargs="+", default=bundled_vehicles(), help="bundled names or vehicle YAML files")
    args = ap.parse_args(argv)
    vehicles = {}
    for spec in args.vehicles:   # every file checked before the (slow) sweeps
        try:
            veh = load_vehicle(spec)
        except VehicleError as e:
            print(f"vehicle_tables: {e}", file=sys.stderr)
            return 2
        stem = os.path.splitext(os.path.basename(spec))[0]
        name = re.sub(r"[^A-Za-z0-9_.-]+", "_", veh.name if veh.name != "vehicle" else stem)
        vehicles[name] = veh
    os.makedirs(args.out, exist_ok=True)
    res = {}
    for name, veh in vehicles.items():
        brakes = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0]
        turn = [steady(veh, 0.0, b)[0] for b in brakes]
        polar = [steady(veh, b, b)[1:] for b in brakes]
        print(f"\n{name}: turn rate vs asymmetric brake (right brake, deg/s; right turn positive)")
        for b, r in zip(brakes, turn):
            print(f"  da {b:4.2f}  {math.degrees(r):7.2f}")
        print(f"{name}: glide polar vs symmetric brake")
        print("  ds     horiz m/s  sink m/s  L/D")
        for b, (h, s) in zip(brakes, polar):
            print(f"  {b:4.2f}  {h:9.2f}  {s:8.2f}  {h / s:5.2f}")
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        ax[0].plot(brakes, [math.degrees(r) for r in turn], "o-")
        ax[0].set_xlabel("asymmetric brake [0..1]")
        ax[0].set_ylabel("steady turn rate [deg/s]")
        ax[0].set_title(f"{name}: turn rate")
        ax[1].plot([h for h, _ in polar], [-s for _, s in polar], "o-")
        for b, (h, s) in zip(brakes, polar):
            ax[1].annotate(f"{b:.1f}", (h, -s), fontsize=7)
        ax[1].set_xlabel("horizontal speed [m/s]")
        ax[1].set_ylabel("vertical speed [m/s]")
        ax[1].set_title(f"{name}: glide polar (labels: symmetric brake)")
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, f"vehicle_{name}.png"), dpi=90)
        plt.close(fig)
        res[name] = {"brake": brakes, "turn_rate_rps": turn, "horizontal_mps": [p[0] for p in polar],
                     "sink_mps": [p[1] for p in polar]}
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
