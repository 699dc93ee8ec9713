"""The 3D scene of a flight as plain data: the target, the keep-out zones and the canopy, in the
`map` frame (REP-103 ENU, target at the origin, metres). The node turns each Marker into a
visualization_msgs/Marker; sizes come from the flight (speed, altitude), not from a vehicle."""
import math
from dataclasses import dataclass

CYLINDER, ARROW, SPHERE = "cylinder", "arrow", "sphere"


@dataclass
class Marker:
    ns: str
    id: int
    kind: str                                   # CYLINDER, ARROW or SPHERE
    position_m: tuple                           # (x, y, z) of the marker's origin
    orientation: tuple = (0.0, 0.0, 0.0, 1.0)   # quaternion (x, y, z, w)
    scale_m: tuple = (1.0, 1.0, 1.0)
    rgba: tuple = (1.0, 1.0, 1.0, 1.0)


def yaw_pitch_quaternion(yaw_rad, pitch_rad):
    """Quaternion (x, y, z, w) turning +x onto the direction at yaw (from east, + left) and pitch
    (+ nose up): q = q_z(yaw) q_y(-pitch)."""
    cy, sy = math.cos(yaw_rad / 2), math.sin(yaw_rad / 2)
    cp, sp = math.cos(-pitch_rad / 2), math.sin(-pitch_rad / 2)
    return (-sy * sp, cy * sp, sy * cp, cy * cp)


def flight_scene(position_m=None, velocity_mps=None, target_xy_m=(0.0, 0.0), keep_out=(), ceiling_m=10.0,
                 target_marker_m=5.0, arrow_time_s=2.0):
    """Markers of the scene. position_m / velocity_mps: the canopy's (None: not yet known);
    keep_out: (x_m, y_m, radius_m) triples, drawn as columns up to ceiling_m (the highest
    altitude flown); the canopy is an arrow along its velocity, arrow_time_s of flight long."""
    h = max(float(ceiling_m), 1.0)
    out = [Marker("target", 0, CYLINDER, (float(target_xy_m[0]), float(target_xy_m[1]), 0.05),
                  scale_m=(target_marker_m, target_marker_m, 0.1), rgba=(0.1, 0.8, 0.1, 0.9))]
    for i, (x, y, r) in enumerate(keep_out):
        out.append(Marker("keep_out", i, CYLINDER, (float(x), float(y), h / 2), scale_m=(2 * r, 2 * r, h),
                          rgba=(0.9, 0.1, 0.1, 0.25)))
    if position_m is not None and velocity_mps is not None and all(map(math.isfinite, (*position_m, *velocity_mps))):
        vx, vy, vz = (float(v) for v in velocity_mps)
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        length = max(speed * arrow_time_s, 1e-3)
        q = yaw_pitch_quaternion(math.atan2(vy, vx), math.atan2(vz, math.hypot(vx, vy)))
        p = tuple(float(c) for c in position_m)
        out.append(Marker("canopy", 0, ARROW, p, q, (length, 0.1 * length, 0.15 * length), (0.2, 0.4, 1.0, 1.0)))
        out.append(Marker("canopy", 1, SPHERE, p, scale_m=(0.2 * length,) * 3, rgba=(1.0, 0.6, 0.1, 1.0)))
    return out
