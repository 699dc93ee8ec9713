"""Closed loop (ROS-free runner): safety properties that must hold whatever the landing accuracy."""
import math

from parafoil_sim.core.closed_loop import Scenario, run


def test_runner_survives_nan_navigation_sample():
    res = run(Scenario(seed=3, z_m=150.0, x_m=150.0, y_m=40.0, inject_nan_at_s=10.0))
    assert "nan_nav_injected" in res["flags"]
    assert "timeout" not in res["flags"]
    for row in res["trajectory"]:
        assert math.isfinite(row[5]) and math.isfinite(row[6])  # brake commands
    assert math.isfinite(res["miss_m"])


def test_fixed_seed_landings_within_the_targets():
    """Regression guard on fixed seeds of the default campaign (statistics: README campaign table).
    Light turbulence: within the p95 target (15 m); calm air and no navigation noise: within 10 m
    (calm air lands ~5 m long in the median: the energy margin does not fully vanish there).
    (The touchdown heading is not asserted here: the campaign median misses its 10 deg target.)"""
    from parafoil_sim.core.campaign import load_campaign, scenario
    for seed in (0, 3):
        res = run(scenario(load_campaign(), seed, "scp"))
        assert res["miss_m"] <= 15.0, (seed, res["miss_m"])
        assert not res["flags"]
    calm = load_campaign(overrides={"turbulence": "none", "nav_position_std_m": 0.0, "nav_velocity_std_mps": 0.0,
                                    "nav_heading_std_deg": 0.0, "nav_latency_s": 0.0})
    for seed in (0, 1):
        res = run(scenario(calm, seed, "scp"))
        assert res["miss_m"] <= 10.0, (seed, res["miss_m"])
