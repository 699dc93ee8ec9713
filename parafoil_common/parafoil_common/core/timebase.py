"""The time grid of ROS stamps (integer nanoseconds), for ROS-free code too.

A time that crosses ROS (builtin_interfaces Time/Duration) comes back as sec + nanosec * 1e-9.
Navigation sample times and plan node times are put on that grid where they are made, so the
ROS-free runner and the node set compute with bit-identical times (a 1e-16 s difference in a
time stamp once grew, through interpolation, replanning and turbulence, into metres at touchdown).
"""
import numpy as np

# slack for comparing times that may have been rounded to the ns grid (a whole number of sample
# periods must compare the same way whatever path the stamps took)
TIME_TOLERANCE_S = 1e-6


def to_ns(t_s):
    """Integer nanoseconds of t (s), as builtin_interfaces stamps hold it."""
    return int(round(float(t_s) * 1e9))


def ns_to_s(ns):
    """Seconds from integer nanoseconds (int or int64 array), exactly as stamps give them back."""
    return ns // 1_000_000_000 + (ns % 1_000_000_000) * 1e-9


def ros_time_s(t_s):
    """t (s, float or array) rounded to the ns grid of ROS stamps; idempotent."""
    if np.ndim(t_s) == 0:
        return ns_to_s(to_ns(t_s))
    return ns_to_s(np.rint(np.asarray(t_s, dtype=float) * 1e9).astype(np.int64))
