"""Single-process composition of the node set (one executor): sim + guidance + control
(+ recorder). The same node classes as the `ros2 run` processes; used by the integration tests and
for Monte-Carlo through ROS. ``fly`` returns the touchdown result dict of the sim node.
"""
import time

from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter


def overrides(d):
    return [Parameter(k, value=v) for k, v in (d or {}).items()]


def fly(context, sim_params=None, guidance_params=None, control_params=None, bag_dir=None,
        timeout_wall_s=300.0, on_step=None, with_guidance=True, guidance="scp"):
    """Fly one mission to touchdown on sim time in one executor. on_step(nodes, executor) is called
    between spins (tests use it to stop a node mid-flight). guidance: scp (guidance_node) or em
    (em_node)."""
    from parafoil_control.node import ControlNode
    from parafoil_guidance.node import GuidanceNode
    from parafoil_sim.node import SimNode
    # generous wall-clock timeouts: in one process a slow machine must not look like a dead node
    sim_over = overrides({"use_sim_time": False, "lockstep_timeout_s": 10.0, **(sim_params or {})})
    nodes = {"sim": SimNode(context=context, parameter_overrides=sim_over)}
    if with_guidance:
        nodes["guidance"] = GuidanceNode(context=context, kind=guidance, parameter_overrides=overrides(
            {"use_sim_time": True, **(guidance_params or {})}))
    nodes["control"] = ControlNode(context=context, parameter_overrides=overrides(
        {"use_sim_time": True, "sync_timeout_s": 5.0, **(control_params or {})}))
    if bag_dir is not None:
        from .recorder import RecorderNode
        nodes["recorder"] = RecorderNode(context=context, parameter_overrides=overrides(
            {"use_sim_time": True, "output": str(bag_dir)}))
    ex = SingleThreadedExecutor(context=context)
    for n in nodes.values():
        ex.add_node(n)
    t0 = time.monotonic()
    try:
        while not nodes["sim"].done and time.monotonic() - t0 < timeout_wall_s:
            ex.spin_once(timeout_sec=0.05)
            if on_step is not None:
                on_step(nodes, ex)
        # let the latched touchdown reach the recorder
        t1 = time.monotonic()
        while time.monotonic() - t1 < 0.3:
            ex.spin_once(timeout_sec=0.02)
    finally:
        for name, n in list(nodes.items()):
            close = getattr(n, "close", None)
            if close:
                close()
            try:
                ex.remove_node(n)
            except Exception:
                pass
            n.destroy_node()
        ex.shutdown()
    res = getattr(nodes["sim"], "result", None)
    if res is not None:
        res = dict(res, wall_time_s=time.monotonic() - t0)
    return res
