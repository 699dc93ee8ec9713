"""VehicleScales and the turn-response fit, against a first-order response made in closed form."""
import math

import numpy as np
import pytest
from parafoil_common.core.vehicle_scales import VehicleScales, fit_turn_response


@pytest.mark.parametrize("k, b, tau", [(0.5, 0.01, 0.25), (0.12, -0.002, 0.9), (1.5, 0.0, 3.0)])
def test_fit_recovers_a_first_order_turn_response_in_coloured_noise(k, b, tau):
    """The exact zero-order-hold response of a first-order lag to a +/- step manoeuvre, plus AR(1)
    noise (std 10 % of a 0.5 step's response, correlation 0.8 per sample: ~6 independent samples
    per 3-s step, so k's standard error is ~4 %), over 9 noise seeds: k within 12 % (3 sigma) on
    every seed and 5 % in the median; b within 10 % of k; tau within 10 % in the median and 50 % on
    every seed (a 0.25-s lag is 2.5 samples at 10 Hz: there the noise moves it most). Without
    noise all three are exact to the tau grid (~8 % steps)."""
    dt, hold = 0.1, max(8.0 * tau, 3.0)
    t = np.arange(0.0, 1.0 + 2 * hold, dt)
    da = np.where(t < 1.0, 0.0, np.where(t < 1.0 + hold, 0.5, -0.5))
    a = math.exp(-dt / tau)
    clean = np.zeros_like(t)
    for i in range(1, t.size):
        clean[i] = a * clean[i - 1] + (1 - a) * (-k * da[i - 1] + b)
    ks, taus = [], []
    for seed in range(9):
        rng = np.random.default_rng(seed)
        noise, r = 0.0, clean.copy()
        for i in range(t.size):
            noise = 0.8 * noise + 0.6 * rng.normal(0.0, 0.1 * k * 0.5)
            r[i] += noise
        k_fit, b_fit, tau_fit, rms = fit_turn_response(t, da, r)
        assert k_fit == pytest.approx(k, rel=0.12)
        assert abs(b_fit - b) < 0.1 * k
        assert tau_fit == pytest.approx(tau, rel=0.5)
        assert rms < 0.1 * k
        ks.append(k_fit)
        taus.append(tau_fit)
    assert float(np.median(ks)) == pytest.approx(k, rel=0.05)
    assert float(np.median(taus)) == pytest.approx(tau, rel=0.1)
    k_fit, b_fit, tau_fit, rms = fit_turn_response(t, da, clean)
    assert k_fit == pytest.approx(k, rel=0.01) and abs(b_fit - b) < 0.01 * k   # to the tau grid
    assert tau_fit == pytest.approx(tau, rel=0.05)


def test_scales_validate_and_round_trip():
    v = VehicleScales(0.48, -0.01, 0.25, 6.8, 3.0, identified_at_s=7.1)
    assert VehicleScales.from_list(v.as_list()) == v
    assert v.turn_radius_m == pytest.approx(6.8 / 0.48)
    for bad in ([0.0, 0, 0.25, 6.8, 3.0, 7.1], [0.48, 0, math.nan, 6.8, 3.0, 7.1], [0.48, 0, 0.25, -1.0, 3.0, 7.1],
                [0.48, math.inf, 0.25, 6.8, 3.0, 7.1]):
        with pytest.raises(ValueError):
            VehicleScales.from_list(bad)
    with pytest.raises(ValueError, match="expected"):
        VehicleScales.from_list([1.0, 2.0])
    with pytest.raises(ValueError):
        fit_turn_response([0.0, 0.1], [0.0, 0.0], [0.0, math.nan])
