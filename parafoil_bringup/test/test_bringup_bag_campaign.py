"""Bag writer (rosbag2 layout, definitions) and campaign files, against independent references."""
import math
import os
import re

import numpy as np
import pytest
import yaml
from parafoil_bringup.core.bag import BagError, read_bag
from parafoil_bringup.core.campaign import CampaignError, load_campaign, scenario
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_common.msg_definitions import message_definition

CONFIG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "config")


def sections(text):
    """{type: [field lines without comments]} of a ros2msg full definition."""
    out, name = {}, "ROOT"
    for block in text.split("=" * 80):
        lines = [re.sub(r"\s+", " ", ln.split("#", 1)[0]).strip() for ln in block.strip().splitlines()]
        lines = [ln for ln in lines if ln]
        if lines and lines[0].startswith("MSG: "):
            name, lines = lines[0][5:], lines[1:]
        out[name] = [ln.replace(" = ", "=") for ln in lines]
    return out


@pytest.mark.parametrize("type_name", ["nav_msgs/msg/Odometry", "diagnostic_msgs/msg/DiagnosticArray",
                                       "trajectory_msgs/msg/MultiDOFJointTrajectory", "sensor_msgs/msg/JointState"])
def test_full_definitions_match_rosbags_typestore(type_name):
    pytest.importorskip("rclpy")  # needs the installed .msg files (AMENT_PREFIX_PATH)
    from rosbags.typesys import Stores, get_typestore
    ref, _ = get_typestore(Stores.ROS2_JAZZY).generate_msgdef(type_name, ros_version=2)
    ours = sections(message_definition(type_name))
    theirs = sections(ref)
    assert ours.keys() == theirs.keys()
    from parafoil_common.msg_definitions import BUILTIN

    def qualified(section, line):
        # the .msg files (and rosbag2) name same-package types unqualified; rosbags qualifies them
        typ, name = line.split()[:2]
        base = re.sub(r"(\[.*\]|<=\d+)$", "", typ)
        if base not in BUILTIN and "/" not in base and "=" not in name:
            pkg = (type_name if section == "ROOT" else section).split("/")[0]
            typ = f"{pkg}/{typ}"
        return [typ, name]
    for k in ours:
        # rosbags drops default values; compare types and names
        assert [qualified(k, ln) for ln in ours[k]] == [ln.split()[:2] for ln in theirs[k]], k


def test_missing_bag_is_a_clear_error(tmp_path):
    with pytest.raises(BagError, match="no such bag"):
        read_bag(str(tmp_path / "nope"))
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match="no .mcap"):
        read_bag(str(tmp_path / "empty"))


def test_default_campaign_file_is_the_default():
    """The defaults are campaign_default.yaml itself (no copy in the code); other files list changes."""
    data = yaml.safe_load(open(os.path.join(CONFIG, "campaign_default.yaml")))
    cfg = load_campaign()
    assert load_campaign(os.path.join(CONFIG, "campaign_default.yaml")) == cfg and set(cfg) == set(data)
    for k, v in data.items():
        assert cfg[k] == ([float(v), float(v)] if isinstance(v, (int, float)) and not isinstance(v, bool) else v), k
    assert load_campaign(os.path.join(CONFIG, "campaign_calm.yaml")) == dict(cfg, turbulence="none")
    fe = load_campaign(os.path.join(CONFIG, "campaign_forecast_error.yaml"))
    assert fe["forecast_bias_mps"] == [1.0, 1.0] and fe["forecast_random_mps"] == [0.5, 0.5]


def test_the_paper_variants_are_the_paper_campaign_and_their_changes():
    """A `base:` file's keys come first, then the file's own: each variant of campaign_paper.yaml
    is that campaign with exactly the keys it states (the paper's conditions, issue 14)."""
    paper = load_campaign(os.path.join(CONFIG, "campaign_paper.yaml"))
    perfect, single = {"wind_knowledge": "perfect"}, {"single_reference": True}
    for name, change in (("wind_known", perfect), ("single_reference", single),
                         ("wind_known_single_reference", {**perfect, **single})):
        assert load_campaign(os.path.join(CONFIG, f"campaign_paper_{name}.yaml")) == dict(paper, **change), name
    assert paper["vehicle"] != load_campaign()["vehicle"]     # the base's vehicle, not the default's


def test_a_campaign_base_is_relative_to_its_file_and_a_cycle_is_an_error(tmp_path):
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "a.yaml").write_text(yaml.safe_dump({"base": "../b.yaml", "turbulence": "none"}))
    (tmp_path / "b.yaml").write_text(yaml.safe_dump({"turbulence": "severe", "release_altitude_m": 300.0}))
    cfg = load_campaign(str(sub / "a.yaml"))
    assert cfg["turbulence"] == "none" and cfg["release_altitude_m"] == [300.0, 300.0]
    (tmp_path / "b.yaml").write_text(yaml.safe_dump({"base": "sub/a.yaml"}))
    with pytest.raises(CampaignError, match="cycle"):
        load_campaign(str(sub / "a.yaml"))
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({"base": "missing.yaml"}))
    with pytest.raises(CampaignError, match="cannot read campaign file"):
        load_campaign(str(tmp_path / "c.yaml"))
    (tmp_path / "d.yaml").write_text(yaml.safe_dump({"base": 3}))
    with pytest.raises(CampaignError, match="base must be"):
        load_campaign(str(tmp_path / "d.yaml"))


@pytest.mark.parametrize("bad,msg", [({"wind_speed_10m_mps": [3.0, 1.0]}, "low <= high"),
                                     ({"release_altitude_m": 5.0}, "above 20"),
                                     ({"turbulence": "hurricane"}, "turbulence"),
                                     ({"nonsense": 1}, "unknown campaign keys"),
                                     ({"replan": {"period": 1.0}}, "unknown ReplanSettings fields"),
                                     ({"replan": {"nodes": 1}}, "out of range"),
                                     ({"gains": {"heading_gain_tau": "fast"}}, "must be float"),
                                     ({"wind_estimator": {"tau": 9.0}}, "unknown WindEstimatorSettings fields")])
def test_campaign_validation(bad, msg):
    with pytest.raises(CampaignError, match=msg):
        load_campaign(overrides=bad)


def test_campaign_overrides_fly_as_checked():
    """NaN for a setting whose None has a meaning (none_as_nan) flies as None, as a ROS parameter
    does: margin_gust_reference NaN is "always the full margin", and the replanner keeps it."""
    from parafoil_guidance.core.replanner import Replanner, ReplanSettings
    scn = scenario(load_campaign(overrides={"replan": {"margin_gust_reference": float("nan"), "nodes": 30}}), 0, "scp")
    assert scn.replan == {"margin_gust_reference": None, "nodes": 30}
    r = Replanner(ReplanSettings(**scn.replan))
    r.set_vehicle(VehicleScales(turn_gain_rps=0.5, turn_bias_rps=0.0, turn_time_constant_s=0.5, speed_mps=7.0,
                                sink_rate_mps=3.0, identified_at_s=0.0))
    r.airspeed, r.sink = 7.0, 3.0
    r.wind_estimator._ms = 0.0        # calm air: only an "always the full margin" setting keeps a margin
    assert r._planning_sink(300.0, r.derived()) > 3.0


def test_scenarios_depend_on_the_seed_only_and_respect_the_ranges():
    cfg = load_campaign()
    assert scenario(load_campaign(overrides={"wind_estimator": {"gust_length_m": 90.0}}), 3, "scp").wind_estimator == \
        {"gust_length_m": 90.0}
    a, b = scenario(cfg, 7, "scp"), scenario(cfg, 7, "em")
    assert (a.x_m, a.y_m, a.wind_from_rad, a.mass_factor) == (b.x_m, b.y_m, b.wind_from_rad, b.mass_factor)
    for s in range(50):
        sc = scenario(cfg, s, "scp")
        assert 400.0 <= sc.z_m <= 600.0 and 0.5 <= sc.wind_speed_mps <= 3.0
        assert 100.0 - 1e-9 <= (sc.x_m ** 2 + sc.y_m ** 2) ** 0.5 <= 400.0 + 1e-9


def test_releases_within_reach_keep_their_spare_and_the_other_draws():
    """release_reach_spare maps each drawn distance into the landing cone along its bearing (the
    cone's own geometry, parafoil_sim test_sim_scenario); every other draw stays the run's own."""
    from parafoil_sim.core.scenario import landing_cone, truth_wind
    over = {"vehicle": "heavy", "release_altitude_m": 1200.0, "release_distance_m": [300.0, 1500.0],
            "release_bearing_from_upwind_deg": [-180.0, 180.0], "wind_speed_10m_mps": [3.0, 6.0]}
    free, kept = load_campaign(overrides=over), load_campaign(overrides=dict(over, release_reach_spare=0.2))
    moved = 0
    for s in range(40):
        a, b = scenario(free, s, "scp"), scenario(kept, s, "scp")
        assert (a.z_m, a.wind_speed_mps, a.heading_rad, a.mass_factor) == (b.z_m, b.wind_speed_mps, b.heading_rad,
                                                                            b.mass_factor)
        assert math.atan2(a.y_m, a.x_m) == pytest.approx(math.atan2(b.y_m, b.x_m))       # the same bearing
        cone = landing_cone(b.vehicle, b.z_m, truth_wind(b), 0.2, b.mass_factor)
        need = math.hypot(b.x_m + cone.drift_m[0], b.y_m + cone.drift_m[1])
        assert need <= 0.8 * cone.air_path_m * (1 + 1e-9)
        d_a, d_b = math.hypot(a.x_m, a.y_m), math.hypot(b.x_m, b.y_m)
        assert d_b <= d_a + 1e-9 and (d_b >= 300.0 - 1e-9 or need == pytest.approx(0.8 * cone.air_path_m))
        moved += d_b < d_a - 1e-6
    assert moved > 0              # the strong wind puts some downwind releases out of reach
    for bad in (1.0, -0.1, "some", True):
        with pytest.raises(CampaignError, match="release_reach_spare"):
            load_campaign(overrides={"release_reach_spare": bad})


def test_a_campaign_whose_runs_all_raise_still_writes_its_summary(tmp_path, monkeypatch, capsys):
    """Every run raising (here: a plant that cannot be built) is a recorded result, not a lost campaign."""
    import json

    from parafoil_bringup import montecarlo

    def broken(scn):
        raise RuntimeError("plant exploded")
    monkeypatch.setattr(montecarlo, "run", broken)
    rc = montecarlo.main(["--runs", "3", "--jobs", "1", "--guidance", "em", "--out", str(tmp_path), "--no-progress"])
    assert rc == 1
    summary = json.load(open(tmp_path / "summary.json"))
    assert [r["flags"] for r in summary["runs"]] == [["exception: RuntimeError: plant exploded"]] * 3
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["em_crashed_runs"] == 3


def test_campaign_statistics_report_the_range_and_cross_range_dispersion():
    from parafoil_bringup.core.campaign import statistics
    along, across = [3.0, -7.0, 12.0, 0.5], [-1.0, 2.0, 4.0, -0.25]
    runs = [{"miss_m": math.hypot(a, c), "heading_error_deg": 1.0, "touchdown_x_m": a, "touchdown_y_m": c,
             "touchdown_vertical_mps": 5.0, "touchdown_horizontal_mps": 10.0, "touchdown_along_m": a,
             "touchdown_across_m": c, "flags": [], "scp_iterations_max": 3, "solve_time_ms_median": 1.0}
            for a, c in zip(along, across)]
    old = dict(runs[0])     # a run logged before the split was recorded counts in the miss, not in the split
    del old["touchdown_along_m"], old["touchdown_across_m"]
    st = statistics(runs + [old])
    assert st["runs"] == 5
    assert st["mean_along_m"] == pytest.approx(sum(along) / 4)
    assert st["std_along_m"] == pytest.approx(float(np.std(along)))
    assert st["mean_across_m"] == pytest.approx(sum(across) / 4)
    assert st["std_across_m"] == pytest.approx(float(np.std(across)))
