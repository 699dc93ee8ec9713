"""Wind: steady profile + Dryden turbulence (MIL-F-8785C), two gust bands, seeded.

Steady part: an altitude table (parafoil_common WindProfile), e.g. from a power-law shear.
Gusts (MIL-F-8785C, low altitude, h in ft below 1000 ft; docs/reference.md):
  L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4; above 2000 ft L = 1750 ft; between
  1000 and 2000 ft L is interpolated linearly and the intensities are held at their 1000 ft
  value (isotropic there). W20 = 15 / 30 / 45 kt for light / moderate / severe.
  H_u = sigma_u sqrt(2 L_u/(pi V)) / (1 + (L_u/V) s),
  H_v = sigma_v sqrt(L_v/(pi V)) (1 + sqrt(3)(L_v/V) s) / (1 + (L_v/V) s)^2, H_w alike with L_w.
Discretization (exact for piecewise-constant L/V, in the spirit of Yeager 1998, NASA
CR-206937): in normalised time tau = V t / L each filter is a fixed linear system; a step of dt
is h = V dt / L, x+ = A(h) x + chol(P - A P A^T) n with P the stationary covariance, so the
stationary std is sigma whatever dt is (the classic mistake is unit-variance noise not scaled
for dt). The paper's two gust bands: low-frequency/high-amplitude = the MIL-F-8785C filters;
high-frequency/low-amplitude = the same filters with L/10 and 0.3 sigma (a project choice: the
paper gives no numbers; documented in docs/method.md). u is along the horizontal mean wind, v lateral
to it (the low-altitude axes, see WindField.step), w vertical (up positive in ENU output).
"""
import math
from dataclasses import dataclass

import numpy as np
from parafoil_common.core import WindProfile
from scipy.special import gammainc

FT = 0.3048
KT = 0.514444
W20_KT = {"none": 0.0, "light": 15.0, "moderate": 30.0, "severe": 45.0}  # MIL-F-8785C


def dryden_scales(h_m, w20_mps):
    """(sigma_u, sigma_w, L_u, L_w) in m/s and m at altitude h (m), MIL-F-8785C low altitude."""
    h_ft = max(h_m / FT, 10.0)  # the spec is defined from 10 ft up
    sig_w = 0.1 * w20_mps

    def low(hf):
        den = 0.177 + 0.000823 * hf
        return sig_w / den ** 0.4, hf / den ** 1.2, hf

    if h_ft <= 1000.0:
        su, lu, lw = low(h_ft)
    else:
        su, lu1000, lw1000 = low(1000.0)
        f = min((h_ft - 1000.0) / 1000.0, 1.0)
        lu = lu1000 + f * (1750.0 - lu1000)
        lw = lw1000 + f * (1750.0 - lw1000)
    return su, sig_w, lu * FT, lw * FT


# normalised second-order (Dryden v/w) filter: x1' = -x1 + x2, x2' = -x2 + n, y = (1-r3) x1 + r3 x2
_R3 = math.sqrt(3.0)
_P2 = np.array([[0.25, 0.25], [0.25, 0.5]])  # stationary covariance, unit white-noise intensity
# output map y = (1 - sqrt3) x1 + sqrt3 x2: var(y) = C P C^T = 1


def _second_order_step(x, h, n0, n1):
    """Exact step of the normalised filter: x+ = A x + chol(P - A P A^T) n, A = e^-h [[1, h], [0, 1]]."""
    e = math.exp(-h)
    # P - A P A^T = int_0^h e^(A s) B B^T e^(A^T s) ds = int_0^h e^(-2s) [[s^2, s], [s, 1]] ds, written as
    # regularized lower incomplete gammas: 1/4 - e^(-2h) (1/4 + h/2 + h^2/2) is the same number, but
    # for the usual h ~ 1e-3 it is a difference of two ~1/4 terms equal to ~h^3/3, and its rounding
    # noise (1e-8 relative) turned a 1e-12 brake difference into 1e-8 m/s of gust within a step
    q11 = 0.25 * float(gammainc(3.0, 2.0 * h))
    q12 = 0.25 * float(gammainc(2.0, 2.0 * h))
    q22 = -0.5 * math.expm1(-2.0 * h)
    l11 = math.sqrt(max(q11, 0.0))
    l21 = q12 / l11 if l11 > 1e-12 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    x1, x2 = x
    return (e * (x1 + h * x2) + l11 * n0, e * x2 + l21 * n0 + l22 * n1)


class DrydenBand:
    """One band of Dryden gusts (u first order, v and w second order), unit-std states."""

    def __init__(self, rng, length_scale=1.0, intensity_scale=1.0):
        self.rng = rng
        self.ls, self.ks = length_scale, intensity_scale
        self.xu = rng.standard_normal()
        c = np.linalg.cholesky(_P2)
        self.xv = tuple(c @ rng.standard_normal(2))
        self.xw = tuple(c @ rng.standard_normal(2))
        self._noise = iter(())

    def step(self, dt, h_m, airspeed_mps, w20_mps):
        su, sw, lu, lw = dryden_scales(h_m, w20_mps)
        lu, lw = lu * self.ls, lw * self.ls
        v = max(airspeed_mps, 0.5)
        n = self._draw5()
        a = math.exp(-v * dt / lu)
        self.xu = a * self.xu + math.sqrt(1.0 - a * a) * n[0]
        self.xv = _second_order_step(self.xv, v * dt / lu, n[1], n[2])
        self.xw = _second_order_step(self.xw, v * dt / lw, n[3], n[4])
        k = self.ks
        c0, c1 = 1.0 - _R3, _R3
        return (k * su * self.xu, k * su * (c0 * self.xv[0] + c1 * self.xv[1]),
                k * sw * (c0 * self.xw[0] + c1 * self.xw[1]))

    def _draw5(self):
        """Normal deviates drawn in blocks (same stream for a given seed, far fewer calls)."""
        try:
            return next(self._noise)
        except StopIteration:
            self._noise = iter(self.rng.standard_normal((1024, 5)).tolist())
            return next(self._noise)


@dataclass
class TurbulenceSettings:
    level: str = "light"           # MIL-F-8785C intensity: none / light / moderate / severe
    hf_length_scale: float = 0.1   # high-frequency band: L / 10 (project choice)
    hf_intensity_scale: float = 0.3  # high-frequency band: 0.3 sigma (project choice)
    vertical: bool = False          # paper: vertical wind neglected; issue: vertical optional

    @property
    def w20_mps(self):
        if self.level not in W20_KT:
            raise ValueError(f"turbulence level must be one of {sorted(W20_KT)}")
        return W20_KT[self.level] * KT


class WindField:
    """Steady profile + LF and HF Dryden bands; call step() once per truth step."""

    def __init__(self, steady, turbulence: TurbulenceSettings | None = None, seed=0):
        """seed: an int or a numpy Generator (the simulator passes its turbulence stream)."""
        self.steady = steady
        self.turb = turbulence or TurbulenceSettings()
        rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self.lf = DrydenBand(rng)
        self.hf = DrydenBand(rng, self.turb.hf_length_scale, self.turb.hf_intensity_scale)
        self.gust_enu = np.zeros(3)
        self._axis_rad = 0.0   # direction of the gust u axis (ENU angle): the mean wind's

    def step(self, dt, h_m, airspeed_mps):
        """Advance the gust filters; returns the total wind (ENU, m/s) at altitude h.

        Gust axes: MIL-F-8785C's low-altitude model (the regime of a landing) aligns u_g with the
        horizontal mean wind and w_g with the vertical (MIL-HDBK-1797; MathWorks' Dryden block,
        "low-altitude model"), so a gust is a property of the air, not of the vehicle's heading:
        a turn does not rotate it. In near-calm air (< 0.1 m/s) the last axis is kept."""
        w20 = self.turb.w20_mps
        if w20 > 0.0:
            u1, v1, w1 = self.lf.step(dt, h_m, airspeed_mps, w20)
            u2, v2, w2 = self.hf.step(dt, h_m, airspeed_mps, w20)
            u, v, w = u1 + u2, v1 + v2, (w1 + w2) if self.turb.vertical else 0.0
            mean = self.steady(h_m)
            if math.hypot(mean[0], mean[1]) >= 0.1:
                self._axis_rad = math.atan2(mean[1], mean[0])
            c, s = math.cos(self._axis_rad), math.sin(self._axis_rad)
            # u along the mean wind, v to its right (FRD-like convention), rotated into ENU
            self.gust_enu = np.array([c * u + s * v, s * u - c * v, w])
        return self.current(h_m)

    def current(self, h_m):
        mean = self.steady(h_m)
        return np.array([mean[0] + self.gust_enu[0], mean[1] + self.gust_enu[1], self.gust_enu[2]])


def power_law_profile(speed_ref_mps, from_direction_rad, ref_altitude_m=10.0, exponent=1.0 / 7.0,
                      top_m=3000.0, veer_rad_per_km=0.0, samples=31):
    """Steady shear profile as a table. from_direction_rad: ENU angle the wind blows FROM
    (CCW from east). Power-law exponent 1/7: neutral boundary layer (e.g. ESDU / IEC 61400-1)."""
    alt = np.linspace(0.0, top_m, samples)
    spd = speed_ref_mps * (np.maximum(alt, 1.0) / ref_altitude_m) ** exponent
    to_dir = from_direction_rad + math.pi + veer_rad_per_km * alt / 1000.0
    return WindProfile(alt, spd * np.cos(to_dir), spd * np.sin(to_dir))


def frozen_in_altitude(steady, turbulence: TurbulenceSettings, rng, z_top_m, descent, dt_s=0.05):
    """One turbulence realization frozen as a function of altitude: the steady profile plus the
    horizontal gusts a WindField meets descending from z_top_m to the ground along a nominal
    descent, as one WindProfile (east, north over altitude).

    Why: the paper's "known wind distribution" is a wind that depends on altitude alone. A
    WindField's gusts depend on time, so a guidance cannot be given the gusts a flight will meet
    without flying it first; flown through this profile, the plant meets exactly the wind the
    guidance is given. The gusts are the same Dryden filters stepped in time at the nominal
    descent's sink and airspeed, so their intensity and, at the nominal sink, their spectrum are
    the time-indexed field's (a canopy sinking faster meets them faster). The vertical gust is not
    in it (a wind profile is horizontal). descent(h_m) -> (sink_mps, airspeed_mps). rng: the
    drop's turbulence stream (an int seeds a new one)."""
    field = WindField(steady, turbulence, seed=rng)
    z = [float(z_top_m)]
    wind = [field.step(dt_s, z[0], descent(z[0])[1])[:2]]
    while z[-1] > 0.0:
        sink, speed = descent(z[-1])
        z.append(max(z[-1] - sink * dt_s, 0.0))
        wind.append(field.step(dt_s, z[-1], speed)[:2])
    z, wind = np.array(z[::-1]), np.array(wind[::-1])
    keep = np.concatenate([[True], np.diff(z) > 1e-9])     # the ground sample once
    z, wind = z[keep], wind[keep]
    above = steady.altitude_m > z[-1]                     # the steady profile above the realization
    return WindProfile(np.concatenate([z, steady.altitude_m[above]]),
                       np.concatenate([wind[:, 0], steady.east_mps[above]]),
                       np.concatenate([wind[:, 1], steady.north_mps[above]]))
