"""In-flight estimate of the wind the forecast does not contain (the low-frequency gust).

The guidance knows a mean profile w(z). Turbulence adds a gust g that stays correlated for tens
of seconds near the ground (Dryden: L_u / V ~ 20-40 s below 100 m, MIL-F-8785C), long enough to
matter for the last replans. With GPS ground velocity v_g, heading psi and yaw rate omega,

    v_g - w(z) = V_a(z) [cos(psi + beta(omega)), sin(psi + beta(omega))] + g + noise,

with two things a parafoil does that a point mass does not:
- V_a(z) = V_ref sqrt(rho(z_ref) / rho(z)): a steady glide keeps its dynamic pressure, so the
  airspeed falls as the air thickens (the paper's own model, Sec. 2; about 6 % from 1200 m to the
  ground). The state is V_ref, the airspeed at the density of the first sample: a random walk
  then only has to follow the brake trim, and the airspeed the planner gets is the one at the
  vehicle's altitude, not one a slow filter is still bringing down.
- beta(omega) = beta_full omega / k: in a turn the canopy points into the turn and the air
  velocity lags the heading. Without the term the crab is a lateral velocity the filter can only
  call a gust, which the plans then fly as wind (the still-air figures: docs/history.md, session
  13). beta_full (the crab at the full turn rate k, the identified turn gain) is a slow state.
An extended Kalman filter on s = [V_ref, beta_full, g_e, g_n] (the air velocity points along
psi + beta: the model is linearized at each prediction), V_ref a slow random walk, g a first-order
Gauss-Markov process (the Dryden u/v bands' low-pass, time constant tau). Straight flight alone
cannot separate V_a from the along-heading gust; turns make it observable and the priors split
the rest (slow = airspeed, fast = gust). No aerodynamic coefficient is needed. Samples are
averaged over `update_period_s` before each filter update: heading noise sits in the regressor
(errors in variables), which biases the airspeed low by ~V sigma_psi^2 per update; averaging 10
samples and updating 10x less often cuts that bias 100x (measured: 1 deg heading noise at 10 Hz
drifted V_a by -3 m/s in 200 s before).

For planning, the predicted gust decays as exp(-dt / tau) along the plan's time of flight, and
its slow average (the forecast error) can be held instead: ``planning_wind`` returns a
WindProfile with that offset added, so the SCP is unchanged.
"""
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import WindProfile
from parafoil_common.core.settings import setting
from parafoil_common.core.timebase import TIME_TOLERANCE_S

from .atmosphere import speed_scale


@dataclass
class WindEstimatorSettings:
    gust_length_m: float = setting(175.0, "gust correlation length: the correlation time is this over the "
                                          "estimated airspeed (Dryden L_u ~ 100-250 m below 100 m, MIL-F-8785C) "
                                          "(m)", 1.0, 5000.0)
    gust_sigma_mps: float = setting(1.2, "gust prior std: light turbulence sigma_u at 50 m (MIL-F-8785C worked "
                                         "value) (m/s)", 0.01, 20.0)
    airspeed_walk_per_sqrt_s: float = setting(0.003, "airspeed random walk, fraction of the airspeed: slow change "
                                                     "with density and brake trim (1/sqrt(s))", 0.0, 1.0)
    measurement_std: float = setting(0.05, "velocity residual std, fraction of the airspeed: sideslip, crab in "
                                           "turns, GNSS noise", 0.0001, 2.0)
    airspeed_prior_std: float = setting(0.15, "airspeed prior std, fraction of the first airspeed guess",
                                        0.0001, 5.0)
    crab_prior_rad: float = setting(0.3, "prior std of the crab angle at a full-authority turn (air velocity minus "
                                         "heading; the bundled 6-DOF vehicles: 0.2-0.3 rad) (rad)", 0.0, 1.5)
    crab_walk_per_sqrt_s: float = setting(0.002, "random walk of that crab angle (rad/sqrt(s))", 0.0, 1.0)
    max_gust_mps: float = setting(5.0, "clamp of the gust estimate: a larger 'gust' is a fault, not wind (m/s)",
                                  0.0, 100.0)
    update_period_s: float = setting(1.0, "samples are averaged over this window, then one update (s)", 0.0, 60.0)
    rms_tau_s: float = setting(30.0, "averaging time of the gust RMS, the turbulence-level estimate (s)",
                               0.1, 3600.0)
    bias_tau_s: float = setting(60.0, "averaging time of the slow part, the forecast error (s)", 0.1, 3600.0)


class WindEstimator:
    def __init__(self, settings: WindEstimatorSettings | None = None):
        self.s = settings or WindEstimatorSettings()
        self.x = None          # [V_ref, beta_full, g_e, g_n]
        self.P = None
        self.t = None
        self._acc = None       # [sum d_e, sum d_n, sum cos, sum sin, count, first t, sum z, sum omega/k, n z]
        self.z_ref = None      # altitude of the first sample: V_ref is the airspeed at its density (m)
        self.z = None          # altitude of the last update (m)
        # running mean square of the gust estimate (m^2/s^2); starts at the prior sigma^2: assume
        # turbulent air until the flight shows otherwise (the conservative side for the margin)
        self._ms = self.s.gust_sigma_mps ** 2
        self._bias = np.zeros(2)   # low-pass of the gust estimate: what the forecast gets wrong

    @property
    def gust_mps(self):
        return np.zeros(2) if self.x is None else self.x[2:].copy()

    @property
    def bias_mps(self):
        """Slow (bias_tau_s) average of the estimated gust: the error of the known wind profile."""
        return self._bias.copy()

    @property
    def gust_rms_mps(self):
        """Running RMS of the estimated gust: how turbulent the air has been (0 in calm air)."""
        return math.sqrt(self._ms)

    @property
    def gust_tau_s(self):
        """Gust correlation time: the correlation length over the airspeed estimate (s)."""
        return self.s.gust_length_m / max(self.airspeed_mps or 0.5, 0.5)

    @property
    def airspeed_mps(self):
        """Horizontal airspeed at the altitude of the last update (m/s)."""
        return None if self.x is None else float(self.x[0]) * self._density_scale(self.z)

    @property
    def crab_rad(self):
        """Estimated crab angle at a full-authority turn (air velocity minus heading, rad)."""
        return 0.0 if self.x is None else float(self.x[1])

    def _density_scale(self, z_m):
        """V_a(z) / V_ref: sqrt(rho(z_ref) / rho(z)), 1 without altitudes."""
        if z_m is None or self.z_ref is None:
            return 1.0
        return float(speed_scale(self.z_ref, z_m))

    def update(self, t, ground_velocity_en, heading_rad, profile_wind_en, airspeed_guess_mps, z_m=None,
               turn_fraction=None):
        """One navigation sample. Non-finite input is ignored (returns False). z_m: altitude (the
        airspeed's density scaling; None: held constant); turn_fraction: the measured yaw rate over
        the identified turn gain, omega / k (the crab regressor; None: not modelled)."""
        vals = (t, *ground_velocity_en, heading_rad, *profile_wind_en, airspeed_guess_mps)
        if not all(math.isfinite(float(v)) for v in vals):
            return False
        z_ok = z_m is not None and math.isfinite(float(z_m))
        w_ok = turn_fraction is not None and math.isfinite(float(turn_fraction))
        d = np.asarray(ground_velocity_en, float)[:2] - np.asarray(profile_wind_en, float)[:2]
        if self._acc is None:
            self._acc = [0.0, 0.0, 0.0, 0.0, 0, t, 0.0, 0.0, 0]
        a = self._acc
        a[0] += d[0]
        a[1] += d[1]
        a[2] += math.cos(heading_rad)
        a[3] += math.sin(heading_rad)
        a[4] += 1
        a[6] += float(z_m) if z_ok else 0.0
        a[7] += float(turn_fraction) if w_ok else 0.0
        a[8] += 1 if z_ok else 0
        if self.x is not None and t - a[5] < self.s.update_period_s - TIME_TOLERANCE_S:
            return True
        self._acc = None
        n = a[4]
        z = a[6] / a[8] if a[8] else None
        return self._kalman(t, np.array([a[0] / n, a[1] / n]), math.atan2(a[3], a[2]), airspeed_guess_mps, z,
                            a[7] / n)

    def _kalman(self, t, d, heading_rad, airspeed_guess_mps, z_m=None, turn_fraction=0.0):
        s = self.s
        if self.x is None:
            self.z_ref = self.z = z_m
            self.x = np.array([float(airspeed_guess_mps), 0.0, 0.0, 0.0])
            self.v_scale = max(float(airspeed_guess_mps), 0.5)   # the speed the fractions are of (m/s)
            self.P = np.diag([(s.airspeed_prior_std * self.v_scale) ** 2, s.crab_prior_rad ** 2,
                              s.gust_sigma_mps ** 2, s.gust_sigma_mps ** 2])
            self.t = t
        if z_m is not None and self.z_ref is None:
            # altitudes arrive after the first samples: V_ref is the airspeed at this density
            self.z_ref = z_m
        self.z = z_m if z_m is not None else self.z
        dt = min(max(t - self.t, 0.0), 5.0)
        self.t = t
        # predict: V_ref and the crab random walks, gust Gauss-Markov (exact discretization)
        a = math.exp(-dt / self.gust_tau_s)
        F = np.diag([1.0, 1.0, a, a])
        Q = np.diag([(s.airspeed_walk_per_sqrt_s * self.v_scale) ** 2 * dt, s.crab_walk_per_sqrt_s ** 2 * dt,
                     s.gust_sigma_mps ** 2 * (1 - a * a), s.gust_sigma_mps ** 2 * (1 - a * a)])
        self.x = F @ self.x
        self.P = F @ self.P @ F.T + Q
        # the air velocity points along heading + crab: h(x) = V_ref scale [cos th, sin th] + g, th = psi +
        # beta_full omega / k, linearized at the prediction (extended Kalman filter)
        scale = self._density_scale(self.z)
        th = heading_rad + float(self.x[1]) * turn_fraction
        c, sn = math.cos(th), math.sin(th)
        v = float(self.x[0]) * scale
        H = np.array([[scale * c, -v * turn_fraction * sn, 1.0, 0.0],
                      [scale * sn, v * turn_fraction * c, 0.0, 1.0]])
        y = d - (v * np.array([c, sn]) + self.x[2:])
        S = H @ self.P @ H.T + np.eye(2) * (s.measurement_std * self.v_scale) ** 2
        K = self.P @ H.T @ np.linalg.inv(S)
        self.x = self.x + K @ y
        self.P = (np.eye(4) - K @ H) @ self.P
        self.P = 0.5 * (self.P + self.P.T)
        g = self.x[2:]
        n = float(np.hypot(*g))
        if n > s.max_gust_mps:
            self.x[2:] *= s.max_gust_mps / n
        b = 1.0 - math.exp(-dt / s.rms_tau_s)
        self._ms += b * (float(self.x[2] ** 2 + self.x[3] ** 2) - self._ms)
        self._bias += (1.0 - math.exp(-dt / s.bias_tau_s)) * (self.x[2:] - self._bias)
        return True

    def planning_wind(self, profile: WindProfile, z_m, sink_rate_mps, gust=True, bias=False):
        """Profile + the estimated wind error over the rest of the descent, as a WindProfile.

        gust: the current gust estimate, decaying as exp(-dt / tau) over the time to reach each
        altitude below z; bias: the slow average (bias_mps, the forecast error) held constant.
        With both, the slow part persists and only the rest of the gust decays."""
        g = self.gust_mps if gust else np.zeros(2)
        b = self.bias_mps if bias else np.zeros(2)
        if not (np.any(g) or np.any(b)):
            return profile
        alt = np.union1d(profile.altitude_m, np.linspace(0.0, max(z_m, 1.0), 25))
        base = profile(alt)
        dt = np.maximum(z_m - alt, 0.0) / max(sink_rate_mps, 0.1)
        decay = np.exp(-dt / self.gust_tau_s) if gust else np.zeros_like(alt)
        offset = b[None, :] + (g - b)[None, :] * decay[:, None]
        return WindProfile(alt, base[:, 0] + offset[:, 0], base[:, 1] + offset[:, 1])
