"""Closed-form descent model against numerical quadrature (independent of the derivation)."""
import math

import numpy as np
import pytest
from parafoil_guidance.core import DescentModel, density_kgpm3
from scipy.integrate import quad, solve_ivp


@pytest.mark.parametrize("z0,r0", [(1200.0, 7.9), (300.0, 4.0), (1500.0, 2.3)])
def test_time_of_flight_matches_quadrature(z0, r0):
    m = DescentModel(z0_m=z0, airspeed0_mps=10.0, sink_rate0_mps=r0)
    for z in (0.0, 0.3 * z0, 0.9 * z0):
        expected, _ = quad(lambda eta: 1.0 / m.sink_rate_mps(eta), z, z0, epsabs=1e-12)
        assert m.time_at_altitude_s(z) == pytest.approx(expected, rel=1e-10)


def test_public_reference_value():
    # public SCP implementation (docs/reference.md): H = 1200 m, r0 = 7.9 m/s -> tf ~ 156 s (vs 152 s at constant sink)
    m = DescentModel(z0_m=1200.0, airspeed0_mps=18.5, sink_rate0_mps=7.9)
    assert 1200.0 / 7.9 == pytest.approx(151.9, abs=0.1)
    assert 154.0 < m.time_at_altitude_s(0.0) < 157.0


def test_inverse_is_exact_and_matches_ode():
    m = DescentModel(z0_m=1000.0, airspeed0_mps=18.5, sink_rate0_mps=7.9, t0_s=12.0)
    z = np.linspace(0.0, 1000.0, 11)
    assert np.allclose(m.altitude_at_time_m(m.time_at_altitude_s(z)), z, atol=1e-9)
    tf = float(m.time_at_altitude_s(0.0))
    sol = solve_ivp(lambda t, y: [-m.sink_rate_mps(y[0])], (12.0, tf), [1000.0], rtol=1e-11, atol=1e-9,
                    dense_output=True)
    ts = np.linspace(12.0, tf, 7)
    assert np.allclose(sol.sol(ts)[0], m.altitude_at_time_m(ts), atol=1e-5)


def test_speed_scaling_keeps_dynamic_pressure():
    m = DescentModel(z0_m=800.0, airspeed0_mps=7.3, sink_rate0_mps=2.5)
    for z in (0.0, 400.0, 1500.0):
        q0 = density_kgpm3(800.0) * (7.3 ** 2 + 2.5 ** 2)
        q = density_kgpm3(z) * (m.airspeed_mps(z) ** 2 + m.sink_rate_mps(z) ** 2)
        assert q == pytest.approx(q0, rel=1e-12)


def test_density_law_values():
    # power law of the paper; ISA gives 1.1117 kg/m^3 at 1000 m (US-1976 table): within 0.1%
    assert density_kgpm3(0.0) == pytest.approx(1.225)
    assert density_kgpm3(1000.0) == pytest.approx(1.1117, rel=1e-3)


# ------------------------------------------------------------------ glide in a wind gradient
def _sheared_wind():
    from parafoil_common.core import WindProfile
    # a headwind for heading 0 (air moving west) that weakens from 9 m/s at 300 m to 3 m/s at 0 m
    return WindProfile(np.array([0.0, 300.0, 2000.0]), np.array([-3.0, -9.0, -9.0]), np.zeros(3))


def test_shear_glide_time_matches_quadrature_and_inverts():
    from parafoil_guidance.core.model import G_MPS2, ShearGlide
    wind = _sheared_wind()
    m0 = DescentModel(z0_m=800.0, airspeed0_mps=17.0, sink_rate0_mps=7.6)
    m = DescentModel(z0_m=800.0, airspeed0_mps=17.0, sink_rate0_mps=7.6, shear=ShearGlide(wind, 0.0, 250.0, 0.0))
    gradient = -6.0 / 300.0                        # d(east wind)/dz below 300 m, 1/s (a second derivation)

    def sink(z):                                   # r = r_still / (1 + V_a . w'(z) / g), V_a = v(z) east
        return m0.sink_rate_mps(z) / (1.0 + m0.airspeed_mps(z) * gradient / G_MPS2) if z < 250.0 \
            else m0.sink_rate_mps(z)

    for z in (0.0, 40.0, 180.0, 250.0, 600.0):
        expected, _ = quad(lambda eta: 1.0 / sink(eta), z, 800.0, points=[250.0], epsabs=1e-10)
        assert m.time_at_altitude_s(z) == pytest.approx(expected, abs=2e-4)
    # steeper: the descent ends sooner, by the integral of the factor (here 3.4 % over 250 m)
    assert m.time_at_altitude_s(0.0) < m0.time_at_altitude_s(0.0) - 1.0
    z = np.linspace(0.0, 800.0, 33)
    assert np.allclose(m.altitude_at_time_m(m.time_at_altitude_s(z)), z, atol=1e-6)
    assert float(m.sink_rate_mps(100.0)) == pytest.approx(sink(100.0), rel=1e-9)


def test_shear_glide_without_gradient_is_the_closed_form():
    from parafoil_common.core import WindProfile
    from parafoil_guidance.core.model import ShearGlide
    m0 = DescentModel(z0_m=800.0, airspeed0_mps=17.0, sink_rate0_mps=7.6, t0_s=3.0)
    m = DescentModel(z0_m=800.0, airspeed0_mps=17.0, sink_rate0_mps=7.6, t0_s=3.0,
                     shear=ShearGlide(WindProfile.constant(-8.0, 2.0), 0.0, 300.0, 0.0))
    z = np.linspace(0.0, 800.0, 17)
    assert np.allclose(m.time_at_altitude_s(z), m0.time_at_altitude_s(z), atol=1e-12)
    t = np.linspace(3.0, float(m0.time_at_altitude_s(0.0)), 9)
    assert np.allclose(m.altitude_at_time_m(t), m0.altitude_at_time_m(t), atol=1e-9)


def test_shear_glide_at_the_headings_of_a_path_matches_quadrature():
    """Above the final approach a replan glides at the previous plan's heading at each height
    (ShearGlide.headings): downwind at the top, a turn into the wind, into the wind below. In a
    gradient everywhere the descent flattens downwind and steepens into the wind, by the factor at
    the heading interpolated in altitude."""
    from parafoil_common.core import WindProfile
    from parafoil_guidance.core.model import G_MPS2, ShearGlide
    wind = WindProfile(np.array([0.0, 800.0, 2000.0]), np.array([-3.0, -11.0, -11.0]), np.zeros(3))
    gradient = -8.0 / 800.0                              # d(east wind)/dz, 1/s
    # a path's (altitudes, headings) as a plan lists them: descending, heading pi (downwind) above
    # 500 m, turning to 2 pi (= 0, into the wind) by 350 m: unwrapped, not wrapped to 0
    zs = np.array([800.0, 500.0, 350.0, 0.0])
    psis = np.array([math.pi, math.pi, 2.0 * math.pi, 2.0 * math.pi])
    m0 = DescentModel(z0_m=800.0, airspeed0_mps=17.0, sink_rate0_mps=7.6)
    m = DescentModel(z0_m=800.0, airspeed0_mps=17.0, sink_rate0_mps=7.6,
                     shear=ShearGlide(wind, 0.0, 250.0, 0.0, (zs[::-1], psis[::-1])))

    def heading(z):
        return float(np.interp(z, zs[::-1], psis[::-1])) if z >= 250.0 else 0.0

    def sink(z):
        return m0.sink_rate_mps(z) / (1.0 + m0.airspeed_mps(z) * math.cos(heading(z)) * gradient / G_MPS2)

    for z in (0.0, 200.0, 400.0, 600.0):
        expected, _ = quad(lambda eta: 1.0 / sink(eta), z, 800.0, points=[250.0, 350.0, 500.0], epsabs=1e-10)
        assert m.time_at_altitude_s(z) == pytest.approx(expected, abs=2e-4)
    # downwind the glide flattens (later at 500 m than in still air), into the wind it steepens
    assert m.time_at_altitude_s(500.0) > m0.time_at_altitude_s(500.0) + 0.1
    assert m.time_at_altitude_s(0.0) - m.time_at_altitude_s(350.0) < \
        m0.time_at_altitude_s(0.0) - m0.time_at_altitude_s(350.0) - 0.3
    z = np.linspace(0.0, 800.0, 33)
    assert np.allclose(m.altitude_at_time_m(m.time_at_altitude_s(z)), z, atol=1e-6)
