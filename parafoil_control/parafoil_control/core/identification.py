"""The identification manoeuvre after canopy opening (issue 14): what the vehicle turns like, so
that every vehicle-dependent G&C setting can be derived from it (parafoil_common VehicleScales).

A straight second, a step of half the asymmetric travel turning towards the target in the air
mass, held until the turn rate settles; if the heading is not yet within 30 deg of that bearing,
all the travel until it is ("face": however long that takes at the settled turn rate, since a
heavy canopy released facing away from the target in a strong wind loses its reach for every
second it flies away, twice as many at half the rate; a turn that does not turn, or a target
inside the turn's circle, ends it MAX_STEP_S after the step began), then half the travel again
until settled ("hold": every brake change of the record stays the size of the steps, so an
actuator's rate limit weighs in the fitted lag as before), the same step the other way, held
until settled, and straight flight until the turn rate has settled again (the glide the guidance
then measures is a straight one); then one fit of a first-order turn response
(fit_turn_response) over the whole record. The two steps are the same size and opposite, so
the fit sees the same turn either way (the trim turn rate is what differs). Amplitudes are
fractions of the brake travel and the step lengths follow the measured response, so nothing in
it belongs to one vehicle: a small canopy settles in about a second, a heavy one in a few.
"""
import math

import numpy as np
from parafoil_common.core.vehicle_scales import VehicleScales, fit_turn_response

AMPLITUDE = 0.5        # asymmetric brake of each step, fraction of the travel (normalized)
FACE_AMPLITUDE = 1.0   # ... of the turn towards the target between the first step and its hold
LEAD_S = 1.0           # straight flight before the first step (s)
MIN_STEP_S = 3.0       # each step lasts at least this long (s)
MAX_STEP_S = 20.0      # a step that never settles (gusts, no authority) ends here (s); the first
                       # step goes on while it turns towards a target it can face (_turning_towards)
SETTLED = 0.1          # settled: the mean turn rate over the last third of the step differs from the
                       # middle third's by less than this fraction of the change the step made
MIN_GAIN_RPS = 1e-3    # a vehicle that does not turn at all is reported with this gain (then a log)
TOWARDS_RAD = math.radians(30.0)   # the first step ends only once the heading is this close to the target
NEXT = {"hold": "second", "second": "recover", "recover": "done"}   # phases that end once settled


class TurnIdentification:
    """Brake commands of the manoeuvre, sample by sample; ``result`` once it is over."""

    def __init__(self):
        self.phase = "lead"            # lead -> first [-> face -> hold] -> second -> recover -> done
        self.sign = 1.0                # the first step's deflection sign (+ = right turn)
        self.t0 = None
        self.t_phase = None
        self.t_first = None            # when the first step began: its MAX_STEP_S cap runs from here
        self.samples = []              # (t, da commanded, yaw rate, horizontal airspeed, sink rate)
        self.result: VehicleScales | None = None
        self.rms_residual_rps = math.nan

    @property
    def done(self) -> bool:
        return self.result is not None

    def _mean(self, t_from, t_to):
        r = [s[2] for s in self.samples if t_from < s[0] <= t_to]
        return float(np.mean(r)) if r else math.nan

    def _turning_towards(self, t, bearing_error_rad, distance_m, airspeed_mps):
        """The turn towards the target (first step or face) may go on: it turns towards it at a
        settled rate, the target lies outside the turn's circle (inside it the bearing turns with
        the vehicle, and circling there costs no reach), and the time to face it at that rate (at
        most half a turn, from the first step's start) has not run out yet."""
        held = t - self.t_first
        rate = self._mean(t - min((t - self.t_phase) / 3.0, 1.0), t)
        if not all(math.isfinite(v) for v in (rate, bearing_error_rad, distance_m, airspeed_mps)) \
                or abs(rate) < MIN_GAIN_RPS or rate * bearing_error_rad <= 0.0:
            return False
        return distance_m > 2.0 * airspeed_mps / abs(rate) and held < MAX_STEP_S + math.pi / abs(rate)

    def _first_step_done(self, t, bearing_error_rad, distance_m, airspeed_mps):
        """The turn towards the target (first step, then face) ends facing the target (or with no
        bearing to face), or MAX_STEP_S after it began unless it is still turning towards a target it
        can face."""
        if not math.isfinite(bearing_error_rad) or abs(bearing_error_rad) < TOWARDS_RAD:
            return True
        return t - self.t_first >= MAX_STEP_S and not self._turning_towards(t, bearing_error_rad, distance_m,
                                                                            airspeed_mps)

    def _settled(self, t):
        held = t - self.t_phase
        if held >= MAX_STEP_S:
            return True
        if held < MIN_STEP_S:
            return False
        third = held / 3.0      # windows that grow with the step: a slow response waits for itself
        before = self._mean(self.t_phase - min(third, 1.0), self.t_phase)
        w0, w1 = self._mean(t - 2 * third, t - third), self._mean(t - third, t)
        return abs(w1 - w0) < SETTLED * abs(w1 - before)

    def _deflection(self):
        return {"lead": 0.0, "first": self.sign * AMPLITUDE, "face": self.sign * FACE_AMPLITUDE,
                "hold": self.sign * AMPLITUDE, "second": -self.sign * AMPLITUDE, "recover": 0.0}[self.phase]

    def command(self, t, yaw_rate_rps, airspeed_mps, sink_rate_mps, bearing_error_rad=math.nan,
                distance_m=math.nan):
        """The asymmetric brake to fly now (+ = right turn), or None once the manoeuvre is over.
        bearing_error_rad: the target's bearing minus the heading (+ = target to the left), NaN if
        unknown; distance_m: how far it is (both in the air mass: TrackingController._air_offset).
        Non-finite samples are skipped (the last command stands)."""
        if self.done:
            return None
        da_now = self._deflection()
        if not all(math.isfinite(v) for v in (t, yaw_rate_rps, airspeed_mps, sink_rate_mps)):
            return da_now
        if self.t0 is None:
            self.t0 = self.t_phase = t
        def facing():
            return self._first_step_done(t, bearing_error_rad, distance_m, airspeed_mps)

        if self.phase == "lead" and t - self.t_phase >= LEAD_S:
            self.phase, self.t_phase, self.t_first = "first", t, t
            self.sign = -1.0 if math.isfinite(bearing_error_rad) and bearing_error_rad > 0.0 else 1.0
        elif self.phase == "first" and self._settled(t):
            self.phase, self.t_phase = ("second" if facing() else "face"), t
        elif self.phase == "face" and facing():
            self.phase, self.t_phase = "hold", t
        elif self.phase in NEXT and self._settled(t):
            if NEXT[self.phase] == "done":
                self._finish()
                return None
            self.phase, self.t_phase = NEXT[self.phase], t
        da = self._deflection()
        # the yaw rate measured now answers the commands before it (first_order's one-step lag)
        self.samples.append((t, da, yaw_rate_rps, airspeed_mps, sink_rate_mps))
        return da

    def _finish(self):
        t, da, r, v, w = (np.array(c) for c in zip(*self.samples))
        k, b, tau, rms = fit_turn_response(t, da, r)
        self.rms_residual_rps = rms
        self.result = VehicleScales(turn_gain_rps=max(k, MIN_GAIN_RPS), turn_bias_rps=b,
                                    turn_time_constant_s=tau, speed_mps=float(np.mean(v)),
                                    sink_rate_mps=float(np.mean(w)), identified_at_s=float(t[-1]))
