"""Control node: follows the newest guidance output at the navigation rate (a reference
trajectory, MultiDOFJointTrajectory, from the SCP guidance; a heading command, PoseStamped, from
the EM guidance) and publishes brake commands (sensor_msgs/JointState, stamped with the
navigation sample).

Fallbacks, all announced on /parafoil/control/diagnostics and in the log:
* no reference yet, or the guidance silent for ``guidance_timeout_s`` (sim time): keep flying the
  last plan while it is younger than ``stale_after_s`` and not finished, then HOMING (heading to
  the target, the wind-blind safe law every parafoil GNC carries);
* invalid navigation sample: hold the last finite command (never a NaN command).
In lockstep runs the command for a sample waits (at most ``sync_timeout_s`` wall) for the
guidance to acknowledge that sample, so it always uses the plan made from it.
"""
import math
import time
from dataclasses import dataclass

from parafoil_common.core import TIME_TOLERANCE_S, HeadingCommand, StampGate
from parafoil_common.core.settings import SettingsError, setting
from parafoil_common.core.wire import brake_state_as_received
from parafoil_common.ros_interface import (
    BRAKE_NAMES,
    TOPIC,
    declare_settings,
    diagnostic_array,
    diagnostic_values,
    heading_command_from_msg,
    latched_qos,
    odometry_state,
    plan_from_trajectory,
    reliable_qos,
    run_node,
    target_from_msg,
    to_sec,
    to_stamp,
    wind_profile_from_msg,
)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from .core import ControllerGains, TrackingController


@dataclass
class ControlNodeSettings:
    """The control node's target and fallbacks (the control law: core.ControllerGains)."""

    target_x_m: float = setting(0.0, "target east for homing (m, map)", -1e5, 1e5, in_flight=True)
    target_y_m: float = setting(0.0, "target north for homing (m, map)", -1e5, 1e5, in_flight=True)
    guidance_timeout_s: float = setting(3.0, "guidance silent this long = lost (sim s)", 0.1, 600.0)
    stale_after_s: float = setting(20.0, "fly a lost guidance's last output this long, then home (sim s)",
                                   0.0, 3600.0)
    sync_with_guidance: bool = setting(True, "wait for the guidance's acknowledgement of each sample (lockstep)")
    sync_timeout_s: float = setting(0.5, "max wall wait for that acknowledgement (s)", 0.0, 10.0)


class ControlNode(Node):
    def __init__(self, context=None, parameter_overrides=None):
        super().__init__("parafoil_control", context=context, parameter_overrides=parameter_overrides or [])
        self.ctrl = TrackingController(declare_settings(self, ControllerGains))   # gains: live, settable in flight
        self.settings = declare_settings(self, ControlNodeSettings, on_change=self._on_target_param)
        st = self.settings
        self.target = [st.target_x_m, st.target_y_m]
        self.guidance_timeout_s, self.stale_after_s = st.guidance_timeout_s, st.stale_after_s
        self.sync, self.sync_timeout_s = st.sync_with_guidance, st.sync_timeout_s
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PointStamped, PoseStamped
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import JointState
        from trajectory_msgs.msg import MultiDOFJointTrajectory
        self._JointState = JointState
        self.pub_cmd = self.create_publisher(JointState, TOPIC["brake_cmd"], reliable_qos())
        self.pub_diag = self.create_publisher(DiagnosticArray, TOPIC["control_diag"], reliable_qos())
        self.create_subscription(Odometry, TOPIC["odom"], self._on_odom, reliable_qos())
        self.create_subscription(MultiDOFJointTrajectory, TOPIC["trajectory"], self._on_traj, latched_qos())
        self.create_subscription(PoseStamped, TOPIC["heading_cmd"], self._on_heading, reliable_qos())
        self.create_subscription(DiagnosticArray, TOPIC["guidance_diag"], self._on_guidance, reliable_qos())
        self.create_subscription(PointStamped, TOPIC["target"], self._on_target, reliable_qos())
        self.create_subscription(JointState, TOPIC["brake_state"], self._on_brake_state, reliable_qos())
        from std_msgs.msg import Float64MultiArray
        self._Float64MultiArray = Float64MultiArray
        self.pub_authority = self.create_publisher(Float64MultiArray, TOPIC["turn_authority"], latched_qos())
        self.pub_vehicle = self.create_publisher(Float64MultiArray, TOPIC["vehicle_identified"], latched_qos())
        self.create_subscription(Float64MultiArray, TOPIC["wind_profile"], self._on_wind, latched_qos())
        self.wind = None                    # the known wind profile: the identification's airspeed
        self.brakes = None                  # actuator positions (left, right), when the sim/winches report them
        self.output = None                  # newest guidance output: ReferenceTrajectory | HeadingCommand
        self.output_t = None                # the time it was made for
        self.guidance_stamp = -math.inf     # newest sample the guidance acknowledged
        self.heading_expected = -math.inf   # newest sample acknowledged with a heading command sent
        self.heading_stamp = -math.inf      # newest heading command received
        self.guidance_seen_t = None         # sim time of that acknowledgement
        self.guidance_responsive = True
        self.pending = None                 # odometry sample waiting for the guidance
        self.pending_wall = 0.0
        self.mode = "init"
        self.last_diag_t = -math.inf
        self.steps = 0
        self.stamps = StampGate()          # no command from a sample out of time order
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(min(0.05, self.sync_timeout_s / 5.0), self._sync_watchdog, clock=self._steady)

    def _on_wind(self, msg):
        try:
            self.wind = wind_profile_from_msg(msg)
        except ValueError as e:
            self.get_logger().error(f"control: wind profile ignored: {e}")

    def _on_brake_state(self, msg):
        pos = dict(zip(msg.name, msg.position))
        if all(n in pos for n in BRAKE_NAMES):
            self.brakes = brake_state_as_received((pos[BRAKE_NAMES[0]], pos[BRAKE_NAMES[1]]))

    def _on_target_param(self, name):
        self.target = [self.settings.target_x_m, self.settings.target_y_m]

    def _on_target(self, msg):
        try:
            self.target = list(target_from_msg(msg, ControlNodeSettings))
        except SettingsError as e:
            self.get_logger().error(f"control: target ignored: {e}")

    def _on_traj(self, msg):
        plan = plan_from_trajectory(msg)
        if plan is None:
            self.get_logger().warning("control: unusable trajectory ignored (empty, non-finite or unordered)")
            return
        self.output, self.output_t = plan, plan.t[0]

    def _on_heading(self, msg):
        cmd = heading_command_from_msg(msg)
        if cmd is None:
            self.get_logger().warning("control: non-finite heading command ignored", throttle_duration_sec=5.0)
            return
        self.output, self.output_t = cmd, cmd.t
        self.heading_stamp = max(self.heading_stamp, cmd.t)
        self._control_pending()

    def _acknowledged(self, t):
        """The guidance has answered the sample at t (and its heading command, if it sent one, is in)."""
        tol = TIME_TOLERANCE_S
        return self.guidance_stamp >= t - tol and (self.heading_expected < t - tol or self.heading_stamp >= t - tol)

    def _control_pending(self):
        if self.pending is not None and self._acknowledged(self.pending.t):
            self._control(self.pending)

    def _on_guidance(self, msg):
        t = to_sec(msg.header.stamp)
        self.guidance_stamp = max(self.guidance_stamp, t)
        self.guidance_seen_t = t
        if not self.guidance_responsive:
            self.get_logger().info("control: guidance is back")
        self.guidance_responsive = True
        if diagnostic_values(msg).get("output") == "heading_cmd":
            self.heading_expected = max(self.heading_expected, t)
        self._control_pending()

    def _on_odom(self, msg):
        sample = odometry_state(msg)
        if not self.stamps.accept(sample.t, self.get_clock().now().nanoseconds * 1e-9):
            self.get_logger().warning(f"control: navigation sample rejected: {self.stamps.reason}",
                                      throttle_duration_sec=5.0)
            return
        if self.sync and self.guidance_responsive and not self._acknowledged(sample.t):
            self.pending, self.pending_wall = sample, time.monotonic()
            return
        self._control(sample)

    def _sync_watchdog(self):
        if self.pending is not None and time.monotonic() - self.pending_wall > self.sync_timeout_s:
            self.guidance_responsive = False
            self.get_logger().warning(f"control: guidance did not answer within {self.sync_timeout_s} s wall; "
                                      "not waiting for it until it speaks again")
            self._control(self.pending)

    def _guidance_lost(self, t):
        return self.guidance_seen_t is None or t - self.guidance_seen_t > self.guidance_timeout_s

    def _control(self, sample):
        self.pending = None
        t = sample.t
        self.steps += 1
        lost = self._guidance_lost(t)
        out = self.output
        # a lost guidance's last output is flown while it is young (and, for a plan, not finished)
        out_ok = out is not None and (not lost or (t - self.output_t <= self.stale_after_s and (
            isinstance(out, HeadingCommand) or t <= out.t[-1])))
        mode = ("track" if not lost else "track_last_plan") if out_ok else "homing"
        cmd = self.ctrl.follow(sample, out if out_ok else None, self.target, brakes=self.brakes, wind=self.wind)
        if self.ctrl.identified_new:
            v = self.ctrl.scales
            self.pub_vehicle.publish(self._Float64MultiArray(data=v.as_list()))
            self.get_logger().info(f"control: vehicle identified at t = {sample.t:.1f} s ({v.describe()}); derived "
                                   f"gains: {self.ctrl.d.describe()}")
        if self.ctrl.jam_new is not None:
            lo, hi = self.ctrl.turn_authority()
            side = ("left", "right")[self.ctrl.jam_new]
            at = self.ctrl.jam.jammed[self.ctrl.jam_new]
            self.get_logger().error(f"control: {side} brake jammed at {at:.2f} (t={t:.1f} s): steering with the "
                                    f"other; turn authority [{lo:.3f}, {hi:.3f}] rad/s")
            self.pub_authority.publish(self._Float64MultiArray(data=[float(lo), float(hi)]))
        if cmd.mode in ("invalid_input",):
            mode = "hold_invalid_nav"
        elif cmd.mode == "identification":
            mode = cmd.mode
        left, right = cmd.left, cmd.right
        if not (math.isfinite(left) and math.isfinite(right)):  # pragma: no cover - core guarantees finite
            left, right = 0.0, 0.0
        m = self._JointState()
        m.header.stamp = to_stamp(t)
        m.name = list(BRAKE_NAMES)
        m.position = [float(left), float(right)]
        self.pub_cmd.publish(m)
        if mode != self.mode:
            text = f"control: mode {self.mode} -> {mode} at t={t:.1f} s" + (
                " (guidance lost: flying its last plan)" if mode == "track_last_plan" else
                " (no usable reference: homing to the target)" if mode == "homing" else "")
            if mode == "track":
                self.get_logger().info(text)
            else:
                self.get_logger().warning(text)
            self.mode = mode
        nav = self.ctrl.nav_filter
        if nav.mode != getattr(self, "_nav_mode", "init") and nav.mode in ("dead_reckoning", "gnss"):
            (self.get_logger().warning if nav.mode == "dead_reckoning" else self.get_logger().info)(
                f"control: navigation {nav.mode.replace('_', ' ')} at t={t:.1f} s")
        self._nav_mode = nav.mode
        if t - self.last_diag_t >= 1.0 or mode != "track" or nav.mode != "gnss":
            self.last_diag_t = t
            self.pub_diag.publish(diagnostic_array(
                t, "parafoil/control", 0 if mode == "track" and nav.mode == "gnss" else 1, mode,
                {"left": left, "right": right, "turn_rate_cmd_rps": cmd.turn_rate_cmd_rps,
                 "turn_gain_identified": self.ctrl.map.k if self.ctrl.map else math.nan,
                 "turn_bias_identified_rps": self.ctrl.map.b if self.ctrl.map else math.nan,
                 "cmd_mode": cmd.mode, "rejected_stamps": self.stamps.rejected, "nav_mode": nav.mode,
                 "nav_outliers": nav.outliers, "nav_dead_reckoned": nav.dead_reckoned,
                 "brake_jam": ",".join(f"{n}@{p:.3f}" for n, p in zip(("left", "right"), self.ctrl.jam.jammed)
                                       if p is not None) or "none"}))


def main(args=None):
    return run_node(ControlNode, args, "control_node")


if __name__ == "__main__":
    import sys
    sys.exit(main())
