"""Dryden turbulence: MIL-F-8785C scales, stationary std, autocorrelation vs transfer function."""
import math

import numpy as np
import pytest
from parafoil_sim.core.environment.wind import FT, KT, DrydenBand, dryden_scales


@pytest.mark.parametrize("h,su,lu", [(50.0, 1.230, 202.0), (100.0, 1.065, 263.0), (300.0, 0.776, 305.0)])
def test_mil_f_8785c_worked_values(h, su, lu):
    s_u, s_w, l_u, l_w = dryden_scales(h, 15.0 * KT)           # light turbulence, W20 = 15 kt
    assert s_w == pytest.approx(0.772, abs=2e-3)
    assert s_u == pytest.approx(su, abs=3e-3)
    assert l_u == pytest.approx(lu, rel=5e-3)
    assert l_w == pytest.approx(min(h / FT, 1000.0) * FT, rel=1e-9)


@pytest.mark.parametrize("dt,V", [(0.1, 7.0), (0.01, 70.0)])
def test_std_and_autocorrelation_match_transfer_function(dt, V):
    # V only sets the time scale L/V: both cases have 4000 correlation times of record, with
    # V dt / L differing 100x (the discretization must hold for any step)
    rng = np.random.default_rng(42)
    band = DrydenBand(rng)
    h, w20 = 100.0, 15.0 * KT
    su, sw, lu, lw = dryden_scales(h, w20)
    n = int(4000 * lu / V / dt)
    out = np.array([band.step(dt, h, V, w20) for _ in range(n)])
    # stationary std within 10 % of sigma (u, v: sigma_u; w: sigma_w)
    assert out[:, 0].std() == pytest.approx(su, rel=0.10)
    assert out[:, 1].std() == pytest.approx(su, rel=0.10)
    assert out[:, 2].std() == pytest.approx(sw, rel=0.10)
    # autocorrelation vs the transfer functions' closed forms:
    # u: exp(-V tau / L); v: (1 - V tau / (2 L)) exp(-V tau / L)
    for lag_s in (0.5 * lu / V, lu / V, 2 * lu / V):
        k = int(round(lag_s / dt))
        x = k * dt * V / lu
        ru = np.corrcoef(out[:-k, 0], out[k:, 0])[0, 1]
        rv = np.corrcoef(out[:-k, 1], out[k:, 1])[0, 1]
        assert ru == pytest.approx(math.exp(-x), abs=0.05)
        assert rv == pytest.approx((1 - x / 2) * math.exp(-x), abs=0.05)


def test_gust_axes_follow_the_mean_wind_not_the_vehicle():
    """Low-altitude axes: u along the horizontal mean wind. With the wind blowing to the north and
    the HF band off, the north gust is the LF band's u output and the east gust its v output (v to
    the right of the wind), whatever the vehicle does (the field has no heading input: a turn cannot rotate a gust)."""
    from parafoil_common.core import WindProfile
    from parafoil_sim.core.environment.wind import TurbulenceSettings, WindField
    steady = WindProfile(np.array([0.0, 1000.0]), np.zeros(2), np.array([3.0, 3.0]))
    wf = WindField(steady, TurbulenceSettings(level="light", hf_intensity_scale=0.0), seed=4)
    for _ in range(50):
        w = wf.step(0.1, 80.0, 6.7)
        su = dryden_scales(80.0, 15.0 * KT)[0]
        xv = wf.lf.xv
        v = su * ((1.0 - math.sqrt(3.0)) * xv[0] + math.sqrt(3.0) * xv[1])
        assert w[1] - 3.0 == pytest.approx(su * wf.lf.xu, abs=1e-12)
        assert w[0] == pytest.approx(v, abs=1e-12)


def test_a_drops_random_streams_are_independent_and_reproducible():
    """Spawned from one SeedSequence: reproducible per seed, distinct per stream and per seed."""
    from parafoil_sim.core.simulator import RANDOM_STREAMS, random_streams
    a, b, c = random_streams(7), random_streams(7), random_streams(8)
    draws = {k: a[k].normal(size=64) for k in RANDOM_STREAMS}
    for k in RANDOM_STREAMS:
        assert np.array_equal(draws[k], b[k].normal(size=64))
        assert not np.array_equal(draws[k], c[k].normal(size=64))
    corr = np.corrcoef([draws[k] for k in RANDOM_STREAMS])
    assert np.all(np.abs(corr[np.triu_indices(len(RANDOM_STREAMS), 1)]) < 0.5)


def test_turbulence_frozen_in_altitude_keeps_the_dryden_intensity():
    """wind_knowledge perfect's plant wind (frozen_in_altitude): at every altitude, over drops, the
    horizontal gust's mean square is MIL-F-8785C's sigma_u^2 + sigma_v^2 (= 2 sigma_u^2 at low
    altitude) times 1 + 0.3^2 (the LF band plus the HF band at 0.3 sigma, independent), and above
    the realization the profile is the steady one. 400 drops: the mean square's sampling error is
    ~5 % (a sum of two squared normals), the tolerance 10 %."""
    from parafoil_sim.core.environment.wind import TurbulenceSettings, frozen_in_altitude, power_law_profile
    steady = power_law_profile(4.0, 1.0, top_m=1000.0)
    heights = np.array([20.0, 80.0, 200.0, 300.0])
    sq = []
    for seed in range(400):
        p = frozen_in_altitude(steady, TurbulenceSettings("light"), seed, 320.0, lambda h: (25.0, 30.0))
        assert np.all(np.diff(p.altitude_m) > 0.0) and p.altitude_m[0] == 0.0
        g = p(heights) - steady(heights)
        sq.append((g ** 2).sum(axis=1))
        assert np.array_equal(p(np.array([400.0, 900.0])), steady(np.array([400.0, 900.0])))
    for h, ms in zip(heights, np.mean(sq, axis=0)):
        su = dryden_scales(h, 15.0 * KT)[0]
        assert ms == pytest.approx(2.0 * su * su * (1.0 + 0.3 ** 2), rel=0.10), h
