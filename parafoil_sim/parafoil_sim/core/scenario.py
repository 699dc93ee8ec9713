"""The conditions of one drop, and the plant, wind and known wind they make (ROS-free).

Used by the sim node and by the closed-loop runner, so both fly the same plant from the same
parameters. The wind the guidance may know (``known_wind``) is the truth's mean profile plus a
forecast error; the truth adds Dryden turbulence inside the simulator.
"""
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import WindProfile

from .environment.wind import TurbulenceSettings, power_law_profile
from .simulator import InitialState, NavNoise, SimConfig, Simulator
from .vehicle import load_vehicle


@dataclass
class FlightConditions:
    """One drop. Wind: power-law shear (speed at 10 m, blowing FROM wind_from_rad, ENU angle)."""

    seed: int = 0
    vehicle: str = "snowflake"
    mass_factor: float = 1.0
    x_m: float = -400.0
    y_m: float = 150.0
    z_m: float = 500.0
    heading_rad: float = 0.0
    wind_speed_mps: float = 3.0
    wind_from_rad: float = 0.0
    shear_exponent: float = 1.0 / 7.0
    veer_rad_per_km: float = 0.3
    turbulence: str = "light"
    nav_position_std_m: float = 0.0
    nav_velocity_std_mps: float = 0.0
    nav_heading_std_rad: float = 0.0
    nav_latency_s: float = 0.0
    forecast_bias_mps: tuple = (0.0, 0.0)   # wind known to the guidance = truth mean + bias + noise
    forecast_random_mps: float = 0.0


# sim_node parameter name -> FlightConditions field (parafoil_sim/config/sim.yaml uses the left names)
SIM_PARAMETERS = {"seed": "seed", "vehicle": "vehicle", "mass_factor": "mass_factor", "initial_x_m": "x_m",
                  "initial_y_m": "y_m", "initial_z_m": "z_m", "initial_heading_rad": "heading_rad",
                  "wind_speed_10m_mps": "wind_speed_mps", "wind_from_rad": "wind_from_rad",
                  "shear_exponent": "shear_exponent", "veer_rad_per_km": "veer_rad_per_km",
                  "turbulence": "turbulence", "nav_position_std_m": "nav_position_std_m",
                  "nav_velocity_std_mps": "nav_velocity_std_mps", "nav_heading_std_rad": "nav_heading_std_rad",
                  "nav_latency_s": "nav_latency_s",
                  "forecast_random_mps": "forecast_random_mps"}


def landing_state(sim: Simulator):
    """(position, velocity, heading, touched_down): at touchdown, or the current truth if none yet."""
    td = sim.touchdown
    if td is not None:
        return td.position_m, td.velocity_mps, td.heading_rad, True
    tr = sim.truth()
    return tr["position_m"], tr["velocity_mps"], tr["heading_rad"], False


def truth_wind(scn: FlightConditions) -> WindProfile:
    return power_law_profile(scn.wind_speed_mps, scn.wind_from_rad, exponent=scn.shear_exponent,
                             top_m=max(3000.0, scn.z_m + 200.0), veer_rad_per_km=scn.veer_rad_per_km)


def known_wind(scn: FlightConditions, truth: WindProfile) -> WindProfile:
    if scn.forecast_random_mps == 0.0 and scn.forecast_bias_mps == (0.0, 0.0):
        return truth
    rng = np.random.default_rng(scn.seed + 104729)
    n = truth.altitude_m.size
    # random error correlated over altitude: a random walk smoothed to ~300 m
    noise = rng.normal(0.0, scn.forecast_random_mps, (n, 2))
    k = max(1, int(300.0 / max(truth.altitude_m[1] - truth.altitude_m[0], 1.0)))
    kern = np.ones(k) / math.sqrt(k)
    noise = np.stack([np.convolve(noise[:, i], kern, mode="same") for i in range(2)], axis=1)
    bx, by = scn.forecast_bias_mps
    return WindProfile(truth.altitude_m, truth.east_mps + bx + noise[:, 0], truth.north_mps + by + noise[:, 1])


def build_sim(scn: FlightConditions, truth: WindProfile) -> Simulator:
    veh = load_vehicle(scn.vehicle)
    if scn.mass_factor != 1.0:
        veh = veh.scaled(scn.mass_factor)
    return Simulator(SimConfig(
        vehicle=veh, wind_profile=truth, turbulence=TurbulenceSettings(level=scn.turbulence),
        initial=InitialState(scn.x_m, scn.y_m, scn.z_m, scn.heading_rad),
        nav_noise=NavNoise(scn.nav_position_std_m, scn.nav_velocity_std_mps, scn.nav_heading_std_rad,
                           scn.nav_latency_s),
        seed=scn.seed))
