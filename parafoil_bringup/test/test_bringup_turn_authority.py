"""benchmarks/turn_authority.py: the scaled airframe is a valid vehicle whose plant turns faster by
the factor (a steady turn at small bank is linear in the yaw control derivative), and nothing
else of the vehicle changes."""
import pytest
from parafoil_control.core.tracking import mix_brakes
from parafoil_sim.core.scenario import steady_flight
from parafoil_sim.core.vehicle import parse_vehicle, read_vehicle_file


@pytest.fixture
def turn_authority(load_script):
    return load_script("benchmarks/turn_authority.py")


def test_scaled_vehicle_changes_only_the_asymmetric_brake_derivatives(turn_authority):
    base = read_vehicle_file("heavy")
    v = turn_authority.scaled_vehicle(base, 2.0)
    assert v["aero"]["Cnda"] == 2.0 * base["aero"]["Cnda"] and v["aero"]["Clda"] == 2.0 * base["aero"]["Clda"]
    for key in base:
        if key not in ("aero", "name"):
            assert v[key] == base[key]
    assert {k: x for k, x in v["aero"].items() if k not in ("Cnda", "Clda")} == \
        {k: x for k, x in base["aero"].items() if k not in ("Cnda", "Clda")}
    assert base["aero"]["Cnda"] == 0.0115      # the base dict is not modified


def test_scaled_vehicle_turns_faster_by_the_factor_on_the_plant(turn_authority):
    base = read_vehicle_file("heavy")
    left, right = mix_brakes(0.2, 0.4)       # the trim brake, a small steady turn (bank ~5 deg)
    rate = [steady_flight(parse_vehicle(v), left, right)[0] for v in (base, turn_authority.scaled_vehicle(base, 2.0))]
    assert rate[1] / rate[0] == pytest.approx(2.0, rel=0.05)
