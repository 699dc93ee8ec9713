"""ReferenceTrajectory.sample: numpy.interp's result bit for bit (the second method), clamped."""
import numpy as np
from parafoil_common.core import ReferenceTrajectory


def test_sample_equals_numpy_interp_bit_for_bit():
    rng = np.random.default_rng(0)
    for _ in range(100):
        n = int(rng.integers(2, 60))
        t = np.cumsum(rng.uniform(0.01, 5.0, n)) + rng.uniform(-100.0, 100.0)
        x, y, h = rng.normal(0, 300, n), rng.normal(0, 300, n), np.cumsum(rng.normal(0, 0.3, n))
        r = rng.normal(0, 0.2, n - 1)
        ref = ReferenceTrajectory(t, x, y, np.zeros(n), h, r, np.zeros(n))
        for q in np.concatenate([rng.uniform(t[0] - 5.0, t[-1] + 5.0, 40), t]):
            tt = float(np.clip(q, t[0], t[-1]))
            k = int(np.clip(np.searchsorted(t, tt, side="right") - 1, 0, n - 2))
            expected = (float(np.interp(tt, t, x)), float(np.interp(tt, t, y)), float(np.interp(tt, t, h)),
                        float(r[k]))
            assert tuple(ref.sample(q)) == expected
