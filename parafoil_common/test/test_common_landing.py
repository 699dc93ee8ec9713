"""The landing errors: the touchdown split in the landing heading's frame."""
import math

import numpy as np
import pytest
from parafoil_common.core import landing_errors

STILL = (0.0, 0.0, -1.0)


def test_along_is_past_the_target_and_across_is_left_of_the_landing_line():
    # landing north (ENU pi/2): 5 m north of the target is long, 3 m west is left of the line
    e = landing_errors((-3.0, 5.0, 0.0), STILL, math.pi / 2, math.pi / 2)
    assert e["touchdown_along_m"] == pytest.approx(5.0)
    assert e["touchdown_across_m"] == pytest.approx(3.0)
    # landing east: 4 m west of the target is short, 2 m south is right of the line
    e = landing_errors((-4.0, -2.0, 0.0), STILL, 0.0, 0.0)
    assert (e["touchdown_along_m"], e["touchdown_across_m"]) == pytest.approx((-4.0, -2.0))


def test_the_split_is_a_rotation_about_the_target():
    rng = np.random.default_rng(3)
    for _ in range(50):
        p = rng.uniform(-100.0, 100.0, 2)
        target = tuple(rng.uniform(-50.0, 50.0, 2))
        psi = float(rng.uniform(-math.pi, math.pi))
        e = landing_errors((*p, 0.0), STILL, psi, psi, target)
        # the radial miss is the same in both frames, and turning the split back gives the offset
        assert math.hypot(e["touchdown_along_m"], e["touchdown_across_m"]) == pytest.approx(e["miss_m"])
        c, s = math.cos(psi), math.sin(psi)
        back = (e["touchdown_along_m"] * c - e["touchdown_across_m"] * s,
                e["touchdown_along_m"] * s + e["touchdown_across_m"] * c)
        assert back == pytest.approx((p[0] - target[0], p[1] - target[1]))
