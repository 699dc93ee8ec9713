"""The exact discretization of the 4-DOF model for one plan (paper Sec. 2-3): node times on the
closed-form time of flight, airspeeds from the density law, wind integrated over each step, and the
quadrature that flies a heading sequence exactly (the feasible trajectory of every SCP iterate)."""
import math

import numpy as np
from parafoil_common.core import wrap_pi

from .model import GL_NODES, DescentModel, ShearGlide
from .problem import GuidanceProblem


def rate_limited(psi_guess, psi0, hi_dpsi, wrap=True, lo_dpsi=None):
    """Headings through the turn-rate limiter (sequential: pure floats, 10x numpy's per-element cost),
    each step's change within [lo_dpsi, hi_dpsi] (lo_dpsi default -hi_dpsi).
    wrap: follow each guessed heading the shorter way round (atan2 headings); False: follow
    the unwrapped guess as given (a cold guess that turns a chosen way)."""
    guess, his = psi_guess.tolist(), hi_dpsi.tolist()
    los = [-m for m in his] if lo_dpsi is None else lo_dpsi.tolist()
    out = [float(psi0)]
    two_pi, pi = 2.0 * math.pi, math.pi
    prev = out[0]
    for k in range(len(guess) - 1):
        d = (guess[k + 1] - prev + pi) % two_pi - pi if wrap else guess[k + 1] - prev
        h, lo = his[k], los[k]
        prev = prev + (h if d > h else lo if d < lo else d)
        out.append(prev)
    return np.array(out)


def _ascending_headings(glide_headings):
    """(altitudes ascending, headings unwrapped along the path) for ShearGlide; None passes."""
    if glide_headings is None:
        return None
    z, psi = (np.asarray(a, dtype=float) for a in glide_headings)
    order = np.argsort(z, kind="stable")
    return z[order], np.unwrap(psi)[order]


class Discretization:
    """Per-plan data: node times, speeds, wind integrals, quadrature for feasible propagation."""

    def __init__(self, problem: GuidanceProblem):
        p = problem
        self.model = DescentModel(p.z_m, p.airspeed_mps, p.sink_rate_mps, p.t0_s)
        final = p.target_heading_rad is not None and p.final_approach_s > 0
        if p.shear_glide and (final or p.glide_headings is not None):
            # the final approach flies the landing heading: its glide in the wind gradient is known;
            # above it, at the headings expected there (glide_headings), when there are some
            below, heading = p.final_altitude_m, 0.0
            if final:
                t_fa = float(self.model.time_at_altitude_s(p.final_altitude_m)) - p.final_approach_s
                below, heading = float(self.model.altitude_at_time_m(max(t_fa, p.t0_s))), p.target_heading_rad
            self.model = DescentModel(p.z_m, p.airspeed_mps, p.sink_rate_mps, p.t0_s,
                                      ShearGlide(p.wind, heading, below, p.final_altitude_m,
                                                 _ascending_headings(p.glide_headings)))
        self.t = self.model.time_grid(p.final_altitude_m, p.nodes)
        self.dt = np.diff(self.t)
        self.z = self.model.altitude_at_time_m(self.t)
        self.v = self.model.airspeed_mps(self.z)
        tq, self.wq = self.model.step_quadrature(self.t)
        zq = self.model.altitude_at_time_m(tq)
        self.vq = self.model.airspeed_mps(zq)
        self.vq_w = self.vq * self.wq
        self.vt = self.vq_w.sum(axis=1) / self.dt
        self.W = np.einsum("mq,mqc->mc", self.wq, p.wind(zq))
        self.x0 = np.array([p.x_m, p.y_m])
        self.target = np.array([p.target_x_m, p.target_y_m])
        # heading change allowed per step: psidot_max, and the final-approach rate over the part of
        # the step inside the last final_approach_s
        inside = np.clip(self.t[1:] - max(self.t[-1] - p.final_approach_s, self.t[0]), 0.0, self.dt)
        lo, hi = p.turn_rate_bounds_rps
        fa = p.final_approach_turn_rate_rps
        hi_fa, lo_fa = min(hi, max(fa, lo)), max(lo, min(-fa, hi))     # (fa, -fa) for the symmetric bounds
        self.hi_dpsi = hi * (self.dt - inside) + hi_fa * inside        # heading change allowed per step, left
        self.lo_dpsi = lo * (self.dt - inside) + lo_fa * inside        # ... and its lower bound (< 0: right)
        self.max_dpsi = np.maximum(self.hi_dpsi, -self.lo_dpsi)        # the symmetric envelope (chord cone)
        self.one_sided = p.min_turn_rate_rps is not None

    def air_displacement(self, psi):
        """Displacement through the air of each step flying at v(z(t)), heading linear in t."""
        dpsi = wrap_pi(np.diff(psi))
        psq = psi[:-1, None] + dpsi[:, None] * GL_NODES[None, :]
        return np.stack([(self.vq_w * np.cos(psq)).sum(1), (self.vq_w * np.sin(psq)).sum(1)], axis=1)

    def propagate(self, psi, air=None):
        disp = (self.air_displacement(psi) if air is None else air) + self.W
        return np.vstack([self.x0, self.x0 + np.cumsum(disp, axis=0)])

    def dense_path(self, psi, pos, samples=16):
        """The flown path between the nodes (samples per step), for checks: heading linear in
        time, the step's mean airspeed and its wind drift spread evenly (both vary < 1 % within a
        step), anchored at the exact node positions pos."""
        tau = np.arange(1, samples + 1) / samples
        dpsi = wrap_pi(np.diff(psi))[:, None]
        ang = psi[:-1, None] + dpsi * tau
        length = (self.vt * self.dt)[:, None]
        small = np.abs(dpsi) < 1e-9
        safe = np.where(small, 1.0, dpsi)
        ex = np.where(small, np.cos(psi[:-1, None]) * tau, (np.sin(ang) - np.sin(psi[:-1, None])) / safe)
        ey = np.where(small, np.sin(psi[:-1, None]) * tau, (np.cos(psi[:-1, None]) - np.cos(ang)) / safe)
        x = pos[:-1, 0:1] + length * ex + self.W[:, 0:1] * tau
        y = pos[:-1, 1:2] + length * ey + self.W[:, 1:2] * tau
        return np.vstack([pos[:1], np.column_stack([x.ravel(), y.ravel()])])

    def unit(self, psi):
        return np.stack([np.cos(psi), np.sin(psi)], axis=-1)

    def limited(self, psi_guess, psi0, wrap=True, shrink=1.0):
        """Headings through this plan's turn-rate limiter (see rate_limited)."""
        return rate_limited(psi_guess, psi0, self.hi_dpsi * shrink, wrap, self.lo_dpsi * shrink)
