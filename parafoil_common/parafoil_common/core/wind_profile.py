"""Wind known to the guidance: a table altitude -> (east, north) wind, linearly interpolated."""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WindProfile:
    """Horizontal wind (m/s, ENU: the direction the air moves TO) vs altitude (m).

    Outside the table the end values are held (no extrapolation of shear).
    """

    altitude_m: np.ndarray
    east_mps: np.ndarray
    north_mps: np.ndarray

    def __post_init__(self):
        alt = np.atleast_1d(np.asarray(self.altitude_m, dtype=float))
        east = np.atleast_1d(np.asarray(self.east_mps, dtype=float))
        north = np.atleast_1d(np.asarray(self.north_mps, dtype=float))
        if not (alt.shape == east.shape == north.shape) or alt.size == 0:
            raise ValueError("wind: altitude_m, east_mps, north_mps must be non-empty and of equal length")
        if not (np.all(np.isfinite(alt)) and np.all(np.isfinite(east)) and np.all(np.isfinite(north))):
            raise ValueError("wind: all values must be finite")
        if np.any(np.diff(alt) <= 0):
            raise ValueError("wind: altitude_m must be strictly increasing")
        object.__setattr__(self, "altitude_m", alt)
        object.__setattr__(self, "east_mps", east)
        object.__setattr__(self, "north_mps", north)

    @classmethod
    def calm(cls):
        return cls(np.array([0.0]), np.array([0.0]), np.array([0.0]))

    @classmethod
    def constant(cls, east_mps, north_mps):
        return cls(np.array([0.0]), np.array([float(east_mps)]), np.array([float(north_mps)]))

    def __call__(self, z_m):
        """Wind at altitude(s) z: array of shape z.shape + (2,)."""
        if isinstance(z_m, float):   # one altitude, every control step: the same numbers without np.stack
            return np.array([np.interp(z_m, self.altitude_m, self.east_mps),
                             np.interp(z_m, self.altitude_m, self.north_mps)])
        z = np.asarray(z_m, dtype=float)
        e = np.interp(z, self.altitude_m, self.east_mps)
        n = np.interp(z, self.altitude_m, self.north_mps)
        return np.stack([e, n], axis=-1)

    def lagged_in_descent(self, length_m: float, from_m: float) -> "WindProfile":
        """The wind a canopy descending through this profile flies in when its ground velocity
        follows the air's with a first-order lag of length_m of descent (its drag time constant
        times its sink rate): y' = (w - y) / length_m along the descent from from_m, where y starts
        at w (the lag's memory beyond ~10 lengths is nil, so it starts there). Exact for the
        piecewise-linear table (each segment's step in closed form), tabulated at the table's
        breakpoints and every length_m / 4. Above from_m + 10 length_m the table is kept."""
        lam = float(length_m)
        if not (lam > 0.0 and np.isfinite(lam) and np.isfinite(from_m)):
            return self
        top = float(from_m) + 10.0 * lam
        alt = self.altitude_m
        # the table's own breakpoints and a grid of lam / 4 (the lagged wind bends between them)
        grid = np.linspace(0.0, top, int(np.ceil(4.0 * top / lam)) + 1)
        z = np.union1d(alt[(alt > 0.0) & (alt < top)], grid)[::-1]     # descending
        w = self(z)
        y = np.empty_like(w)
        y[0] = w[0]
        d = -np.diff(z)
        e = np.exp(-d / lam)
        g = lam / d * (1.0 - e)
        for i in range(1, z.size):   # segment [z[i-1] -> z[i]], w linear on it
            y[i] = w[i] + (y[i - 1] - w[i - 1]) * e[i - 1] - (w[i] - w[i - 1]) * g[i - 1]
        keep = alt > top
        return WindProfile(np.concatenate([z[::-1], alt[keep]]), np.concatenate([y[::-1, 0], self.east_mps[keep]]),
                           np.concatenate([y[::-1, 1], self.north_mps[keep]]))

    def to_dict(self):
        return {"altitude_m": self.altitude_m.tolist(), "east_mps": self.east_mps.tolist(),
                "north_mps": self.north_mps.tolist()}
