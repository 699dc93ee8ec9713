"""Seeded random guidance problems spanning the benchmark envelope (issue 3):
start distance 0.3-3 km, altitude 300-1500 m, wind 0-8 m/s (with shear), any headings.
Vehicle speeds: the public SCP implementation's 18.5 m/s / 7.9 m/s, 0.2187 rad/s
(yuliangzhong/6dof_parafoil_simulation, docs/reference.md)."""
import numpy as np
from parafoil_common.core import WindProfile

from .problem import DEFAULT_NODES, GuidanceProblem


def random_problem(rng: np.random.Generator, nodes=DEFAULT_NODES, airspeed_mps=18.5, sink_rate_mps=7.9,
                   max_turn_rate_rps=0.2187, distance_m=(300.0, 3000.0), altitude_m=(300.0, 1500.0),
                   wind_mps=(0.0, 8.0)):
    dist = rng.uniform(*distance_m)
    bearing = rng.uniform(-np.pi, np.pi)
    z0 = rng.uniform(*altitude_m)
    wspd = rng.uniform(*wind_mps)
    wdir = rng.uniform(-np.pi, np.pi)
    # wind grows with altitude (power law 1/7, a common boundary-layer shear), direction veers 20 deg
    alt = np.linspace(0.0, max(z0, 1.0) + 100.0, 8)
    spd = wspd * np.clip((np.maximum(alt, 1.0) / max(z0, 1.0)) ** (1 / 7), 0, 1.2)
    dirs = wdir + np.deg2rad(20.0) * alt / alt[-1]
    wind = WindProfile(alt, spd * np.cos(dirs), spd * np.sin(dirs))
    return GuidanceProblem(
        x_m=dist * np.cos(bearing), y_m=dist * np.sin(bearing), z_m=z0,
        heading_rad=rng.uniform(-np.pi, np.pi), target_x_m=0.0, target_y_m=0.0,
        target_heading_rad=float(np.arctan2(-np.sin(wdir), -np.cos(wdir))),  # land into the wind
        airspeed_mps=airspeed_mps, sink_rate_mps=sink_rate_mps, max_turn_rate_rps=max_turn_rate_rps,
        wind=wind, nodes=nodes)


def replan_problem(problem: GuidanceProblem, plan, t_s: float) -> GuidanceProblem:
    """The problem seen at time t_s when the vehicle has flown `plan` exactly (warm-start cases)."""
    import dataclasses

    from .model import DescentModel

    x, y, psi, _ = plan.sample(t_s)
    z = float(np.interp(t_s, plan.t, plan.z))
    m = DescentModel(problem.z_m, problem.airspeed_mps, problem.sink_rate_mps, problem.t0_s)
    return dataclasses.replace(problem, x_m=x, y_m=y, z_m=z, heading_rad=psi, t0_s=t_s,
                               airspeed_mps=float(m.airspeed_mps(z)), sink_rate_mps=float(m.sink_rate_mps(z)))
