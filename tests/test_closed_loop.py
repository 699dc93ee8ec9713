"""Closed loop (ROS-free runner): safety properties that must hold whatever the landing accuracy."""
import math

import numpy as np
import pytest
from parafoil_bringup.core.closed_loop import Scenario, known_wind, run, truth_wind


def _fly(scenarios):
    """The flights on both cores, in order (each flight is independent and deterministic)."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context
    with ProcessPoolExecutor(2, mp_context=get_context("fork")) as ex:
        return list(ex.map(run, scenarios))


def test_runner_survives_nan_navigation_sample():
    res = run(Scenario(seed=3, z_m=150.0, x_m=150.0, y_m=40.0, inject_nan_at_s=10.0))
    assert "nan_nav_injected" in res["flags"]
    assert "timeout" not in res["flags"]
    for row in res["trajectory"]:
        assert math.isfinite(row[5]) and math.isfinite(row[6])  # brake commands
    assert math.isfinite(res["miss_m"])


def test_fixed_seed_landings_within_the_targets():
    """Regression guard on fixed seeds of the default campaign (the statistics: docs/history.md).
    Light turbulence, seeds 0-19: median miss within the p95 target (15 m) and median heading error
    within the 10 deg target, no flags. No single seed is bounded: in the 600-run campaign about a
    third of the flights miss by more than 15 m, so a one-seed bound tests the realization, and
    the identification manoeuvre (issue 14) gave every seed a new one. Calm air without navigation
    noise, seeds 0-7: median within 2.5 m, none beyond the calm campaign's max (the loop itself,
    with the 4-DOF / 6-DOF mismatch, is not what limits the campaign; two seeds alone, as this
    test had, tested their release geometry)."""
    from parafoil_bringup.core.campaign import load_campaign, scenario
    runs = _fly([scenario(load_campaign(), seed, "scp") for seed in range(20)])
    assert np.median([r["miss_m"] for r in runs]) <= 15.0, [r["miss_m"] for r in runs]
    assert np.median([r["heading_error_deg"] for r in runs]) <= 10.0, [r["heading_error_deg"] for r in runs]
    assert not any(r["flags"] for r in runs)
    calm = load_campaign(overrides={"turbulence": "none", "nav_position_std_m": 0.0, "nav_velocity_std_mps": 0.0,
                                    "nav_heading_std_deg": 0.0, "nav_latency_s": 0.0})
    calm_miss = [r["miss_m"] for r in _fly([scenario(calm, seed, "scp") for seed in range(8)])]
    # the calm campaign (100 runs, docs/history.md): median 2.0 m, max 12.3 m
    assert np.median(calm_miss) <= 2.5 and max(calm_miss) <= 12.3, calm_miss


def test_guidance_wind_override_and_observer_see_the_same_flight():
    """guidance_wind = the wind the guidance knows anyway flies the identical flight; the observer
    is handed the simulator (gust studies read its wind field)."""
    scn = dict(seed=5, z_m=120.0, x_m=120.0, y_m=-30.0, turbulence="light")
    gusts = []
    base = run(Scenario(**scn), observer=lambda t, nav, rp, sim: gusts.append(sim.wind.gust_enu.copy()))
    again = run(Scenario(**scn), guidance_wind=known_wind(Scenario(**scn), truth_wind(Scenario(**scn))))
    assert again["touchdown_x_m"] == base["touchdown_x_m"] and again["touchdown_y_m"] == base["touchdown_y_m"]
    assert len(gusts) > 100 and np.std(np.array(gusts)[:, 0]) > 0.05   # light turbulence seen by the observer


def test_single_reference_flies_one_plan_to_the_ground():
    """single_reference: the paper's Fig. 'landing' mode, one plan at release tracked to touchdown."""
    from parafoil_guidance.core import replanner
    made = []
    orig = replanner.Replanner.update

    def spy(self, *a, **k):
        p = orig(self, *a, **k)
        if p is not None:
            made.append(p)
        return p
    replanner.Replanner.update = spy
    try:
        res = run(Scenario(seed=3, z_m=200.0, x_m=150.0, y_m=40.0, single_reference=True))
    finally:
        replanner.Replanner.update = orig
    assert len(made) == 1 and res["replans"] == 1 and math.isfinite(res["miss_m"])
    assert made[0].t[-1] >= res["flight_time_s"] - 5.0      # the plan spans the descent (no energy margin)


def test_perfect_wind_knowledge_plans_with_the_realized_wind():
    """wind_knowledge perfect: the plant flies the drop's turbulence frozen in altitude and the
    guidance is given it (mean profile plus gusts), so the guidance's plans see the gusts: over 12
    seeds in light turbulence the median miss falls well below the forecast's (6 seeds were too
    few: one realization moved the ratio from 0.4 to 1.0). The plant meets, at every control
    step, the wind the guidance holds for an altitude it passed within its last wind update."""
    from parafoil_bringup.core.campaign import load_campaign, scenario
    forecast = [r["miss_m"] for r in _fly([scenario(load_campaign(), s, "scp") for s in range(12)])]
    from parafoil_bringup.core import closed_loop
    given, gaps = [], []
    real = closed_loop.perfect_wind

    def spy(*args, **kw):
        out = real(*args, **kw)
        given.append(out[1])
        return out

    def observe(t, nav, guidance, sim):
        # the plant's wind is updated at wind_rate_hz: it is the profile's at an altitude passed
        # at most one update (and one control step's sink of a few m/s) ago
        z = sim.truth()["position_m"][2] + np.linspace(0.0, 1.0, 2001)
        gaps.append(np.min(np.abs(given[-1](z) - sim._wind_now[:2]).max(axis=1)))

    closed_loop.perfect_wind = spy
    try:
        perfect = [run(scenario(load_campaign(overrides={"wind_knowledge": "perfect"}), s, "scp"),
                       observer=observe)["miss_m"] for s in range(12)]
    finally:
        closed_loop.perfect_wind = real
    assert len(given) == 12 and max(gaps) < 0.01, max(gaps)   # 0.5 mm of profile: ~2e-3 m/s
    assert np.median(perfect) < 0.7 * np.median(forecast), (perfect, forecast)


@pytest.mark.parametrize("guidance", ["scp", "em"])
def test_one_shared_navigation_filter_flies_as_two(monkeypatch, guidance):
    """The closed loop runs the guidance's and the controller's navigation filters as one
    (SharedNavFilter); with each node's own filter, as in ROS, the flight is the same to the bit
    (navigation noise and outliers on)."""
    from parafoil_bringup.core import closed_loop
    scn = dict(seed=5, z_m=160.0, x_m=160.0, y_m=30.0, guidance=guidance, nav_position_std_m=0.3,
               nav_heading_std_rad=0.02, nav_outlier_rate_hz=0.5)
    shared = run(Scenario(**scn))
    monkeypatch.setattr(closed_loop, "_share_navigation_filter", lambda guidance, ctrl: None)
    separate = run(Scenario(**scn))
    for k in ("miss_m", "heading_error_deg", "touchdown_x_m", "touchdown_y_m", "flight_time_s", "replans", "flags"):
        assert separate[k] == shared[k], k
    assert np.array_equal(np.array(separate["trajectory"]), np.array(shared["trajectory"]), equal_nan=True)
    assert any(f.startswith("nav_outliers:") for f in shared["flags"])     # the gate was exercised
