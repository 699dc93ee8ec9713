"""One home per default: the settings dataclasses. Parameter and campaign files are copies that
must agree with them (checked here without ROS; the nodes are checked in test_ros_nodes.py)."""
import glob
import math
import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_settings_fields_check_their_ranges_and_types():
    from parafoil_common.core.settings import SettingsError, settings_from_dict
    from parafoil_guidance.core import ReplanSettings
    s = settings_from_dict(ReplanSettings, {"nodes": 30, "time_margin": 0})
    assert s.nodes == 30 and s.time_margin == 0.0 and isinstance(s.time_margin, float)
    for bad in ({"nodes": 2}, {"nodes": 3.5}, {"time_margin": float("inf")}, {"estimate_gust": 1},
                {"no_such": 1}, {"target_heading_rad": "north"}):
        with pytest.raises(SettingsError):
            settings_from_dict(ReplanSettings, bad)
    assert settings_from_dict(ReplanSettings, {"target_heading_rad": float("nan")}).target_heading_rad is None


def test_scenario_defaults_are_the_sim_yaml_mission():
    from parafoil_bringup.core.closed_loop import Scenario, scenario_from_sim_yaml
    from parafoil_sim.core.scenario import FlightConditions
    yaml_scn = scenario_from_sim_yaml(os.path.join(ROOT, "parafoil_sim", "config", "sim.yaml"))
    assert yaml_scn == Scenario()
    assert FlightConditions().x_m == yaml_scn.x_m


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(ROOT, "parafoil_bringup", "config",
                                                                 "campaign_*.yaml"))))
def test_every_campaign_file_loads(path):
    from parafoil_bringup.core.campaign import load_campaign
    cfg = load_campaign(path)
    assert all(math.isfinite(v) for k in cfg if isinstance(cfg[k], list) for v in cfg[k])
