"""The node set through ROS, in process on sim time (one executor), plus the recorder and the
parameter checks as real processes."""
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROS2 = os.path.join(ROOT, "tools", "bin", "ros2")
pytestmark = pytest.mark.ros

SIM_YAML = os.path.join(ROOT, "parafoil_sim", "config", "sim.yaml")


def _read_all(bag):
    """Decode every message with both independent readers; returns (rosbags count, mcap count, topics)."""
    from pathlib import Path

    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    n1, topics = 0, {}
    with AnyReader([Path(bag)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as r:
        for c, _, raw in r.messages():
            r.deserialize(raw, c.msgtype)
            n1 += 1
            topics[c.topic] = topics.get(c.topic, 0) + 1
    n2 = 0
    mcap = [f for f in os.listdir(bag) if f.endswith(".mcap")][0]
    with open(os.path.join(bag, mcap), "rb") as f:
        for _ in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages():
            n2 += 1
    return n1, n2, topics


def test_landing_through_ros_matches_ros_free_runner_and_records(ros_context, tmp_path):
    import yaml
    from parafoil_bringup.compose import fly
    from parafoil_bringup.core.closed_loop import run, scenario_from_sim_yaml
    bag = tmp_path / "bag"
    params = yaml.safe_load(open(SIM_YAML))["parafoil_sim"]["ros__parameters"]   # the `make land` mission
    params = {k: v for k, v in params.items() if k not in ("exit_on_touchdown", "lockstep_timeout_s")}
    res = fly(ros_context, sim_params=params, bag_dir=bag, timeout_wall_s=240.0)
    assert res is not None, "no touchdown within the wall-time limit"
    ref = run(scenario_from_sim_yaml(SIM_YAML))
    # the same seed through ROS and through the ROS-free runner
    assert math.hypot(res["x_m"] - ref["touchdown_x_m"], res["y_m"] - ref["touchdown_y_m"]) <= 1.0
    assert res["held_steps"] == 0                       # lockstep: no command ever missed
    # one flight through ROS: within the default campaign's p95 miss (the 41 m of issue 14) and
    # p95 touchdown heading error (47 deg, docs/history.md); a single seed cannot show a median
    assert res["miss_m"] <= 41.0 and res["heading_error_deg"] <= 47.0, (res["miss_m"], res["heading_error_deg"])
    assert res["touchdown_vertical_mps"] < 4.0
    # the bag: complete, decodable by both independent readers
    n1, n2, topics = _read_all(bag)
    assert n1 == n2 > 1000
    for t in ("/clock", "/parafoil/odom", "/parafoil/brake_cmd", "/parafoil/guidance/trajectory",
              "/parafoil/guidance/path", "/parafoil/guidance/diagnostics", "/parafoil/touchdown",
              "/parafoil/wind_profile"):
        assert topics.get(t, 0) >= 1, t
    assert topics["/parafoil/odom"] == topics["/parafoil/brake_cmd"]
    # report from the bag alone agrees with the sim's own touchdown result
    from parafoil_bringup.report import report
    summary, out = report(str(bag), str(tmp_path / "report"))
    assert summary["miss_m"] == pytest.approx(res["miss_m"], abs=1e-3)
    assert os.path.getsize(os.path.join(out, "report.png")) > 10000


def test_em_guidance_through_ros_matches_ros_free_runner(ros_context):
    """The EM baseline as a node (em_node's class) flies the ROS-free runner's flight."""
    import yaml
    from parafoil_bringup.compose import fly
    from parafoil_bringup.core.closed_loop import run, scenario_from_sim_yaml
    params = yaml.safe_load(open(SIM_YAML))["parafoil_sim"]["ros__parameters"]
    params = {k: v for k, v in params.items() if k not in ("exit_on_touchdown", "lockstep_timeout_s")}
    params.update(seed=3, initial_z_m=250.0)
    res = fly(ros_context, sim_params=params, guidance="em", timeout_wall_s=240.0)
    assert res is not None, "no touchdown within the wall-time limit"
    ref = run(scenario_from_sim_yaml(SIM_YAML, seed=3, z_m=250.0, guidance="em"))
    assert math.hypot(res["x_m"] - ref["touchdown_x_m"], res["y_m"] - ref["touchdown_y_m"]) <= 1.0
    assert res["held_steps"] == 0


def test_guidance_stopped_mid_flight_controller_flies_last_plan_then_homes(ros_context):
    from parafoil_bringup.compose import fly
    modes = []

    def kill_guidance(nodes, ex):
        ctrl = nodes["control"]
        if not modes or modes[-1] != ctrl.mode:      # every mode change, in order
            modes.append(ctrl.mode)
        g = nodes.get("guidance")
        if g is not None and nodes["sim"].sim.t >= 60.0:
            ex.remove_node(g)
            g.close()
            g.destroy_node()
            del nodes["guidance"]
    res = fly(ros_context, sim_params={"seed": 2, "initial_z_m": 300.0}, on_step=kill_guidance,
              control_params={"stale_after_s": 15.0, "sync_timeout_s": 0.2}, timeout_wall_s=240.0)
    assert res is not None, "the system did not land after losing the guidance"
    # the identification manoeuvre, homing while the guidance measures the glide, then the plans
    assert modes[1] == "identification" and modes.index("identification") < modes.index("track")
    flown = modes[modes.index("track"):]
    assert flown.index("track_last_plan") < flown.index("homing")
    assert math.isfinite(res["miss_m"])


def _ros2(*args, timeout=120, **kw):
    return subprocess.run([sys.executable, ROS2, *args], capture_output=True, text=True, timeout=timeout, **kw)


@pytest.mark.parametrize("pkg,exe,arg,msg", [
    ("parafoil_guidance", "guidance_node", "nodes:=1", "nodes"),
    ("parafoil_control", "control_node", "heading_gain_tau:=-1.0", "heading_gain_tau"),
    ("parafoil_sim", "sim_node", "turbulence:=hurricane", "turbulence"),
])
def test_wrong_parameter_rejected_at_start(pkg, exe, arg, msg):
    r = _ros2("run", pkg, exe, "--ros-args", "-p", arg)
    assert r.returncode != 0
    err = r.stderr + r.stdout
    assert "invalid parameter" in err and msg in err
    assert "Traceback" not in err


@pytest.mark.parametrize("module,cls,param_file", [
    ("parafoil_sim.node", "SimNode", "parafoil_sim/config/sim.yaml"),
    ("parafoil_guidance.node", "GuidanceNode", "parafoil_guidance/config/guidance.yaml"),
    ("parafoil_guidance.node", "EmNode", "parafoil_guidance/config/em.yaml"),
    ("parafoil_control.node", "ControlNode", "parafoil_control/config/control.yaml"),
    ("parafoil_foxglove.node", "LiveNode", "parafoil_foxglove/config/live.yaml"),
])
def test_node_defaults_equal_their_param_file(ros_context, module, cls, param_file):
    """A bare `ros2 run` and `--params-file config/...yaml` run the same node: every value in the
    file equals the parameter the node declares by default (a second copy, never a second truth)."""
    import importlib

    import yaml
    doc = yaml.safe_load(open(os.path.join(ROOT, param_file)))
    (params,) = [v["ros__parameters"] for v in doc.values()]
    node = getattr(importlib.import_module(module), cls)(context=ros_context)
    try:
        declared = set(node._parafoil_settings)   # every parameter declared from a settings dataclass
        assert declared == set(params), (declared ^ set(params))   # the file lists every parameter
        for name, value in params.items():
            got = node.get_parameter(name).value
            if isinstance(value, float) and math.isnan(value):
                assert math.isnan(got), name
            else:
                assert got == value, (name, got, value)
    finally:
        if hasattr(node, "close"):
            node.close()
        node.destroy_node()


def test_in_flight_parameters_take_effect_and_the_others_are_read_only(ros_context):
    """`ros2 param set` on a target or weight changes what the running guidance uses; on a
    structural parameter it is refused, never reported as done and ignored."""
    from parafoil_guidance.node import GuidanceNode
    from rclpy.parameter import Parameter
    node = GuidanceNode(context=ros_context)
    try:
        r = node.set_parameters([Parameter("target_x_m", value=25.0), Parameter("heading_weight_radii", value=0.5)])
        assert all(x.successful for x in r)
        assert node.guidance.s.target_x_m == 25.0 and node.guidance.s.heading_weight_radii == 0.5
        assert node.guidance.t_last == -math.inf          # a new target replans at the next sample
        for p in (Parameter("nodes", value=20), Parameter("replan_period_turns", value=0.5)):
            (res,) = node.set_parameters([p])
            assert not res.successful and "read-only" in res.reason
        from parafoil_guidance.core.problem import DEFAULT_NODES
        assert node.guidance.s.nodes == DEFAULT_NODES     # unchanged by the refused set
        (res,) = node.set_parameters([Parameter("miss_weight", value=-1.0)])   # outside its range
        assert not res.successful and node.guidance.s.miss_weight == 100.0
        (res,) = node.set_parameters([Parameter("target_heading_rad", value=float("nan"))])
        assert res.successful and node.guidance.s.target_heading_rad is None   # NaN = into the wind
    finally:
        node.close()
        node.destroy_node()


def test_recorder_killed_mid_run_leaves_a_complete_bag(ros_context, tmp_path):
    import rclpy
    from nav_msgs.msg import Odometry
    from parafoil_common.core import NavState
    from parafoil_common.ros_interface import odometry_msg
    bag = tmp_path / "bag"
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_context.get_domain_id()))
    p = subprocess.Popen([sys.executable, ROS2, "run", "parafoil_bringup", "recorder", "--ros-args", "-p",
                          f"output:={bag}"], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    node = rclpy.create_node("talker", context=ros_context)
    from parafoil_common.ros_interface import reliable_qos
    pub = node.create_publisher(Odometry, "/parafoil/odom", reliable_qos(depth=1000))
    t0 = time.monotonic()
    while pub.get_subscription_count() == 0 and time.monotonic() - t0 < 30:
        time.sleep(0.05)
    assert pub.get_subscription_count() == 1, "recorder never subscribed"
    sent = 300
    for k in range(sent):
        pub.publish(odometry_msg(NavState(0.1 * k, (k, 2.0 * k, 500.0 - k), (1.0, 0.5, -3.0), 0.01 * k, 0.1)))
        time.sleep(0.002)
    time.sleep(1.0)                  # let the last messages arrive
    p.send_signal(signal.SIGTERM)    # killed mid-run (SIGTERM, as a process manager would)
    out, _ = p.communicate(timeout=30)
    node.destroy_node()
    assert p.returncode == 0, out
    n1, n2, topics = _read_all(bag)
    assert topics["/parafoil/odom"] == sent and n1 == n2
    meta = open(bag / "metadata.yaml").read()
    assert "message_count: 300" in meta and "version: 9" in meta


def test_report_and_replay_reject_a_truncated_bag(tmp_path):
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "bad_0.mcap").write_bytes(b"\x89MCAP0\r\n" + b"\x01" * 50)
    for exe in ("report", "replay"):
        r = _ros2("run", "parafoil_bringup", exe, str(bad))
        assert r.returncode == 2, (exe, r.stderr)
        assert "truncated or corrupt" in r.stderr and "Traceback" not in r.stderr


def test_replay_republishes_every_message_with_its_timing(ros_context, tmp_path):
    import rclpy
    from nav_msgs.msg import Odometry
    from parafoil_bringup.core.bag import BagWriter
    from parafoil_common.core import NavState
    from parafoil_common.ros_interface import odometry_msg, reliable_qos, to_stamp
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock
    w = BagWriter(str(tmp_path / "bag"))
    w.add_topic("/parafoil/odom", "nav_msgs/msg/Odometry")
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
    n = 100
    for k in range(n):   # 2 s of bag time
        t = 0.02 * k
        w.write("/clock", serialize_message(Clock(clock=to_stamp(t))), int(t * 1e9))
        w.write("/parafoil/odom", serialize_message(odometry_msg(NavState(t, (k, 0.0, 100.0), (1.0, 0.0, -1.0), 0.0,
                                                                           0.0))),
                int(t * 1e9))
    w.close()
    node = rclpy.create_node("listener", context=ros_context)
    got, clocks = [], []
    node.create_subscription(Odometry, "/parafoil/odom", lambda m: got.append((time.monotonic(), m)),
                             reliable_qos(depth=1000))
    node.create_subscription(Clock, "/clock", lambda m: clocks.append(m), 100)
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_context.get_domain_id()))
    p = subprocess.Popen([sys.executable, ROS2, "run", "parafoil_bringup", "replay", str(tmp_path / "bag"), "--rate",
                          "2"], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    from rclpy.executors import SingleThreadedExecutor
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(node)
    t0 = time.monotonic()
    while p.poll() is None and time.monotonic() - t0 < 60:
        ex.spin_once(timeout_sec=0.01)
    for _ in range(50):
        ex.spin_once(timeout_sec=0.01)
    out = p.communicate()[0]
    node.destroy_node()
    assert p.returncode == 0, out
    assert len(got) == n and [m.pose.pose.position.x for _, m in got] == [float(k) for k in range(n)]
    assert len(clocks) >= n - 5
    span = got[-1][0] - got[0][0]
    assert 0.8 <= span <= 2.0   # 1.98 s of bag time at x2 = ~1 s


def test_a_target_out_of_range_or_not_finite_is_rejected_with_a_diagnostic(ros_context):
    from geometry_msgs.msg import PointStamped
    from parafoil_control.node import ControlNode
    from parafoil_guidance.node import GuidanceNode
    g, c = GuidanceNode(context=ros_context), ControlNode(context=ros_context)
    try:
        for x, y in ((float("nan"), 0.0), (1e9, 0.0), (0.0, -float("inf"))):
            m = PointStamped()
            m.point.x, m.point.y = x, y
            g._on_target(m)
            c._on_target(m)
            assert (g.guidance.s.target_x_m, g.guidance.s.target_y_m) == (0.0, 0.0)
            assert c.target == [0.0, 0.0]
            assert "target rejected" in g.guidance.last_error
        m = PointStamped()
        m.point.x, m.point.y = 120.0, -40.0
        g._on_target(m)
        c._on_target(m)
        assert (g.guidance.s.target_x_m, g.guidance.s.target_y_m) == (120.0, -40.0) and c.target == [120.0, -40.0]
    finally:
        g.close()
        g.destroy_node()
        c.destroy_node()


def test_the_node_set_rides_through_a_lossy_navigation_link(ros_context):
    """nav_drop_rate 0.2: a fifth of the odometry never arrives; the sim holds the last command for
    those samples and the guidance and controller fly on what they get, to touchdown."""
    from parafoil_bringup.compose import fly
    res = fly(ros_context, sim_params={"seed": 4, "initial_z_m": 250.0, "nav_drop_rate": 0.2}, timeout_wall_s=240.0)
    assert res is not None, "no touchdown with a lossy link"
    steps = res["t_s"] * 10.0
    assert 0.15 * steps < res["nav_dropped"] < 0.25 * steps
    assert res["held_steps"] == 0          # a lost sample never stalls the lockstep
    assert math.isfinite(res["miss_m"]) and res["miss_m"] < 60.0 and res["touchdown_vertical_mps"] < 4.0


def test_a_navigation_stamp_from_the_past_or_the_future_is_not_acted_on(ros_context):
    """A clock jump: the controller sends no command and the guidance makes no plan from such a
    sample; both say so (counter in the control diagnostics, last_error in the guidance's)."""
    from parafoil_common.core import NavState
    from parafoil_common.ros_interface import odometry_msg
    from parafoil_control.node import ControlNode
    from parafoil_guidance.node import GuidanceNode
    c = ControlNode(context=ros_context, parameter_overrides=[])
    g = GuidanceNode(context=ros_context)
    sent = []
    c.pub_cmd.publish = lambda m: sent.append(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9)
    c.sync = False
    try:
        now = c.get_clock().now().nanoseconds * 1e-9
        for t in (now - 2.0, now - 1.9, now - 30.0, now + 500.0, now - 1.8):
            m = odometry_msg(NavState(t, (0.0, 0.0, 300.0), (7.0, 0.0, -3.0), 0.0, 0.0))
            c._on_odom(m)
            g._on_odom(m)
        assert sent == pytest.approx([now - 2.0, now - 1.9, now - 1.8])
        assert c.stamps.rejected == 2 and g.stamps.rejected == 2
        assert "ahead of the clock" in g.guidance.last_error
    finally:
        g.close()
        g.destroy_node()
        c.destroy_node()


def test_a_restarted_guidance_plans_from_the_first_sample_it_gets(ros_context):
    """The guidance node killed at t = 60 s and started again, cold: it gets the latched wind
    profile and plans from the current state on the first navigation sample it processes (so
    within one replan period of its start in a real-time flight), and the flight lands."""
    import rclpy
    from parafoil_bringup.compose import fly
    from parafoil_guidance.node import GuidanceNode
    state = {"killed_at": None, "calls": []}

    def restart(nodes, ex):
        sim_t = nodes["sim"].sim.t
        if state["killed_at"] is None and sim_t >= 60.0:
            g = nodes.pop("guidance")
            ex.remove_node(g)
            g.close()
            g.destroy_node()
            state["killed_at"] = sim_t
        elif state["killed_at"] is not None and "new" not in state and sim_t >= state["killed_at"] + 1.0:
            g = GuidanceNode(context=ros_context, parameter_overrides=[rclpy.parameter.Parameter("use_sim_time",
                                                                                               value=True)])
            step = g.guidance.step

            def recorded(nav, wind):
                out = step(nav, wind)
                state["calls"].append((nav.t, nav.position_m.copy(), out))
                return out
            g.guidance.step = recorded
            nodes["guidance"] = state["new"] = g
            ex.add_node(g)
    res = fly(ros_context, sim_params={"seed": 2, "initial_z_m": 300.0}, on_step=restart,
              control_params={"sync_timeout_s": 0.2}, timeout_wall_s=240.0)
    assert res is not None and math.isfinite(res["miss_m"])
    t, pos, plan = state["calls"][0]
    assert t > state["killed_at"] and plan is not None              # the first sample gives a plan
    assert (plan.x[0], plan.y[0]) == pytest.approx((pos[0], pos[1]))  # from the current state


def test_keep_out_zones_from_the_parameter_and_the_topic(ros_context):
    """Zones come from the `keep_out` parameter (at start and in flight) and from the keep_out
    topic; bad zones are refused (parameter) or rejected with a diagnostic (topic), never used."""
    from parafoil_guidance.core.problem import KeepOutZone
    from parafoil_guidance.node import GuidanceNode
    from rclpy.parameter import Parameter
    from std_msgs.msg import Float64MultiArray
    g = GuidanceNode(context=ros_context, parameter_overrides=[Parameter("keep_out", value=[10.0, 20.0, 30.0])])
    try:
        assert g.guidance.keep_out == (KeepOutZone(10.0, 20.0, 30.0),)
        r = g.set_parameters([Parameter("keep_out", value=[1.0, 2.0])])
        assert not r[0].successful and "triples" in r[0].reason
        assert g.guidance.keep_out == (KeepOutZone(10.0, 20.0, 30.0),)
        assert g.set_parameters([Parameter("keep_out", value=[5.0, 5.0, 50.0, -5.0, 0.0, 1.0])])[0].successful
        assert len(g.guidance.keep_out) == 2
        g._on_keep_out(Float64MultiArray(data=[0.0, 0.0, float("nan")]))
        assert len(g.guidance.keep_out) == 2 and "keep-out zones rejected" in g.guidance.last_error
        g._on_keep_out(Float64MultiArray(data=[]))
        assert g.guidance.keep_out == ()
    finally:
        g.close()
        g.destroy_node()
    with pytest.raises(Exception, match="keep_out"):
        GuidanceNode(context=ros_context, parameter_overrides=[Parameter("keep_out", value=[0.0, 0.0, -3.0])])


def test_a_flight_through_ros_keeps_out_of_a_zone_and_the_bag_shows_it(ros_context, tmp_path):
    """A zone on the free flight's path (found by flying it first): the flight with the zone as a
    node parameter goes round it, and the bag holds the zone (active set and outline) and plans
    that keep out of it."""
    from nav_msgs.msg import Odometry, Path
    from parafoil_bringup.compose import fly
    from parafoil_bringup.core.bag import read_bag
    from parafoil_guidance.core.scp import KEEP_OUT_TOLERANCE_M
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import Float64MultiArray
    sim = {"seed": 4, "initial_z_m": 250.0}

    def track(bag):
        xy = [(m.pose.pose.position.x, m.pose.pose.position.y)
              for topic, _, _, data in read_bag(str(bag)) if topic == "/parafoil/odom"
              for m in [deserialize_message(data, Odometry)]]
        return np.array(xy)

    free = fly(ros_context, sim_params=sim, bag_dir=tmp_path / "free", timeout_wall_s=240.0)
    assert free is not None
    xy = track(tmp_path / "free")
    # a third of the way from the end of the identification manoeuvre (which flies no plan) to
    # touchdown; the stamp of the manoeuvre's end is in the latched vehicle message
    (ident,) = [deserialize_message(d, Float64MultiArray).data[-1] for t, _, _, d in read_bag(str(tmp_path / "free"))
                if t == "/parafoil/control/vehicle_identified"]
    stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
                       for topic, _, _, data in read_bag(str(tmp_path / "free")) if topic == "/parafoil/odom"
                       for m in [deserialize_message(data, Odometry)]])
    after = int(np.searchsorted(stamps, ident))
    centre = xy[after + (len(xy) - after) // 3]
    radius = 25.0
    zone = [float(centre[0]), float(centre[1]), radius]
    res = fly(ros_context, sim_params=sim, guidance_params={"keep_out": zone}, bag_dir=tmp_path / "zone",
              timeout_wall_s=240.0)
    assert res is not None and math.isfinite(res["miss_m"])
    msgs = read_bag(str(tmp_path / "zone"))
    active = [deserialize_message(d, Float64MultiArray) for t, _, _, d in msgs
              if t == "/parafoil/guidance/keep_out_active"]
    outline = [deserialize_message(d, Path) for t, _, _, d in msgs if t == "/parafoil/guidance/keep_out_outline"]
    plans = [deserialize_message(d, Path) for t, _, _, d in msgs if t == "/parafoil/guidance/path"]
    assert active and list(active[-1].data) == pytest.approx(zone)
    assert outline and all(abs(math.hypot(p.pose.position.x - zone[0], p.pose.position.y - zone[1]) - radius) < 1e-6
                           for p in outline[0].poses)
    assert plans
    # a plan made from more than a turn radius (~28 m at the Snowflake's planning bound; 30 m here)
    # outside the zone keeps every node out; one made at its edge, heading in, cannot (it reports
    # keep_out_violation with the least intrusion), and the flown path is the test below
    far = 0
    for p in plans:
        d = [math.hypot(q.pose.position.x - zone[0], q.pose.position.y - zone[1]) for q in p.poses]
        if d[0] - radius >= 30.0:
            far += 1
            assert min(d) >= radius - KEEP_OUT_TOLERANCE_M, "a plan node inside the zone"   # the planner's numerics
    assert far >= 3
    flown = track(tmp_path / "zone")
    print(f"free flight through the zone centre; with the zone: closest approach "
          f"{np.hypot(*(flown - centre).T).min():.1f} m (radius {radius} m), miss {res['miss_m']:.1f} m "
          f"(free {free['miss_m']:.1f} m)")
    assert np.hypot(*(flown - centre).T).min() >= radius


def test_land_with_the_guidance_killed_and_restarted_records_the_restart(restart_flight):
    """Multi-process: the guidance node is SIGKILLed at t = 60 s and started again; the flight
    lands, the restart is in the bag (the plan counter starts again), both logs are kept. (The
    x1 figure is in docs/history.md.)"""
    import json
    r, run_dir, _ = restart_flight
    assert "guidance killed at t=60" in r.stdout, r.stdout + r.stderr
    s = json.load(open(run_dir / "summary.json"))
    assert s["touchdown"] == "touchdown" and math.isfinite(s["miss_m"])
    assert len(s["guidance_restarts_at_s"]) == 1 and 60.0 <= s["guidance_restarts_at_s"][0] < s["flight_time_s"]
    assert s["exit_codes"]["guidance_killed"] == -9 and s["exit_codes"]["guidance"] == 0
    assert (run_dir / "guidance_killed.log").stat().st_size > 0 and (run_dir / "guidance.log").stat().st_size > 0
    # the vehicle is identified once (control) and each guidance process, the restarted one from
    # the latched message, logs the settings it derived from it in one line
    logs = {n: (run_dir / f"{n}.log").read_text() for n in ("control", "guidance_killed", "guidance")}
    assert logs["control"].count("control: vehicle identified") == 1
    for n in ("guidance_killed", "guidance"):
        lines = [x for x in logs[n].splitlines() if "guidance: vehicle identified" in x]
        assert len(lines) == 1 and "derived settings: max_turn_rate_rps" in lines[0], (n, lines)
