"""4-DOF guidance model: density-scaled speeds and altitude as a closed-form function of time.

With the lift balancing the weight, rho * V^2 is constant along the descent (paper Sec. 2.3), so
v(z) = v0 sqrt(rho(z0)/rho(z)) and r(z) = r0 sqrt(rho(z0)/rho(z)), both measured at z0.
Altitude decreases with dz/dt = -r(z), hence (derived here; the paper's printed form is wrong,
see docs/reference.md):

    t(z) = t0 + K [ (1 - c_rho z)^cf - (1 - c_rho z0)^cf ],  cf = c_e/2 + 1,
    K    = sqrt(c_h) / (r0 sqrt(rho(z0)) c_rho cf),
    z(t) = (1 - [ (1 - c_rho z0)^cf + (t - t0)/K ]^(1/cf)) / c_rho.
"""
from dataclasses import dataclass

import numpy as np

from .atmosphere import C_E, C_H_KGPM3, C_RHO_PER_M, density_kgpm3

CF = C_E / 2.0 + 1.0

# Gauss-Legendre nodes on [0, 1] for integrals over one time step (8 points: exact for
# polynomials of degree 15; the integrands here are smooth within a step).
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
GL_NODES = 0.5 * (_GL_X + 1.0)
GL_WEIGHTS = 0.5 * _GL_W


@dataclass(frozen=True)
class DescentModel:
    """Speeds measured at (t0, z0); everything else follows from the density law."""

    z0_m: float
    airspeed0_mps: float
    sink_rate0_mps: float
    t0_s: float = 0.0

    def __post_init__(self):
        if not (np.isfinite(self.z0_m) and np.isfinite(self.airspeed0_mps)
                and np.isfinite(self.sink_rate0_mps) and np.isfinite(self.t0_s)):
            raise ValueError("descent model: non-finite input")
        if self.sink_rate0_mps <= 0 or self.airspeed0_mps <= 0:
            raise ValueError("descent model: airspeed and sink rate must be positive")

    @property
    def _k(self):
        return np.sqrt(C_H_KGPM3) / (self.sink_rate0_mps * np.sqrt(density_kgpm3(self.z0_m))
                                     * C_RHO_PER_M * CF)

    def _scale(self, z_m):
        return np.sqrt(density_kgpm3(self.z0_m) / density_kgpm3(z_m))

    def airspeed_mps(self, z_m):
        return self.airspeed0_mps * self._scale(z_m)

    def sink_rate_mps(self, z_m):
        return self.sink_rate0_mps * self._scale(z_m)

    def time_at_altitude_s(self, z_m):
        z = np.asarray(z_m, dtype=float)
        return self.t0_s + self._k * ((1.0 - C_RHO_PER_M * z) ** CF - (1.0 - C_RHO_PER_M * self.z0_m) ** CF)

    def altitude_at_time_m(self, t_s):
        t = np.asarray(t_s, dtype=float)
        base = (1.0 - C_RHO_PER_M * self.z0_m) ** CF + (t - self.t0_s) / self._k
        return (1.0 - base ** (1.0 / CF)) / C_RHO_PER_M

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
