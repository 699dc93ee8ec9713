"""Message conversions and the node main loop shared by every node."""
import math

import numpy as np
import pytest

pytest.importorskip("nav_msgs.msg")


def test_odometry_round_trip_enu():
    from parafoil_common.core import NavState
    from parafoil_common.core.wire import nav_as_received
    from parafoil_common.ros_interface import odometry_msg, odometry_state
    sent = NavState(12.5, np.array([1.0, -2.0, 300.0]), np.array([3.0, 4.0, -2.5]), 2.5, -0.1, 0.2, 0.1)
    m = odometry_msg(sent)
    nav = odometry_state(m)
    assert nav.t == pytest.approx(12.5) and nav.heading_rad == pytest.approx(2.5)
    assert nav.yaw_rate_rps == pytest.approx(-0.1)
    np.testing.assert_allclose(nav.position_m, (1.0, -2.0, 300.0))
    np.testing.assert_allclose(nav.velocity_mps, (3.0, 4.0, -2.5), atol=1e-12)
    assert (m.header.frame_id, m.child_frame_id) == ("map", "base_link")
    # what the ROS-free runner feeds its guidance and controller is what a node decodes, bit for bit
    pre = nav_as_received(sent)
    assert (pre.t, pre.heading_rad, pre.yaw_rate_rps) == (nav.t, nav.heading_rad, nav.yaw_rate_rps)
    assert np.array_equal(pre.position_m, nav.position_m) and np.array_equal(pre.velocity_mps, nav.velocity_mps)


def test_heading_command_round_trip():
    from parafoil_common.core import HeadingCommand
    from parafoil_common.core.wire import heading_command_as_received
    from parafoil_common.ros_interface import heading_command_from_msg, heading_command_msg
    for h in np.linspace(-3.1, 3.1, 25):
        cmd = HeadingCommand(t=4.2, heading_rad=float(h))
        back = heading_command_from_msg(heading_command_msg(cmd, (1, 2, 3)))
        assert back.t == pytest.approx(4.2, abs=1e-9)
        pre = heading_command_as_received(cmd)
        assert (pre.t, pre.heading_rad) == (back.t, back.heading_rad)
        assert math.remainder(back.heading_rad - h, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_unusable_trajectory_is_refused():
    from parafoil_common.ros_interface import plan_from_trajectory
    from trajectory_msgs.msg import MultiDOFJointTrajectory
    assert plan_from_trajectory(MultiDOFJointTrajectory()) is None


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
        from parafoil_common.ros_interface import run_node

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


def test_diagnostics_round_trip_typed_and_exact():
    """The schema replaces the old %.6g strings: values come back with their type and every bit."""
    from parafoil_common.ros_interface import diagnostic_array, diagnostic_values
    values = {"miss_m": 5.093721199399915, "heading_error_deg": 1e-17, "held_steps": 3, "seed": 1, "t_s": 166.2,
              "x_m": -0.0, "y_m": float("nan")}
    back = diagnostic_values(diagnostic_array(1.5, "parafoil/touchdown", 0, "touchdown", values))
    assert back.keys() == values.keys()
    for k, v in values.items():
        assert type(back[k]) is type(v) and (back[k] == v or (math.isnan(v) and math.isnan(back[k]))), k
    g = diagnostic_values(diagnostic_array(0.0, "parafoil/guidance", 0, "ok", {
        "new_plan": True, "iteration_times_ms": [0.91, 1.25], "status": "converged"}))
    assert g == {"new_plan": True, "iteration_times_ms": [0.91, 1.25], "status": "converged"}
    with pytest.raises(KeyError, match="not in the diagnostics schema"):
        diagnostic_array(0.0, "parafoil/guidance", 0, "ok", {"typo_key": 1})


def test_stamp_gate_refuses_samples_out_of_time_order():
    from parafoil_common.core import StampGate
    g = StampGate(future_tolerance_s=1.0)
    assert g.accept(10.0, now_s=10.0) and g.accept(10.0, now_s=10.0)       # a repeated sample is fine
    assert g.accept(10.1, now_s=10.05)                                       # ahead by less than the tolerance
    assert not g.accept(5.0, now_s=10.2) and "older" in g.reason            # clock jump back / replay
    assert not g.accept(80.0, now_s=10.2) and "ahead of the clock" in g.reason
    assert not g.accept(float("nan")) and g.rejected == 3
    assert g.accept(10.2, now_s=10.2) and g.last_t == 10.2
