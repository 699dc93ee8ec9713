#!/usr/bin/env python3
"""Plant benchmark: a 200 s flight of the 6-DOF truth at 100 Hz (RK4) with Dryden light
turbulence and shear, commands changed at 10 Hz, on one core; the compiled inner loop
(core/fast_plant.py, numba) and the pure-Python reference path in the same run (best of 3 each,
after one warm-up flight that compiles). Prints the real-time factors and their ratio; last line JSON."""
import json
import os
import sys
import time

sys.path[:0] = [os.path.join(os.path.dirname(__file__), ".."),
                os.path.join(os.path.dirname(__file__), "..", "..", "parafoil_common")]
from parafoil_sim.core.environment.wind import power_law_profile  # noqa: E402
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator  # noqa: E402


def flight_wall_s(compiled, seed):
    sim = Simulator(SimConfig(wind_profile=power_law_profile(3.0, 0.5), initial=InitialState(z_m=2000.0),
                              truth_rate_hz=100.0, seed=seed, compiled=compiled))
    t0 = time.perf_counter()
    k = 0
    while sim.t < 200.0 - 1e-9:
        sim.step(0.1 + 0.1 * ((k // 50) % 2), 0.15, 0.1)
        k += 1
    return time.perf_counter() - t0


def main():
    flight_wall_s(True, 99)   # warm-up: numba compiles (or loads its cache) on the first flight
    res = {"flight_s": 200.0, "truth_rate_hz": 100.0}
    for name, compiled in (("compiled", True), ("reference", False)):
        walls = sorted(flight_wall_s(compiled, rep) for rep in range(3))
        res[f"{name}_wall_s_min"] = walls[0]
        res[f"{name}_real_time_factor"] = 200.0 / walls[0]
        print(f"{name}: 200 s flight at 100 Hz in {walls[0]:.3f} s wall (best of 3), real-time factor "
              f"{200.0 / walls[0]:.0f}")
    res["real_time_factor"] = res["compiled_real_time_factor"]
    res["speedup"] = res["reference_wall_s_min"] / res["compiled_wall_s_min"]
    print(f"compiled / reference: {res['speedup']:.1f}x")
    print(json.dumps(res))


if __name__ == "__main__":
    main()
