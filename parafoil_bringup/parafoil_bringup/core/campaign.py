"""Monte-Carlo campaign: dispersions (from a YAML file) -> scenarios -> runs -> statistics.

Every run's scenario is drawn from its own seed alone (numpy default_rng(seed)), so run k of a
campaign is reproducible by itself, whatever --jobs is. Both guidances fly the same scenarios.
A dispersion is [low, high] (uniform) or a single number (fixed). The defaults are the file
parafoil_bringup/config/campaign_default.yaml (its comments say where each range comes from);
another campaign file lists only what it changes.
"""
import copy
import math
import os

import numpy as np
import yaml
from parafoil_common.core.settings import SettingsError, settings_from_dict
from parafoil_control.core import ControllerGains
from parafoil_guidance.core import ReplanSettings
from parafoil_guidance.core.energy_management import EmSettings
from parafoil_guidance.core.wind_estimator import WindEstimatorSettings
from parafoil_sim.core.scenario import landing_cone, truth_wind
from parafoil_sim.core.vehicle import VehicleError, resolve_vehicle

from .closed_loop import Scenario

DEFAULT_FILE = "campaign_default.yaml"
# faults: section keys (core/faults.py); each [low, high] uniform or a number; absent = off.
# brake_jam is the probability that a run gets the jam.
FAULT_KEYS = ("gnss_outage_s", "brake_jam", "rigging_asymmetry", "turn_rate_scale", "nav_outlier_rate_hz")
FAULT_RANGES = {"gnss_outage_s": (0.0, 600.0), "brake_jam": (0.0, 1.0), "rigging_asymmetry": (-0.5, 0.5),
                "turn_rate_scale": (0.2, 3.0), "nav_outlier_rate_hz": (0.0, 10.0)}
MIN_FAULT_ALTITUDE_M = {"gnss_outage_s": 50.0, "brake_jam": 20.0}   # faults start anywhere above these
_SETTINGS = {"replan": ReplanSettings, "gains": ControllerGains, "wind_estimator": WindEstimatorSettings,
             "em": EmSettings}
TURBULENCE_LEVELS = ("none", "light", "moderate", "severe")


class CampaignError(ValueError):
    pass


def config_path(name):
    """A file of parafoil_bringup/config: from the source tree (also under colcon --symlink-install),
    else from the installed share directory."""
    src = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "config", name)
    if os.path.exists(src):
        return os.path.normpath(src)
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):   # the ament index's rule
        path = os.path.join(prefix, "share", "parafoil_bringup", "config", name)
        if prefix and os.path.exists(path):
            return path
    raise CampaignError(f"cannot find {name}: neither in the source tree nor in an installed parafoil_bringup")


def _read(path):
    try:
        with open(path) as f:
            data = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        raise CampaignError(f"cannot read campaign file {path}: {e}") from e
    if not isinstance(data, dict):
        raise CampaignError(f"campaign file {path}: expected a mapping at top level")
    return data


def _read_campaign(path, _chain=()):
    """A campaign file's keys over those of the file its `base:` names (a path relative to it),
    so a variant lists only what it changes from another campaign, not from the defaults. A
    relative `vehicle:` is a file beside the campaign file that names it, if there is one. The
    `cases:` of a multi-case file are campaign_cases()' own."""
    data = _read(path)
    data.pop("cases", None)
    v = data.get("vehicle")
    if isinstance(v, str) and not os.path.isabs(v):   # a vehicle file next to the campaign file
        beside = os.path.join(os.path.dirname(os.path.abspath(path)), v)
        if os.path.isfile(beside):
            data["vehicle"] = beside
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise CampaignError(f"campaign file {path}: base must be the path of a campaign file (got {base!r})")
    base_path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), base))
    chain = (*_chain, os.path.abspath(path))
    if base_path in chain:
        raise CampaignError(f"campaign file {path}: base {base!r} makes a cycle")
    merged = _read_campaign(base_path, chain)
    merged.update(data)
    return merged


def load_campaign(path=None, overrides=None):
    """The default campaign file, updated by a campaign file and then by a dict; validated."""
    defaults = _read(config_path(DEFAULT_FILE))
    cfg = copy.deepcopy(defaults)
    if path:
        cfg.update(_read_campaign(path))
    if overrides:
        cfg.update(overrides)
    unknown = set(cfg) - set(defaults)
    if unknown:
        raise CampaignError(f"unknown campaign keys: {sorted(unknown)} (known: {sorted(defaults)})")
    for k, default in defaults.items():   # dispersions: the keys whose default is a number or a range
        if not isinstance(default, (int, float, list)) or isinstance(default, bool):
            continue
        v = cfg[k]
        lo_hi = v if isinstance(v, (list, tuple)) else [v, v]
        if len(lo_hi) != 2 or not all(isinstance(x, (int, float)) and math.isfinite(x) for x in lo_hi) \
                or lo_hi[0] > lo_hi[1]:
            raise CampaignError(f"{k}: expected a number or [low, high] with low <= high (got {v!r})")
        cfg[k] = [float(lo_hi[0]), float(lo_hi[1])]
    if cfg["release_altitude_m"][0] <= 20.0:
        raise CampaignError("release_altitude_m must be above 20 m")
    try:   # a vehicle file is read here, so a bad one is one clear error, not 600 failed runs
        cfg["vehicle"] = resolve_vehicle(cfg["vehicle"])
    except VehicleError as e:
        raise CampaignError(f"vehicle: {e}") from None
    if cfg["turbulence"] not in TURBULENCE_LEVELS:
        raise CampaignError(f"turbulence must be none|light|moderate|severe (got {cfg['turbulence']!r})")
    cfg["faults"] = _faults(cfg.get("faults") or {})
    if cfg["wind_knowledge"] not in ("forecast", "perfect"):
        raise CampaignError(f"wind_knowledge must be forecast|perfect (got {cfg['wind_knowledge']!r})")
    spare = cfg["release_reach_spare"]
    if spare is not None and (isinstance(spare, bool) or not isinstance(spare, (int, float))
                              or not 0.0 <= spare < 1.0):
        raise CampaignError(f"release_reach_spare must be null or a fraction in [0, 1) (got {spare!r})")
    if not isinstance(cfg["single_reference"], bool):
        raise CampaignError(f"single_reference must be true|false (got {cfg['single_reference']!r})")
    for k, settings in _SETTINGS.items():
        if not isinstance(cfg[k], dict):
            raise CampaignError(f"{k} must be a mapping")
        try:
            checked = settings_from_dict(settings, cfg[k], where=f"{k}: ")
        except SettingsError as e:
            raise CampaignError(str(e)) from e
        # the checked values fly, not the file's: a NaN meaning "none" (none_as_nan) becomes None, as
        # a ROS parameter does (the raw NaN turned margin_gust_reference's "always the full margin"
        # into no margin at all)
        cfg[k] = {name: getattr(checked, name) for name in cfg[k]}
    return cfg


def campaign_cases(path):
    """{case name: overrides} of a multi-case campaign file (its `cases:` mapping), else None.
    Each case is the file's campaign updated by the case's keys (e.g. campaign_faults.yaml: the
    no-fault baseline, each fault alone, all together)."""
    if not path:
        return None
    cases = _read(path).get("cases")
    if cases is None:
        return None
    if not isinstance(cases, dict) or not cases or not all(isinstance(v, dict) for v in cases.values()):
        raise CampaignError(f"{path}: cases must map case names to mappings of campaign keys")
    return {str(k): dict(v) for k, v in cases.items()}


def _faults(section):
    if not isinstance(section, dict):
        raise CampaignError("faults must be a mapping")
    unknown = set(section) - set(FAULT_KEYS)
    if unknown:
        raise CampaignError(f"unknown fault keys: {sorted(unknown)} (known: {list(FAULT_KEYS)})")
    out = {}
    for k, v in section.items():
        lo_hi = v if isinstance(v, (list, tuple)) else [v, v]
        lo, hi = FAULT_RANGES[k]
        if len(lo_hi) != 2 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                                      for x in lo_hi) or not lo <= lo_hi[0] <= lo_hi[1] <= hi:
            raise CampaignError(f"faults.{k}: expected a number or [low, high] within [{lo}, {hi}] (got {v!r})")
        out[k] = [float(lo_hi[0]), float(lo_hi[1])]
    return out


def _fault_draws(cfg, seed, release_altitude_m):
    """Scenario fields of the run's faults, from a generator of their own (the run's other draws
    stay what they are without faults)."""
    faults = cfg.get("faults") or {}
    if not faults:
        return {}
    rng = np.random.default_rng([seed, 16])

    def u(key):
        lo, hi = faults[key]
        return float(rng.uniform(lo, hi)) if hi > lo else lo

    def altitude(key):   # where it starts: anywhere in the descent above the floor
        return float(rng.uniform(min(MIN_FAULT_ALTITUDE_M[key], release_altitude_m), release_altitude_m))

    out = {}
    if "gnss_outage_s" in faults:
        out.update(gnss_outage_s=u("gnss_outage_s"), gnss_outage_altitude_m=altitude("gnss_outage_s"))
    if "brake_jam" in faults:
        p, side, alt = u("brake_jam"), ("left", "right")[int(rng.integers(2))], altitude("brake_jam")
        if rng.random() < p:
            out.update(brake_jam=side, brake_jam_altitude_m=alt)
    if "rigging_asymmetry" in faults:
        out["rigging_asymmetry"] = u("rigging_asymmetry") * (1.0 if rng.random() < 0.5 else -1.0)
    if "turn_rate_scale" in faults:
        out["turn_rate_scale"] = u("turn_rate_scale")
    if "nav_outlier_rate_hz" in faults:
        out["nav_outlier_rate_hz"] = u("nav_outlier_rate_hz")
    return out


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
    mass_factor = u("mass_factor")      # (the draws keep their order: run k's scenario never changes)
    z0 = u("release_altitude_m")
    scn = Scenario(
        seed=int(seed), guidance=guidance, vehicle=cfg["vehicle"], mass_factor=mass_factor,
        x_m=dist * math.cos(bearing), y_m=dist * math.sin(bearing), z_m=z0,
        heading_rad=math.radians(u("heading_deg")), wind_speed_mps=u("wind_speed_10m_mps"),
        wind_from_rad=wind_from, shear_exponent=u("shear_exponent"), veer_rad_per_km=u("veer_rad_per_km"),
        turbulence=cfg["turbulence"], nav_position_std_m=u("nav_position_std_m"),
        nav_velocity_std_mps=u("nav_velocity_std_mps"), nav_heading_std_rad=math.radians(u("nav_heading_std_deg")),
        nav_latency_s=u("nav_latency_s"), forecast_bias_mps=(b * math.cos(bias_dir), b * math.sin(bias_dir)),
        forecast_random_mps=u("forecast_random_mps"), replan=dict(cfg["replan"]), gains=dict(cfg["gains"]),
        wind_estimator=dict(cfg["wind_estimator"]), em=dict(cfg["em"]), wind_knowledge=cfg["wind_knowledge"],
        single_reference=cfg["single_reference"], **_fault_draws(cfg, seed, z0),
    )
    if cfg["release_reach_spare"] is not None:
        dist = _within_reach(cfg, scn, bearing, dist)
        scn.x_m, scn.y_m = dist * math.cos(bearing), dist * math.sin(bearing)
    return scn


def _within_reach(cfg, scn, bearing, dist):
    """The release distance drawn over release_distance_m, mapped onto the part of that range from
    which the target stays within the landing cone (parafoil_sim LandingCone) with
    release_reach_spare of the air path to spare, along the drawn bearing: a computed air release
    point's dispersion, never a release no guidance could bring home. Where the cone ends inside
    the range's low end, the release is at the cone's edge."""
    lo, hi = cfg["release_distance_m"]
    ds_trim = cfg["gains"].get("ds_trim", ControllerGains().ds_trim)
    cone = landing_cone(scn.vehicle, scn.z_m, truth_wind(scn), ds_trim, scn.mass_factor)
    edge = cone.distance_to_edge_m(bearing, cfg["release_reach_spare"])
    if edge <= lo:
        return edge
    top = min(hi, edge)
    return lo + (dist - lo) * (top - lo) / (hi - lo) if hi > lo else lo


def _range_dispersion(runs):
    """Mean and std of the touchdown along (+ = long) and across (+ = left of) the landing heading:
    range and cross-range dispersion. Runs logged before the split was recorded are left out."""
    out = {}
    for axis in ("along", "across"):
        v = np.array([r[f"touchdown_{axis}_m"] for r in runs if f"touchdown_{axis}_m" in r], dtype=float)
        v = v[np.isfinite(v)]
        out[f"mean_{axis}_m"] = float(v.mean()) if v.size else float("nan")
        out[f"std_{axis}_m"] = float(v.std()) if v.size else float("nan")
    return out


def statistics(runs):
    miss = np.array([r["miss_m"] for r in runs], dtype=float)
    head = np.array([r["heading_error_deg"] for r in runs], dtype=float)
    if miss.size == 0:
        return {}
    xy = np.array([[r["touchdown_x_m"], r["touchdown_y_m"]] for r in runs], dtype=float)
    centre = xy.mean(axis=0)
    return {
        "runs": int(miss.size),
        # the median radial miss about the target is the CEP50 about the target; the mean point
        # of impact (the bias) is reported beside it
        "median_miss_m": float(np.median(miss)),
        "p95_miss_m": float(np.percentile(miss, 95)),
        "max_miss_m": float(miss.max()),
        "mean_miss_m": float(miss.mean()),
        "mean_point_of_impact_m": centre.tolist(),
        **_range_dispersion(runs),
        "median_heading_error_deg": float(np.median(head)),
        "p95_heading_error_deg": float(np.percentile(head, 95)),
        "median_touchdown_vertical_mps": float(np.median([r["touchdown_vertical_mps"] for r in runs])),
        "median_touchdown_horizontal_mps": float(np.median([r["touchdown_horizontal_mps"] for r in runs])),
        "runs_with_flags": int(sum(1 for r in runs if r["flags"])),
        "scp_iterations_max": int(max(r["scp_iterations_max"] for r in runs)),
        "median_solve_time_ms": float(np.median([r["solve_time_ms_median"] for r in runs])),
    }
