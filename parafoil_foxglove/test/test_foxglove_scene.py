"""The live view's scene: the canopy arrow points along the velocity (checked by rotating +x with
the quaternion, q v q*), zones are columns of their radius, a NaN state draws no canopy."""
import math

import numpy as np
import pytest
from parafoil_foxglove.core.scene import ARROW, CYLINDER, flight_scene, yaw_pitch_quaternion


def rotate(q, v):
    x, y, z, w = q
    u = np.array([x, y, z])
    v = np.asarray(v, dtype=float)
    return 2.0 * u.dot(v) * u + (w * w - u.dot(u)) * v + 2.0 * w * np.cross(u, v)


@pytest.mark.parametrize("vel", [(3.0, 0.0, 0.0), (0.0, 5.0, -2.0), (-4.0, -1.0, -3.0), (1.0, -6.0, 0.5)])
def test_canopy_arrow_points_along_the_velocity(vel):
    markers = flight_scene((10.0, 20.0, 300.0), vel, keep_out=[(50.0, -20.0, 15.0)], ceiling_m=500.0)
    (arrow,) = [m for m in markers if m.kind == ARROW]
    q = np.array(arrow.orientation)
    assert np.linalg.norm(q) == pytest.approx(1.0)
    direction = np.asarray(vel) / np.linalg.norm(vel)
    assert rotate(q, [1.0, 0.0, 0.0]) == pytest.approx(direction, abs=1e-12)
    assert arrow.scale_m[0] == pytest.approx(2.0 * np.linalg.norm(vel))   # 2 s of flight
    assert arrow.position_m == (10.0, 20.0, 300.0)


def test_zones_are_columns_and_the_target_a_disc():
    markers = flight_scene(None, None, target_xy_m=(5.0, -3.0), keep_out=[(50.0, -20.0, 15.0), (0, 0, 4)],
                           ceiling_m=420.0)
    zones = [m for m in markers if m.ns == "keep_out"]
    assert [m.kind for m in zones] == [CYLINDER, CYLINDER]
    assert zones[0].scale_m == (30.0, 30.0, 420.0) and zones[0].position_m == (50.0, -20.0, 210.0)
    (target,) = [m for m in markers if m.ns == "target"]
    assert target.position_m[:2] == (5.0, -3.0)
    assert not [m for m in markers if m.ns == "canopy"]       # no state yet: no canopy


def test_a_non_finite_state_draws_no_canopy():
    markers = flight_scene((math.nan, 0.0, 10.0), (1.0, 0.0, 0.0))
    assert not [m for m in markers if m.ns == "canopy"]
    assert yaw_pitch_quaternion(0.0, 0.0) == (0.0, 0.0, 0.0, 1.0)
