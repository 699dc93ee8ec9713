"""Faults of one drop (issue 16), all unknown to the guidance and control.

Each one happens in practice: GNSS dropouts under the canopy (the antenna shadowed by the canopy
in turns, jamming), a brake line that snags or a winch that stalls, a canopy rigged so that it
turns with zero input, a turn response off the identified one after a canopy change, and
navigation outliers (multipath). The simulator applies them; ``flags`` names the ones a run met.
"""
import math
from dataclasses import dataclass

BRAKE_SIDES = ("left", "right")


@dataclass(frozen=True)
class Faults:
    """Off by default. Altitudes are where a fault starts on the way down (the descent's clock is
    the vehicle's, so an altitude places a fault in the descent for any vehicle)."""

    gnss_outage_s: float = 0.0              # position and velocity unavailable for this long ...
    gnss_outage_altitude_m: float = 0.0     # ... from when the vehicle descends through this altitude
    brake_jam: str = "none"                 # none | left | right: that brake freezes where it is ...
    brake_jam_altitude_m: float = 0.0       # ... when the vehicle descends through this altitude
    rigging_asymmetry: float = 0.0          # constant offset of da = right - left (normalized deflection)
    turn_rate_scale: float = 1.0            # scale of the turn response (the Clda and Cnda derivatives)
    nav_outlier_rate_hz: float = 0.0        # navigation outliers (10-50 m, 10-40 deg) at this mean rate

    def __post_init__(self):
        if self.brake_jam not in ("none",) + BRAKE_SIDES:
            raise ValueError(f"brake_jam must be none|left|right (got {self.brake_jam!r})")
        for name in ("gnss_outage_s", "gnss_outage_altitude_m", "brake_jam_altitude_m", "rigging_asymmetry",
                     "turn_rate_scale", "nav_outlier_rate_hz"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"fault {name} must be finite")
        if self.gnss_outage_s < 0 or self.nav_outlier_rate_hz < 0 or self.turn_rate_scale <= 0:
            raise ValueError("faults: gnss_outage_s and nav_outlier_rate_hz must be >= 0, turn_rate_scale > 0")

    @property
    def any(self):
        return self != Faults()


# outlier sizes (the issue's): multipath-like jumps of the position fix, and of the heading
OUTLIER_POSITION_M = (10.0, 50.0)
OUTLIER_HEADING_RAD = (math.radians(10.0), math.radians(40.0))
