"""`ros2 run parafoil_bringup replay BAG [--rate R]`: republish a bag with its timing.

Every topic is republished with its recorded type (raw CDR, not re-serialized) and durability
(latched topics stay latched); the recorded /clock goes out too, so nodes with use_sim_time or a
visualizer follow the bag's time. --rate 2 = twice as fast. --loop repeats. Exit code 2 on a
missing, truncated or corrupt bag.
"""
import argparse
import sys
import time

from .core.bag import BagError, read_bag

DISCOVERY_SETTLE_S = 0.5   # after every topic has a subscriber (s): see main


def main(argv=None):
    ap = argparse.ArgumentParser(prog="replay", description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("--rate", type=float, default=1.0, help="playback speed factor (> 0)")
    ap.add_argument("--loop", action="store_true")
    ap.add_argument("--wait-s", type=float, default=3.0,
                    help="wait up to this long for a subscriber on every topic before playing (s)")
    ap.add_argument("--ros-args", nargs=argparse.REMAINDER, default=None)
    args = ap.parse_args(argv)
    if not args.rate > 0:
        print("replay: --rate must be > 0", file=sys.stderr)
        return 2
    try:
        msgs = read_bag(args.bag)
    except BagError as e:
        print(f"replay: {e}", file=sys.stderr)
        return 2
    if not msgs:
        print("replay: the bag holds no messages", file=sys.stderr)
        return 2
    msgs.sort(key=lambda m: m[2])
    import rclpy
    from parafoil_common.ros_interface import message_class
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    rclpy.init(args=["--ros-args", *(args.ros_args or [])])
    node = rclpy.create_node("parafoil_replay")
    meta = _durabilities(args.bag)
    pubs = {}
    for topic, type_name, _, _ in msgs:
        if topic not in pubs:
            latched = meta.get(topic) == "transient_local"
            pubs[topic] = node.create_publisher(message_class(type_name), topic, QoSProfile(
                depth=100, reliability=ReliabilityPolicy.RELIABLE,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE))
    node.get_logger().info(f"replay: {len(msgs)} messages on {len(pubs)} topics, "
                           f"{(msgs[-1][2] - msgs[0][2]) * 1e-9:.1f} s of bag time at x{args.rate}")
    # discovery: start when every topic has a subscriber, or after wait_s (then say how many have)
    t_wait = time.monotonic()
    while time.monotonic() - t_wait < args.wait_s and any(p.get_subscription_count() == 0 for p in pubs.values()):
        time.sleep(0.02)
    # then let the subscribers finish matching us: a count can come from another subscriber of the
    # topic (every use_sim_time node subscribes to /clock) or from our side of a match the other side
    # has not completed, and what is published before a reader has matched is lost to it, reliable or
    # not (0.1 s lost the first 7 clocks of the test bag once, in a CI run on this 2-core machine)
    time.sleep(DISCOVERY_SETTLE_S)
    matched = sum(p.get_subscription_count() > 0 for p in pubs.values())
    node.get_logger().info(f"replay: starting, {matched} of {len(pubs)} topics have subscribers")
    try:
        while True:
            w0, b0 = time.monotonic(), msgs[0][2]
            for topic, _, log_ns, data in msgs:
                due = w0 + (log_ns - b0) * 1e-9 / args.rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                pubs[topic].publish(bytes(data))
            if not args.loop:
                break
    except KeyboardInterrupt:
        pass
    finally:
        from rclpy.duration import Duration
        for p in pubs.values():   # reliable: let the last messages be acknowledged before leaving
            p.wait_for_all_acked(Duration(seconds=2.0))
        node.get_logger().info("replay: done")
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0


def _durabilities(bag):
    import os

    import yaml
    try:
        info = yaml.safe_load(open(os.path.join(bag, "metadata.yaml")))["rosbag2_bagfile_information"]
        return {t["topic_metadata"]["name"]: (t["topic_metadata"]["offered_qos_profiles"] or [{}])[0].get("durability")
                for t in info["topics_with_message_count"]}
    except (OSError, KeyError, TypeError, IndexError, AttributeError, ValueError):
        return {}


if __name__ == "__main__":
    sys.exit(main())
