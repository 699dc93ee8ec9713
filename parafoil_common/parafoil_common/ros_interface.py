"""The node set's ROS interface, in one place: topic names, message <-> core conversions, and
declared, validated parameters, the nodes' main loop. Used by every node (the cores stay
ROS-free).

Frames (REP-103/105): world frame ``map`` = ENU with the target at the origin (x east, y north,
z up = altitude above the landing site); body frame ``base_link`` = FLU. Heading = yaw, CCW from
east. Units SI. Brake commands are normalised deflections in [0, 1].

Topics
  /clock                         rosgraph_msgs/Clock          sim time (sim node)
  /parafoil/odom                 nav_msgs/Odometry            navigation solution (map -> base_link)
  /parafoil/wind_profile         std_msgs/Float64MultiArray   wind the guidance may know: rows
                                                              [altitude_m, east_mps, north_mps] (latched)
  /parafoil/wind_truth           geometry_msgs/Vector3Stamped true local wind incl. gusts (analysis only)
  /parafoil/touchdown            diagnostic_msgs/DiagnosticArray  landing result (latched)
  /parafoil/brake_cmd            sensor_msgs/JointState       [left_brake, right_brake] positions 0..1,
                                                              stamp = the odometry it answers
  /parafoil/guidance/path        nav_msgs/Path                newest plan, for display
  /parafoil/guidance/trajectory  trajectory_msgs/MultiDOFJointTrajectory  newest plan, timed reference
                                 (translation, yaw, angular.z = turn-rate feedforward)
  /parafoil/guidance/heading_cmd geometry_msgs/PoseStamped    heading to hold (EM guidance): orientation =
                                 the heading, position = where it was made, stamp = the odometry it answers
  /parafoil/guidance/diagnostics diagnostic_msgs/DiagnosticArray  per navigation sample processed
  /parafoil/target               geometry_msgs/PointStamped   new target (x, y in map; z ignored)
  /parafoil/control/diagnostics  diagnostic_msgs/DiagnosticArray  controller mode (track / homing ...)
  /parafoil/control/vehicle_identified std_msgs/Float64MultiArray  the identified vehicle (latched):
                                 [turn_gain_rps, turn_bias_rps, turn_time_constant_s, speed_mps, sink_rate_mps,
                                 identified_at_s]
  /parafoil/control/turn_authority std_msgs/Float64MultiArray  [min, max] turn rate left after a jam (latched)
"""
import math

import numpy as np

from .core import HeadingCommand, NavState, ReferenceTrajectory, WindProfile, diagnostics, wire
from .core.settings import NONE_AS_NAN, SettingsError, check_value, described_fields
from .core.timebase import ns_to_s, to_ns

TOPIC = {
    "clock": "/clock",
    "odom": "/parafoil/odom",
    "wind_profile": "/parafoil/wind_profile",
    "wind_truth": "/parafoil/wind_truth",
    "touchdown": "/parafoil/touchdown",
    "brake_cmd": "/parafoil/brake_cmd",
    "brake_state": "/parafoil/brake_state",                    # actuator positions (sim -> control)
    "turn_authority": "/parafoil/control/turn_authority",      # [min, max] turn rate left after a jam
    "vehicle_identified": "/parafoil/control/vehicle_identified",  # latched VehicleScales.as_list()
    "path": "/parafoil/guidance/path",
    "trajectory": "/parafoil/guidance/trajectory",
    "heading_cmd": "/parafoil/guidance/heading_cmd",
    "guidance_diag": "/parafoil/guidance/diagnostics",
    "target": "/parafoil/target",
    "keep_out": "/parafoil/guidance/keep_out",                 # in: zones, std_msgs/Float64MultiArray [x, y, r]*
    "keep_out_active": "/parafoil/guidance/keep_out_active",   # out (latched): the zones the plans keep out of
    "keep_out_outline": "/parafoil/guidance/keep_out_outline", # out (latched): a closed nav_msgs/Path per zone
    "control_diag": "/parafoil/control/diagnostics",
    "scene": "/parafoil/scene",                                # out: visualization_msgs/MarkerArray (live view)
}
WORLD_FRAME = "map"
BODY_FRAME = "base_link"
BRAKE_NAMES = ["left_brake", "right_brake"]


def message_class(type_name):
    """The Python class of 'pkg/msg/Type' (the generated message module)."""
    import importlib
    pkg, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def discoverable_topics(node, known):
    """(topic, type name) of the graph's topics not in `known`, /rosout and /parameter_events left
    out: what a node that records or forwards every topic subscribes to next."""
    for topic, types in node.get_topic_names_and_types():
        if topic in known or not types or topic.startswith("/rosout") or topic == "/parameter_events":
            continue
        yield topic, types[0]


def matching_qos(node, topic, depth):
    """(the publishers' QoS profiles, a subscription QoS that receives from all of them: latched if
    any publisher is, reliable only if all are), or None while the topic has no publisher."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    qos = [i.qos_profile for i in node.get_publishers_info_by_topic(topic)]
    if not qos:
        return None
    latched = any(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in qos)
    reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in qos)
    return qos, QoSProfile(depth=depth,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
                           reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT)


def latched_qos():
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)


def reliable_qos(depth=50):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)


# ---------------------------------------------------------------------------- time / geometry
def to_sec(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


def _msg_ns(t):
    """builtin_interfaces Time or Duration -> integer ns (exact)."""
    return t.sec * 1_000_000_000 + t.nanosec


def _split_ns(ns):
    """Integer ns -> (sec, nanosec) fields of a Time or Duration."""
    return dict(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def to_stamp(t_s):
    from builtin_interfaces.msg import Time
    ns = to_ns(t_s)
    return Time(**_split_ns(ns))


def _quaternion_msg(xyzw):
    from geometry_msgs.msg import Quaternion
    x, y, z, w = xyzw
    return Quaternion(x=x, y=y, z=z, w=w)


def yaw_quaternion(yaw):
    return _quaternion_msg(wire.yaw_to_quaternion(yaw))


def quaternion_yaw(q):
    return wire.quaternion_to_yaw(q.x, q.y, q.z, q.w)


# ---------------------------------------------------------------------------- odometry
def odometry_msg(nav: NavState):
    """nav_msgs/Odometry of a NavState: pose in map (ENU), twist in base_link (REP-105: child frame)."""
    from nav_msgs.msg import Odometry
    t, position, q, linear, yaw_rate = wire.odometry_fields(nav)
    m = Odometry()
    m.header.stamp = to_stamp(t)
    m.header.frame_id = WORLD_FRAME
    m.child_frame_id = BODY_FRAME
    m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z = position
    m.pose.pose.orientation = _quaternion_msg(q)
    m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z = linear
    m.twist.twist.angular.z = yaw_rate
    return m


def odometry_state(m) -> NavState:
    """NavState (ENU position and velocity, heading, yaw rate) from nav_msgs/Odometry."""
    p, q, lin = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear
    return wire.nav_from_odometry_fields(to_sec(m.header.stamp), (p.x, p.y, p.z), (q.x, q.y, q.z, q.w),
                                         (lin.x, lin.y, lin.z), m.twist.twist.angular.z)


# ---------------------------------------------------------------------------- wind profile
def wind_profile_msg(profile):
    from std_msgs.msg import Float64MultiArray, MultiArrayDimension
    m = Float64MultiArray()
    n = len(profile.altitude_m)
    m.layout.dim = [MultiArrayDimension(label="altitude", size=n, stride=3 * n),
                    MultiArrayDimension(label="altitude_m,east_mps,north_mps", size=3, stride=3)]
    m.data = np.stack([profile.altitude_m, profile.east_mps, profile.north_mps], axis=1).ravel().tolist()
    return m


def wind_profile_from_msg(m):
    a = np.asarray(m.data, dtype=float)
    if a.size == 0 or a.size % 3:
        raise ValueError(f"wind profile: expected rows of 3 values, got {a.size} values")
    a = a.reshape(-1, 3)
    return WindProfile(a[:, 0], a[:, 1], a[:, 2])


# ---------------------------------------------------------------------------- plans
def circle_path_msg(x_m, y_m, radius_m, z_m=0.0, points=48, stamp_s=0.0):
    """A closed nav_msgs/Path around a circle (a keep-out zone's outline, for RViz and bags)."""
    import math

    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path
    path = Path()
    path.header.stamp, path.header.frame_id = to_stamp(stamp_s), WORLD_FRAME
    for k in range(points + 1):
        a = 2.0 * math.pi * k / points
        ps = PoseStamped()
        ps.header = path.header
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (x_m + radius_m * math.cos(a),
                                                                      y_m + radius_m * math.sin(a), z_m)
        ps.pose.orientation = yaw_quaternion(a + 0.5 * math.pi)
        path.poses.append(ps)
    return path


def plan_msgs(plan, stamp_s=None):
    """(nav_msgs/Path, trajectory_msgs/MultiDOFJointTrajectory) of a ReferenceTrajectory."""
    from builtin_interfaces.msg import Duration
    from geometry_msgs.msg import PoseStamped, Transform, Twist
    from nav_msgs.msg import Path
    from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
    t0 = float(plan.t[0])
    stamp = to_stamp(t0 if stamp_s is None else stamp_s)
    path = Path()
    path.header.stamp, path.header.frame_id = stamp, WORLD_FRAME
    traj = MultiDOFJointTrajectory()
    traj.header.stamp, traj.header.frame_id = to_stamp(t0), WORLD_FRAME
    traj.joint_names = [BODY_FRAME]
    for k in range(len(plan.t)):
        q = yaw_quaternion(float(plan.heading[k]))
        ps = PoseStamped()
        ps.header.stamp, ps.header.frame_id = to_stamp(float(plan.t[k])), WORLD_FRAME
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (float(plan.x[k]), float(plan.y[k]),
                                                                      float(plan.z[k]))
        ps.pose.orientation = q
        path.poses.append(ps)
        pt = MultiDOFJointTrajectoryPoint()
        tr = Transform()
        tr.translation.x, tr.translation.y, tr.translation.z = ps.pose.position.x, ps.pose.position.y, \
            ps.pose.position.z
        tr.rotation = q
        tw = Twist()
        tw.angular.z = float(plan.turn_rate[min(k, len(plan.turn_rate) - 1)])
        tw.linear.x = float(plan.airspeed[k]) if len(plan.airspeed) > k else 0.0
        pt.transforms, pt.velocities = [tr], [tw]
        # integer ns offsets from the header stamp: the receiver adds them in ns (exact round trip)
        ns = to_ns(plan.t[k]) - to_ns(t0)
        pt.time_from_start = Duration(**_split_ns(ns))
        traj.points.append(pt)
    return path, traj


def plan_from_trajectory(m):
    """A ReferenceTrajectory from trajectory_msgs/MultiDOFJointTrajectory; None if unusable."""
    if not m.points:
        return None
    ns0 = _msg_ns(m.header.stamp)
    t = np.array([ns_to_s(ns0 + _msg_ns(p.time_from_start)) for p in m.points])
    tr = [p.transforms[0] if p.transforms else None for p in m.points]
    if any(x is None for x in tr) or len(t) < 2 or np.any(np.diff(t) <= 0):
        return None
    x = np.array([a.translation.x for a in tr])
    y = np.array([a.translation.y for a in tr])
    z = np.array([a.translation.z for a in tr])
    heading = np.unwrap([quaternion_yaw(a.rotation) for a in tr])   # = wire.headings_as_received
    rate = np.array([p.velocities[0].angular.z if p.velocities else 0.0 for p in m.points])
    air = np.array([p.velocities[0].linear.x if p.velocities else 0.0 for p in m.points])
    arrays = (t, x, y, z, heading, rate)
    if not all(np.all(np.isfinite(a)) for a in arrays):
        return None
    return ReferenceTrajectory(t=t, x=x, y=y, z=z, heading=heading, turn_rate=rate[:-1], airspeed=air)


def heading_command_msg(cmd: HeadingCommand, position):
    """geometry_msgs/PoseStamped of a HeadingCommand (orientation = heading, at the given position)."""
    from geometry_msgs.msg import PoseStamped
    m = PoseStamped()
    m.header.stamp, m.header.frame_id = to_stamp(cmd.t), WORLD_FRAME
    m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in position)
    m.pose.orientation = yaw_quaternion(float(cmd.heading_rad))
    return m


def heading_command_from_msg(m):
    """HeadingCommand from geometry_msgs/PoseStamped; None if the heading is not finite."""
    heading = quaternion_yaw(m.pose.orientation)
    if not math.isfinite(heading):
        return None
    return HeadingCommand(t=to_sec(m.header.stamp), heading_rad=heading)


# ---------------------------------------------------------------------------- diagnostics
def diagnostic_array(t_s, name, level, message, values: dict, hardware_id="parafoil"):
    """DiagnosticArray with one status; values follow the core.diagnostics schema of `name`."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    a = DiagnosticArray()
    a.header.stamp = to_stamp(t_s)
    st = DiagnosticStatus(level=bytes([level]), name=name, message=message, hardware_id=hardware_id)
    st.values = [KeyValue(key=k, value=v) for k, v in diagnostics.encode(name, values)]
    a.status = [st]
    return a


def diagnostic_values(a):
    """Typed values of the first status (core.diagnostics schema)."""
    if not a.status:
        return {}
    st = a.status[0]
    return diagnostics.decode(st.name, [(kv.key, kv.value) for kv in st.values])


# ---------------------------------------------------------------------------- parameters
class ParameterError(ValueError):
    """A parameter value was rejected at start."""


def declare_settings(node, cls, names=None, prefix="", only=None, on_change=None):
    """Declare one ROS parameter per described field of a settings dataclass (core.settings) and
    return the settings object built from the declared (possibly overridden) values.

    names: field -> parameter name (default: prefix + field name); only: the fields to declare.
    Fields marked in_flight take effect on ``ros2 param set``: an on-set callback checks the value
    with the same rule as at start and writes it into the returned (live) object, then calls
    on_change(field_name). All other parameters are declared read-only, so a set is refused
    instead of reported as done and ignored."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    values, declared = {}, {}
    defaults = cls()
    for f in described_fields(cls):
        if only is not None and f.name not in only:
            continue
        pname = (names or {}).get(f.name, prefix + f.name)
        meta = f.metadata
        default = getattr(defaults, f.name)
        if default is None and meta.get(NONE_AS_NAN):
            default = float("nan")
        desc = ParameterDescriptor(description=meta["description"], read_only=not meta["in_flight"])
        low, high = meta.get("low"), meta.get("high")
        if low is not None and not meta.get("allow_nan") and not isinstance(default, bool):
            if isinstance(default, int):
                desc.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=0)]
            elif isinstance(default, float):
                desc.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high),
                                                                step=0.0)]
        if meta.get("choices"):
            desc.additional_constraints = f"one of {list(meta['choices'])}"
        try:
            value = node.declare_parameter(pname, default, desc).value
        except Exception as e:  # rclpy raises InvalidParameterValueException / InvalidParameterTypeException
            raise ParameterError(f"parameter '{pname}': {e}") from e
        try:
            values[f.name] = check_value(f, value, pname)
        except SettingsError as e:
            raise ParameterError(str(e)) from e
        declared[pname] = f
    obj = cls(**values)
    live = getattr(node, "_parafoil_settings", None)
    if live is None:
        live = node._parafoil_settings = {}
        node.add_on_set_parameters_callback(lambda params: _apply_settings(node, params))
    for pname, f in declared.items():
        live[pname] = (obj, f, on_change)
    return obj


def target_from_msg(msg, settings_cls):
    """(x, y) of a geometry_msgs/PointStamped target, checked against the target_x_m / target_y_m
    fields of settings_cls (the same range as the parameters); SettingsError says why not."""
    fields = {f.name: f for f in described_fields(settings_cls)}
    return (check_value(fields["target_x_m"], msg.point.x, "target.x"),
            check_value(fields["target_y_m"], msg.point.y, "target.y"))


def _apply_settings(node, params):
    from rcl_interfaces.msg import SetParametersResult
    updates = []
    for p in params:
        entry = node._parafoil_settings.get(p.name)
        if entry is None:
            continue
        obj, f, hook = entry
        try:
            updates.append((obj, f, hook, check_value(f, p.value, p.name)))
        except SettingsError as e:
            return SetParametersResult(successful=False, reason=str(e))
    for obj, f, hook, value in updates:
        setattr(obj, f.name, value)
        node.get_logger().info(f"parameter {f.name} set to {value!r} in flight")
        if hook is not None:
            hook(f.name)
    return SetParametersResult(successful=True)


def _ignore_stop_signals():
    import signal
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)


def run_node(factory, args=None, name="node"):
    """main() body shared by the nodes: init, spin, clean shutdown on SIGINT/SIGTERM; a rejected
    parameter prints one clear line and exits 2."""
    import sys

    import rclpy
    from rclpy.executors import ExternalShutdownException
    rclpy.init(args=args)
    node = None
    try:
        node = factory()
        rclpy.spin(node)
    except ParameterError as e:
        print(f"[{name}] invalid parameter: {e}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as e:
        # rclpy's signal handler shuts the context down; a spin already past its shutdown check
        # then fails to build its wait set on the invalid context (RCLError): that is the same stop
        if type(e).__name__ != "RCLError" or rclpy.ok():
            raise
    finally:
        # a second SIGINT/SIGTERM (a launcher signalling the process group while `ros2 run` also
        # forwards it) must not interrupt the shutdown: it truncated a bag mid-chunk, and landing
        # between the first signal and this line it raised a KeyboardInterrupt traceback
        _ignore_stop_signals()
        if node is not None:
            close = getattr(node, "close", None)
            if close:
                close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return getattr(node, "exit_code", 0)
