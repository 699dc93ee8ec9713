"""Parafoil-payload parameters: loaded from YAML and validated (clear errors, never NaN)."""
import math
import os
from dataclasses import dataclass

import numpy as np
import yaml

DATA_DIR = os.path.join(os.path.dirname(__file__), "data")
AERO_KEYS = ("CD0", "CDa2", "CYb", "CL0", "CLa", "Cm0", "Cma", "Cmq", "Clb", "Clp", "Clr", "Clda",
             "Cnb", "Cnp", "Cnr", "Cnda", "CLds", "CDds")


class VehicleError(ValueError):
    pass


@dataclass
class VehicleParameters:
    name: str
    mass_kg: float
    span_m: float
    chord_m: float
    area_m2: float
    rigging_angle_rad: float
    inertia_kgm2: np.ndarray
    apparent_mass_kg: np.ndarray
    apparent_inertia_kgm2: np.ndarray
    cg_to_canopy_m: np.ndarray
    max_brake_m: float
    aero: dict
    payload_drag_area_m2: float
    actuator_time_constant_s: float
    actuator_rate_limit_per_s: float
    published_trim_airspeed_mps: float | None = None

    def scaled(self, mass_factor=1.0):
        """Copy with the mass (and inertia) scaled, e.g. for Monte-Carlo dispersions."""
        import copy
        v = copy.deepcopy(self)
        v.mass_kg *= mass_factor
        v.inertia_kgm2 = v.inertia_kgm2 * mass_factor
        return v


def _num(d, key, where, positive=False, nonneg=False):
    if key not in d:
        raise VehicleError(f"{where}: missing '{key}'")
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise VehicleError(f"{where}: '{key}' must be a finite number (got {v!r})")
    if positive and v <= 0:
        raise VehicleError(f"{where}: '{key}' must be > 0 (got {v})")
    if nonneg and v < 0:
        raise VehicleError(f"{where}: '{key}' must be >= 0 (got {v})")
    return float(v)


def _vec(d, key, where, shape):
    if key not in d:
        raise VehicleError(f"{where}: missing '{key}'")
    try:
        a = np.asarray(d[key], dtype=float)
    except (TypeError, ValueError):
        raise VehicleError(f"{where}: '{key}' must be numeric") from None
    if a.shape != shape or not np.all(np.isfinite(a)):
        raise VehicleError(f"{where}: '{key}' must be a finite array of shape {shape}")
    return a


def parse_vehicle(d, where="vehicle"):
    if not isinstance(d, dict):
        raise VehicleError(f"{where}: expected a mapping")
    inertia = _vec(d, "inertia_kgm2", where, (3, 3))
    if not np.allclose(inertia, inertia.T) or np.any(np.linalg.eigvalsh(inertia) <= 0):
        raise VehicleError(f"{where}: inertia_kgm2 must be symmetric positive definite")
    am = _vec(d, "apparent_mass_kg", where, (3,))
    ai = _vec(d, "apparent_inertia_kgm2", where, (3,))
    if np.any(am < 0) or np.any(ai < 0):
        raise VehicleError(f"{where}: apparent mass/inertia must be >= 0")
    aero_d = d.get("aero")
    if not isinstance(aero_d, dict):
        raise VehicleError(f"{where}: missing 'aero' mapping")
    aero = {k: _num(aero_d, k, where + ".aero") for k in AERO_KEYS}
    if aero["CD0"] <= 0:
        raise VehicleError(f"{where}.aero: CD0 must be > 0")
    act = d.get("actuator") or {}
    payload = d.get("payload") or {}
    for key, sub in (("actuator", act), ("payload", payload)):
        if not isinstance(sub, dict):
            raise VehicleError(f"{where}: '{key}' must be a mapping (got {sub!r})")
    trim = d.get("published_trim_airspeed_mps")
    return VehicleParameters(
        name=str(d.get("name", "vehicle")),
        mass_kg=_num(d, "mass_kg", where, positive=True), span_m=_num(d, "span_m", where, positive=True),
        chord_m=_num(d, "chord_m", where, positive=True), area_m2=_num(d, "area_m2", where, positive=True),
        rigging_angle_rad=math.radians(_num(d, "rigging_angle_deg", where)),
        inertia_kgm2=inertia, apparent_mass_kg=am, apparent_inertia_kgm2=ai,
        cg_to_canopy_m=_vec(d, "cg_to_canopy_m", where, (3,)),
        max_brake_m=_num(d, "max_brake_m", where, positive=True), aero=aero,
        payload_drag_area_m2=_num(payload, "drag_area_m2", where + ".payload", nonneg=True)
        if "drag_area_m2" in payload else 0.0,
        actuator_time_constant_s=_num(act, "time_constant_s", where + ".actuator", positive=True),
        actuator_rate_limit_per_s=_num(act, "rate_limit_per_s", where + ".actuator", positive=True),
        published_trim_airspeed_mps=None if trim is None else _num(d, "published_trim_airspeed_mps", where,
                                                                   positive=True),
    )


LENGTH_KEYS = ("span_m", "chord_m", "thickness_m", "max_brake_m")


def geometric_scaling(d: dict, k: float, mass_kg: float, name: str) -> dict:
    """A vehicle file (as a dict) scaled by the length ratio k to another mass: the rule heavy.yaml and
    medium.yaml state. Lengths x k, area x k^2, inertia x (mass ratio) k^2, apparent mass x k^3 and
    apparent inertia x k^5 (they are air volumes and their moments); the aerodynamic coefficients,
    the payload and the actuator are kept (set them after). A published trim airspeed no longer holds.
    For families of vehicles nobody has flown here (benchmarks/unseen_vehicles.py)."""
    import copy
    if not (k > 0.0 and mass_kg > 0.0):
        raise VehicleError(f"geometric_scaling: k and mass must be > 0 (got {k}, {mass_kg})")
    out, m = copy.deepcopy(d), mass_kg / float(d["mass_kg"])
    out["name"], out["mass_kg"] = name, float(mass_kg)
    for key in LENGTH_KEYS:
        if key in d:
            out[key] = float(d[key]) * k
    out["area_m2"] = float(d["area_m2"]) * k * k
    out["inertia_kgm2"] = [[float(x) * m * k * k for x in row] for row in d["inertia_kgm2"]]
    out["apparent_mass_kg"] = [float(x) * k ** 3 for x in d["apparent_mass_kg"]]
    out["apparent_inertia_kgm2"] = [float(x) * k ** 5 for x in d["apparent_inertia_kgm2"]]
    out["cg_to_canopy_m"] = [float(x) * k for x in d["cg_to_canopy_m"]]
    out["published_trim_airspeed_mps"] = None
    return out


def read_vehicle_file(name_or_path) -> dict:
    """The YAML of a bundled vehicle or a path, as a dict (not validated: parse_vehicle does that)."""
    return _read_yaml(vehicle_path(name_or_path))


def _read_yaml(path) -> dict:
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise VehicleError(f"{path}: cannot read: {e}") from None
    except yaml.YAMLError as e:
        raise VehicleError(f"{path}: invalid YAML: {' '.join(str(e).split())}") from None


def bundled_vehicles():
    """Names of the vehicle files shipped in vehicle/data/."""
    return sorted(f[:-5] for f in os.listdir(DATA_DIR) if f.endswith(".yaml"))


def vehicle_path(name_or_path):
    """The YAML file of a bundled vehicle name or of a path; VehicleError if there is none."""
    if not isinstance(name_or_path, str) or not name_or_path:
        raise VehicleError(f"vehicle must be a bundled name or a YAML path (got {name_or_path!r})")
    if name_or_path in bundled_vehicles():
        return os.path.join(DATA_DIR, f"{name_or_path}.yaml")
    if os.path.isfile(name_or_path):
        return os.path.abspath(name_or_path)
    raise VehicleError(f"vehicle {name_or_path!r} is neither a bundled vehicle ({', '.join(bundled_vehicles())}) "
                       "nor a file")


def resolve_vehicle(name_or_path):
    """A bundled name as it is, a file as its absolute path (what another process or a worker in
    another directory can load), after checking that it loads: VehicleError says why not."""
    load_vehicle(name_or_path)
    return name_or_path if name_or_path in bundled_vehicles() else vehicle_path(name_or_path)


def load_vehicle(name_or_path="snowflake"):
    """Load a bundled vehicle by name (see bundled_vehicles()) or a YAML file of the same schema."""
    path = vehicle_path(name_or_path)
    return parse_vehicle(_read_yaml(path), where=os.path.basename(path))
