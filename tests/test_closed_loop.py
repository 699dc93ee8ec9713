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
