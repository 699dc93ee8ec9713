"""Closed-form descent model against numerical quadrature (independent of the derivation)."""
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
