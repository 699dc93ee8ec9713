"""Truth plant against independent expectations: published trim, physics invariants, ISA table."""
import math

import numpy as np
import pytest
from parafoil_sim.core.dynamics.sixdof import SixDofModel, quat_from_euler, rotation_matrix
from parafoil_sim.core.environment import atmosphere
from parafoil_sim.core.environment.wind import TurbulenceSettings
from parafoil_sim.core.simulator import InitialState, SimConfig, Simulator
from parafoil_sim.core.vehicle import load_vehicle
from parafoil_sim.core.vehicle.parameters import VehicleError, parse_vehicle


def steady(vehicle="snowflake", left=0.0, right=0.0, seconds=40.0):
    sim = Simulator(SimConfig(vehicle=load_vehicle(vehicle), turbulence=TurbulenceSettings(level="none"),
                              initial=InitialState(z_m=3000.0)))
    sim.step(left, right, seconds)
    tr = sim.truth()
    v = tr["velocity_mps"]
    return sim, math.hypot(v[0], v[1]), -v[2], tr


def test_trim_glide_matches_published_snowflake():
    sim, horiz, sink, tr = steady()
    airspeed = math.hypot(horiz, sink)
    # Yakimenko 2015 Table 5.3: ~7.3 m/s (sea level): compare the equivalent airspeed
    eas = airspeed * math.sqrt(atmosphere.density_kgpm3(tr["position_m"][2]) / 1.225)
    assert eas == pytest.approx(7.3, rel=0.10)
    # glide ratio = L/D of the coefficient polar at the simulated trim angle of attack
    vp = sim.vehicle
    a = vp.aero
    gamma = math.atan2(sink, horiz)
    alpha = tr["pitch_rad"] + gamma + vp.rigging_angle_rad
    ld = (a["CL0"] + a["CLa"] * alpha) / (a["CD0"] + a["CDa2"] * alpha ** 2)
    assert horiz / sink == pytest.approx(ld, rel=0.10)
    # the heavy set: same coefficients, so the same glide ratio, speed ~ sqrt(wing loading)
    _, h2, s2, _ = steady("heavy")
    assert h2 / s2 == pytest.approx(horiz / sink, rel=0.10)
    expect = airspeed * math.sqrt((1555.0 / 100.0) / (2.4 / 1.0))
    assert math.hypot(h2, s2) == pytest.approx(expect, rel=0.10)


@pytest.mark.parametrize("from_rad", [0.0, math.pi / 2, math.pi, -math.pi / 4])
def test_uniform_wind_does_not_change_flight_relative_to_air(from_rad):
    """Galilean invariance: in a uniform steady wind the air-relative trim equals the still-air
    trim, the heading does not weathervane, and ground velocity = air velocity + wind."""
    from parafoil_common.core import WindProfile

    def fly(wind_en):
        sim = Simulator(SimConfig(turbulence=TurbulenceSettings(level="none"), initial=InitialState(z_m=3000.0),
                                  wind_profile=WindProfile.constant(*wind_en)))
        sim.step(0.3, 0.1, 40.0)
        tr = sim.truth()
        return tr["velocity_mps"] - np.r_[wind_en, 0.0], tr
    still, tr0 = fly((0.0, 0.0))
    w = 6.0 * np.array([math.cos(from_rad + math.pi), math.sin(from_rad + math.pi)])
    air, tr1 = fly(w)
    np.testing.assert_allclose(air, still, atol=1e-6)
    assert tr1["heading_rad"] == pytest.approx(tr0["heading_rad"], abs=1e-6)
    np.testing.assert_allclose(tr1["position_m"][:2] - tr0["position_m"][:2], w * 40.0, atol=1e-4)


def test_turn_rate_monotone_and_saturates():
    rates = []
    for da in (0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5):
        sim, *_ = steady(right=da, seconds=30.0)
        rates.append(-sim.truth()["yaw_rate_rps"])  # right brake: clockwise (heading decreases)
    assert rates[0] == pytest.approx(0.0, abs=1e-3)
    assert all(b > a for a, b in zip(rates[:-2], rates[1:-1]))
    assert rates[-1] == pytest.approx(rates[-2], abs=1e-6)  # command above 1 saturates


@pytest.mark.parametrize("name", ["snowflake", "heavy"])
def test_a_steady_glide_is_density_similar(name):
    """Every force but weight scales with rho V^2 once the apparent mass scales with rho (it is air
    moved with the canopy), so a steady glide keeps its attitude and glide ratio, and airspeed and
    sink both scale as sqrt(rho0 / rho) (ISA truth density). With the apparent mass held at its
    sea-level value the trim drifted with altitude and this failed (docs/history.md)."""
    sim = Simulator(SimConfig(vehicle=load_vehicle(name), turbulence=TurbulenceSettings(level="none"),
                              initial=InitialState(z_m=1300.0)))
    for _ in range(120):                   # settle on the trim glide in 0.5 s holds
        sim.step(0.2, 0.2, 0.5)
    rows = []
    while sim.truth()["position_m"][2] > 60.0:
        tr = sim.truth()
        v = tr["velocity_mps"]
        rows.append((tr["position_m"][2], math.hypot(v[0], v[1]), -v[2]))
        sim.step(0.2, 0.2, 0.5)
    (z0, v0, w0), (z1, v1, w1) = rows[0], rows[-1]
    law = math.sqrt(atmosphere.density_kgpm3(z0) / atmosphere.density_kgpm3(z1))
    assert z0 - z1 > 400.0 and law < 0.975
    assert v1 / v0 == pytest.approx(law, abs=5e-4)
    assert w1 / w0 == pytest.approx(law, abs=5e-4)


def test_free_fall_closed_form():
    vp = load_vehicle("snowflake")
    m = SixDofModel(vp, aero_enabled=False, apparent_mass_enabled=False)
    s = [0.0, 0.0, -1000.0, 3.0, 0.0, 0.0, *quat_from_euler(0.0, 0.0, 0.0), 0.0, 0.0, 0.0]
    for _ in range(500):
        s = m.rk4(s, 0.01, (0.0, 0.0, 0.0), 1.2, 0.0, 0.0)
    t = 5.0
    assert s[2] == pytest.approx(-1000.0 + 0.5 * 9.80665 * t * t, abs=1e-6)
    assert s[0] == pytest.approx(3.0 * t, abs=1e-9)
    assert s[5] == pytest.approx(9.80665 * t, abs=1e-9)


def test_torque_free_motion_conserves_energy_and_momentum():
    vp = load_vehicle("snowflake")
    m = SixDofModel(vp, aero_enabled=False, gravity_enabled=False)  # apparent mass kept (Kirchhoff)
    s = [0.0, 0.0, 0.0, 2.0, 0.3, -0.5, *quat_from_euler(0.1, 0.2, 0.3), 0.8, -0.4, 1.1]

    def inertial(s):
        P = m.momenta(s)
        R = rotation_matrix(*s[6:10])
        Pi, Hi = R @ P[:3], R @ P[3:]
        return Pi, Hi + np.cross(np.array(s[0:3]), Pi)

    e0, (P0, H0) = m.kinetic_energy(s), inertial(s)
    for _ in range(2000):
        s = m.rk4(s, 0.005, (0.0, 0.0, 0.0), 1.2, 0.0, 0.0)
    P1, H1 = inertial(s)
    assert m.kinetic_energy(s) == pytest.approx(e0, rel=1e-6)
    assert np.allclose(P1, P0, rtol=0, atol=1e-6 * np.linalg.norm(P0))
    assert np.allclose(H1, H0, rtol=0, atol=1e-6 * np.linalg.norm(H0))


@pytest.mark.parametrize("h,rho", [(0.0, 1.2250), (500.0, 1.1673), (1000.0, 1.1117), (2000.0, 1.0066),
                                   (5000.0, 0.73643)])
def test_isa_density_table(h, rho):
    # U.S. Standard Atmosphere 1976, tabulated densities
    assert atmosphere.density_kgpm3(h) == pytest.approx(rho, rel=2e-4)


def test_identical_seeds_identical_runs():
    def run(seed):
        from parafoil_sim.core.environment.wind import power_law_profile
        sim = Simulator(SimConfig(wind_profile=power_law_profile(4.0, 1.0), seed=seed,
                                  initial=InitialState(z_m=200.0)))
        out = [sim.step(0.1, 0.3, 0.5).position_m for _ in range(40)]
        return np.array(out)

    assert np.array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


def test_touchdown_is_interpolated_to_ground():
    sim = Simulator(SimConfig(initial=InitialState(z_m=30.0), turbulence=TurbulenceSettings(level="none")))
    while sim.touchdown is None:
        sim.step(0.0, 0.0, 0.1)
    td = sim.touchdown
    assert abs(td.position_m[2]) < 1e-9
    assert td.velocity_mps[2] < 0
    assert sim.t == pytest.approx(td.t)


def test_vehicle_validation_errors():
    import copy

    import yaml
    from parafoil_sim.core.vehicle.parameters import DATA_DIR
    base = yaml.safe_load(open(f"{DATA_DIR}/snowflake.yaml"))
    for mutate, msg in [(lambda d: d.pop("mass_kg"), "missing 'mass_kg'"),
                        (lambda d: d.update(mass_kg=-1.0), "must be > 0"),
                        (lambda d: d.update(area_m2=float("nan")), "finite"),
                        (lambda d: d["aero"].pop("Cnr"), "missing 'Cnr'"),
                        (lambda d: d.update(inertia_kgm2=[[1, 0, 0], [0, -1, 0], [0, 0, 1]]), "positive definite")]:
        d = copy.deepcopy(base)
        mutate(d)
        with pytest.raises(VehicleError, match=msg):
            parse_vehicle(d)


@pytest.mark.parametrize("name, k, mass_kg, keys, rel", [
    # medium.yaml states every field below as the rule's value to 3 significant digits
    ("medium", 5.48, 200.0, ("span_m", "chord_m", "area_m2", "max_brake_m", "inertia_kgm2", "apparent_mass_kg",
                             "apparent_inertia_kgm2", "cg_to_canopy_m"), 0.005),
    # heavy.yaml: the published span sets k; its published area and chord are not the rule's, and its
    # apparent inertia is rounded to 2-3 digits
    ("heavy", 14.3 / 1.35, 1555.0, ("span_m", "max_brake_m", "inertia_kgm2", "apparent_mass_kg",
                                    "apparent_inertia_kgm2", "cg_to_canopy_m"), 0.02)])
def test_geometric_scaling_of_the_snowflake_gives_the_bundled_files_it_made(name, k, mass_kg, keys, rel):
    from parafoil_sim.core.vehicle import geometric_scaling, read_vehicle_file
    scaled = geometric_scaling(read_vehicle_file("snowflake"), k, mass_kg, name)
    bundled = read_vehicle_file(name)
    for key in keys:
        np.testing.assert_allclose(np.array(scaled[key], float), np.array(bundled[key], float), rtol=rel, atol=1e-9,
                                   err_msg=key)
    v = parse_vehicle(scaled)     # a valid vehicle: SPD inertia, positive sizes
    assert v.mass_kg == mass_kg and v.published_trim_airspeed_mps is None
    with pytest.raises(VehicleError, match="must be > 0"):
        geometric_scaling(read_vehicle_file("snowflake"), 0.0, mass_kg, name)


def test_turbulent_flight_depends_smoothly_on_the_commands():
    """A 1e-12 change of one brake command must stay a ~1e-12 m change of the flight, turbulence or
    not (the gust filters' noise covariance was once a difference of two ~1/4 terms equal to
    ~h^3/3: its rounding noise turned this into 2e-7 m after 6 s)."""
    from parafoil_common.core import WindProfile

    def fly(eps):
        sim = Simulator(SimConfig(vehicle=load_vehicle("snowflake"), turbulence=TurbulenceSettings(level="light"),
                                  wind_profile=WindProfile(np.array([0.0, 1000.0]), np.array([-2.0, -3.0]),
                                                           np.array([0.5, 1.0])),
                                  initial=InitialState(0.0, 0.0, 500.0, 0.0), seed=1))
        for k in range(60):
            sim.step(0.2 + 0.1 * math.sin(0.5 * sim.t) + (eps if k == 1 else 0.0), 0.2, 0.1)
        return np.array(sim.truth()["position_m"])

    assert np.linalg.norm(fly(1e-12) - fly(0.0)) < 1e-9


@pytest.mark.parametrize("turbulence", ["light", "none"])
def test_compiled_plant_agrees_with_the_reference_path_over_a_flight(turbulence):
    """The numba inner loop (core/fast_plant.py) against the pure-Python reference: the same flight
    to touchdown, with turbulence, shear and changing brakes, to 1e-9 relative at every step."""
    from parafoil_sim.core import fast_plant
    from parafoil_sim.core.environment.wind import power_law_profile
    if not fast_plant.AVAILABLE:
        pytest.skip("numba not installed")   # pragma: no cover - a declared dependency

    def fly(compiled):
        sim = Simulator(SimConfig(wind_profile=power_law_profile(3.0, 0.5), initial=InitialState(z_m=150.0),
                                  turbulence=TurbulenceSettings(level=turbulence), seed=11, compiled=compiled))
        rows, k = [], 0
        while sim.touchdown is None and k < 2000:
            nav = sim.step(0.1 + 0.3 * ((k // 37) % 2), 0.2 + 0.1 * ((k // 23) % 3), 0.1)
            rows.append([*sim.state, sim.t, *sim.brakes, *sim.wind.gust_enu, *nav.position_m, nav.heading_rad])
            k += 1
        td = sim.touchdown
        return np.array(rows), np.array([td.t, *td.position_m, *td.velocity_mps, td.heading_rad])

    ref, ref_td = fly(False)
    fast, fast_td = fly(True)
    assert ref.shape == fast.shape and len(ref) > 300
    scale = np.maximum(np.abs(ref), 1.0)
    assert np.max(np.abs(fast - ref) / scale) < 1e-9
    assert np.max(np.abs(fast_td - ref_td) / np.maximum(np.abs(ref_td), 1.0)) < 1e-9
