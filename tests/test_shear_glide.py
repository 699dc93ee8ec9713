"""The glide in a wind gradient (parafoil_guidance core/model.py ShearGlide) against the 6-DOF
plant: flown straight into a power-law headwind that weakens towards the ground, the plant sinks
faster than in still air by the factor 1 / (1 + V_a . w'(z) / g) the guidance plans with."""
import dataclasses
import math

import numpy as np
import pytest
from parafoil_guidance.core.model import shear_denominator
from parafoil_sim.core.scenario import FlightConditions, build_sim, truth_wind


def _fly(fc, heading_rad):
    sim = build_sim(dataclasses.replace(fc, heading_rad=heading_rad), truth_wind(fc))
    out = []
    while sim.touchdown is None:
        sim.step(0.2, 0.2, 0.1)
        tr = sim.truth()
        out.append((tr["position_m"][2], -tr["velocity_mps"][2], *tr["velocity_mps"][:2]))
    return np.array(out)


@pytest.mark.parametrize("vehicle", ["heavy", "snowflake"])
def test_plant_sinks_as_the_shear_glide_says(vehicle):
    fc = FlightConditions(vehicle=vehicle, turbulence="none", z_m=400.0, wind_speed_mps=5.0,
                          wind_from_rad=0.0, shear_exponent=0.15, seed=1)
    wind = truth_wind(fc)
    calm = _fly(dataclasses.replace(fc, wind_speed_mps=0.0), 0.0)
    into = _fly(fc, 0.0)                 # heading east, into the wind from the east
    for z in (40.0, 20.0, 8.0):          # steady in the lowest segment of the profile (below 100 m)
        still = calm[np.argmin(abs(calm[:, 0] - z)), 1]
        row = into[np.argmin(abs(into[:, 0] - z))]
        air = row[2:4] - wind(z)
        predicted = still / float(shear_denominator(air, wind, z))
        assert row[1] == pytest.approx(predicted, rel=0.015)
        assert row[1] > still * (1.0 + 0.5 * (predicted / still - 1.0))   # the effect is there
    assert math.isfinite(predicted)


@pytest.mark.parametrize("vehicle", ["heavy", "snowflake"])
def test_downwind_the_plant_sinks_slower_as_the_shear_glide_says(vehicle):
    """The other sign, which replans now plan with above the final approach (shear_glide_headings):
    flown downwind through a wind that weakens towards the ground, the plant gains airspeed from
    the gradient and sinks slower than in still air, by the same factor."""
    fc = FlightConditions(vehicle=vehicle, turbulence="none", z_m=400.0, wind_speed_mps=5.0,
                          wind_from_rad=0.0, shear_exponent=0.15, seed=1)
    wind = truth_wind(fc)
    calm = _fly(dataclasses.replace(fc, wind_speed_mps=0.0), math.pi)
    down = _fly(fc, math.pi)             # heading west, with the wind from the east
    for z in (40.0, 20.0, 8.0):
        still = calm[np.argmin(abs(calm[:, 0] - z)), 1]
        row = down[np.argmin(abs(down[:, 0] - z))]
        air = row[2:4] - wind(z)
        predicted = still / float(shear_denominator(air, wind, z))
        assert predicted < still
        assert row[1] == pytest.approx(predicted, rel=0.015)
        assert row[1] < still * (1.0 - 0.5 * (1.0 - predicted / still))   # the effect is there
