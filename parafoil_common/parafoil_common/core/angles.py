"""Angles: one wrap for scalars (math, fast in the control loop) and arrays (numpy)."""
import math

import numpy as np


def wrap_pi(a):
    """Angle(s) wrapped to [-pi, pi)."""
    if isinstance(a, (float, int)):
        return (a + math.pi) % (2.0 * math.pi) - math.pi
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi
