"""A vehicle is a file: bundled names and vehicle YAML paths work everywhere, and a bad file is one
clear line with exit code 2 (sim node, vehicle_tables, montecarlo, land), never a traceback."""
import os
import subprocess
import sys

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROS2 = os.path.join(ROOT, "tools", "bin", "ros2")
SNOWFLAKE = os.path.join(ROOT, "parafoil_sim", "parafoil_sim", "core", "vehicle", "data", "snowflake.yaml")
needs_ws = pytest.mark.skipif(not os.environ.get("AMENT_PREFIX_PATH"), reason="needs `source env.sh`")


def _variant(tmp_path, name, mutate):
    d = yaml.safe_load(open(SNOWFLAKE))
    mutate(d)
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(d))
    return str(p)


BAD = {
    "missing_key": (lambda d: d.pop("mass_kg"), "missing 'mass_kg'"),
    "negative_mass": (lambda d: d.update(mass_kg=-2.0), "'mass_kg' must be > 0"),
    "not_spd": (lambda d: d.update(inertia_kgm2=[[1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]]), "positive definite"),
}


def _bad_files(tmp_path):
    files = {k: (_variant(tmp_path, k, m), msg) for k, (m, msg) in BAD.items()}
    files["no_such_file"] = (str(tmp_path / "nope.yaml"), "neither a bundled vehicle")
    return files


def _one_clean_line(r, msg):
    err = r.stderr + r.stdout
    assert r.returncode == 2, err
    assert msg in err and "Traceback" not in err, err


def test_vehicle_tables_takes_a_path_and_names_its_png_after_the_vehicle(tmp_path):
    path = _variant(tmp_path, "my_canopy", lambda d: d.update(name="test canopy/v2"))
    r = subprocess.run([sys.executable, "-m", "parafoil_sim.vehicle_tables", "--vehicles", path, "--out",
                        str(tmp_path / "png")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert os.listdir(tmp_path / "png") == ["vehicle_test_canopy_v2.png"]


@pytest.mark.parametrize("case", sorted(BAD) + ["no_such_file"])
def test_bad_vehicle_file_is_one_clear_error(tmp_path, case):
    path, msg = _bad_files(tmp_path)[case]
    r = subprocess.run([sys.executable, "-m", "parafoil_sim.vehicle_tables", "--vehicles", path, "--out",
                        str(tmp_path / "png")], capture_output=True, text=True, timeout=120)
    _one_clean_line(r, msg)
    camp = tmp_path / "c.yaml"
    camp.write_text(yaml.safe_dump({"vehicle": path}))
    r = subprocess.run([sys.executable, "-m", "parafoil_bringup.montecarlo", "--runs", "1", "--campaign", str(camp),
                        "--out", str(tmp_path / "mc")], capture_output=True, text=True, timeout=120)
    _one_clean_line(r, msg)


@needs_ws
@pytest.mark.parametrize("case", ["not_spd", "no_such_file"])
def test_sim_node_and_land_reject_a_bad_vehicle(tmp_path, case):
    path, msg = _bad_files(tmp_path)[case]
    r = subprocess.run([sys.executable, ROS2, "run", "parafoil_sim", "sim_node", "--ros-args", "-p",
                        f"vehicle:={path}"], capture_output=True, text=True, timeout=120)
    err = r.stderr + r.stdout
    assert r.returncode != 0 and "invalid parameter" in err and msg in err and "Traceback" not in err, err
    r = subprocess.run([sys.executable, ROS2, "run", "parafoil_bringup", "land", "--vehicle", path, "--runs-dir",
                        str(tmp_path / "runs")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and msg in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_a_campaign_flies_a_vehicle_file_next_to_it(tmp_path):
    """`vehicle:` in a campaign file may name a file beside it; runs fly that vehicle."""
    from parafoil_bringup.core.campaign import load_campaign, scenario
    from parafoil_bringup.core.closed_loop import run
    _variant(tmp_path, "copy", lambda d: None)
    camp = tmp_path / "c.yaml"
    camp.write_text(yaml.safe_dump({"vehicle": "copy.yaml", "release_altitude_m": [60.0, 80.0],
                                    "release_distance_m": [50.0, 90.0]}))
    cfg = load_campaign(str(camp))
    assert cfg["vehicle"] == str(tmp_path / "copy.yaml")
    a = run(scenario(cfg, 3, "em"))
    b = run(scenario(load_campaign(str(camp), overrides={"vehicle": "snowflake"}), 3, "em"))
    assert (a["touchdown_x_m"], a["touchdown_y_m"]) == (b["touchdown_x_m"], b["touchdown_y_m"])  # same physics
