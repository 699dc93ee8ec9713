"""6-DOF rigid parafoil-payload model with apparent mass (Kirchhoff form).

Internal convention (this module only): NED world, FRD body, quaternion body->NED (w, x, y, z).
State s = [pN, pE, pD, u, v, w, qw, qx, qy, qz, p, q, r] (13), where (u, v, w) is the velocity
RELATIVE TO THE AIR in body axes. Everything outside converts to ENU.

Equations: generalized momenta (P, H) = M6 [v; omega] with
  M6 = [[m I + Ma, -Ma S(r)], [S(r) Ma, I + Ia - S(r) Ma S(r)]]
(Ma, Ia diagonal apparent mass/inertia located at r = CG -> canopy; Lissaman & Brown 1993 as
used in Yakimenko 2015 Ch. 5), Kirchhoff: dP/dt = -w x P + F, dH/dt = -w x H - v x P + M.
Apparent mass is the air the canopy moves with it, so it scales with the air density: Lissaman
& Brown's coefficients are rho times canopy volumes. The vehicle file gives it at sea level
(APPARENT_MASS_DENSITY_KGPM3, this project's reading of Table 5.3), and set_air_density scales it.
Held fixed instead, it made the trim drift with altitude: the Munk moment (Ma_x - Ma_z) u w grows
as 1 / rho while every aerodynamic moment stays the same (measured in docs/history.md). Its rate of
change (dMa/dt: the density's, ~1e-4 per metre of descent) is neglected, as the reaction to air
acceleration is.
The equations are written in the frame moving with the local air mass: in a uniform steady wind
that frame is inertial, so the flight relative to the air is exactly the still-air flight
(Galilean invariance, tested), and the ground velocity is R (u, v, w) + wind. When the wind changes
(gust update, shear crossed while descending), the simulator keeps the ground velocity continuous
by shifting (u, v, w) by the wind step (the rigid body's inertia; the added-mass reaction to air
acceleration, Ma dw/dt, is neglected).
Canopy aerodynamics (Yakimenko 2015 Table 5.3 coefficient model) act at r with the canopy-point
air velocity; the canopy angle of attack includes the rigging angle; payload drag at the CG.
Brakes are normalised deflections in [0, 1] of max_brake_m: asymmetric da = right - left
(positive: right brake, turn to the right, i.e. heading decreases in ENU), symmetric
ds = (left + right) / 2.
"""
import math

import numpy as np

G_MPS2 = 9.80665  # standard gravity (US-1976)
APPARENT_MASS_DENSITY_KGPM3 = 1.225   # US-1976 sea level: the density the vehicle file's apparent masses hold at


def skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


class SixDofModel:
    def __init__(self, vehicle, aero_enabled=True, gravity_enabled=True, apparent_mass_enabled=True):
        self.vp = vehicle
        self.aero_enabled = aero_enabled
        self.gravity_enabled = gravity_enabled
        m = vehicle.mass_kg
        r = vehicle.cg_to_canopy_m
        ma = np.diag(vehicle.apparent_mass_kg) if apparent_mass_enabled else np.zeros((3, 3))
        ia = np.diag(vehicle.apparent_inertia_kgm2) if apparent_mass_enabled else np.zeros((3, 3))
        S = skew(r)
        self._M_rigid = np.zeros((6, 6))
        self._M_rigid[:3, :3] = m * np.eye(3)
        self._M_rigid[3:, 3:] = vehicle.inertia_kgm2
        self._M_air = np.zeros((6, 6))    # the apparent part at APPARENT_MASS_DENSITY_KGPM3
        self._M_air[:3, :3] = ma
        self._M_air[:3, 3:] = -ma @ S
        self._M_air[3:, :3] = S @ ma
        self._M_air[3:, 3:] = ia - S @ ma @ S
        self.density_ratio = None
        self.set_air_density(APPARENT_MASS_DENSITY_KGPM3)
        self._r = [float(x) for x in r]
        a = vehicle.aero
        self._coef = tuple(a[k] for k in ("CL0", "CLa", "CLds", "CD0", "CDa2", "CDds", "CYb", "Clb", "Clp",
                                          "Clr", "Clda", "Cm0", "Cma", "Cmq", "Cnb", "Cnp", "Cnr", "Cnda"))
        self._S, self._b, self._c = vehicle.area_m2, vehicle.span_m, vehicle.chord_m
        self._rig = vehicle.rigging_angle_rad
        self._pd = 0.5 * vehicle.payload_drag_area_m2
        self._mg = m * G_MPS2 if gravity_enabled else 0.0

    def set_air_density(self, rho_kgpm3, tolerance=1e-4):
        """Scale the apparent mass and inertia to the air density (kg/m^3). Returns True when the
        mass matrix changed: a change of the density ratio under tolerance is ignored (1e-4: the
        density changes so much in ~1 m of altitude)."""
        ratio = float(rho_kgpm3) / APPARENT_MASS_DENSITY_KGPM3
        if self.density_ratio is not None and abs(ratio - self.density_ratio) < tolerance:
            return False
        self.density_ratio = ratio
        self.M6 = self._M_rigid + ratio * self._M_air
        self._M6 = self.M6.tolist()
        self._Minv = np.linalg.inv(self.M6).tolist()
        return True

    def momenta(self, s):
        nu = np.asarray(s[3:6] + s[10:13] if isinstance(s, list) else np.r_[s[3:6], s[10:13]])
        return self.M6 @ nu

    def kinetic_energy(self, s):
        nu = np.r_[np.asarray(s)[3:6], np.asarray(s)[10:13]]
        return 0.5 * float(nu @ self.M6 @ nu)

    def rhs(self, s, wind_ned, rho, da, ds):
        """Time derivative of the state (pure-Python floats: this is the simulation hot path)."""
        _, _, _, u, v, w, qw, qx, qy, qz, p, q, r = s
        # rotation body->NED
        r11 = 1 - 2 * (qy * qy + qz * qz)
        r12 = 2 * (qx * qy - qw * qz)
        r13 = 2 * (qx * qz + qw * qy)
        r21 = 2 * (qx * qy + qw * qz)
        r22 = 1 - 2 * (qx * qx + qz * qz)
        r23 = 2 * (qy * qz - qw * qx)
        r31 = 2 * (qx * qz - qw * qy)
        r32 = 2 * (qy * qz + qw * qx)
        r33 = 1 - 2 * (qx * qx + qy * qy)
        wn, we, wd = wind_ned
        fx = fy = fz = mx = my = mz = 0.0
        if self._mg:
            fx, fy, fz = r31 * self._mg, r32 * self._mg, r33 * self._mg
        if self.aero_enabled:
            (CL0, CLa, CLds, CD0, CDa2, CDds, CYb, Clb, Clp, Clr, Clda, Cm0, Cma, Cmq, Cnb, Cnp, Cnr,
             Cnda) = self._coef
            rx, ry, rz = self._r
            # air velocity at the canopy: v_air + omega x r
            ax = u + (q * rz - r * ry)
            ay = v + (r * rx - p * rz)
            az = w + (p * ry - q * rx)
            V = math.sqrt(ax * ax + ay * ay + az * az)
            if V > 1e-3:
                alpha_b = math.atan2(az, ax)
                beta = math.asin(max(-1.0, min(1.0, ay / V)))
                alpha = alpha_b + self._rig
                qS = 0.5 * rho * V * V * self._S
                CL = CL0 + CLa * alpha + CLds * ds
                CD = CD0 + CDa2 * alpha * alpha + CDds * ds
                CY = CYb * beta
                ca, sa = math.cos(alpha_b), math.sin(alpha_b)
                # drag opposes the air velocity, lift perpendicular to it in the x-z plane
                Fx = qS * (-CD * ax / V + CL * sa)
                Fy = qS * (-CD * ay / V + CY)
                Fz = qS * (-CD * az / V - CL * ca)
                b, c = self._b, self._c
                k = 1.0 / (2.0 * V)
                Cl = Clb * beta + (Clp * p + Clr * r) * b * k + Clda * da
                Cm = Cm0 + Cma * alpha + Cmq * c * q * k
                Cn = Cnb * beta + (Cnp * p + Cnr * r) * b * k + Cnda * da
                fx += Fx
                fy += Fy
                fz += Fz
                mx += ry * Fz - rz * Fy + qS * b * Cl
                my += rz * Fx - rx * Fz + qS * c * Cm
                mz += rx * Fy - ry * Fx + qS * b * Cn
            if self._pd:
                px, py, pz = u, v, w
                Vp = math.sqrt(px * px + py * py + pz * pz)
                kd = -self._pd * rho * Vp
                fx += kd * px
                fy += kd * py
                fz += kd * pz
        # generalized momenta
        Px, Py, Pz, Hx, Hy, Hz = [m0 * u + m1 * v + m2 * w + m3 * p + m4 * q + m5 * r
                                  for m0, m1, m2, m3, m4, m5 in self._M6]
        g0 = fx - (q * Pz - r * Py)
        g1 = fy - (r * Px - p * Pz)
        g2 = fz - (p * Py - q * Px)
        g3 = mx - (q * Hz - r * Hy) - (v * Pz - w * Py)
        g4 = my - (r * Hx - p * Hz) - (w * Px - u * Pz)
        g5 = mz - (p * Hy - q * Hx) - (u * Py - v * Px)
        dnu = [m0 * g0 + m1 * g1 + m2 * g2 + m3 * g3 + m4 * g4 + m5 * g5
               for m0, m1, m2, m3, m4, m5 in self._Minv]
        return [
            r11 * u + r12 * v + r13 * w + wn, r21 * u + r22 * v + r23 * w + we, r31 * u + r32 * v + r33 * w + wd,
            dnu[0], dnu[1], dnu[2],
            0.5 * (-qx * p - qy * q - qz * r), 0.5 * (qw * p + qy * r - qz * q),
            0.5 * (qw * q + qz * p - qx * r), 0.5 * (qw * r + qx * q - qy * p),
            dnu[3], dnu[4], dnu[5],
        ]

    def rk4(self, s, dt, wind_ned, rho, da, ds):
        f = self.rhs
        k1 = f(s, wind_ned, rho, da, ds)
        s2 = [x + 0.5 * dt * k for x, k in zip(s, k1)]
        k2 = f(s2, wind_ned, rho, da, ds)
        s3 = [x + 0.5 * dt * k for x, k in zip(s, k2)]
        k3 = f(s3, wind_ned, rho, da, ds)
        s4 = [x + dt * k for x, k in zip(s, k3)]
        k4 = f(s4, wind_ned, rho, da, ds)
        out = [x + dt / 6.0 * (a + 2 * b + 2 * c + d) for x, a, b, c, d in zip(s, k1, k2, k3, k4)]
        n = math.sqrt(out[6] ** 2 + out[7] ** 2 + out[8] ** 2 + out[9] ** 2)
        out[6:10] = [x / n for x in out[6:10]]
        return out


def quat_from_euler(roll, pitch, yaw):
    """Body->NED quaternion from 3-2-1 Euler angles (yaw from north, clockwise)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]


def euler_from_quat(qw, qx, qy, qz):
    roll = math.atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (qw * qy - qz * qx))))
    yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    return roll, pitch, yaw


def rotation_matrix(qw, qx, qy, qz):
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)],
    ])
