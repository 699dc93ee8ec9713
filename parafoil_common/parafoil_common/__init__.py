"""parafoil_common: what every node of the parafoil node set shares.

Frame convention of the whole repository, stated once: REP-103 ENU world frame (``map``), x east,
y north, z up = height above the landing plane; body frame ``base_link`` = FLU; heading = yaw
measured counter-clockwise from east, so ground velocity = v [cos psi, sin psi] + wind; SI units.
Brakes are normalised deflections in [0, 1]; asymmetric ``da = right - left`` (positive: right
turn, heading decreases), symmetric ``ds = (left + right) / 2``.

``parafoil_common.core`` is ROS-free (numpy only): time base, wind profile, angles, navigation
and reference-trajectory dataclasses, the landing-heading rule. ``ros_interface`` holds topic
names, QoS, message conversions, parameter declaration and the nodes' main loop.
"""
