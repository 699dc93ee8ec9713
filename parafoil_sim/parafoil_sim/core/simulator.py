"""Truth simulator: 6-DOF plant + actuators + ISA atmosphere + wind field + navigation output.

API (ROS-free): ``sim = Simulator(config); nav = sim.reset(); nav = sim.step(left, right, dt)``.
Commands are normalised brake deflections (0..1, saturated here); the truth integrates with RK4
at ``truth_rate_hz``; ``sim.touchdown`` is set (interpolated to z = 0) when the ground is hit.
"""
import copy
import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from parafoil_common.core import NavState, WindProfile, ros_time_s

from .dynamics.sixdof import SixDofModel, euler_from_quat, quat_from_euler, rotation_matrix
from .environment import atmosphere
from .environment.wind import TurbulenceSettings, WindField
from .faults import BRAKE_SIDES, OUTLIER_HEADING_RAD, OUTLIER_POSITION_M, Faults


@dataclass
class Touchdown:
    t: float
    position_m: np.ndarray
    velocity_mps: np.ndarray
    heading_rad: float


@dataclass
class NavNoise:
    position_std_m: float = 0.0
    velocity_std_mps: float = 0.0
    heading_std_rad: float = 0.0
    latency_s: float = 0.0


@dataclass
class InitialState:
    x_m: float = 0.0
    y_m: float = 0.0
    z_m: float = 1000.0
    heading_rad: float = 0.0


@dataclass
class SimConfig:
    vehicle: object = None
    wind_profile: object = None            # parafoil_common WindProfile (steady part)
    turbulence: TurbulenceSettings = field(default_factory=TurbulenceSettings)
    initial: InitialState = field(default_factory=InitialState)
    nav_noise: NavNoise = field(default_factory=NavNoise)
    truth_rate_hz: float = 100.0
    wind_rate_hz: float = 20.0   # gust filters are discretized exactly: any step keeps their statistics
    seed: int = 0
    compiled: bool = True        # the numba inner loop (core/fast_plant.py); False: the pure-Python reference
    faults: Faults = field(default_factory=Faults)


APPARENT_MASS_UPDATE_S = 0.5   # the apparent mass follows the density every this many s (4 m of a heavy descent)
RANDOM_STREAMS = ("turbulence", "navigation", "forecast", "link", "faults")


def random_streams(seed):
    """The independent random generators of one drop, spawned from its seed (numpy SeedSequence):
    turbulence, navigation noise, forecast error, message loss on the link (sim node), fault draws
    (jam side and outliers). A stream added
    later leaves the others unchanged (child i of a SeedSequence depends on i alone)."""
    children = np.random.SeedSequence(seed).spawn(len(RANDOM_STREAMS))
    return {name: np.random.default_rng(c) for name, c in zip(RANDOM_STREAMS, children)}


def enu_to_ned(v):
    """ENU -> NED as Python floats (numpy scalars are ~3x slower in the RK4 hot path)."""
    return (float(v[1]), float(v[0]), -float(v[2]))


class Simulator:
    def __init__(self, config: SimConfig):
        from .vehicle import load_vehicle

        self.cfg = config
        self.vehicle = config.vehicle or load_vehicle("snowflake")
        self.faults = config.faults
        if self.faults.turn_rate_scale != 1.0:     # the turn response off the identified one
            self.vehicle = copy.deepcopy(self.vehicle)
            for key in ("Clda", "Cnda"):
                self.vehicle.aero[key] *= self.faults.turn_rate_scale
        self.model = SixDofModel(self.vehicle)
        streams = random_streams(config.seed)
        self._fault_rng = streams["faults"]
        self.wind = WindField(config.wind_profile or WindProfile.calm(), config.turbulence, seed=streams["turbulence"])
        self.dt = 1.0 / config.truth_rate_hz
        self._wind_every = max(1, int(round(config.truth_rate_hz / config.wind_rate_hz)))
        self.rng = streams["navigation"]
        self.reset()

    def reset(self):
        ini = self.cfg.initial
        yaw_ned = math.pi / 2 - ini.heading_rad
        # start near trim: airspeed ~ the published/approximate trim, body pitched like trim
        trim = self.vehicle.published_trim_airspeed_mps or 7.5 * math.sqrt(
            (self.vehicle.mass_kg / self.vehicle.area_m2) / 2.4)
        self.state = [ini.y_m, ini.x_m, -ini.z_m, trim * 0.9, 0.0, trim * 0.4,
                      *quat_from_euler(0.0, 0.0, yaw_ned), 0.0, 0.0, 0.0]
        self.state = [float(x) for x in self.state]
        self.t = 0.0
        self.brakes = [0.0, 0.0]     # actual (after lag/rate limit/saturation)
        self.command = [0.0, 0.0]
        self.touchdown = None
        self._nav_queue = deque()
        self._wind_now = self.wind.current(ini.z_m)
        self._wind_ned = enu_to_ned(self._wind_now)
        self._steps = 0
        self.model.set_air_density(float(atmosphere.density_kgpm3(ini.z_m)))
        self._kernel = self._setup_kernel()
        self.fault_events = {}       # fault name -> sim time it started (flags of the run)
        self.outliers = 0
        self._jam = None             # (side index, frozen position)
        self._outage_t0 = None
        self._t_nav = None
        return self.nav()

    # ------------------------------------------------------------------ truth
    def truth(self):
        s = self.state
        R = rotation_matrix(*s[6:10])
        v_ned = R @ np.array(s[3:6]) + np.array(self._wind_ned)   # state velocity is air-relative
        roll, pitch, yaw = euler_from_quat(*s[6:10])
        return dict(position_m=np.array([s[1], s[0], -s[2]]), velocity_mps=np.array([v_ned[1], v_ned[0], -v_ned[2]]),
                    heading_rad=math.pi / 2 - yaw, roll_rad=roll, pitch_rad=pitch, yaw_rate_rps=-s[12],
                    wind_mps=np.array(self._wind_now))

    def airspeed_mps(self):
        s = self.state
        return math.sqrt(s[3] ** 2 + s[4] ** 2 + s[5] ** 2)

    def _actuators(self, dt):
        vp = self.vehicle
        a = 1.0 - math.exp(-dt / vp.actuator_time_constant_s)
        lim = vp.actuator_rate_limit_per_s * dt
        for i in range(2):
            cmd = min(max(self.command[i], 0.0), 1.0)            # saturation
            d = (cmd - self.brakes[i]) * a
            self.brakes[i] += min(max(d, -lim), lim)             # rate limit

    def warm_up(self):
        """Load (or compile) the numba inner loop now, on a copy: a flight's first step then does
        not pay it (about 1.5 s in a fresh process). The simulator itself is unchanged."""
        if self._kernel is not None:
            copy.deepcopy(self).step(0.0, 0.0, self.dt)

    def step(self, left, right, duration_s):
        """Hold the commands for duration_s (integer number of truth steps); returns nav."""
        if not (math.isfinite(left) and math.isfinite(right)):
            left, right = self.command            # a NaN command is ignored (hold last)
        self.command = [float(left), float(right)]
        self._apply_jam()
        n = max(1, int(round(duration_s / self.dt)))
        chunk = max(1, int(round(APPARENT_MASS_UPDATE_S / self.dt)))
        while n > 0 and self.touchdown is None:
            # the apparent mass at this altitude's density, for the next chunk (both paths alike)
            if self.model.set_air_density(float(atmosphere.density_kgpm3(-self.state[2]))) and \
                    self._kernel is not None:
                self._kernel["M6"][:] = self.model._M6
                self._kernel["Minv"][:] = self.model._Minv
            m = min(n, chunk)
            n -= m
            if self._kernel is not None:
                self._steps_compiled(m)
                continue
            for _ in range(m):
                if self.touchdown is not None:
                    break
                self._substep()
        return self.nav()

    def _apply_jam(self):
        """A jammed brake stays where it was when it jammed: its command is its position, so the
        actuator's lag and rate limit leave it there."""
        f = self.faults
        if self._jam is None and f.brake_jam != "none" and -self.state[2] <= f.brake_jam_altitude_m:
            side = BRAKE_SIDES.index(f.brake_jam)
            self._jam = (side, self.brakes[side])
            self.fault_events[f"brake_jam_{f.brake_jam}"] = self.t
        if self._jam is not None:
            self.command[self._jam[0]] = self._jam[1]

    # ------------------------------------------------------------ compiled path
    def _setup_kernel(self):
        """Arrays of the numba inner loop (core/fast_plant.py), or None for the reference path."""
        from . import fast_plant
        if not (self.cfg.compiled and fast_plant.AVAILABLE):
            return None
        m, w, vp = self.model, self.wind, self.vehicle
        bands = np.array([[b.xu, *b.xv, *b.xw] for b in (w.lf, w.hf)], dtype=float)
        steady = np.array([w.steady.altitude_m, w.steady.east_mps, w.steady.north_mps], dtype=float)
        turb = np.array([w.turb.w20_mps, float(w.turb.vertical), w._axis_rad, 0.0, self.dt * self._wind_every,
                         w.lf.ls, w.lf.ks, w.hf.ls, w.hf.ks])
        return {"run": fast_plant.run_steps, "bands": bands, "steady": steady, "turb": turb,
                "noise": np.zeros((2, 1024, 5)), "idx": np.array([1024, 1024], dtype=np.int64),
                "coef": np.array(m._coef, dtype=float), "rvec": np.array(m._r, dtype=float),
                "M6": np.array(m._M6), "Minv": np.array(m._Minv),
                "geo": np.array([m._S, m._b, m._c, m._rig, m._pd], dtype=float), "mg": float(m._mg),
                "aero": bool(m.aero_enabled),
                "act": np.array([1.0 - math.exp(-self.dt / vp.actuator_time_constant_s),
                                 vp.actuator_rate_limit_per_s * self.dt, self.faults.rigging_asymmetry])}

    def _steps_compiled(self, n):
        k = self._kernel
        s = np.array(self.state, dtype=float)
        brakes, command = np.array(self.brakes, dtype=float), np.array(self.command, dtype=float)
        wind_ned, wind_enu = np.array(self._wind_ned, dtype=float), np.array(self._wind_now, dtype=float)
        gust = np.array(self.wind.gust_enu, dtype=float)
        k["turb"][3] = getattr(self, "_rho", 0.0)
        ints = np.array([self._steps, self._wind_every], dtype=np.int64)
        left = n
        while left > 0 and self.touchdown is None:
            done, frac, why = k["run"](left, self.dt, s, brakes, command, wind_ned, wind_enu, gust, k["steady"],
                                       k["turb"], k["bands"], k["noise"], k["idx"], ints, k["coef"], k["rvec"],
                                       k["M6"], k["Minv"], k["geo"], k["mg"], k["aero"], k["act"])
            for _ in range(done - (1 if why == 1 else 0)):
                self.t += self.dt                 # one add per step, as the reference path does
            left -= done
            if why == 2:                          # gust noise: the same blocks of the same generator
                for band in (0, 1):
                    if k["idx"][band] >= k["noise"].shape[1]:
                        k["noise"][band] = (self.wind.lf if band == 0 else self.wind.hf).rng.standard_normal(
                            (1024, 5))
                        k["idx"][band] = 0
            elif why == 1:
                self.t += frac * self.dt
                self.state = s.tolist()
                self._wind_ned = (float(wind_ned[0]), float(wind_ned[1]), float(wind_ned[2]))
                tr = self.truth()
                self.touchdown = Touchdown(self.t, tr["position_m"], tr["velocity_mps"], tr["heading_rad"])
        self.state = s.tolist()
        self.brakes = brakes.tolist()
        self._wind_ned = (float(wind_ned[0]), float(wind_ned[1]), float(wind_ned[2]))
        self._wind_now = wind_enu.copy()
        self.wind.gust_enu = gust.copy()
        self.wind._axis_rad = float(k["turb"][2])
        self._rho = float(k["turb"][3])
        self._steps = int(ints[0])

    def _substep(self):
        dt = self.dt
        s = self.state
        h = -s[2]
        self._actuators(dt)
        bl, br = self.brakes
        da, ds = br - bl + self.faults.rigging_asymmetry, 0.5 * (bl + br)
        if self._steps % self._wind_every == 0:
            speed = math.sqrt(s[3] ** 2 + s[4] ** 2 + s[5] ** 2)  # ~airspeed scale for the gust filters
            self._wind_now = self.wind.step(dt * self._wind_every, h, speed)
            old = self._wind_ned
            self._wind_ned = enu_to_ned(self._wind_now)
            # ground velocity is continuous across the wind step: shift the air-relative velocity
            R = rotation_matrix(*s[6:10])
            dw = R.T @ np.subtract(self._wind_ned, old)
            s[3], s[4], s[5] = s[3] - float(dw[0]), s[4] - float(dw[1]), s[5] - float(dw[2])
            self._rho = float(atmosphere.density_kgpm3(h))
        self._steps += 1
        new = self.model.rk4(s, dt, self._wind_ned, self._rho, da, ds)
        if -new[2] <= 0.0:
            f = h / (h - (-new[2]))  # fraction of the step to z = 0
            interp = [a + f * (b - a) for a, b in zip(s, new)]
            self.state = interp
            self.t += f * dt
            tr = self.truth()
            self.touchdown = Touchdown(self.t, tr["position_m"], tr["velocity_mps"], tr["heading_rad"])
            return
        self.state = new
        self.t += dt

    def _nav_faults(self, pos, vel, hdg):
        """GNSS outage (position and velocity unavailable: NaN, attitude and heading go on) and
        outliers (one sample's position and heading jump), on the measurement."""
        f = self.faults
        if f.gnss_outage_s > 0.0:
            if self._outage_t0 is None and -self.state[2] <= f.gnss_outage_altitude_m:
                self._outage_t0 = self.t
                self.fault_events["gnss_outage"] = self.t
            if self._outage_t0 is not None and self.t < self._outage_t0 + f.gnss_outage_s:
                pos, vel = np.full(3, np.nan), np.full(3, np.nan)
        if f.nav_outlier_rate_hz > 0.0:
            dt = 0.0 if self._t_nav is None else self.t - self._t_nav
            rng = self._fault_rng
            if rng.random() < 1.0 - math.exp(-f.nav_outlier_rate_hz * dt):
                r, a = rng.uniform(*OUTLIER_POSITION_M), rng.uniform(-math.pi, math.pi)
                pos = pos + np.array([r * math.cos(a), r * math.sin(a), 0.0])
                hdg = hdg + rng.choice((-1.0, 1.0)) * rng.uniform(*OUTLIER_HEADING_RAD)
                self.outliers += 1
                self.fault_events.setdefault("nav_outliers", self.t)
        self._t_nav = self.t
        return pos, vel, hdg

    def fault_flags(self):
        """The faults this run met (campaign flags), e.g. ['brake_jam_left', 'gnss_outage', 'nav_outliers:7']."""
        flags = [k if k != "nav_outliers" else f"nav_outliers:{self.outliers}" for k in self.fault_events]
        f = self.faults
        if f.rigging_asymmetry != 0.0:
            flags.append(f"rigging_asymmetry:{f.rigging_asymmetry:+.3f}")
        if f.turn_rate_scale != 1.0:
            flags.append(f"turn_rate_scale:{f.turn_rate_scale:.3f}")
        return sorted(flags)

    def truth_track(self):
        qw, qx, qy, qz = self.state[6:10]
        return math.pi / 2 - math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))

    # -------------------------------------------------------------- navigation
    def nav(self):
        tr = self.truth()
        nz = self.cfg.nav_noise
        pos = tr["position_m"].copy()
        vel = tr["velocity_mps"].copy()
        hdg = tr["heading_rad"]
        if nz.position_std_m > 0:
            pos += self.rng.normal(0.0, nz.position_std_m, 3)
        if nz.velocity_std_mps > 0:
            vel += self.rng.normal(0.0, nz.velocity_std_mps, 3)
        if nz.heading_std_rad > 0:
            hdg += self.rng.normal(0.0, nz.heading_std_rad)
        pos, vel, hdg = self._nav_faults(pos, vel, hdg)
        # stamped on the ns grid of ROS time (what a subscriber of the sim node receives)
        sample = NavState(ros_time_s(self.t), pos, vel, hdg, tr["yaw_rate_rps"], tr["roll_rad"], tr["pitch_rad"])
        if nz.latency_s <= 0:
            return sample
        self._nav_queue.append(sample)
        while len(self._nav_queue) > 1 and self._nav_queue[1].t <= self.t - nz.latency_s:
            self._nav_queue.popleft()
        return self._nav_queue[0]
