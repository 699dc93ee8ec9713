"""Monte-Carlo campaign: dispersions (from a YAML file) -> scenarios -> runs -> statistics.

Every run's scenario is drawn from its own seed alone (numpy default_rng(seed)), so run k of a
campaign is reproducible by itself, whatever --jobs is. Both guidances fly the same scenarios.
A dispersion is [low, high] (uniform) or a single number (fixed). The default file is
parafoil_sim/config/campaign_default.yaml; its comments say where each range comes from.
"""
import copy
import dataclasses
import math

import numpy as np
import yaml
from parafoil_control.core import ControllerGains
from parafoil_guidance.core import ReplanSettings
from parafoil_guidance.core.wind_estimator import WindEstimatorSettings

from .closed_loop import Scenario

DEFAULT_CAMPAIGN = {
    "vehicle": "snowflake",
    "mass_factor": [0.9, 1.1],
    "release_altitude_m": [400.0, 600.0],
    "release_distance_m": [100.0, 400.0],
    "release_bearing_from_upwind_deg": [-60.0, 60.0],
    "heading_deg": [-180.0, 180.0],
    "wind_speed_10m_mps": [0.5, 3.0],
    "wind_from_deg": [0.0, 360.0],
    "shear_exponent": [0.10, 0.20],
    "veer_rad_per_km": [-0.3, 0.3],
    "turbulence": "light",
    "nav_position_std_m": 0.3,
    "nav_velocity_std_mps": 0.05,
    "nav_heading_std_deg": 1.0,
    "nav_latency_s": 0.1,
    "forecast_bias_mps": 0.0,
    "forecast_random_mps": 0.0,
    "replan": {},
    "gains": {},
    "wind_estimator": {},
}

_RANGES = ("mass_factor", "release_altitude_m", "release_distance_m", "release_bearing_from_upwind_deg",
           "heading_deg", "wind_speed_10m_mps", "wind_from_deg", "shear_exponent", "veer_rad_per_km",
           "nav_position_std_m", "nav_velocity_std_mps", "nav_heading_std_deg", "nav_latency_s",
           "forecast_bias_mps", "forecast_random_mps")


class CampaignError(ValueError):
    pass


def load_campaign(path=None, overrides=None):
    """Default campaign, updated by a YAML file and then by a dict; validated."""
    cfg = copy.deepcopy(DEFAULT_CAMPAIGN)
    if path:
        try:
            with open(path) as f:
                data = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            raise CampaignError(f"cannot read campaign file {path}: {e}") from e
        if not isinstance(data, dict):
            raise CampaignError(f"campaign file {path}: expected a mapping at top level")
        cfg.update(data)
    if overrides:
        cfg.update(overrides)
    unknown = set(cfg) - set(DEFAULT_CAMPAIGN)
    if unknown:
        raise CampaignError(f"unknown campaign keys: {sorted(unknown)} (known: {sorted(DEFAULT_CAMPAIGN)})")
    for k in _RANGES:
        v = cfg[k]
        lo_hi = v if isinstance(v, (list, tuple)) else [v, v]
        if len(lo_hi) != 2 or not all(isinstance(x, (int, float)) and math.isfinite(x) for x in lo_hi) \
                or lo_hi[0] > lo_hi[1]:
            raise CampaignError(f"{k}: expected a number or [low, high] with low <= high (got {v!r})")
        cfg[k] = [float(lo_hi[0]), float(lo_hi[1])]
    if cfg["release_altitude_m"][0] <= 20.0:
        raise CampaignError("release_altitude_m must be above 20 m")
    if cfg["turbulence"] not in ("none", "light", "moderate", "severe"):
        raise CampaignError(f"turbulence must be none|light|moderate|severe (got {cfg['turbulence']!r})")
    for k, settings in (("replan", ReplanSettings), ("gains", ControllerGains),
                        ("wind_estimator", WindEstimatorSettings)):
        if not isinstance(cfg[k], dict):
            raise CampaignError(f"{k} must be a mapping")
        known = {f.name for f in dataclasses.fields(settings)}
        if set(cfg[k]) - known:
            raise CampaignError(f"{k}: unknown {settings.__name__} fields {sorted(set(cfg[k]) - known)} "
                                f"(known: {sorted(known)})")
    return cfg


def scenario(cfg, seed, guidance):
    """The scenario of run `seed` (identical for both guidances)."""
    rng = np.random.default_rng(seed)

    def u(key):
        lo, hi = cfg[key]
        return float(rng.uniform(lo, hi)) if hi > lo else lo

    wind_from = math.radians(u("wind_from_deg"))
    bearing = wind_from + math.radians(u("release_bearing_from_upwind_deg"))
    dist = u("release_distance_m")
    b = u("forecast_bias_mps")
    bias_dir = rng.uniform(0.0, 2.0 * math.pi)
    return Scenario(
        seed=int(seed), guidance=guidance, vehicle=cfg["vehicle"], mass_factor=u("mass_factor"),
        x_m=dist * math.cos(bearing), y_m=dist * math.sin(bearing), z_m=u("release_altitude_m"),
        heading_rad=math.radians(u("heading_deg")), wind_speed_mps=u("wind_speed_10m_mps"),
        wind_from_rad=wind_from, shear_exponent=u("shear_exponent"), veer_rad_per_km=u("veer_rad_per_km"),
        turbulence=cfg["turbulence"], nav_position_std_m=u("nav_position_std_m"),
        nav_velocity_std_mps=u("nav_velocity_std_mps"), nav_heading_std_rad=math.radians(u("nav_heading_std_deg")),
        nav_latency_s=u("nav_latency_s"), forecast_bias_mps=(b * math.cos(bias_dir), b * math.sin(bias_dir)),
        forecast_random_mps=u("forecast_random_mps"), replan=dict(cfg["replan"]), gains=dict(cfg["gains"]),
        wind_estimator=dict(cfg["wind_estimator"]),
    )


def statistics(runs):
    miss = np.array([r["miss_m"] for r in runs], dtype=float)
    head = np.array([r["heading_error_deg"] for r in runs], dtype=float)
    if miss.size == 0:
        return {}
    xy = np.array([[r["touchdown_x_m"], r["touchdown_y_m"]] for r in runs], dtype=float)
    centre = xy.mean(axis=0)
    return {
        "runs": int(miss.size),
        "median_miss_m": float(np.median(miss)),
        # CEP50 about the target (= median radial miss); the mean point of impact is reported beside
        "cep50_m": float(np.percentile(miss, 50)),
        "p95_miss_m": float(np.percentile(miss, 95)),
        "max_miss_m": float(miss.max()),
        "mean_miss_m": float(miss.mean()),
        "mean_point_of_impact_m": centre.tolist(),
        "median_heading_error_deg": float(np.median(head)),
        "p95_heading_error_deg": float(np.percentile(head, 95)),
        "median_touchdown_vertical_mps": float(np.median([r["touchdown_vertical_mps"] for r in runs])),
        "median_touchdown_horizontal_mps": float(np.median([r["touchdown_horizontal_mps"] for r in runs])),
        "runs_with_flags": int(sum(1 for r in runs if r["flags"])),
        "scp_iterations_max": int(max(r["scp_iterations_max"] for r in runs)),
        "median_solve_time_ms": float(np.median([r["solve_time_ms_median"] for r in runs])),
    }
