"""Message conversions of the node set: a plan and an odometry sample survive the round trip."""
import math

import numpy as np
import pytest

pytest.importorskip("nav_msgs.msg")


def test_plan_round_trip_through_trajectory_message_samples_identically():
    from parafoil_guidance.core import ScpGuidance
    from parafoil_guidance.core.cases import random_problem
    from parafoil_guidance.ros_interface import plan_from_trajectory, plan_msgs
    plan = ScpGuidance().solve(random_problem(np.random.default_rng(3)))
    path, traj = plan_msgs(plan)
    back = plan_from_trajectory(traj)
    assert len(path.poses) == len(plan.t)
    for t in np.linspace(plan.t[0], plan.t[-1], 57):
        a, b = plan.sample(t), back.sample(t)
        assert a[0] == pytest.approx(b[0], abs=1e-6) and a[1] == pytest.approx(b[1], abs=1e-6)
        assert math.remainder(a[2] - b[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-6)  # heading (unwrapped)
        assert a[3] == pytest.approx(b[3], abs=1e-9)                                       # turn-rate feedforward


def test_odometry_round_trip_enu():
    from parafoil_guidance.ros_interface import odometry_msg, odometry_state
    m = odometry_msg(12.5, (1.0, -2.0, 300.0), (3.0, 4.0, -2.5), 2.5, -0.1, roll=0.2, pitch=0.1)
    t, p, v, h, r = odometry_state(m)
    assert t == pytest.approx(12.5) and h == pytest.approx(2.5) and r == pytest.approx(-0.1)
    np.testing.assert_allclose(p, (1.0, -2.0, 300.0))
    np.testing.assert_allclose(v, (3.0, 4.0, -2.5), atol=1e-12)
    assert (m.header.frame_id, m.child_frame_id) == ("map", "base_link")


def test_unusable_trajectory_is_refused():
    from parafoil_guidance.ros_interface import plan_from_trajectory
    from trajectory_msgs.msg import MultiDOFJointTrajectory
    assert plan_from_trajectory(MultiDOFJointTrajectory()) is None


def test_times_cross_ros_bit_identically():
    """Plan node times and stamps live on the ns grid (core.timebase): the node set then computes
    with the same floats as the ROS-free runner (a 1e-16 s difference once grew into metres)."""
    import dataclasses

    from parafoil_guidance.core import ScpGuidance
    from parafoil_guidance.core.cases import random_problem
    from parafoil_guidance.core.timebase import ros_time_s
    from parafoil_guidance.ros_interface import plan_from_trajectory, plan_msgs, to_sec, to_stamp
    rng = np.random.default_rng(5)
    for t in np.concatenate([rng.uniform(0.0, 2000.0, 200), 0.1 * np.arange(1, 50)]):
        q = ros_time_s(t)
        assert to_sec(to_stamp(q)) == q and ros_time_s(q) == q and abs(q - t) <= 5e-10
    p = dataclasses.replace(random_problem(rng), t0_s=ros_time_s(sum([0.1] * 1234)))
    plan = ScpGuidance().solve(p)
    back = plan_from_trajectory(plan_msgs(plan)[1])
    assert np.array_equal(back.t, plan.t) and np.array_equal(back.x, plan.x) and np.array_equal(back.y, plan.y)
    assert np.array_equal(ros_time_s(plan.t), plan.t)


def test_a_second_stop_signal_does_not_interrupt_the_close(tmp_path):
    """A launcher signals the process group and `ros2 run` forwards the signal too: the node gets
    SIGINT twice. The second one, arriving while close() writes the log, must not cut it short."""
    import subprocess
    import sys
    import textwrap
    marker = tmp_path / "closed"
    script = textwrap.dedent(f"""
        import os, signal, time
        import rclpy.node
        from parafoil_guidance.ros_interface import run_node

        class N(rclpy.node.Node):
            def __init__(self):
                super().__init__("close_probe")
                self.create_timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT))

            def close(self):
                os.kill(os.getpid(), signal.SIGINT)   # the second signal, mid-close
                time.sleep(0.2)
                open({str(marker)!r}, "w").write("ok")

        raise SystemExit(run_node(N, name="probe"))
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert marker.read_text() == "ok"
