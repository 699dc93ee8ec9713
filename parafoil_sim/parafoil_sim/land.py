"""`make land`: fly the default mission to touchdown and write runs/<run id>/.

Until the ROS node set exists (issue 6) this is the most complete flight: the ROS-free closed
loop (6-DOF plant + Dryden light turbulence + SCP replanning guidance + tracking control).
Writes summary.json and flight.png, points runs/latest at it, prints the landing summary.
"""
import argparse
import datetime
import json
import os
import sys

from .core.closed_loop import Scenario, run
from .core.plots import flight_plots


def main(argv=None):
    ap = argparse.ArgumentParser(prog="land", description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--guidance", choices=("scp", "em"), default="scp")
    ap.add_argument("--runs-dir", default=os.path.join(os.environ.get("PARAFOIL_ROOT", "."), "runs"))
    args = ap.parse_args(argv)
    run_id = datetime.datetime.now().strftime("%Y%m%d-%H%M%S") + f"-{args.guidance}-s{args.seed}"
    out = os.path.join(args.runs_dir, run_id)
    os.makedirs(out, exist_ok=True)
    scn = Scenario(seed=args.seed, guidance=args.guidance, x_m=350.0, y_m=120.0, z_m=500.0, heading_rad=2.0,
                   wind_speed_mps=2.5, wind_from_rad=0.0)
    print(f"land: flying {args.guidance} from ({scn.x_m:.0f}, {scn.y_m:.0f}, {scn.z_m:.0f}) m ENU, wind "
          f"{scn.wind_speed_mps} m/s at 10 m (1/7 power-law shear), MIL-F-8785C {scn.turbulence} turbulence",
          flush=True)
    res = run(scn)
    flight_plots(res, os.path.join(out, "flight.png"), title=f"{args.guidance} seed {args.seed}")
    summary = {k: v for k, v in res.items() if k != "trajectory"}
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    latest = os.path.join(args.runs_dir, "latest")
    if os.path.islink(latest) or os.path.exists(latest):
        os.remove(latest)
    os.symlink(run_id, latest)
    print(f"land: touchdown after {res['flight_time_s']:.1f} s: miss {res['miss_m']:.2f} m, heading error "
          f"{res['heading_error_deg']:.1f} deg, vertical {res['touchdown_vertical_mps']:.2f} m/s, "
          f"horizontal {res['touchdown_horizontal_mps']:.2f} m/s; {res['replans']} replans, "
          f"median solve {res['solve_time_ms_median']:.1f} ms; wall {res['wall_time_s']:.1f} s")
    print(f"land: results in {out} (summary.json, flight.png); runs/latest -> {run_id}")
    print(json.dumps({k: summary[k] for k in ("miss_m", "heading_error_deg", "flight_time_s", "wall_time_s")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
