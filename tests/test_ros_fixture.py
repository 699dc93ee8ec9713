"""The in-process fixture works: two nodes in one isolated context exchange a message on sim time."""
import pytest

pytestmark = pytest.mark.ros


def test_isolated_context_pub_sub_with_sim_time(ros_context):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    a = rclpy.create_node("talker", context=ros_context)
    b = rclpy.create_node("listener", context=ros_context,
                          parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, True)])
    got = []
    b.create_subscription(Float64, "x", lambda m: got.append(m.data), 10)
    pub = a.create_publisher(Float64, "x", 10)
    clock = a.create_publisher(Clock, "/clock", 10)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(a)
    ex.add_node(b)
    msg = Clock()
    msg.clock.sec = 42
    for _ in range(200):
        pub.publish(Float64(data=1.5))
        clock.publish(msg)
        ex.spin_once(timeout_sec=0.01)
        if got and b.get_clock().now().nanoseconds == 42 * 10 ** 9:
            break
    assert got and got[0] == 1.5
    assert b.get_clock().now().nanoseconds == 42 * 10 ** 9   # listener runs on the published /clock
    ex.shutdown()
    a.destroy_node()
    b.destroy_node()
