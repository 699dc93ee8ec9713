"""Live view node: serves every topic of the flight over Foxglove's WebSocket protocol (the
foxglove-sdk server, loopback unless told otherwise) and publishes the 3D scene on /parafoil/scene
(visualization_msgs/MarkerArray: target, keep-out zones, canopy), which it serves too.

Topics are forwarded as the ROS 2 CDR bytes they arrive in, under a ros2msg schema (the full
definition text, as rosbag2 writes into a bag): Foxglove decodes the live stream and a recorded bag
alike, so one layout (docs/foxglove_layout.json) opens both.
"""
from dataclasses import dataclass

from parafoil_common.core.settings import setting
from parafoil_common.msg_definitions import DefinitionError, message_definition
from parafoil_common.ros_interface import (
    TOPIC,
    ParameterError,
    declare_settings,
    discoverable_topics,
    latched_qos,
    matching_qos,
    message_class,
    reliable_qos,
    run_node,
)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from .core.scene import ARROW, CYLINDER, SPHERE, flight_scene


@dataclass
class LiveSettings:
    host: str = setting("127.0.0.1", "address the WebSocket server binds to (loopback unless told otherwise)")
    port: int = setting(8765, "WebSocket port (0: any free port, logged)", 0, 65535)
    discovery_period_s: float = setting(0.5, "topic discovery period (wall s)", 0.05, 10.0)
    scene_period_s: float = setting(0.2, "3D scene update period (wall s)", 0.02, 10.0)
    target_marker_m: float = setting(5.0, "diameter of the target's disc in the scene (m)", 0.1, 1000.0)


class LiveNode(Node):
    def __init__(self, context=None, parameter_overrides=None):
        super().__init__("parafoil_live", context=context, parameter_overrides=parameter_overrides or [])
        st = declare_settings(self, LiveSettings)
        self.st = st
        import foxglove
        self._foxglove = foxglove
        try:
            self.server = foxglove.start_server(name="parafoil", host=st.host, port=st.port)
        except Exception as e:   # a port in use or a bad address: one line, exit 2 (as a wrong parameter)
            raise ParameterError(f"cannot serve on {st.host}:{st.port}: {e}") from None
        self.port = self.server.port
        self.channels = {}      # topic -> foxglove.Channel (None: a type that cannot be served)
        self.subs = {}
        self.forwarded = 0
        from geometry_msgs.msg import PointStamped
        from nav_msgs.msg import Odometry
        from std_msgs.msg import Float64MultiArray
        from visualization_msgs.msg import Marker, MarkerArray
        self._Marker, self._MarkerArray = Marker, MarkerArray
        self.odom = None
        self.ceiling_m = 10.0
        self.target = (0.0, 0.0)
        self.keep_out = ()
        self.create_subscription(Odometry, TOPIC["odom"], self._on_odom, reliable_qos())
        self.create_subscription(PointStamped, TOPIC["target"], self._on_target, reliable_qos())
        self.create_subscription(Float64MultiArray, TOPIC["keep_out_active"], self._on_keep_out, latched_qos())
        self.pub_scene = self.create_publisher(MarkerArray, TOPIC["scene"], reliable_qos())
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(st.discovery_period_s, self._discover, clock=steady)
        self.create_timer(st.scene_period_s, self._publish_scene, clock=steady)
        self._discover()
        self.get_logger().info(f"live: Foxglove WebSocket on ws://{st.host}:{self.port} (open it in Foxglove: "
                               "Open connection -> Foxglove WebSocket; layout docs/foxglove_layout.json)")

    # ------------------------------------------------------------------ forwarding
    def _discover(self):
        for topic, type_name in discoverable_topics(self, self.channels):
            found = matching_qos(self, topic, depth=100)
            if found is None:
                continue
            try:
                schema = self._foxglove.Schema(name=type_name, encoding="ros2msg",
                                               data=message_definition(type_name).encode())
                cls = message_class(type_name)
            except (DefinitionError, ImportError, AttributeError, ValueError) as e:
                self.get_logger().warning(f"live: {topic} ({type_name}) not served: {e}")
                self.channels[topic] = None
                continue
            channel = self._foxglove.Channel(topic, schema=schema, message_encoding="cdr")
            self.channels[topic] = channel
            self.subs[topic] = self.create_subscription(cls, topic, lambda data, c=channel: self._forward(c, data),
                                                        found[1], raw=True)

    def _forward(self, channel, data):
        # log time = the ROS time of receipt (sim time on a simulated flight), as the recorder's
        channel.log(bytes(data), log_time=self.get_clock().now().nanoseconds)
        self.forwarded += 1

    # ------------------------------------------------------------------ scene
    def _on_odom(self, msg):
        p, v = msg.pose.pose.position, msg.twist.twist.linear
        self.odom = ((p.x, p.y, p.z), (v.x, v.y, v.z))
        self.ceiling_m = max(self.ceiling_m, p.z)

    def _on_target(self, msg):
        self.target = (msg.point.x, msg.point.y)

    def _on_keep_out(self, msg):
        d = list(msg.data)
        self.keep_out = tuple(tuple(d[i:i + 3]) for i in range(0, len(d) - 2, 3))

    def _publish_scene(self):
        pos, vel = self.odom if self.odom is not None else (None, None)
        markers = flight_scene(pos, vel, self.target, self.keep_out, self.ceiling_m, self.st.target_marker_m)
        kinds = {CYLINDER: self._Marker.CYLINDER, ARROW: self._Marker.ARROW, SPHERE: self._Marker.SPHERE}
        stamp = self.get_clock().now().to_msg()
        out = self._MarkerArray()
        for m in markers:
            r = self._Marker()
            r.header.stamp, r.header.frame_id = stamp, "map"
            r.ns, r.id, r.type, r.action = m.ns, m.id, kinds[m.kind], self._Marker.ADD
            r.pose.position.x, r.pose.position.y, r.pose.position.z = m.position_m
            (r.pose.orientation.x, r.pose.orientation.y, r.pose.orientation.z,
             r.pose.orientation.w) = m.orientation
            r.scale.x, r.scale.y, r.scale.z = m.scale_m
            r.color.r, r.color.g, r.color.b, r.color.a = m.rgba
            r.frame_locked = True
            out.markers.append(r)
        self.pub_scene.publish(out)

    def close(self):
        self.server.stop()
        self.get_logger().info(f"live: stopped after {self.forwarded} messages")


def main(args=None):
    return run_node(LiveNode, args, "live_node")


if __name__ == "__main__":
    import sys
    sys.exit(main())
