"""The landing cone (core/scenario.py) against the 6-DOF plant gliding through the same wind."""
import math

import pytest
from parafoil_sim.core.scenario import FlightConditions, build_sim, landing_cone, truth_wind


def test_landing_cone_is_calm_air_glide_disc():
    """Without wind the cone is a disc about the target of the glide ratio times the height."""
    scn = FlightConditions(vehicle="snowflake", z_m=300.0, wind_speed_mps=0.0)
    cone = landing_cone("snowflake", 300.0, truth_wind(scn), 0.2)
    assert cone.drift_m == pytest.approx((0.0, 0.0), abs=1e-9)
    for bearing in (0.0, 1.0, -2.5):
        assert cone.distance_to_edge_m(bearing) == pytest.approx(cone.air_path_m)
        assert cone.distance_to_edge_m(bearing, spare=0.25) == pytest.approx(0.75 * cone.air_path_m)


@pytest.mark.parametrize("vehicle,z_m,wind_mps", [("snowflake", 400.0, 3.0), ("heavy", 600.0, 6.0)])
def test_a_release_on_the_cone_edge_glides_onto_the_target(vehicle, z_m, wind_mps):
    """Released on the cone's edge, heading (in the air mass) where the cone says, and gliding
    straight at the trim through a sheared, veering wind, the plant lands on the target and takes the
    cone's descent time. Allowed: 2 % of the air path and 3 % of the time, what the release
    transient (the plant starts at 0.9 of its trim speed) and the glide's change in the wind
    gradient add to the cone's steady glide (measured: 0.3 % and 0.6 % on the Snowflake, up to 1.5 %
    and 2.1 % on the heavy canopy flying downwind)."""
    kw = dict(vehicle=vehicle, z_m=z_m, wind_speed_mps=wind_mps, wind_from_rad=0.7, shear_exponent=0.15,
              veer_rad_per_km=0.3, turbulence="none")
    cone = landing_cone(vehicle, z_m, truth_wind(FlightConditions(**kw)), 0.2)
    assert math.hypot(*cone.drift_m) > 0.3 * cone.air_path_m          # a wind that shapes the cone
    edges = [cone.distance_to_edge_m(b) for b in (0.0, 4.0)]
    assert edges[0] > cone.air_path_m > edges[1] > 0.0                 # long upwind, short downwind
    for bearing, d in zip((0.0, 4.0), edges):
        px, py = d * math.cos(bearing), d * math.sin(bearing)
        air = (-(px + cone.drift_m[0]), -(py + cone.drift_m[1]))
        scn = FlightConditions(**kw, x_m=px, y_m=py, heading_rad=math.atan2(air[1], air[0]))
        sim = build_sim(scn, truth_wind(scn))
        while sim.touchdown is None and sim.t < 3.0 * cone.descent_s:
            sim.step(0.2, 0.2, 1.0)
        x, y = sim.touchdown.position_m[:2]
        assert math.hypot(x, y) < 0.02 * cone.air_path_m, (bearing, x, y)
        assert sim.t == pytest.approx(cone.descent_s, rel=0.03)
