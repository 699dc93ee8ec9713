"""Recorder node: every topic of the run into a rosbag2-compatible MCAP bag (core/bag.py).

`ros2 run parafoil_bringup recorder --ros-args -p output:=runs/x/bag -p use_sim_time:=true`
Topics are discovered every ``discovery_period_s`` (wall); subscriptions are raw (CDR bytes as
received, nothing re-serialized) with the publishers' durability, so latched topics (wind profile,
plans, touchdown) are caught even when they were published before the recorder started.
SIGINT/SIGTERM (or node shutdown) close the bag properly: summary, footer, metadata.yaml.
"""
import os
from dataclasses import dataclass

from parafoil_common.core.settings import setting
from parafoil_common.ros_interface import declare_settings, discoverable_topics, matching_qos, message_class, run_node
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from .core.bag import BagWriter


@dataclass
class RecorderSettings:
    output: str = setting("bag", "bag directory to create (must not exist or be empty)")
    discovery_period_s: float = setting(0.2, "topic discovery period (wall s)", 0.01, 10.0)


class RecorderNode(Node):
    def __init__(self, context=None, parameter_overrides=None):
        super().__init__("parafoil_recorder", context=context, parameter_overrides=parameter_overrides or [])
        st = declare_settings(self, RecorderSettings)
        out, period = st.output, st.discovery_period_s
        self.writer = BagWriter(os.path.abspath(out))
        self.subs = {}
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(period, self._discover, clock=self._steady)
        self._discover()
        self.get_logger().info(f"recorder: writing {self.writer.dir}")

    def _discover(self):
        for topic, type_name in discoverable_topics(self, self.subs):
            try:
                cls = message_class(type_name)
            except (ImportError, AttributeError, ValueError):
                self.get_logger().warning(f"recorder: cannot import {type_name}; {topic} not recorded")
                self.subs[topic] = None
                continue
            found = matching_qos(self, topic, depth=1000)
            if found is None:
                continue
            qos, sub_qos = found
            self.writer.add_topic(topic, type_name, qos)
            self.subs[topic] = self.create_subscription(cls, topic, lambda data, t=topic: self._on_msg(t, data),
                                                        sub_qos, raw=True)

    def _on_msg(self, topic, data):
        self.writer.write(topic, data, self.get_clock().now().nanoseconds)

    def close(self):
        self.writer.close()
        self.get_logger().info(f"recorder: closed {self.writer.dir} with {self.writer.message_count} messages")


def main(args=None):
    return run_node(RecorderNode, args, "recorder")


if __name__ == "__main__":
    import sys
    sys.exit(main())
