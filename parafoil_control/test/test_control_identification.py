"""The identification manoeuvre's first step on a kinematic first-order turn (no plant): it ends
facing the target in the air mass however slow the canopy turns, but not when the target lies
inside the turn's circle, where the bearing turns with the vehicle."""
import math

import pytest
from parafoil_common.core import WindProfile, wrap_pi
from parafoil_control.core import TrackingController, identification
from parafoil_control.core.identification import TurnIdentification


def _fly(gain_rps, bearing_of, distance_m, tau_s=1.0, dt=0.1):
    """Heading history and the time the first step ended; bearing_of(heading) -> bearing error."""
    ident, psi, rate, t, first_end = TurnIdentification(), 0.0, 0.0, 0.0, None
    while not ident.done and t < 300.0:
        da = ident.command(t, rate, 17.0, 7.5, bearing_of(psi), distance_m)
        if da is None:
            break
        if ident.phase not in ("lead", "first", "face") and first_end is None:   # the turn towards it is over
            first_end = (t, bearing_of(psi))
        rate += (-gain_rps * da - rate) * (1.0 - math.exp(-dt / tau_s))     # + da = right turn
        psi += rate * dt
        t += dt
    return first_end


def test_slow_canopy_faces_a_far_target_before_the_second_step():
    # 0.12 rad/s at full travel: 140 deg (170 less the 30-deg window) take ~20 s after the settled
    # half-travel step, longer than MAX_STEP_S in all
    t_end, bearing_error = _fly(0.12, lambda psi: wrap_pi(math.radians(170.0) - psi), 5000.0)
    assert t_end > identification.LEAD_S + identification.MAX_STEP_S
    assert abs(bearing_error) < identification.TOWARDS_RAD + 0.1


def test_the_turn_towards_the_target_uses_all_the_travel(monkeypatch):
    """The face phase turns at full travel: the 170-deg turn ends in a little over half the time it
    takes at the step's half travel (the settled half-travel step comes first in both)."""
    full, _ = _fly(0.12, lambda psi: wrap_pi(math.radians(170.0) - psi), 5000.0)
    monkeypatch.setattr(identification, "FACE_AMPLITUDE", identification.AMPLITUDE)
    half, _ = _fly(0.12, lambda psi: wrap_pi(math.radians(170.0) - psi), 5000.0)
    assert full < 0.65 * half


def test_target_inside_the_turn_circle_ends_the_step_at_the_cap():
    # the bearing turns with the vehicle (error held at 100 deg), 100 m away: inside 2 V / rate
    t_end, _ = _fly(0.12, lambda psi: math.radians(100.0), 100.0)
    assert t_end <= identification.LEAD_S + identification.MAX_STEP_S + 0.2


def test_air_offset_removes_the_drift_of_the_descent():
    # constant wind 5 m/s east, 7.5 m/s sink from 750 m: 100 s of drift, 500 m east
    dx, dy = TrackingController._air_offset(0.0, 0.0, 750.0, 7.5, WindProfile.constant(5.0, 0.0), (1000.0, 0.0))
    assert (dx, dy) == pytest.approx((500.0, 0.0), abs=1e-6)
