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

    def to_dict(self):
        return {"altitude_m": self.altitude_m.tolist(), "east_mps": self.east_mps.tolist(),
                "north_mps": self.north_mps.tolist()}
