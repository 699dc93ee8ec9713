"""report.analyse on hand-built message streams: what a bag says about guidance restarts."""
import numpy as np
from parafoil_bringup.report import TOPICS, analyse
from parafoil_common.core.navigation import NavState
from parafoil_common.ros_interface import diagnostic_array, odometry_msg


def stream(diagnostics):
    """Decoded-bag dict: 10 s of odometry and the given (t, values) guidance diagnostics."""
    dec = {t: [] for t in TOPICS}
    for t in np.arange(0.0, 10.0, 0.5):
        dec["/parafoil/odom"].append((t, odometry_msg(NavState(t, np.array([t, 0.0, 100.0 - t]), np.array([1.0, 0, -1]),
                                                               0.0, 0.0))))
    for t, v in diagnostics:
        dec["/parafoil/guidance/diagnostics"].append((t, diagnostic_array(t, "parafoil/guidance", 0, "", v)))
    return dec


def test_a_restart_found_by_the_instance_id_even_when_the_new_counter_is_past_the_old_one():
    # the recorder discovered the new process late: its first recorded sample already counts 9 plans
    diags = [(1.0, {"instance": "a", "plans": 2}), (2.0, {"instance": "a", "plans": 3}),
             (6.0, {"instance": "b", "plans": 9}), (7.0, {"instance": "b", "plans": 10})]
    assert analyse(stream(diags))[0]["guidance_restarts_at_s"] == [6.0]


def test_bags_without_the_instance_id_fall_back_on_the_counter_starting_again():
    diags = [(1.0, {"plans": 2}), (2.0, {"plans": 3}), (6.0, {"plans": 1}), (7.0, {"plans": 2})]
    assert analyse(stream(diags))[0]["guidance_restarts_at_s"] == [6.0]


def test_one_process_is_no_restart():
    diags = [(float(t), {"instance": "a", "plans": t // 2}) for t in range(1, 9)]
    assert analyse(stream(diags))[0]["guidance_restarts_at_s"] == []
