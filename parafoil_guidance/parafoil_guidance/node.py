"""Guidance nodes. ``guidance_node`` replans with the SCP (core.Replanner: period/deviation
triggers, warm start) and publishes the reference (nav_msgs/Path +
trajectory_msgs/MultiDOFJointTrajectory); ``em_node`` runs the energy-management baseline
(core.EnergyManagementGuidance) and publishes heading commands (geometry_msgs/PoseStamped). Both
publish diagnostics and are the same node class around the one guidance interface.

The guidance runs in a worker thread, off the executor, so subscriptions and parameter services
stay responsive while it solves; only the newest navigation sample is kept.
Every processed sample is acknowledged by a diagnostics message with the sample's stamp (the
controller uses it to act on the newest plan in lockstep runs).
"""
import collections
import math
import threading
import time
import uuid
from dataclasses import dataclass

from parafoil_common.core import HeadingCommand, StampGate
from parafoil_common.core.settings import SettingsError, setting
from parafoil_common.core.vehicle_scales import VehicleScales
from parafoil_common.ros_interface import (
    TOPIC,
    ParameterError,
    circle_path_msg,
    declare_settings,
    diagnostic_array,
    heading_command_msg,
    latched_qos,
    odometry_state,
    plan_msgs,
    reliable_qos,
    run_node,
    target_from_msg,
    wind_profile_from_msg,
)
from rclpy.node import Node

from .core import EmSettings, EnergyManagementGuidance, ProblemError, Replanner, ReplanSettings, ScpSettings
from .core.problem import MAX_KEEP_OUT_ZONES, keep_out_from_triples, keep_out_to_triples


@dataclass
class GuidanceNodeSettings:
    wind_wait_s: float = setting(1.0, "wall time to wait for the wind profile on a sample (s)", 0.0, 60.0)


class GuidanceNode(Node):
    KIND = "scp"

    def __init__(self, context=None, parameter_overrides=None, kind=None):
        super().__init__("parafoil_guidance", context=context, parameter_overrides=parameter_overrides or [])
        self.kind = kind or self.KIND
        # in-flight parameters (target, weights) write into the live settings object; a new target
        # makes the SCP replan at the next sample
        if self.kind == "em":
            settings = declare_settings(self, EmSettings, on_change=self._on_target_param)
            self.guidance = EnergyManagementGuidance(settings)
            describe = (f"energy management (EM baseline), loiter radius {settings.loiter_radius_radii} min turn "
                        f"radii")
        else:
            settings = declare_settings(self, ReplanSettings, on_change=self._on_target_param)
            scp = declare_settings(self, ScpSettings, prefix="scp_")
            self.guidance = Replanner(settings, scp)
            describe = (f"SCP N={settings.nodes}, replan every {settings.replan_period_turns} / k or "
                        f"{settings.replan_deviation_radii} min turn radii off")
        self.wind_wait_s = declare_settings(self, GuidanceNodeSettings).wind_wait_s
        # one id per process, in every diagnostic: a restart shows in a bag even when the recorder
        # discovers the new process late (its plan counter may then already be past the old one's)
        self.instance = uuid.uuid4().hex[:12]
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PointStamped, PoseStamped
        from nav_msgs.msg import Odometry, Path
        from std_msgs.msg import Float64MultiArray
        from trajectory_msgs.msg import MultiDOFJointTrajectory
        self.pub_path = self.create_publisher(Path, TOPIC["path"], latched_qos())
        self.pub_traj = self.create_publisher(MultiDOFJointTrajectory, TOPIC["trajectory"], latched_qos())
        self.pub_heading = self.create_publisher(PoseStamped, TOPIC["heading_cmd"], reliable_qos())
        self.pub_diag = self.create_publisher(DiagnosticArray, TOPIC["guidance_diag"], reliable_qos())
        self.create_subscription(Odometry, TOPIC["odom"], self._on_odom, reliable_qos())
        self.create_subscription(Float64MultiArray, TOPIC["wind_profile"], self._on_wind, latched_qos())
        self.create_subscription(PointStamped, TOPIC["target"], self._on_target, reliable_qos())
        self.create_subscription(Float64MultiArray, TOPIC["vehicle_identified"], self._on_vehicle, latched_qos())
        if self.kind == "scp":
            self._init_keep_out(Float64MultiArray, Path)
            self.create_subscription(Float64MultiArray, TOPIC["turn_authority"], self._on_turn_authority,
                                     latched_qos())
        self.wind = None
        self._vehicle_waited = False
        self.stamps = StampGate()          # no plan from a sample out of time order
        self._cv = threading.Condition()
        self._pending = collections.deque()   # samples not yet processed (see _work)
        self._backlog = True                    # start-up: every sample in order, none dropped
        self._stop = False
        self.plans = 0
        self._worker = threading.Thread(target=self._work, name="scp", daemon=True)
        self._worker.start()
        self.get_logger().info(f"guidance: {describe}, target ({settings.target_x_m}, {settings.target_y_m})")

    def _init_keep_out(self, Float64MultiArray, Path):
        """Keep-out zones from the `keep_out` parameter (settable in flight) and the keep_out topic
        (the newest set wins), both flat [x, y, radius_m]* ENU m; the active set is republished
        (latched) as the same array and as one closed nav_msgs/Path outline per zone."""
        from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
        from rclpy.parameter import Parameter
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        self._Float64MultiArray = Float64MultiArray
        self.pub_keep_out = self.create_publisher(Float64MultiArray, TOPIC["keep_out_active"], latched_qos())
        outline_qos = QoSProfile(depth=MAX_KEEP_OUT_ZONES, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                 reliability=ReliabilityPolicy.RELIABLE)
        self.pub_outline = self.create_publisher(Path, TOPIC["keep_out_outline"], outline_qos)
        value = self.declare_parameter("keep_out", Parameter.Type.DOUBLE_ARRAY, ParameterDescriptor(
            description="keep-out zones [x1, y1, r1, x2, ...] (ENU m, map); settable in flight")).value
        try:
            self._set_keep_out(keep_out_from_triples(value), "parameter")
        except ProblemError as e:
            raise ParameterError(f"parameter 'keep_out': {e}") from e

        def on_set(params):
            for p in params:
                if p.name == "keep_out":
                    try:
                        self._set_keep_out(keep_out_from_triples(p.value), "parameter")
                    except ProblemError as e:
                        return SetParametersResult(successful=False, reason=str(e))
            return SetParametersResult(successful=True)

        self.add_on_set_parameters_callback(on_set)
        self.create_subscription(Float64MultiArray, TOPIC["keep_out"], self._on_keep_out, latched_qos())

    def _on_vehicle(self, msg):
        """The vehicle the control identified: the guidance derives its settings and plans."""
        try:
            scales = VehicleScales.from_list(msg.data)
        except ValueError as e:
            self.get_logger().error(f"guidance: vehicle identification ignored: {e}")
            return
        self.guidance.set_vehicle(scales)
        self.get_logger().info(f"guidance: vehicle identified ({scales.describe()}); derived settings: "
                               f"{self.guidance.describe_derived()}")

    def _on_turn_authority(self, msg):
        data = list(msg.data)
        if len(data) != 2 or not all(map(math.isfinite, data)) or not data[0] < data[1]:
            self.get_logger().error(f"guidance: turn authority ignored: expected [min, max] rad/s, got {data}")
            return
        self.guidance.set_turn_authority(*data)
        lo, hi = self.guidance.turn_bounds
        self.get_logger().warning(f"guidance: turn authority [{data[0]:.3f}, {data[1]:.3f}] rad/s reported (a "
                                  f"brake jam): planning within [{lo:.3f}, {hi:.3f}] rad/s")

    def _on_keep_out(self, msg):
        try:
            self._set_keep_out(keep_out_from_triples(msg.data), "topic")
        except ProblemError as e:
            self.get_logger().error(f"guidance: keep-out zones ignored: {e}")
            self.guidance.last_error = f"keep-out zones rejected: {e}"

    def _set_keep_out(self, zones, source):
        self.guidance.set_keep_out(zones)
        self.pub_keep_out.publish(self._Float64MultiArray(data=keep_out_to_triples(zones)))
        stamp = self.get_clock().now().nanoseconds * 1e-9
        for z in zones:
            self.pub_outline.publish(circle_path_msg(z.x_m, z.y_m, z.radius_m, stamp_s=stamp))
        if zones or source == "topic":
            self.get_logger().info(f"guidance: {len(zones)} keep-out zone(s) from the {source}: " + ", ".join(
                f"({z.x_m:.0f}, {z.y_m:.0f}) r {z.radius_m:.0f} m" for z in zones))

    def _on_wind(self, msg):
        try:
            self.wind = wind_profile_from_msg(msg)
            self.get_logger().info(f"guidance: wind profile with {len(self.wind.altitude_m)} levels received")
        except ValueError as e:
            self.get_logger().error(f"guidance: wind profile rejected: {e}")

    def _on_target_param(self, name):
        if name.startswith("target_"):
            self.guidance.set_target(self.guidance.s.target_x_m, self.guidance.s.target_y_m)

    def _on_target(self, msg):
        try:
            x, y = target_from_msg(msg, type(self.guidance.s))
        except SettingsError as e:
            self.get_logger().error(f"guidance: target ignored: {e}")
            # reported with the next sample's diagnostics: a message stamped with the target's own
            # stamp would read as a lockstep acknowledgement
            self.guidance.last_error = f"target rejected: {e}"
            return
        self.guidance.set_target(x, y)   # the SCP replans at the next sample
        self.get_logger().info(f"guidance: new target ({x:.1f}, {y:.1f}) m")

    def _on_odom(self, msg):
        sample = odometry_state(msg)
        if not self.stamps.accept(sample.t, self.get_clock().now().nanoseconds * 1e-9):
            self.get_logger().warning(f"guidance: navigation sample rejected: {self.stamps.reason}",
                                      throttle_duration_sec=5.0)
            self.guidance.last_error = f"navigation sample rejected: {self.stamps.reason}"
            return
        with self._cv:
            self._pending.append(sample)
            self._cv.notify()

    def _work(self):
        while True:
            with self._cv:
                while not self._pending and not self._stop:
                    self._cv.wait(0.5)
                if self._stop:
                    return
                # in flight only the newest sample is planned from (a late guidance never works on
                # stale states); at start-up, while the first sample waits for the wind profile and
                # the vehicle, the samples that arrive are processed in order once it is done, so
                # the estimators see the whole flight whatever the start-up's wall time
                if self._backlog:
                    sample = self._pending.popleft()
                else:
                    sample = self._pending.pop()
                    self._pending.clear()
            try:
                self._process(sample)
            except Exception as e:  # never let a solver/numerics surprise kill the guidance thread
                self.get_logger().error(f"guidance: replan failed: {type(e).__name__}: {e}")
            with self._cv:
                if self._backlog and not self._pending:
                    self._backlog = False

    def _process(self, sample):
        t, pos = sample.t, sample.position_m
        t_wait = time.monotonic()
        while self.wind is None and time.monotonic() - t_wait < self.wind_wait_s:
            time.sleep(0.005)   # the latched profile is usually in flight while the first sample arrives
        if self.wind is None:
            self._diag(t, 1, "waiting for the wind profile", {})
            return
        if not self._vehicle_waited:
            # a guidance started mid-flight (after a crash) gets the identified vehicle latched,
            # maybe just after its first sample: wait for it once, as for the wind profile (on a
            # fresh flight the identification is still to come and this first wait runs out)
            self._vehicle_waited = True
            while self.guidance.scales is None and time.monotonic() - t_wait < self.wind_wait_s:
                time.sleep(0.005)
        w0 = time.perf_counter()
        out = self.guidance.step(sample, self.wind)
        heading_cmd = out if isinstance(out, HeadingCommand) else None
        plan = None if heading_cmd is not None else out
        if heading_cmd is not None:   # shown at the state it was made from (dead-reckoned in an outage)
            self.pub_heading.publish(heading_command_msg(heading_cmd, self.guidance.nav_filter.last.position_m))
        if plan is not None:
            self.plans += 1
            path, traj = plan_msgs(plan)
            self.pub_traj.publish(traj)
            self.pub_path.publish(path)
            msg = (f"plan {self.plans} at t={t:.1f} s z={pos[2]:.0f} m: {plan.iterations} it, "
                   f"{plan.solve_time_s * 1e3:.1f} ms, miss {plan.terminal_miss_m:.1f} m, {plan.status}, "
                   f"reach margin {self.guidance.reach_margin * 100:.1f} %"
                   + (", final approach released" if self.guidance.final_approach_released else "")
                   + (", beyond the planning turn bound" if self.guidance.authority_recovered else ""))
            if plan.status in ("converged", "max_iterations", "unreachable"):
                self.get_logger().info(msg, throttle_duration_sec=10.0)
            else:
                self.get_logger().warning(msg)
        p = self.guidance.output
        values = {"new_plan": plan is not None, "processing_ms": (time.perf_counter() - w0) * 1e3}
        if heading_cmd is not None:
            values.update(output="heading_cmd", phase=heading_cmd.phase, heading_cmd_rad=heading_cmd.heading_rad)
        if plan is not None:
            values.update(iterations=plan.iterations, solve_time_ms=plan.solve_time_s * 1e3,
                          iteration_times_ms=[x * 1e3 for x in plan.iteration_times_s],
                          cost=plan.cost, terminal_miss_m=plan.terminal_miss_m,
                          terminal_heading_error_rad=plan.terminal_heading_error_rad, converged=plan.converged,
                          status=plan.status, reachable_miss_lower_bound_m=plan.reachable_miss_lower_bound_m,
                          reach_margin=self.guidance.reach_margin,
                          final_approach_released=self.guidance.final_approach_released,
                          authority_recovered=self.guidance.authority_recovered,
                          starts=plan.starts, keep_out_zones=len(self.guidance.keep_out),
                          keep_out_intrusion_m=plan.keep_out_intrusion_m)
        nav = self.guidance.nav_filter
        values.update(nav_mode=nav.mode, nav_outliers=nav.outliers)
        if self.guidance.last_error:
            values["last_error"] = self.guidance.last_error
            self.guidance.last_error = ""
        level, text = (0, "tracking plan" if heading_cmd is None else "heading command") if p is not None else (
            1, "no output yet")
        self._diag(t, level, text, values)

    def _diag(self, t, level, text, values):
        values = {"instance": self.instance, "plans": self.plans, **values}
        self.pub_diag.publish(diagnostic_array(t, "parafoil/guidance", level, text, values))

    def close(self):
        with self._cv:
            self._stop = True
            self._cv.notify()
        self._worker.join(timeout=2.0)


class EmNode(GuidanceNode):
    KIND = "em"


def main(args=None):
    return run_node(GuidanceNode, args, "guidance_node")


def main_em(args=None):
    return run_node(EmNode, args, "em_node")


if __name__ == "__main__":
    import sys
    sys.exit(main())
