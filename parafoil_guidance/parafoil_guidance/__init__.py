"""parafoil_guidance: successive-convexification guidance for parafoil precision landing.

Frame convention (used by every package of this repo, stated once here): REP-103 ENU world
frame, x east, y north, z up (altitude above the landing plane), SI units, heading psi measured
counter-clockwise from east (so ground velocity = v [cos psi, sin psi] + wind).
The ROS-free core lives in ``parafoil_guidance.core``; ``node`` is the thin rclpy adapter.
"""
