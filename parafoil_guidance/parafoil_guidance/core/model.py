"""4-DOF guidance model: density-scaled speeds and altitude as a closed-form function of time.

With the lift balancing the weight, rho * V^2 is constant along the descent (paper Sec. 2.3), so
v(z) = v0 sqrt(rho(z0)/rho(z)) and r(z) = r0 sqrt(rho(z0)/rho(z)), both measured at z0.
Altitude decreases with dz/dt = -r(z), hence (derived here; the paper's printed form is wrong,
see docs/reference.md):

    t(z) = t0 + K [ (1 - c_rho z)^cf - (1 - c_rho z0)^cf ],  cf = c_e/2 + 1,
    K    = sqrt(c_h) / (r0 sqrt(rho(z0)) c_rho cf),
    z(t) = (1 - [ (1 - c_rho z0)^cf + (t - t0)/K ]^(1/cf)) / c_rho.

Glide in a wind gradient (beyond the paper; `ShearGlide`): at a steady airspeed through a wind
w(z) that changes with altitude, the vehicle must take the inertial acceleration dw/dt = -r w'(z),
and the glide pays for it. The energy balance along the air velocity V_a (horizontal) gives
g r = g r_still + V_a . dw/dt, hence r = r_still / (1 + V_a . w'(z) / g). Landing into a headwind
that weakens towards the ground (a boundary-layer profile, so every landing into the wind) steepens
the glide by several per cent near the ground for a fast canopy: with 17 m/s airspeed and a
0.03 1/s gradient, 5 %, which the 6-DOF plant flies (tests/test_shear_glide.py).
Below the altitude where the plan's final approach starts the heading is the landing heading, so
the factor is known there and t(z) is integrated numerically. Above it the plan turns, and the
heading at each height is a decision of the plan; a replan takes the previous plan's heading at
each height (`ShearGlide.headings`), which the new plan mostly flies again. Without one the factor
is left out there.
"""
import math
from dataclasses import dataclass

import numpy as np

from .atmosphere import C_E, C_H_KGPM3, C_RHO_PER_M, density_kgpm3, speed_scale

CF = C_E / 2.0 + 1.0

# Gauss-Legendre nodes on [0, 1] for integrals over one time step (8 points: exact for
# polynomials of degree 15; the integrands here are smooth within a step).
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
GL_NODES = 0.5 * (_GL_X + 1.0)
GL_WEIGHTS = 0.5 * _GL_W


G_MPS2 = 9.80665        # standard gravity (3rd CGPM, 1901; ISO 80000-3)
# bounds of 1 + V_a . w'(z) / g: beyond them no steady glide balances the gradient (the canopy
# would stall or dive), so the model stops following it (a 0.3 1/s gradient at 17 m/s is 0.5)
SHEAR_DENOMINATOR_BOUNDS = (0.5, 1.5)


def shear_denominator(air_velocity_mps, wind, z_m):
    """1 + V_a . w'(z) / g (bounded): the still-air sink rate over the sink flown in the gradient.
    air_velocity_mps: horizontal air velocity (..., 2) ENU; wind: callable z -> (..., 2)."""
    if isinstance(z_m, float):   # one altitude (the sink filter, every step): the same sums in floats
        dw = wind(z_m + 0.5) - wind(z_m - 0.5)
        d = 1.0 + (air_velocity_mps[0] * dw[0] + air_velocity_mps[1] * dw[1]) / G_MPS2
        return min(max(d, SHEAR_DENOMINATOR_BOUNDS[0]), SHEAR_DENOMINATOR_BOUNDS[1])
    z = np.asarray(z_m, dtype=float)
    dw = wind(z + 0.5) - wind(z - 0.5)                           # per metre (central difference)
    return np.clip(1.0 + np.sum(np.asarray(air_velocity_mps) * dw, axis=-1) / G_MPS2, *SHEAR_DENOMINATOR_BOUNDS)


@dataclass(frozen=True)
class ShearGlide:
    """The wind gradient's effect on the glide below below_m, flying heading_rad (rad, ENU) down
    to floor_m: the sink rate is multiplied by factor(z) = 1 / (1 + V_a . w'(z) / g). headings:
    (altitudes ascending, headings unwrapped) of the path expected above below_m, whose glide then
    follows the gradient too (interpolated in altitude, held beyond the ends); None: still air
    there."""

    wind: object              # WindProfile (callable: z -> (..., 2) ENU m/s)
    heading_rad: float
    below_m: float
    floor_m: float
    headings: tuple | None = None

    @property
    def top_m(self):
        """The highest altitude the factor applies at (m)."""
        return math.inf if self.headings is not None else self.below_m

    def factor(self, z_m, airspeed_mps):
        z = np.asarray(z_m, dtype=float)
        psi = np.full(z.shape, self.heading_rad)
        if self.headings is not None:
            psi = np.where(z < self.below_m, psi, np.interp(z, *self.headings))
        va = np.asarray(airspeed_mps, dtype=float)[..., None] * np.stack([np.cos(psi), np.sin(psi)], axis=-1)
        f = 1.0 / shear_denominator(va, self.wind, z)
        return f if self.headings is not None else np.where(z < self.below_m, f, 1.0)


@dataclass(frozen=True)
class DescentModel:
    """Speeds measured at (t0, z0); everything else follows from the density law (and, with
    shear, from the glide in the wind gradient near the ground)."""

    z0_m: float
    airspeed0_mps: float
    sink_rate0_mps: float
    t0_s: float = 0.0
    shear: ShearGlide | None = None

    def __post_init__(self):
        if not (np.isfinite(self.z0_m) and np.isfinite(self.airspeed0_mps)
                and np.isfinite(self.sink_rate0_mps) and np.isfinite(self.t0_s)):
            raise ValueError("descent model: non-finite input")
        if self.sink_rate0_mps <= 0 or self.airspeed0_mps <= 0:
            raise ValueError("descent model: airspeed and sink rate must be positive")
        table = None
        sh = self.shear
        if sh is not None and min(sh.top_m, self.z0_m) > sh.floor_m:
            # time gained below `top` against the still-air glide (< 0 when steeper):
            # gain(z) = integral_z^top (1/(r f) - 1/r) dz', midpoint rule on 1 m steps, at most 600 of
            # them (2 m on a 1200 m plan glided at its headings; the midpoints keep clear of the
            # factor's step at `below`)
            top = min(sh.top_m, self.z0_m)
            z = np.linspace(sh.floor_m, top, int(np.clip(top - sh.floor_m, 50, 600)) + 1)
            zm = 0.5 * (z[1:] + z[:-1])
            seg = (1.0 / sh.factor(zm, self.airspeed_mps(zm)) - 1.0) / self._still_sink(zm) * np.diff(z)
            gain = np.append(np.cumsum(seg[::-1])[::-1], 0.0)
            table = (z, gain, self._closed_time(z) + gain)
        object.__setattr__(self, "_table", table)

    @property
    def _k(self):
        return np.sqrt(C_H_KGPM3) / (self.sink_rate0_mps * np.sqrt(density_kgpm3(self.z0_m))
                                     * C_RHO_PER_M * CF)

    def _scale(self, z_m):
        return speed_scale(self.z0_m, z_m)

    def airspeed_mps(self, z_m):
        return self.airspeed0_mps * self._scale(z_m)

    def _still_sink(self, z_m):
        return self.sink_rate0_mps * self._scale(z_m)

    def sink_rate_mps(self, z_m):
        r = self._still_sink(z_m)
        return r if self.shear is None else r * self.shear.factor(z_m, self.airspeed_mps(z_m))

    def _closed_time(self, z):
        return self.t0_s + self._k * ((1.0 - C_RHO_PER_M * z) ** CF - (1.0 - C_RHO_PER_M * self.z0_m) ** CF)

    def _closed_altitude(self, t):
        base = (1.0 - C_RHO_PER_M * self.z0_m) ** CF + (t - self.t0_s) / self._k
        return (1.0 - base ** (1.0 / CF)) / C_RHO_PER_M

    def time_at_altitude_s(self, z_m):
        z = np.asarray(z_m, dtype=float)
        if self._table is None:
            return self._closed_time(z)
        zt, gain, _ = self._table
        return self._closed_time(z) + np.interp(z, zt, gain)    # (the floor's gain held below it)

    def altitude_at_time_m(self, t_s):
        t = np.asarray(t_s, dtype=float)
        if self._table is None:
            return self._closed_altitude(t)
        zt, gain, tt = self._table
        inside = np.interp(t, tt[::-1], zt[::-1])             # tt falls as z rises
        return np.where(t <= tt[-1], self._closed_altitude(t),
                        np.where(t >= tt[0], self._closed_altitude(t - gain[0]), inside))

    def time_grid(self, final_altitude_m, nodes):
        """Uniform node times from t0 to t(z_f)."""
        tf = float(self.time_at_altitude_s(final_altitude_m))
        return np.linspace(self.t0_s, tf, nodes)

    def step_quadrature(self, t_nodes):
        """Quadrature points (M, 8) and weights (M, 8) (including dt) for each step."""
        dt = np.diff(t_nodes)
        tq = t_nodes[:-1, None] + dt[:, None] * GL_NODES[None, :]
        wq = dt[:, None] * GL_WEIGHTS[None, :]
        return tq, wq
