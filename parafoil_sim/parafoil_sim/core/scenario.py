"""The conditions of one drop, and the plant, wind and known wind they make (ROS-free).

Used by the sim node and by the closed-loop runner, so both fly the same plant from the same
parameters. The wind the guidance may know (``known_wind``) is the truth's mean profile plus a
forecast error; the truth adds Dryden turbulence inside the simulator.
"""
import functools
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import WindProfile
from parafoil_common.core.settings import described_fields, setting

from .environment import atmosphere
from .environment.wind import TurbulenceSettings, frozen_in_altitude, power_law_profile
from .faults import Faults
from .simulator import InitialState, NavNoise, SimConfig, Simulator, random_streams
from .vehicle import load_vehicle


@dataclass
class FlightConditions:
    """One drop. Wind: power-law shear (speed at 10 m, blowing FROM wind_from_rad, ENU angle).
    Defaults: the `make land` mission (config/sim.yaml, tested equal), released upwind of the target."""

    seed: int = setting(1, "turbulence / navigation noise / forecast error seed", 0, 2 ** 31 - 1)
    vehicle: str = setting("snowflake", "vehicle: a bundled name (snowflake, heavy) or a vehicle YAML file")
    mass_factor: float = setting(1.0, "payload mass scale", 0.5, 2.0)
    x_m: float = setting(350.0, "release east of the target (m)", -2e4, 2e4)
    y_m: float = setting(120.0, "release north of the target (m)", -2e4, 2e4)
    z_m: float = setting(500.0, "release altitude above the target (m)", 20.0, 1e4)
    heading_rad: float = setting(2.0, "heading at release, CCW from east (rad)", -10.0, 10.0)
    wind_speed_mps: float = setting(2.5, "mean wind at 10 m (m/s)", 0.0, 30.0)
    wind_from_rad: float = setting(0.0, "direction the wind blows FROM (ENU rad)", -10.0, 10.0)
    shear_exponent: float = setting(1.0 / 7.0, "power-law shear exponent (1/7: neutral boundary layer)", 0.0, 0.6)
    veer_rad_per_km: float = setting(0.3, "wind veer with altitude (rad/km)", -3.0, 3.0)
    turbulence: str = setting("light", "MIL-F-8785C turbulence level", choices=("none", "light", "moderate",
                                                                                  "severe"))
    nav_position_std_m: float = setting(0.0, "navigation position noise (m)", 0.0, 50.0)
    nav_velocity_std_mps: float = setting(0.0, "navigation velocity noise (m/s)", 0.0, 5.0)
    nav_heading_std_rad: float = setting(0.0, "navigation heading noise (rad)", 0.0, 0.5)
    nav_latency_s: float = setting(0.0, "navigation latency; odometry is stamped with the measurement time (s)",
                                   0.0, 2.0)
    forecast_bias_mps: tuple = (0.0, 0.0)   # wind known to the guidance = truth mean + bias + noise
    forecast_random_mps: float = setting(0.0, "random error of the known wind profile (m/s)", 0.0, 10.0)
    # faults (core/faults.py), unknown to the guidance and control; off by default
    gnss_outage_s: float = setting(0.0, "fault: GNSS outage, position and velocity unavailable for this long (s)",
                                   0.0, 600.0)
    gnss_outage_altitude_m: float = setting(0.0, "fault: the GNSS outage starts at this altitude on the way down (m)",
                                            0.0, 1e4)
    brake_jam: str = setting("none", "fault: this brake freezes where it is", choices=("none", "left", "right"))
    brake_jam_altitude_m: float = setting(0.0, "fault: the brake jams at this altitude on the way down (m)", 0.0, 1e4)
    rigging_asymmetry: float = setting(0.0, "fault: asymmetric brake offset the G&C do not know (normalized "
                                            "deflection, + = right turn)", -0.5, 0.5)
    turn_rate_scale: float = setting(1.0, "fault: scale of the plant's turn response (Clda, Cnda)", 0.2, 3.0)
    nav_outlier_rate_hz: float = setting(0.0, "fault: navigation outliers (10-50 m, 10-40 deg) per second",
                                         0.0, 10.0)

    def faults(self) -> Faults:
        return Faults(**{f: getattr(self, f) for f in FAULT_FIELDS})


FAULT_FIELDS = ("gnss_outage_s", "gnss_outage_altitude_m", "brake_jam", "brake_jam_altitude_m", "rigging_asymmetry",
                "turn_rate_scale", "nav_outlier_rate_hz")

# FlightConditions field -> sim_node parameter name, where they differ (config/sim.yaml uses the parameters)
PARAMETER_NAMES = {"x_m": "initial_x_m", "y_m": "initial_y_m", "z_m": "initial_z_m",
                   "heading_rad": "initial_heading_rad", "wind_speed_mps": "wind_speed_10m_mps"}


def conditions_from_parameters(params: dict) -> dict:
    """FlightConditions fields from sim_node parameters (a params file's ros__parameters)."""
    names = [(f.name, PARAMETER_NAMES.get(f.name, f.name)) for f in described_fields(FlightConditions)]
    return {field: params[name] for field, name in names if name in params}


@dataclass
class LandingState:
    """Where a flight ended: at touchdown, or the current truth if it has not touched down yet."""

    position_m: np.ndarray
    velocity_mps: np.ndarray
    heading_rad: float
    touched_down: bool


def landing_state(sim: Simulator) -> LandingState:
    td = sim.touchdown
    if td is not None:
        return LandingState(td.position_m, td.velocity_mps, td.heading_rad, True)
    tr = sim.truth()
    return LandingState(tr["position_m"], tr["velocity_mps"], tr["heading_rad"], False)


def truth_wind(scn: FlightConditions) -> WindProfile:
    return power_law_profile(scn.wind_speed_mps, scn.wind_from_rad, exponent=scn.shear_exponent,
                             top_m=max(3000.0, scn.z_m + 200.0), veer_rad_per_km=scn.veer_rad_per_km)


def known_wind(scn: FlightConditions, truth: WindProfile) -> WindProfile:
    if scn.forecast_random_mps == 0.0 and scn.forecast_bias_mps == (0.0, 0.0):
        return truth
    rng = random_streams(scn.seed)["forecast"]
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
        seed=scn.seed, faults=scn.faults()))


def steady_flight(vehicle, left, right, settle_s=40.0, z_m=300.0):
    """The plant settled at fixed brakes in still air, released 6 m/s x settle_s above z_m: (turn rate
    rad/s, + right; horizontal speed m/s; sink m/s; altitude m where it was measured). vehicle_tables' tables and
    the landing cone read the vehicle's glide from here, not from a file's number."""
    sim = Simulator(SimConfig(vehicle=vehicle, turbulence=TurbulenceSettings(level="none"),
                              initial=InitialState(z_m=z_m + 6.0 * settle_s)))
    sim.step(left, right, settle_s)
    tr = sim.truth()
    v = tr["velocity_mps"]
    return -tr["yaw_rate_rps"], math.hypot(v[0], v[1]), -v[2], float(tr["position_m"][2])


@functools.lru_cache(maxsize=32)
def _trim_glide(vehicle, ds_trim):
    """(horizontal speed, sink, density where measured) of the straight glide at the symmetric brake."""
    _, speed, sink, z = steady_flight(load_vehicle(vehicle), ds_trim, ds_trim)
    return speed, sink, atmosphere.density_kgpm3(z)


@dataclass(frozen=True)
class LandingCone:
    """The releases from which the target (the origin) can still be reached gliding at a fixed
    symmetric brake through the mean wind: the vehicle flies an air path of at most ``air_path_m``
    (its glide ratio times the height; turns only shorten the reach) while the air mass drifts it by
    ``drift_m``, so the release must lie within air_path_m of the point -drift_m upwind of the
    target: the paper's "landing cone", the set of positions from which a feasible trajectory exists.
    The turbulence, the turns and the identification manoeuvre are not in it: a release needs spare."""

    drift_m: tuple           # (east, north) drift of the air mass over the descent
    air_path_m: float        # the still-air glide path from the release height
    descent_s: float         # the descent's duration at the trim sink

    def distance_to_edge_m(self, bearing_rad, spare=0.0):
        """How far from the target along the bearing (ENU angle of the release seen from the target)
        a release still has `spare` of its air path to spare; 0 if none does (a drift that large)."""
        ux, uy = math.cos(bearing_rad), math.sin(bearing_rad)
        r = (1.0 - spare) * self.air_path_m
        ud = ux * self.drift_m[0] + uy * self.drift_m[1]
        disc = ud * ud - (self.drift_m[0] ** 2 + self.drift_m[1] ** 2) + r * r
        return max(0.0, -ud + math.sqrt(disc)) if disc >= 0.0 else 0.0


def landing_cone(vehicle: str, z_m: float, wind: WindProfile, ds_trim: float, mass_factor: float = 1.0,
                 dz_m: float = 5.0) -> LandingCone:
    """The landing cone of a release at z_m above the target in the mean wind, from the plant's
    straight glide at ds_trim in still air (steady_flight): the speeds scale with sqrt(wing loading /
    density) (the glide ratio stays), the drift is the wind integrated over the descent's time."""
    speed, sink, _ = _trim_glide(vehicle, float(ds_trim))
    descent = nominal_descent(vehicle, ds_trim, mass_factor)
    z = np.arange(0.5 * dz_m, z_m, dz_m)
    dz = np.full(z.shape, dz_m)
    if z.size:
        dz[-1] = z_m - (z[-1] - 0.5 * dz_m)
    dt = dz / np.array([descent(float(h))[0] for h in z])
    drift = (wind(z) * dt[:, None]).sum(axis=0)
    return LandingCone((float(drift[0]), float(drift[1])), float(speed / sink * z_m), float(dt.sum()))


def nominal_descent(vehicle: str, ds_trim: float, mass_factor: float = 1.0):
    """descent(h_m) -> (sink_mps, airspeed_mps) of the straight glide at the symmetric brake ds_trim
    (steady_flight in still air), at altitude h: the speeds scale with sqrt(wing loading / density)."""
    speed, sink, rho_ref = _trim_glide(vehicle, float(ds_trim))
    airspeed = math.hypot(speed, sink)

    def descent(h_m):
        f = math.sqrt(mass_factor * rho_ref / atmosphere.density_kgpm3(h_m))
        return sink * f, airspeed * f
    return descent


def perfect_wind(scn: FlightConditions, truth: WindProfile, known: WindProfile, ds_trim: float,
                 above_release_m: float = 50.0):
    """wind_knowledge "perfect" (the paper's "known wind distribution"): (the plant's wind, the
    guidance's wind). The drop's turbulence, from its own stream, frozen as a function of altitude
    along the nominal descent at ds_trim (frozen_in_altitude); the plant flies it with its own
    time-indexed gusts off, and the guidance is given its known mean profile plus the same gusts,
    so what it knows is what the plant meets at every altitude (mean known: the truth's)."""
    rng = random_streams(scn.seed)["turbulence"]
    plant = frozen_in_altitude(truth, TurbulenceSettings(level=scn.turbulence), rng, scn.z_m + above_release_m,
                               nominal_descent(scn.vehicle, ds_trim, scn.mass_factor))
    z = plant.altitude_m
    gust = plant(z) - truth(z)
    mean = known(z)
    return plant, WindProfile(z, mean[:, 0] + gust[:, 0], mean[:, 1] + gust[:, 1])
