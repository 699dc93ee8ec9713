"""Truth-plant node: steps the 6-DOF plant, owns /clock, publishes navigation, the known wind
profile, the true local wind and the touchdown result; takes brake commands.

Stepping is event-driven (never blocks the executor, so it also runs in a single-process
composition): after publishing navigation for time t it waits for the brake command stamped t
(lockstep) and then advances one navigation period. ``rate_factor`` 0 = as fast as the other
nodes answer; R > 0 = R x real time. If no command arrives within ``lockstep_timeout_s`` of wall
time, the last command is held and the sim advances anyway (and says so): a dead controller
never freezes the simulation.
"""
import math
import time
from dataclasses import dataclass

from parafoil_common.core import TIME_TOLERANCE_S, landing_errors, landing_heading_rad
from parafoil_common.core.settings import setting
from parafoil_common.ros_interface import (
    BRAKE_NAMES,
    TOPIC,
    ParameterError,
    declare_settings,
    diagnostic_array,
    latched_qos,
    odometry_msg,
    reliable_qos,
    run_node,
    to_sec,
    to_stamp,
    wind_profile_msg,
)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from .core.scenario import PARAMETER_NAMES, FlightConditions, build_sim, known_wind, landing_state, truth_wind
from .core.simulator import random_streams
from .core.vehicle import VehicleError


@dataclass
class SimNodeSettings:
    """Stepping of the sim node (the flight itself: core.scenario.FlightConditions)."""

    nav_rate_hz: float = setting(10.0, "navigation / control rate (Hz)", 1.0, 100.0)
    rate_factor: float = setting(0.0, "x real time; 0 = as fast as the other nodes answer", 0.0, 1000.0)
    lockstep_timeout_s: float = setting(1.0, "wall time to wait for a brake command before holding the last (s)",
                                        0.01, 60.0)
    max_time_s: float = setting(1500.0, "end the run after this sim time (s)", 1.0, 1e5)
    exit_on_touchdown: bool = setting(False, "stop spinning after touchdown")
    start_when_subscribers: int = setting(0, "start the flight when this many nodes subscribe to the odometry "
                                             "and a brake publisher is matched", 0, 100)
    start_timeout_s: float = setting(10.0, "start anyway after this wall time (s)", 0.0, 600.0)
    start_settle_s: float = setting(0.5, "wall time between the subscribers matching and the first step (s): "
                                         "every endpoint of theirs finishes matching", 0.0, 10.0)
    nav_drop_rate: float = setting(0.0, "fraction of navigation messages lost on the link (the sample is not "
                                        "published; the sim holds the last command and steps on)", 0.0, 0.9)


class SimNode(Node):
    def __init__(self, context=None, parameter_overrides=None):
        super().__init__("parafoil_sim", context=context, parameter_overrides=parameter_overrides or [])
        self.scn = declare_settings(self, FlightConditions, names=PARAMETER_NAMES)
        st = declare_settings(self, SimNodeSettings)
        self.nav_rate_hz, self.rate_factor, self.lockstep_timeout_s = st.nav_rate_hz, st.rate_factor, \
            st.lockstep_timeout_s
        self.max_time_s, self.exit_on_touchdown = st.max_time_s, st.exit_on_touchdown
        self.start_subscribers, self.start_timeout_s = st.start_when_subscribers, st.start_timeout_s
        self.start_settle_s = st.start_settle_s
        self.t_matched = None
        self.nav_drop_rate = st.nav_drop_rate
        self.nav_dropped = 0
        self.truth = truth_wind(self.scn)
        self.known = known_wind(self.scn, self.truth)
        try:
            self.sim = build_sim(self.scn, self.truth)
        except VehicleError as e:
            raise ParameterError(f"parameter 'vehicle': {e}") from None
        self.sim.warm_up()
        self._link_rng = random_streams(self.scn.seed)["link"]
        self.psi_f = landing_heading_rad(self.known)   # what the report measures the heading error to
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import Vector3Stamped
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock as ClockMsg
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64MultiArray
        self._ClockMsg, self._Vec = ClockMsg, Vector3Stamped
        self.pub_clock = self.create_publisher(ClockMsg, TOPIC["clock"], 10)
        self.pub_odom = self.create_publisher(Odometry, TOPIC["odom"], reliable_qos())
        self.pub_brake_state = self.create_publisher(JointState, TOPIC["brake_state"], reliable_qos())
        self._JointState = JointState
        self.pub_wind = self.create_publisher(Float64MultiArray, TOPIC["wind_profile"], latched_qos())
        self.pub_wind_truth = self.create_publisher(Vector3Stamped, TOPIC["wind_truth"], reliable_qos())
        self.pub_td = self.create_publisher(DiagnosticArray, TOPIC["touchdown"], latched_qos())
        self.sub_brakes = self.create_subscription(JointState, TOPIC["brake_cmd"], self._on_brakes, reliable_qos())
        self.command = (0.0, 0.0)
        self.awaiting_stamp = None
        self.ready = False
        self.wall_published = None
        self.t_wall0 = None
        self.held_steps = 0
        self.done = False
        self.exit_code = 0
        self.pub_wind.publish(wind_profile_msg(self.known))
        self._publish_clock(0.0)
        self.get_logger().info(
            f"sim: {self.scn.vehicle} from ({self.scn.x_m:.0f}, {self.scn.y_m:.0f}, {self.scn.z_m:.0f}) m ENU, wind "
            f"{self.scn.wind_speed_mps} m/s at 10 m from {math.degrees(self.scn.wind_from_rad):.0f} deg, "
            f"{self.scn.turbulence} turbulence, seed {self.scn.seed}, rate factor {self.rate_factor or 'max'}")
        # wall-clock watchdog: kicks off the run, paces rate_factor > 0, enforces the lockstep timeout
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        # paced runs step on it (5 ms of jitter); lockstep runs only need it for the start and the
        # lockstep timeout, and each wake-up costs the executor a wait-set rebuild
        self.timer = self.create_timer(0.005 if self.rate_factor > 0.0 else 0.05, self._watchdog, clock=self._steady)
        self._started = False
        self.t_created = None

    # ------------------------------------------------------------------ stepping
    def _publish_clock(self, t):
        m = self._ClockMsg()
        m.clock = to_stamp(t)
        self.pub_clock.publish(m)

    def _publish_nav(self):
        nav = self.sim.nav()
        t = self.sim.t
        self._publish_clock(t)
        # the actuators' positions (winch encoders), before the sample they go with
        bs = self._JointState()
        bs.header.stamp = to_stamp(nav.t)
        bs.name = list(BRAKE_NAMES)
        bs.position = [float(b) for b in self.sim.brakes]
        self.pub_brake_state.publish(bs)
        # stamped with the measurement time (older than /clock by the navigation latency)
        self.pub_odom.publish(odometry_msg(nav))
        w = self.sim.truth()["wind_mps"]
        v = self._Vec()
        v.header.stamp, v.header.frame_id = to_stamp(t), "map"
        v.vector.x, v.vector.y, v.vector.z = float(w[0]), float(w[1]), float(w[2])
        self.pub_wind_truth.publish(v)
        self.awaiting_stamp = nav.t   # the controller stamps its command with the sample it acted on
        self.wall_published = time.monotonic()

    def _on_brakes(self, msg):
        try:
            pos = dict(zip(msg.name, msg.position))
            left, right = float(pos[BRAKE_NAMES[0]]), float(pos[BRAKE_NAMES[1]])
        except (KeyError, ValueError, TypeError):
            self.get_logger().warning("brake_cmd without left_brake/right_brake ignored", throttle_duration_sec=5.0)
            return
        if math.isfinite(left) and math.isfinite(right):
            self.command = (left, right)
        else:
            self.get_logger().warning("non-finite brake command ignored (holding last)", throttle_duration_sec=5.0)
        if self.awaiting_stamp is not None and to_sec(msg.header.stamp) >= self.awaiting_stamp - TIME_TOLERANCE_S:
            self.ready = True
            self._try_advance()

    def _try_advance(self):
        """Step when the command for the current sample is in (or timed out) and pacing allows."""
        if self.done or self.awaiting_stamp is None or not self.ready:
            return
        if self.rate_factor > 0.0 and time.monotonic() - self.t_wall0 < self.sim.t / self.rate_factor:
            return  # the watchdog retries when real time has caught up
        self.awaiting_stamp, self.ready = None, False
        while True:
            self.sim.step(self.command[0], self.command[1], 1.0 / self.nav_rate_hz)
            if self.sim.touchdown is not None or self.sim.t >= self.max_time_s:
                self._finish()
                return
            if not (self.nav_drop_rate > 0.0 and self._link_rng.random() < self.nav_drop_rate):
                break
            self.nav_dropped += 1            # a sample lost on the link: nobody answers it, step on
            self._publish_clock(self.sim.t)
        self._publish_nav()

    def _watchdog(self):
        if self.done:
            return
        if not self._started:
            if self.t_created is None:
                self.t_created = time.monotonic()
            n = self.start_subscribers
            matched = n == 0 or (self.pub_odom.get_subscription_count() >= n
                                 and self.sub_brakes.get_publisher_count() >= 1)
            if not matched and time.monotonic() - self.t_created < self.start_timeout_s:
                return
            if matched and n > 0:
                if self.t_matched is None:
                    self.t_matched = time.monotonic()
                if time.monotonic() - self.t_matched < self.start_settle_s:
                    return
            if not matched:
                self.get_logger().warning(f"only {self.pub_odom.get_subscription_count()} odometry subscribers after "
                                          f"{self.start_timeout_s} s: starting anyway")
            self._started = True
            self.t_wall0 = time.monotonic()
            self._publish_nav()
            return
        if self.awaiting_stamp is not None and not self.ready and \
                time.monotonic() - self.wall_published > self.lockstep_timeout_s:
            self.held_steps += 1
            self.get_logger().warning(f"no brake command for t={self.awaiting_stamp:.1f} s within "
                                      f"{self.lockstep_timeout_s} s wall: holding the last command",
                                      throttle_duration_sec=5.0)
            self.ready = True
        self._try_advance()

    def _finish(self):
        self.done = True
        self.timer.cancel()
        land = landing_state(self.sim)
        pos = land.position_m
        values = {"t_s": float(self.sim.t), "x_m": float(pos[0]), "y_m": float(pos[1]),
                  **landing_errors(pos, land.velocity_mps, land.heading_rad, self.psi_f),
                  "held_steps": self.held_steps, "nav_dropped": self.nav_dropped, "seed": self.scn.seed,
                  "flight_wall_s": time.monotonic() - self.t_wall0,   # first step to touchdown
                  "sim_cpu_s": time.process_time()}
        self._publish_clock(self.sim.t)
        level, text = (0, "touchdown") if land.touched_down else (2, "timeout before touchdown")
        self.pub_td.publish(diagnostic_array(self.sim.t, "parafoil/touchdown", level, text, values))
        self.result = values
        self.get_logger().info(f"{text} at t={self.sim.t:.1f} s: miss {values['miss_m']:.2f} m, heading error "
                               f"{values['heading_error_deg']:.1f} deg, "
                               f"vertical {values['touchdown_vertical_mps']:.2f} m/s")
        if self.exit_on_touchdown:
            # give subscribers (recorder, launcher) a moment to receive the latched result
            self.create_timer(0.3, self._exit, clock=self._steady)

    def _exit(self):
        raise SystemExit(0)


def main(args=None):
    return run_node(SimNode, args, "sim_node")


if __name__ == "__main__":
    import sys
    sys.exit(main())
