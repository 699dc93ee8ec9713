#!/usr/bin/env python3
"""Plant benchmark (issue 4): a 200 s flight of the 6-DOF truth at 100 Hz (RK4) with Dryden
light turbulence and shear, commands changed at 10 Hz, on one core. Prints the real-time
factor; last line JSON."""
import json
import os
import sys
import time

sys.path[:0] = [os.path.join(os.path.dirname(__file__), ".."),
                os.path.join(os.path.dirname(__file__), "..", "..", "parafoil_common")]
from parafoil_sim.core.environment.wind import power_law_profile  # noqa: E402
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator  # noqa: E402


def main():
    walls = []
    for rep in range(3):
        sim = Simulator(SimConfig(wind_profile=power_law_profile(3.0, 0.5), initial=InitialState(z_m=2000.0),
                                  truth_rate_hz=100.0, seed=rep))
        t0 = time.perf_counter()
        k = 0
        while sim.t < 200.0 - 1e-9:
            sim.step(0.1 + 0.1 * ((k // 50) % 2), 0.15, 0.1)
            k += 1
        walls.append(time.perf_counter() - t0)
    best = min(walls)
    res = {"flight_s": 200.0, "truth_rate_hz": 100.0, "wall_s_min": best, "wall_s_median": sorted(walls)[1],
           "real_time_factor": 200.0 / best}
    print(f"200 s flight at 100 Hz: {best:.3f} s wall (best of 3), real-time factor {200.0 / best:.0f}")
    print(json.dumps(res))


if __name__ == "__main__":
    main()
