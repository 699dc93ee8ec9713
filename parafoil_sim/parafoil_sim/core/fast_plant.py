"""The simulator's inner loop compiled with numba: actuators, Dryden gust update, RK4 of the
6-DOF equations and the touchdown test, for a run of truth steps.

The pure-Python path of ``Simulator`` (``SixDofModel.rk4``, ``WindField.step``) stays the
reference; this kernel computes the same equations in the same order (tested to agree to 1e-9
relative over a flight). The one different formula is the regularized lower incomplete gamma of
the gust filters' covariance: a power series here, scipy's ``gammainc`` in the reference. Normal
deviates come from the reference's blocks of the same generator, so a seed gives the same gusts.
Without numba the simulator uses the reference path.
"""
import math

import numpy as np

# the reference modules' constants (numba freezes module globals at compile time)
from .environment.atmosphere import _EXP, LAPSE_KPM, P0_PA, R_AIR_JPKGK, R_EARTH_M, T0_K
from .environment.wind import _R3 as R3
from .environment.wind import FT

try:
    import numba
    njit = numba.njit(cache=True, nogil=True)
    AVAILABLE = True
except ImportError:  # pragma: no cover - numba is a declared dependency
    AVAILABLE = False

    def njit(f):
        return f



@njit
def _gammainc(a, x):
    """Regularized lower incomplete gamma P(a, x), integer a >= 1, x >= 0 (series; 1e-16 relative)."""
    if x <= 0.0:
        return 0.0
    if x > 30.0:
        return 1.0
    term = 1.0
    for k in range(1, int(a) + 1):
        term *= x / k                       # x^a / a!
    total = term
    k = 1
    while term > 1e-17 * total:
        term *= x / (a + k)
        total += term
        k += 1
    return math.exp(-x) * total


@njit
def _dryden_scales(h_m, w20):
    h_ft = max(h_m / FT, 10.0)
    sig_w = 0.1 * w20
    if h_ft <= 1000.0:
        den = 0.177 + 0.000823 * h_ft
        su, lu, lw = sig_w / den ** 0.4, h_ft / den ** 1.2, h_ft
    else:
        den = 0.177 + 0.000823 * 1000.0
        su, lu1000, lw1000 = sig_w / den ** 0.4, 1000.0 / den ** 1.2, 1000.0
        f = min((h_ft - 1000.0) / 1000.0, 1.0)
        lu = lu1000 + f * (1750.0 - lu1000)
        lw = lw1000 + f * (1750.0 - lw1000)
    return su, sig_w, lu * FT, lw * FT


@njit
def _second_order(x1, x2, h, n0, n1):
    e = math.exp(-h)
    q11 = 0.25 * _gammainc(3.0, 2.0 * h)
    q12 = 0.25 * _gammainc(2.0, 2.0 * h)
    q22 = -0.5 * math.expm1(-2.0 * h)
    l11 = math.sqrt(max(q11, 0.0))
    l21 = q12 / l11 if l11 > 1e-12 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    return e * (x1 + h * x2) + l11 * n0, e * x2 + l21 * n0 + l22 * n1


@njit
def _band_step(band, noise, dt, h_m, airspeed, w20, ls, ks):
    """DrydenBand.step: band = [xu, xv1, xv2, xw1, xw2] (updated), noise = 5 deviates."""
    su, sw, lu, lw = _dryden_scales(h_m, w20)
    lu, lw = lu * ls, lw * ls
    v = max(airspeed, 0.5)
    a = math.exp(-v * dt / lu)
    band[0] = a * band[0] + math.sqrt(1.0 - a * a) * noise[0]
    band[1], band[2] = _second_order(band[1], band[2], v * dt / lu, noise[1], noise[2])
    band[3], band[4] = _second_order(band[3], band[4], v * dt / lw, noise[3], noise[4])
    c0, c1 = 1.0 - R3, R3
    return ks * su * band[0], ks * su * (c0 * band[1] + c1 * band[2]), ks * sw * (c0 * band[3] + c1 * band[4])


@njit
def _rhs(s, out, wn, we, wd, rho, da, ds, coef, rvec, M6, Minv, geo, mg, aero):
    u, v, w = s[3], s[4], s[5]
    qw, qx, qy, qz = s[6], s[7], s[8], s[9]
    p, q, r = s[10], s[11], s[12]
    r11 = 1 - 2 * (qy * qy + qz * qz)
    r12 = 2 * (qx * qy - qw * qz)
    r13 = 2 * (qx * qz + qw * qy)
    r21 = 2 * (qx * qy + qw * qz)
    r22 = 1 - 2 * (qx * qx + qz * qz)
    r23 = 2 * (qy * qz - qw * qx)
    r31 = 2 * (qx * qz - qw * qy)
    r32 = 2 * (qy * qz + qw * qx)
    r33 = 1 - 2 * (qx * qx + qy * qy)
    fx = fy = fz = mx = my = mz = 0.0
    if mg != 0.0:
        fx, fy, fz = r31 * mg, r32 * mg, r33 * mg
    if aero:
        CL0, CLa, CLds, CD0, CDa2, CDds, CYb, Clb, Clp = coef[0], coef[1], coef[2], coef[3], coef[4], coef[5], \
            coef[6], coef[7], coef[8]
        Clr, Clda, Cm0, Cma, Cmq, Cnb, Cnp, Cnr, Cnda = coef[9], coef[10], coef[11], coef[12], coef[13], coef[14], \
            coef[15], coef[16], coef[17]
        rx, ry, rz = rvec[0], rvec[1], rvec[2]
        ax = u + (q * rz - r * ry)
        ay = v + (r * rx - p * rz)
        az = w + (p * ry - q * rx)
        V = math.sqrt(ax * ax + ay * ay + az * az)
        if V > 1e-3:
            alpha_b = math.atan2(az, ax)
            beta = math.asin(max(-1.0, min(1.0, ay / V)))
            alpha = alpha_b + geo[3]
            qS = 0.5 * rho * V * V * geo[0]
            CL = CL0 + CLa * alpha + CLds * ds
            CD = CD0 + CDa2 * alpha * alpha + CDds * ds
            CY = CYb * beta
            ca, sa = math.cos(alpha_b), math.sin(alpha_b)
            Fx = qS * (-CD * ax / V + CL * sa)
            Fy = qS * (-CD * ay / V + CY)
            Fz = qS * (-CD * az / V - CL * ca)
            b, c = geo[1], geo[2]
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
        if geo[4] != 0.0:
            Vp = math.sqrt(u * u + v * v + w * w)
            kd = -geo[4] * rho * Vp
            fx += kd * u
            fy += kd * v
            fz += kd * w
    nu = (u, v, w, p, q, r)
    P = np.empty(6)
    for i in range(6):
        P[i] = (M6[i, 0] * nu[0] + M6[i, 1] * nu[1] + M6[i, 2] * nu[2] + M6[i, 3] * nu[3] + M6[i, 4] * nu[4]
                + M6[i, 5] * nu[5])
    Px, Py, Pz, Hx, Hy, Hz = P[0], P[1], P[2], P[3], P[4], P[5]
    g = np.empty(6)
    g[0] = fx - (q * Pz - r * Py)
    g[1] = fy - (r * Px - p * Pz)
    g[2] = fz - (p * Py - q * Px)
    g[3] = mx - (q * Hz - r * Hy) - (v * Pz - w * Py)
    g[4] = my - (r * Hx - p * Hz) - (w * Px - u * Pz)
    g[5] = mz - (p * Hy - q * Hx) - (u * Py - v * Px)
    out[0] = r11 * u + r12 * v + r13 * w + wn
    out[1] = r21 * u + r22 * v + r23 * w + we
    out[2] = r31 * u + r32 * v + r33 * w + wd
    out[6] = 0.5 * (-qx * p - qy * q - qz * r)
    out[7] = 0.5 * (qw * p + qy * r - qz * q)
    out[8] = 0.5 * (qw * q + qz * p - qx * r)
    out[9] = 0.5 * (qw * r + qx * q - qy * p)
    for i in range(6):
        d = (Minv[i, 0] * g[0] + Minv[i, 1] * g[1] + Minv[i, 2] * g[2] + Minv[i, 3] * g[3] + Minv[i, 4] * g[4]
             + Minv[i, 5] * g[5])
        out[3 + i if i < 3 else 7 + i] = d


@njit
def _rk4(s, dt, wn, we, wd, rho, da, ds, coef, rvec, M6, Minv, geo, mg, aero):
    k1, k2, k3, k4 = np.empty(13), np.empty(13), np.empty(13), np.empty(13)
    tmp = np.empty(13)
    _rhs(s, k1, wn, we, wd, rho, da, ds, coef, rvec, M6, Minv, geo, mg, aero)
    for i in range(13):
        tmp[i] = s[i] + 0.5 * dt * k1[i]
    _rhs(tmp, k2, wn, we, wd, rho, da, ds, coef, rvec, M6, Minv, geo, mg, aero)
    for i in range(13):
        tmp[i] = s[i] + 0.5 * dt * k2[i]
    _rhs(tmp, k3, wn, we, wd, rho, da, ds, coef, rvec, M6, Minv, geo, mg, aero)
    for i in range(13):
        tmp[i] = s[i] + dt * k3[i]
    _rhs(tmp, k4, wn, we, wd, rho, da, ds, coef, rvec, M6, Minv, geo, mg, aero)
    out = np.empty(13)
    for i in range(13):
        out[i] = s[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i])
    n = math.sqrt(out[6] ** 2 + out[7] ** 2 + out[8] ** 2 + out[9] ** 2)
    for i in range(6, 10):
        out[i] = out[i] / n
    return out


@njit
def _density(z_m):
    """atmosphere.density_kgpm3 (US-1976 troposphere), the same constants and order."""
    zc = min(max(z_m, -500.0), 11000.0)
    h = R_EARTH_M * zc / (R_EARTH_M + zc)
    t = T0_K + LAPSE_KPM * h
    return P0_PA * (t / T0_K) ** _EXP / (R_AIR_JPKGK * t)


@njit
def run_steps(n, dt, s, brakes, command, wind_ned, wind_enu, gust, steady, turb, bands, noise, idx, ints,
              coef, rvec, M6, Minv, geo, mg, aero, act):
    """Up to n truth steps. Arrays are updated in place:
    s (13) state; brakes (2); wind_ned, wind_enu, gust (3); turb = [w20, vertical, axis_rad, rho, dt_wind,
    ls_lf, ks_lf, ls_hf, ks_hf]; bands (2, 5); noise (2, 1024, 5) with idx (2) the next row of each
    band; ints = [steps, wind_every]. steady: (3, M) altitude, east, north. act = [lag, rate_limit, da offset
    (rigging asymmetry)].
    Returns (steps done, touchdown fraction or -1, stop reason: 0 done, 1 touchdown, 2 noise needed)."""
    for k in range(n):
        if ints[0] % ints[1] == 0 and turb[0] > 0.0 and (idx[0] >= noise.shape[1] or idx[1] >= noise.shape[1]):
            return k, -1.0, 2          # the caller refills the gust noise and calls again
        # actuators: lag, rate limit, saturation (Simulator._actuators)
        for i in range(2):
            cmd = min(max(command[i], 0.0), 1.0)
            d = (cmd - brakes[i]) * act[0]
            brakes[i] += min(max(d, -act[1]), act[1])
        bl, br = brakes[0], brakes[1]
        da, ds = br - bl + act[2], 0.5 * (bl + br)
        h = -s[2]
        if ints[0] % ints[1] == 0:
            w20 = turb[0]
            speed = math.sqrt(s[3] ** 2 + s[4] ** 2 + s[5] ** 2)
            mean_e = np.interp(h, steady[0], steady[1])
            mean_n = np.interp(h, steady[0], steady[2])
            if w20 > 0.0:
                u1, v1, w1 = _band_step(bands[0], noise[0, idx[0]], turb[4], h, speed, w20, turb[5], turb[6])
                idx[0] += 1
                u2, v2, w2 = _band_step(bands[1], noise[1, idx[1]], turb[4], h, speed, w20, turb[7], turb[8])
                idx[1] += 1
                gu, gv = u1 + u2, v1 + v2
                gw = (w1 + w2) if turb[1] != 0.0 else 0.0
                if math.hypot(mean_e, mean_n) >= 0.1:
                    turb[2] = math.atan2(mean_n, mean_e)
                c, sn = math.cos(turb[2]), math.sin(turb[2])
                gust[0], gust[1], gust[2] = c * gu + sn * gv, sn * gu - c * gv, gw
            wind_enu[0], wind_enu[1], wind_enu[2] = mean_e + gust[0], mean_n + gust[1], gust[2]
            on, oe, od = wind_ned[0], wind_ned[1], wind_ned[2]
            wind_ned[0], wind_ned[1], wind_ned[2] = wind_enu[1], wind_enu[0], -wind_enu[2]
            qw, qx, qy, qz = s[6], s[7], s[8], s[9]
            dn, de, dd = wind_ned[0] - on, wind_ned[1] - oe, wind_ned[2] - od
            # R^T dw (body axes), R body->NED as in rotation_matrix
            s[3] -= (1 - 2 * (qy * qy + qz * qz)) * dn + (2 * (qx * qy + qw * qz)) * de + (2 * (qx * qz - qw * qy)) * dd
            s[4] -= (2 * (qx * qy - qw * qz)) * dn + (1 - 2 * (qx * qx + qz * qz)) * de + (2 * (qy * qz + qw * qx)) * dd
            s[5] -= (2 * (qx * qz + qw * qy)) * dn + (2 * (qy * qz - qw * qx)) * de + (1 - 2 * (qx * qx + qy * qy)) * dd
            turb[3] = _density(h)
        ints[0] += 1
        new = _rk4(s, dt, wind_ned[0], wind_ned[1], wind_ned[2], turb[3], da, ds, coef, rvec, M6, Minv, geo, mg,
                   aero)
        if -new[2] <= 0.0:
            f = h / (h - (-new[2]))
            for i in range(13):
                s[i] = s[i] + f * (new[i] - s[i])
            return k + 1, f, 1
        for i in range(13):
            s[i] = new[i]
    return n, -1.0, 0
