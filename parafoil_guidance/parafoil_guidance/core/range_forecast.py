"""How much the range forecast moves between replans: the spread behind the plans' reach margin.

Each plan flies the measured airspeed V for the time to go T at the measured sink rate, so it
forecasts an air path R = V T for the rest of the descent (V at the current density; the paper's
density law scales it on the way down, and a forecast made higher up is compared at the density
of the newer one, so a steady glide has no jump). The next replan forecasts again, from
fresh measurements. In still air the two agree (R falls by exactly the path flown in between); in
turbulence they do not: the filtered sink and airspeed follow the gusts, and R jumps by a few
percent. The jumps cost range one way only. A surplus a plan sees is spent in turns at once, while
a deficit seen at the next replan cannot be recovered, since the canopy has no faster glide to
fly. The replanner therefore plans with V (1 - n sigma), where sigma is the RMS fractional jump
measured on this flight: a reserve as large as the forecast's own error. Each jump weighs as much
as the path it forecast, so the last seconds' forecasts, whose small time to go turns a fraction
of a second into percent, do not set the reserve of the whole flight. No vehicle enters: sigma is
a fraction of the vehicle's own forecast, and samples are taken once per replan period (a fixed
number of turns of the vehicle).
"""
import math

from .atmosphere import density_kgpm3


class RangeForecastSpread:
    """Path-weighted RMS of ln(R_new / R_predicted) between consecutive forecasts at least
    min_interval_s apart. R_predicted is the older forecast's path left at the newer time and
    altitude: V_old sqrt(rho(z_old) / rho(z_new)) (T_old - elapsed), also each sample's weight. The
    RMS starts from zero with PRIOR_SAMPLES mean samples' weight, so one early jump does not set it."""

    PRIOR_SAMPLES = 2.0

    def __init__(self):
        self.reset()

    def reset(self):
        self._last = None            # (t_s, z_m, airspeed_mps, time_to_go_s) of the forecast compared against
        self._sum_sq, self._sum_w, self.samples = 0.0, 0.0, 0   # sum of w jump^2, sum of w (m), count

    @property
    def rms(self) -> float:
        """The RMS fractional jump (dimensionless; 0 before any sample)."""
        if not self.samples:
            return 0.0
        return math.sqrt(self._sum_sq / (self._sum_w * (1.0 + self.PRIOR_SAMPLES / self.samples)))

    def update(self, t_s: float, z_m: float, airspeed_mps: float, time_to_go_s: float, min_interval_s: float):
        """A new forecast (the airspeed and time to go a plan is made with). Returns the sample
        ln(R_new / R_predicted), or None when no sample is taken: the first forecast, one closer
        than min_interval_s to the last (a forced replan), or a time to go under 1 s."""
        if not all(map(math.isfinite, (t_s, z_m, airspeed_mps, time_to_go_s))) or airspeed_mps <= 0.0:
            return None
        if self._last is None:
            self._last = (t_s, z_m, airspeed_mps, time_to_go_s)
            return None
        t0, z0, v0, go0 = self._last
        elapsed = t_s - t0
        if elapsed < min_interval_s:
            return None
        self._last = (t_s, z_m, airspeed_mps, time_to_go_s)
        left = go0 - elapsed
        if left <= 1.0 or time_to_go_s <= 1.0:
            return None
        v_pred = v0 * math.sqrt(float(density_kgpm3(z0)) / float(density_kgpm3(z_m)))
        jump = math.log(airspeed_mps / v_pred) + math.log(time_to_go_s / left)
        weight = v_pred * left
        self._sum_sq += weight * jump * jump
        self._sum_w += weight
        self.samples += 1
        return jump
