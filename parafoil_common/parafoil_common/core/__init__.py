"""ROS-free shared core: importable without rclpy."""
from .angles import path_errors, wrap_pi
from .landing import landing_errors, landing_heading_rad
from .navigation import NavFilter, NavState, StampGate
from .reference import HeadingCommand, ReferenceSample, ReferenceTrajectory
from .timebase import TIME_TOLERANCE_S, ns_to_s, ros_time_s, to_ns
from .wind_profile import WindProfile

__all__ = [
    "HeadingCommand", "NavFilter", "NavState", "ReferenceSample", "ReferenceTrajectory", "StampGate",
    "TIME_TOLERANCE_S", "WindProfile", "landing_errors", "landing_heading_rad", "ns_to_s", "path_errors",
    "ros_time_s", "to_ns", "wrap_pi",
]
