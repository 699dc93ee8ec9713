"""SCP plans through the trajectory message: the controller samples what the planner made."""
import math

import numpy as np
import pytest

pytest.importorskip("nav_msgs.msg")


def test_plan_round_trip_through_trajectory_message_samples_identically():
    from parafoil_common.ros_interface import plan_from_trajectory, plan_msgs
    from parafoil_guidance.core import ScpGuidance
    from parafoil_guidance.core.cases import random_problem
    plan = ScpGuidance().solve(random_problem(np.random.default_rng(3)))
    path, traj = plan_msgs(plan)
    back = plan_from_trajectory(traj)
    assert len(path.poses) == len(plan.t)
    for t in np.linspace(plan.t[0], plan.t[-1], 57):
        a, b = plan.sample(t), back.sample(t)
        assert a[0] == pytest.approx(b[0], abs=1e-6) and a[1] == pytest.approx(b[1], abs=1e-6)
        assert math.remainder(a[2] - b[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-6)  # heading (unwrapped)
        assert a.turn_rate_rps == pytest.approx(b.turn_rate_rps, abs=1e-9)                 # turn-rate feedforward


def test_times_cross_ros_bit_identically():
    """Plan node times and stamps live on the ns grid (core.timebase): the node set then computes
    with the same floats as the ROS-free runner (a 1e-16 s difference once grew into metres)."""
    import dataclasses

    from parafoil_common.core.timebase import ros_time_s
    from parafoil_common.ros_interface import plan_from_trajectory, plan_msgs, to_sec, to_stamp
    from parafoil_guidance.core import ScpGuidance
    from parafoil_guidance.core.cases import random_problem
    rng = np.random.default_rng(5)
    for t in np.concatenate([rng.uniform(0.0, 2000.0, 200), 0.1 * np.arange(1, 50)]):
        q = ros_time_s(t)
        assert to_sec(to_stamp(q)) == q and ros_time_s(q) == q and abs(q - t) <= 5e-10
    p = dataclasses.replace(random_problem(rng), t0_s=ros_time_s(sum([0.1] * 1234)))
    plan = ScpGuidance().solve(p)
    back = plan_from_trajectory(plan_msgs(plan)[1])
    assert np.array_equal(back.t, plan.t) and np.array_equal(back.x, plan.x) and np.array_equal(back.y, plan.y)
    from parafoil_common.core.wire import reference_as_received
    pre = reference_as_received(plan)    # what the ROS-free runner's controller tracks
    for k in ("t", "x", "y", "z", "heading", "turn_rate", "airspeed"):
        assert np.array_equal(getattr(pre, k), getattr(back, k)), k
    assert np.array_equal(ros_time_s(plan.t), plan.t)
