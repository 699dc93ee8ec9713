"""ROS-free closed loop: truth plant + guidance (SCP replanning or EM baseline) + tracking control.

One function, ``run(scenario)``, used by the Monte-Carlo campaign, the tests and as the reference
for the ROS node set. Never emits a NaN command: every command is checked; bad navigation
samples are skipped by the guidance and held over by the controller.
"""
import math
import time
from dataclasses import dataclass, field

import numpy as np
from parafoil_control.core import ControllerGains, TrackingController
from parafoil_guidance.core import Replanner, ReplanSettings, WindProfile
from parafoil_guidance.core.wind_estimator import WindEstimatorSettings

from .baseline import EmSettings, EnergyManagementGuidance
from .environment.wind import TurbulenceSettings, power_law_profile
from .simulator import InitialState, NavNoise, SimConfig, Simulator
from .vehicle import load_vehicle


@dataclass
class Scenario:
    """One flight. Wind: power-law shear (speed at 10 m, blowing FROM wind_from_rad, ENU angle)."""

    seed: int = 0
    guidance: str = "scp"             # scp | em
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
    control_rate_hz: float = 10.0
    inject_nan_at_s: float | None = None    # test hook: one NaN navigation sample at this time
    record_every_s: float = 1.0
    max_time_s: float = 1500.0
    replan: dict = field(default_factory=dict)            # ReplanSettings overrides
    gains: dict = field(default_factory=dict)             # ControllerGains overrides
    wind_estimator: dict = field(default_factory=dict)    # WindEstimatorSettings overrides


# sim_node parameter name -> Scenario field (parafoil_sim/config/sim.yaml uses the left names)
SIM_PARAMETERS = {"seed": "seed", "vehicle": "vehicle", "mass_factor": "mass_factor", "initial_x_m": "x_m",
                  "initial_y_m": "y_m", "initial_z_m": "z_m", "initial_heading_rad": "heading_rad",
                  "wind_speed_10m_mps": "wind_speed_mps", "wind_from_rad": "wind_from_rad",
                  "shear_exponent": "shear_exponent", "veer_rad_per_km": "veer_rad_per_km",
                  "turbulence": "turbulence", "nav_position_std_m": "nav_position_std_m",
                  "nav_velocity_std_mps": "nav_velocity_std_mps", "nav_heading_std_rad": "nav_heading_std_rad",
                  "nav_latency_s": "nav_latency_s",
                  "forecast_random_mps": "forecast_random_mps"}


def scenario_from_sim_yaml(path, **overrides):
    """The Scenario a sim_node parameter file describes (so the ROS-free runner flies the same)."""
    import yaml
    params = yaml.safe_load(open(path))["parafoil_sim"]["ros__parameters"]
    kw = {field: params[name] for name, field in SIM_PARAMETERS.items() if name in params}
    kw.update(overrides)
    return Scenario(**kw)


def landing_state(sim: Simulator):
    """(position, velocity, heading, touched_down): at touchdown, or the current truth if none yet."""
    td = sim.touchdown
    if td is not None:
        return td.position_m, td.velocity_mps, td.heading_rad, True
    tr = sim.truth()
    return tr["position_m"], tr["velocity_mps"], tr["heading_rad"], False


def landing_errors(position, velocity, heading, landing_heading_rad):
    """Miss from the target (the ENU origin), heading error to the landing heading, touchdown speeds."""
    err = (heading - landing_heading_rad + math.pi) % (2 * math.pi) - math.pi
    return {"miss_m": float(math.hypot(position[0], position[1])),
            "heading_error_deg": float(abs(math.degrees(err))),
            "touchdown_vertical_mps": float(-velocity[2]),
            "touchdown_horizontal_mps": float(math.hypot(velocity[0], velocity[1]))}


def truth_wind(scn: Scenario) -> WindProfile:
    return power_law_profile(scn.wind_speed_mps, scn.wind_from_rad, exponent=scn.shear_exponent,
                             top_m=max(3000.0, scn.z_m + 200.0), veer_rad_per_km=scn.veer_rad_per_km)


def known_wind(scn: Scenario, truth: WindProfile) -> WindProfile:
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


def build_sim(scn: Scenario, truth: WindProfile) -> Simulator:
    veh = load_vehicle(scn.vehicle)
    if scn.mass_factor != 1.0:
        veh = veh.scaled(scn.mass_factor)
    return Simulator(SimConfig(
        vehicle=veh, wind_profile=truth, turbulence=TurbulenceSettings(level=scn.turbulence),
        initial=InitialState(scn.x_m, scn.y_m, scn.z_m, scn.heading_rad),
        nav_noise=NavNoise(scn.nav_position_std_m, scn.nav_velocity_std_mps, scn.nav_heading_std_rad,
                           scn.nav_latency_s),
        seed=scn.seed))


def run(scn: Scenario, observer=None, guidance_wind: WindProfile | None = None) -> dict:
    """Fly one scenario to touchdown. observer(t, nav, replanner, sim), if given, is called at
    every control step after guidance (diagnostics such as benchmarks/miss_budget.py).
    guidance_wind replaces the wind the guidance knows (studies such as benchmarks/gust_preview.py);
    the landing heading stays the one of the scenario's known wind."""
    wall0 = time.perf_counter()
    truth = truth_wind(scn)
    wind = known_wind(scn, truth)
    sim = build_sim(scn, truth)
    ctrl = TrackingController(ControllerGains(**scn.gains))
    replanner = (Replanner(ReplanSettings(**scn.replan), wind_settings=WindEstimatorSettings(**scn.wind_estimator))
                 if scn.guidance == "scp" else None)
    em = EnergyManagementGuidance(EmSettings()) if scn.guidance == "em" else None
    if replanner is None and em is None:
        raise ValueError(f"guidance must be 'scp' or 'em' (got {scn.guidance!r})")
    psi_f = (replanner.target_heading(wind) if replanner else
             Replanner(ReplanSettings()).target_heading(wind))
    if guidance_wind is not None:
        wind = guidance_wind
        if replanner is not None:
            replanner.s.target_heading_rad = psi_f
    dt = 1.0 / scn.control_rate_hz
    nav = sim.nav()
    flags, rec, plans = set(), [], []
    next_rec = 0.0
    nan_injected = False
    while sim.touchdown is None and sim.t < scn.max_time_s:
        pos, vel, hdg = nav.position_m, nav.velocity_mps, nav.heading_rad
        if scn.inject_nan_at_s is not None and not nan_injected and nav.t >= scn.inject_nan_at_s:
            pos, vel, hdg = np.full(3, np.nan), np.full(3, np.inf), float("nan")
            nan_injected = True
            flags.add("nan_nav_injected")
        if replanner is not None:
            plan = replanner.update(nav.t, pos, vel, hdg, wind)
            if plan is not None:
                plans.append(plan)
                if plan.status == "solver_failure":
                    flags.add("solver_failure")
            if replanner.plan is not None:
                cmd = ctrl.track(nav.t, pos[0], pos[1], pos[2], hdg, nav.yaw_rate_rps,
                                 replanner.plan.sample(nav.t))
            else:
                cmd = ctrl.steer_heading(nav.t, pos[2], hdg, nav.yaw_rate_rps,
                                         math.atan2(-pos[1], -pos[0]), mode="homing")
        else:
            w = wind(pos[2]) if np.all(np.isfinite(pos)) else np.zeros(2)
            air = math.hypot(vel[0] - w[0], vel[1] - w[1]) if np.all(np.isfinite(vel)) else 7.0
            h_des = em.heading_command(pos[0], pos[1], pos[2], hdg, air, -vel[2], wind(0.0))
            cmd = ctrl.steer_heading(nav.t, pos[2], hdg, nav.yaw_rate_rps, h_des, mode=em.phase)
        if observer is not None:
            observer(nav.t, nav, replanner, sim)
        if not (math.isfinite(cmd.left) and math.isfinite(cmd.right)):  # pragma: no cover - guarded
            raise AssertionError("NaN brake command")
        if sim.t >= next_rec:
            tr = sim.truth()
            ref = replanner.plan.sample(sim.t) if (replanner and replanner.plan) else (np.nan,) * 4
            rec.append([sim.t, *tr["position_m"], tr["heading_rad"], cmd.left, cmd.right, ref[0], ref[1]])
            next_rec += scn.record_every_s
        nav = sim.step(cmd.left, cmd.right, dt)
    pos, vel, head, touched = landing_state(sim)
    if not touched:
        flags.add("timeout")
    hist = replanner.history if replanner else []
    return {
        "seed": scn.seed, "guidance": scn.guidance, **landing_errors(pos, vel, head, psi_f),
        "touchdown_x_m": float(pos[0]), "touchdown_y_m": float(pos[1]),
        "flight_time_s": float(sim.t), "wall_time_s": time.perf_counter() - wall0,
        "scp_iterations_max": int(max((h[1] for h in hist), default=0)),
        "solve_time_ms_median": float(np.median([h[2] for h in hist]) * 1e3) if hist else 0.0,
        "replans": len(hist), "turn_gain_identified": ctrl.map.k,
        "flags": sorted(flags), "trajectory": rec,
    }
