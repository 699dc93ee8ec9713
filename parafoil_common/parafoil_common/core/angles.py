"""Angles: one wrap for scalars (math, fast in the control loop) and arrays (numpy), and the
along / cross split of a position in a heading's frame (tracking errors, touchdown dispersion)."""
import math

import numpy as np


def wrap_pi(a):
    """Angle(s) wrapped to [-pi, pi)."""
    if isinstance(a, (float, int)):
        return (a + math.pi) % (2.0 * math.pi) - math.pi
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def path_errors(x, y, x_ref, y_ref, heading_ref):
    """(along, cross): along > 0 = ahead of the reference point, cross > 0 = left of the path."""
    dx, dy = x - x_ref, y - y_ref
    c, s = math.cos(heading_ref), math.sin(heading_ref)
    return dx * c + dy * s, -dx * s + dy * c
