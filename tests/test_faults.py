"""Faults (issue 16) through campaigns and the ROS-free loop: keys, draws, flags, no NaN command."""
import dataclasses
import math

import numpy as np
import pytest
from parafoil_bringup.core.campaign import CampaignError, campaign_cases, config_path, load_campaign, scenario
from parafoil_bringup.core.closed_loop import Scenario, run
from parafoil_sim.core.scenario import FAULT_FIELDS


def test_fault_keys_are_checked():
    for bad, match in (({"gnss_outage": 10.0}, "unknown fault keys"), ({"brake_jam": 1.5}, "within"),
                       ({"turn_rate_scale": [1.3, 0.7]}, "low"), ({"rigging_asymmetry": "x"}, "number")):
        with pytest.raises(CampaignError, match=match if match != "low" else "within"):
            load_campaign(overrides={"faults": bad})


def test_fault_draws_leave_every_other_draw_of_the_run_unchanged():
    base = load_campaign()
    faulty = load_campaign(overrides={"faults": {"gnss_outage_s": 10.0, "brake_jam": 1.0,
                                                 "rigging_asymmetry": 0.1, "turn_rate_scale": [0.7, 1.3],
                                                 "nav_outlier_rate_hz": 0.2}})
    for seed in range(20):
        a, b = scenario(base, seed, "scp"), scenario(faulty, seed, "scp")
        assert dataclasses.replace(b, **{f: getattr(a, f) for f in FAULT_FIELDS}) == a
        assert b.gnss_outage_s == 10.0 and 50.0 <= b.gnss_outage_altitude_m <= b.z_m
        assert b.brake_jam in ("left", "right") and 20.0 <= b.brake_jam_altitude_m <= b.z_m
        assert abs(b.rigging_asymmetry) == pytest.approx(0.1) and 0.7 <= b.turn_rate_scale <= 1.3


def test_the_fault_campaign_file_has_a_baseline_and_each_fault():
    cases = campaign_cases(config_path("campaign_faults.yaml"))
    assert list(cases)[0] == "no_fault" and cases["no_fault"] == {}
    for key in ("gnss_outage_s", "brake_jam", "rigging_asymmetry", "turn_rate_scale", "nav_outlier_rate_hz"):
        assert any(set(c.get("faults", {})) == {key} for c in cases.values()), key
    assert set(cases["all"]["faults"]) == {"gnss_outage_s", "brake_jam", "rigging_asymmetry", "turn_rate_scale",
                                           "nav_outlier_rate_hz"}


@pytest.mark.parametrize("fault,flags", [
    (dict(gnss_outage_s=10.0, gnss_outage_altitude_m=120.0), {"gnss_outage"}),
    (dict(brake_jam="left", brake_jam_altitude_m=150.0), {"brake_jam_left", "jam_detected_left"}),
    (dict(brake_jam="right", brake_jam_altitude_m=150.0), {"brake_jam_right", "jam_detected_right"}),
    (dict(nav_outlier_rate_hz=0.5), None),
])
def test_each_fault_is_flagged_and_flown_to_the_ground_without_a_nan_command(fault, flags):
    res = run(Scenario(seed=2, z_m=200.0, x_m=150.0, y_m=60.0, **fault))
    got = set(res["flags"])
    if flags is None:
        assert any(f.startswith("nav_outliers:") for f in got)
    else:
        assert flags <= got
    assert "timeout" not in got and math.isfinite(res["miss_m"]) and res["miss_m"] < 150.0
    brakes = np.array([row[5:7] for row in res["trajectory"]])
    assert np.all(np.isfinite(brakes)) and np.all((brakes >= 0.0) & (brakes <= 1.0))


def test_a_gnss_outage_is_flown_on_dead_reckoning_not_on_a_held_command():
    """During the outage the controller keeps tracking (its commands change with the plan), and
    the first fix afterwards replans."""
    from parafoil_bringup.core import closed_loop
    from parafoil_guidance.core import replanner
    forced = []
    orig = replanner.Replanner.update

    def spy(self, *a, force=False, **k):
        if force:
            forced.append(a[0])
        return orig(self, *a, force=force, **k)
    replanner.Replanner.update = spy
    try:
        res = closed_loop.run(Scenario(seed=2, z_m=250.0, x_m=150.0, y_m=60.0, gnss_outage_s=10.0,
                                       gnss_outage_altitude_m=200.0, record_every_s=0.1))
    finally:
        replanner.Replanner.update = orig
    t = np.array([r[0] for r in res["trajectory"]])
    z = np.array([r[3] for r in res["trajectory"]])
    t0 = t[np.argmax(z <= 200.0)]
    during = (t > t0 + 1.0) & (t < t0 + 9.0)
    left = np.array([r[5] for r in res["trajectory"]])[during]
    assert np.ptp(left) > 0.0                     # not one held command
    assert forced and t0 + 9.9 <= forced[0] <= t0 + 10.5


def test_a_multi_case_campaign_runs_each_case_and_compares_them(tmp_path):
    import json

    import yaml
    from parafoil_bringup.montecarlo import main
    camp = tmp_path / "c.yaml"
    camp.write_text(yaml.safe_dump({"release_altitude_m": [60.0, 80.0], "release_distance_m": [50.0, 90.0],
                                    "cases": {"base": {}, "outage": {"faults": {"gnss_outage_s": 5.0}}}}))
    assert main(["--campaign", str(camp), "--runs", "2", "--jobs", "1", "--guidance", "scp", "--out",
                 str(tmp_path / "out"), "--no-progress"]) == 0
    flat = json.load(open(tmp_path / "out" / "cases.json"))
    assert flat["base_scp_median_over_base"] == 1.0 and flat["outage_scp_flagged_runs"] == 2
    assert flat["base_scp_flagged_runs"] == 0 and flat["outage_scp_crashed_runs"] == 0
    assert "| outage | scp | 2 |" in (tmp_path / "out" / "cases.md").read_text()
