#!/usr/bin/env python3
"""What the flare adds to the glide (issue 14's miss budget): per vehicle, a straight glide in
still air from 400 m at the trim brake, against the same glide with the controller's flare (full
symmetric brake below its flare height, derived from the identified vehicle). The plans end at the
ground at the trim glide, so the flare's gain in flight time and ground distance is how far past a
plan's end a vehicle that holds its plan touches down.
Usage: python parafoil_bringup/benchmarks/flare_float.py [--vehicles heavy medium snowflake my.yaml].
Prints one line per vehicle, last line JSON."""
import argparse
import json
import sys
from pathlib import Path

from parafoil_control.core import ControllerGains
from parafoil_sim.core.environment.wind import TurbulenceSettings
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator
from parafoil_sim.core.vehicle import bundled_vehicles, load_vehicle

sys.path.insert(0, str(Path(__file__).resolve().parent))
from derived_settings import derived  # noqa: E402  (the identified vehicle, as the campaigns fly it)


def glide(vehicle, flare_altitude_m, flare_brake, trim, dt=0.01):
    """(flight time s, ground distance m, touchdown sink m/s) of a straight glide east in still air."""
    sim = Simulator(SimConfig(vehicle=vehicle, turbulence=TurbulenceSettings(level="none"),
                              initial=InitialState(0.0, 0.0, 400.0, 0.0)))
    while sim.touchdown is None and sim.t < 600.0:
        z = sim.truth()["position_m"][2]
        ds = flare_brake if z < flare_altitude_m else trim
        sim.step(ds, ds, dt)
    td = sim.touchdown      # interpolated to z = 0
    return float(td.t), float(td.position_m[0]), float(-td.velocity_mps[2])


def flare_float(name):
    d = derived(name)
    g = ControllerGains()
    scales, flare_m = d["scales"], d["control"]["flare_altitude_m"]
    v = load_vehicle(name)
    t0, x0, w0 = glide(v, -1.0, g.flare_brake, g.ds_trim)
    t1, x1, w1 = glide(v, flare_m, g.flare_brake, g.ds_trim)
    tau = scales["turn_time_constant_s"]
    return {"flare_altitude_m": flare_m, "time_gained_s": t1 - t0, "distance_gained_m": x1 - x0,
            "time_gained_turn_lags": (t1 - t0) / tau, "turn_time_constant_s": tau,
            "touchdown_sink_trim_mps": w0, "touchdown_sink_flare_mps": w1}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", nargs="+", default=bundled_vehicles())
    a = ap.parse_args(argv)
    out = {}
    for name in a.vehicles:
        out[name] = r = flare_float(name)
        print(f"{name}: flare below {r['flare_altitude_m']:.2f} m gains {r['time_gained_s']:.3f} s "
              f"({r['time_gained_turn_lags']:.2f} turn lags) and {r['distance_gained_m']:.2f} m; touchdown sink "
              f"{r['touchdown_sink_trim_mps']:.2f} -> {r['touchdown_sink_flare_mps']:.2f} m/s")
    print(json.dumps({k: {q: round(float(x), 4) for q, x in r.items()} for k, r in out.items()}))


if __name__ == "__main__":
    main()
