"""What a value becomes when it crosses ROS, computed without ROS.

The nodes carry headings as quaternions and velocities in the body frame (REP-105), so a heading
comes back from a message changed by ~1e-16 rad. In closed loop under turbulence that grows into
metres at touchdown. The message conversions of ros_interface use exactly these functions, and
the ROS-free runner passes its navigation samples, plans and heading commands through the
``as_received`` functions, so both paths compute with the same floats (the same reason times
live on the ns grid, core.timebase).
"""
import math

import numpy as np

from .navigation import NavState
from .reference import HeadingCommand, ReferenceTrajectory
from .timebase import ros_time_s


def yaw_to_quaternion(yaw):
    """(x, y, z, w) of a rotation about z."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def rpy_to_quaternion(roll, pitch, yaw):
    """(x, y, z, w) of ZYX Euler angles."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def quaternion_to_yaw(x, y, z, w):
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def odometry_fields(nav: NavState):
    """(t, position, quaternion xyzw, body-frame linear velocity, yaw rate) as a message holds them.
    Twist in the child frame with a yaw-only rotation (horizontal FLU), as a GNSS/INS reports it."""
    heading = nav.heading_rad
    c, s = math.cos(heading), math.sin(heading)
    vx, vy, vz = (float(v) for v in nav.velocity_mps)
    return (ros_time_s(nav.t), tuple(float(v) for v in nav.position_m),
            rpy_to_quaternion(nav.roll_rad, nav.pitch_rad, heading),
            (c * vx + s * vy, -s * vx + c * vy, vz), float(nav.yaw_rate_rps))


def nav_from_odometry_fields(t, position, quaternion, linear, yaw_rate) -> NavState:
    heading = quaternion_to_yaw(*quaternion)
    c, s = math.cos(heading), math.sin(heading)
    lx, ly, lz = linear
    vel = np.array([c * lx - s * ly, s * lx + c * ly, lz])
    return NavState(t, np.array(position, dtype=float), vel, heading, yaw_rate)


def nav_as_received(nav: NavState) -> NavState:
    """The NavState a node decodes from the odometry message of nav."""
    return nav_from_odometry_fields(*odometry_fields(nav))


def headings_as_received(heading):
    """A plan's headings as decoded from the trajectory message: quaternion round trip, unwrapped."""
    return np.unwrap([quaternion_to_yaw(*yaw_to_quaternion(float(h))) for h in heading])


def reference_as_received(ref: ReferenceTrajectory) -> ReferenceTrajectory:
    """The ReferenceTrajectory a node decodes from the trajectory message of ref (times are already
    on the ns grid; positions, rates and airspeeds cross exactly)."""
    return ReferenceTrajectory(t=np.asarray(ref.t, dtype=float), x=np.asarray(ref.x, dtype=float),
                               y=np.asarray(ref.y, dtype=float), z=np.asarray(ref.z, dtype=float),
                               heading=headings_as_received(ref.heading),
                               turn_rate=np.asarray(ref.turn_rate, dtype=float)[:len(ref.t) - 1],
                               airspeed=np.asarray(ref.airspeed, dtype=float))


def heading_command_as_received(cmd: HeadingCommand) -> HeadingCommand:
    return HeadingCommand(t=ros_time_s(cmd.t),
                          heading_rad=quaternion_to_yaw(*yaw_to_quaternion(float(cmd.heading_rad))))


def brake_state_as_received(brakes):
    """Actuator positions (left, right) as a sensor_msgs/JointState carries them (float64: exact)."""
    return (float(brakes[0]), float(brakes[1]))
