"""Hostile inputs on every interface (hypothesis, bounded examples): each gets a clear error of its
own kind (ProblemError, CampaignError, VehicleError, SettingsError, BagError) or a valid result;
never another exception, a hang or a NaN output."""
import copy
import json
import math
import os

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLE = json.load(open(os.path.join(ROOT, "parafoil_guidance", "config", "example_problem.json")))
KEEP_OUT_EXAMPLE = json.load(open(os.path.join(ROOT, "parafoil_guidance", "config", "example_keep_out.json")))
SNOWFLAKE = yaml.safe_load(open(os.path.join(ROOT, "parafoil_sim", "parafoil_sim", "core", "vehicle", "data",
                                             "snowflake.yaml")))
# CI: 60 derandomized examples per interface (reproducible, a few seconds); PARAFOIL_FUZZ_EXAMPLES=N
# explores N random examples each (how the suite was shaken out before it went into CI)
_N = int(os.environ.get("PARAFOIL_FUZZ_EXAMPLES", "60"))
FUZZ = settings(max_examples=_N, deadline=None, derandomize="PARAFOIL_FUZZ_EXAMPLES" not in os.environ,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

hostile_numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10 ** 30, 10 ** 30),
                            st.sampled_from([0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 2 ** 63, True, False]))
hostile_values = st.one_of(hostile_numbers, st.none(), st.text(max_size=8),
                           st.lists(hostile_numbers, max_size=4), st.dictionaries(st.text(max_size=4), hostile_numbers,
                                                                                  max_size=3))


def _paths(d, prefix=()):
    """Every key path of a nested dict (where a mutation can go)."""
    for k, v in d.items():
        yield prefix + (k,)
        if isinstance(v, dict):
            yield from _paths(v, prefix + (k,))


def _mutate(base, path, action, value):
    d = copy.deepcopy(base)
    node = d
    for k in path[:-1]:
        node = node[k]
    if action == "drop":
        node.pop(path[-1], None)
    elif action == "extra":
        node[str(path[-1]) + "_extra"] = value
    else:
        node[path[-1]] = value
    return d


def _mutations(base):
    return st.tuples(st.sampled_from(list(_paths(base))), st.sampled_from(["set", "drop", "extra"]), hostile_values)


@FUZZ
@given(_mutations(EXAMPLE))
def test_plan_json_gives_a_problem_error_or_a_finite_plan(m):
    from parafoil_guidance.core import GuidanceProblem, ProblemError, ScpGuidance
    d = _mutate(EXAMPLE, *m)
    try:
        problem = GuidanceProblem.from_dict(d)
    except ProblemError as e:
        assert str(e) and "\n" not in str(e)
        return
    plan = ScpGuidance().solve(problem)
    assert plan.status
    assert np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.y)) and np.all(np.isfinite(plan.heading))


@FUZZ
@given(st.one_of(st.none(), st.integers(0, 1)), st.sampled_from(["x", "y", "radius_m"]),
       st.sampled_from(["set", "drop", "extra"]), hostile_values)
def test_keep_out_json_gives_a_problem_error_or_a_finite_plan(zone, key, action, value):
    """Hostile keep-out zones: one field of a zone set, dropped or added, or the whole list replaced."""
    from parafoil_guidance.core import GuidanceProblem, ProblemError, ScpGuidance
    d = copy.deepcopy(KEEP_OUT_EXAMPLE)
    if zone is None:
        d["keep_out"] = value
    else:
        d = _mutate(d, ("keep_out", zone, key), action, value)
    try:
        problem = GuidanceProblem.from_dict(d)
    except ProblemError as e:
        assert str(e) and "\n" not in str(e)
        return
    plan = ScpGuidance().solve(problem)
    assert plan.status in ("converged", "max_iterations", "time_budget", "unreachable", "keep_out_violation")
    assert np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.y)) and math.isfinite(plan.keep_out_intrusion_m)


@settings(max_examples=25, deadline=None)
@given(st.floats(-3e5, 3e5), st.floats(-3e5, 3e5), st.floats(1.0, 5000.0), st.floats(-40.0, 40.0),
       st.floats(-40.0, 40.0))
def test_unreachable_targets_and_strong_winds_give_a_finite_best_plan(x, y, z, we, wn):
    """Far targets and wind above the airspeed: the SCP returns its best feasible plan, finite."""
    from parafoil_guidance.core import GuidanceProblem, ScpGuidance, WindProfile
    p = GuidanceProblem(x_m=x, y_m=y, z_m=z, heading_rad=0.3, target_x_m=0.0, target_y_m=0.0, target_heading_rad=0.0,
                        airspeed_mps=7.0, sink_rate_mps=3.0, max_turn_rate_rps=0.3, wind=WindProfile.constant(we, wn))
    plan = ScpGuidance().solve(p)
    assert np.all(np.isfinite(plan.x)) and np.all(np.isfinite(plan.y)) and math.isfinite(plan.terminal_miss_m)


CAMPAIGN_KEYS = sorted(yaml.safe_load(open(os.path.join(ROOT, "parafoil_bringup", "config",
                                                        "campaign_default.yaml"))))


@FUZZ
@given(st.dictionaries(st.sampled_from(CAMPAIGN_KEYS + ["nonsense"]), hostile_values, max_size=4))
def test_campaign_overrides_give_a_campaign_error_or_a_valid_campaign(overrides):
    from parafoil_bringup.core.campaign import CampaignError, load_campaign, scenario
    try:
        cfg = load_campaign(overrides=overrides)
    except CampaignError as e:
        assert str(e) and "\n" not in str(e)
        return
    scn = scenario(cfg, 1, "scp")
    assert math.isfinite(scn.x_m) and math.isfinite(scn.z_m) and scn.z_m > 20.0


@FUZZ
@given(st.dictionaries(st.sampled_from(["gnss_outage_s", "brake_jam", "rigging_asymmetry", "turn_rate_scale",
                                        "nav_outlier_rate_hz"]), hostile_values, max_size=3))
def test_fault_sections_give_a_campaign_error_or_valid_faults(faults):
    from parafoil_bringup.core.campaign import CampaignError, load_campaign, scenario
    from parafoil_sim.core.faults import Faults
    try:
        cfg = load_campaign(overrides={"faults": faults})
    except CampaignError as e:
        assert str(e) and "\n" not in str(e)
        return
    scn = scenario(cfg, 1, "scp")
    assert isinstance(scn.faults(), Faults)


@FUZZ
@given(st.lists(hostile_numbers, max_size=10))
def test_keep_out_parameter_arrays_give_a_problem_error_or_zones(values):
    """The guidance node's keep_out parameter / topic layout: flat x, y, radius_m triples."""
    from parafoil_guidance.core import ProblemError
    from parafoil_guidance.core.problem import keep_out_from_triples
    try:
        zones = keep_out_from_triples(values)
    except ProblemError as e:
        assert str(e) and "\n" not in str(e)
        return
    assert len(zones) == len(values) // 3 and all(z.radius_m > 0 and math.isfinite(z.x_m) for z in zones)


@FUZZ
@given(st.text(max_size=200))
def test_campaign_files_of_any_text_are_read_or_refused(tmp_path_factory, text):
    from parafoil_bringup.core.campaign import CampaignError, load_campaign
    p = tmp_path_factory.mktemp("c") / "c.yaml"
    p.write_text(text)
    try:
        load_campaign(str(p))
    except CampaignError as e:
        assert str(e)


@FUZZ
@given(_mutations(SNOWFLAKE))
def test_vehicle_files_give_a_vehicle_error_or_a_valid_vehicle(m):
    from parafoil_sim.core.vehicle.parameters import VehicleError, parse_vehicle
    d = _mutate(SNOWFLAKE, *m)
    try:
        v = parse_vehicle(d)
    except VehicleError as e:
        assert str(e) and "\n" not in str(e)
        return
    assert v.mass_kg > 0 and np.all(np.linalg.eigvalsh(v.inertia_kgm2) > 0)


def _described():
    from parafoil_bringup.recorder import RecorderSettings
    from parafoil_common.core.settings import described_fields
    from parafoil_control.core import ControllerGains
    from parafoil_guidance.core import EmSettings, ReplanSettings, ScpSettings
    from parafoil_guidance.core.wind_estimator import WindEstimatorSettings
    from parafoil_sim.core.scenario import FlightConditions
    return [f for cls in (ReplanSettings, ScpSettings, EmSettings, ControllerGains, WindEstimatorSettings,
                          FlightConditions, RecorderSettings) for f in described_fields(cls)]


FIELDS = _described()


@FUZZ
@given(st.sampled_from(range(len(FIELDS))), hostile_values)
def test_parameter_values_are_checked_or_refused(i, value):
    """Every node parameter goes through check_value (at start and on `ros2 param set`)."""
    from parafoil_common.core.settings import SettingsError, check_value
    f = FIELDS[i]
    try:
        v = check_value(f, value)
    except SettingsError as e:
        assert f.name in str(e)
        return
    if isinstance(v, float) and not (f.metadata.get("allow_nan") and math.isnan(v)):
        assert math.isfinite(v)
        low, high = f.metadata.get("low"), f.metadata.get("high")
        if low is not None:
            assert low <= v <= high


@pytest.fixture(scope="module")
def small_bag(tmp_path_factory):
    from parafoil_bringup.core.bag import BagWriter
    from parafoil_common.core import NavState
    from parafoil_common.ros_interface import odometry_msg
    from rclpy.serialization import serialize_message
    d = tmp_path_factory.mktemp("bag") / "bag"
    w = BagWriter(str(d))
    w.add_topic("/parafoil/odom", "nav_msgs/msg/Odometry")
    for k in range(300):
        w.write("/parafoil/odom", serialize_message(odometry_msg(NavState(0.1 * k, (k, 0.0, 100.0 - 0.3 * k),
                                                                          (1.0, 0.0, -3.0), 0.0, 0.0))),
                int(0.1 * k * 1e9))
    w.close()
    return d


@FUZZ
@given(st.floats(0.0, 1.0), st.binary(max_size=16))
def test_a_bag_cut_anywhere_is_read_or_refused_with_a_bag_error(small_bag, tmp_path_factory, frac, garbage):
    pytest.importorskip("rclpy")
    from parafoil_bringup.core.bag import BagError
    from parafoil_bringup.report import report
    mcap = [f for f in os.listdir(small_bag) if f.endswith(".mcap")][0]
    data = (small_bag / mcap).read_bytes()
    cut = tmp_path_factory.mktemp("cut")
    (cut / "bag_0.mcap").write_bytes(data[:int(frac * len(data))] + garbage)
    try:
        summary, _ = report(str(cut), str(cut / "out"))
    except BagError as e:
        assert "\n" not in str(e)
        return
    assert math.isfinite(summary["flight_time_s"])
