"""Workspace contract: packages built by colcon, `ros2 run` lookup rules, plan command exit codes,
cores importable without rclpy, closed-loop NaN safety."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROS2 = os.path.join(ROOT, "tools", "bin", "ros2")
PACKAGES = ("parafoil_common", "parafoil_guidance", "parafoil_control", "parafoil_sim", "parafoil_bringup")
needs_ws = pytest.mark.skipif(not os.environ.get("AMENT_PREFIX_PATH"),
                              reason="needs `source env.sh` (make test does this)")


def ros2(*args, **kw):
    return subprocess.run([sys.executable, ROS2, *args], capture_output=True, text=True, timeout=120, **kw)


@needs_ws
def test_ros2_run_prints_usage_of_a_package_executable():
    r = ros2("run", "parafoil_guidance", "plan", "--help")
    assert r.returncode == 0, r.stderr
    assert "usage: plan" in r.stdout


@needs_ws
def test_ros2_run_unknown_package_and_executable():
    r = ros2("run", "nosuchpkg", "x")
    assert r.returncode == 1 and "Package 'nosuchpkg' not found" in r.stderr
    r = ros2("run", "parafoil_sim", "nosuchexe")
    assert r.returncode == 1 and "No executable found" in r.stderr
    r = ros2("topic", "list")
    assert r.returncode != 0 and "not provided" in r.stderr


@needs_ws
def test_ros2_run_forwards_exit_code(tmp_path):
    bad = tmp_path / "p.json"
    bad.write_text(json.dumps({"initial": {"x": 0, "y": 0, "z": 100, "heading": 0}}))
    r = ros2("run", "parafoil_guidance", "plan", "--problem", str(bad))
    assert r.returncode == 2
    assert "missing field 'target'" in r.stderr
    assert "[ros2run]: Process exited with failure 2" in r.stderr


@pytest.mark.parametrize("mutate,msg", [
    (lambda d: d.pop("airspeed_mps"), "missing field 'airspeed_mps'"),
    (lambda d: d["initial"].update(z=float("nan")), "finite"),
    (lambda d: d.update(sink_rate_mps=-1.0), "sink_rate_mps must be positive"),
    (lambda d: d.update(nodes=2), "nodes must be an integer >= 3"),
    (lambda d: d.update(nodes=100000), "nodes must be an integer >= 3 and <= 200"),
    (lambda d: d.update(airspeed_mps=1000.0), "implausible vehicle"),
    (lambda d: d["target"].update(z=10.0), "differs from final_altitude_m"),
])
def test_plan_command_rejects_bad_input(tmp_path, mutate, msg):
    d = json.load(open(os.path.join(ROOT, "parafoil_guidance", "config", "example_problem.json")))
    mutate(d)
    p = tmp_path / "p.json"
    p.write_text(json.dumps(d))  # NaN is written as NaN (Python's JSON extension)
    r = subprocess.run([sys.executable, "-m", "parafoil_guidance.plan_cli", "--problem", str(p)],
                       capture_output=True, text=True, cwd=os.path.join(ROOT, "parafoil_guidance"))
    assert r.returncode == 2
    assert msg in r.stderr


def test_plan_command_writes_solution(tmp_path):
    out = tmp_path / "s.json"
    r = subprocess.run([sys.executable, "-m", "parafoil_guidance.plan_cli", "--problem",
                        os.path.join(ROOT, "parafoil_guidance", "config", "example_problem.json"), "--out", str(out)],
                       capture_output=True, text=True, cwd=os.path.join(ROOT, "parafoil_guidance"))
    assert r.returncode == 0, r.stderr
    s = json.load(open(out))
    for key in ("t", "x", "y", "z", "heading", "turn_rate", "iterations", "solve_time_s", "iteration_times_s",
                "cost", "terminal_miss_m", "terminal_heading_error_rad", "converged", "status"):
        assert key in s
    assert len(s["t"]) == 40 and s["terminal_miss_m"] < 1.0


def test_cores_import_without_rclpy():
    code = ("import sys; sys.modules['rclpy'] = None\n"
            "import parafoil_guidance.core, parafoil_control.core, parafoil_bringup.core.closed_loop\n"
            "print('ok')")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        os.path.join(ROOT, p) for p in PACKAGES))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.returncode == 0 and "ok" in r.stdout, r.stderr


@needs_ws
def test_colcon_build_of_the_packages_alone(tmp_path):
    """The packages build with plain colcon (no project scripts) into a scratch workspace."""
    src = tmp_path / "src"
    src.mkdir()
    for p in PACKAGES:
        os.symlink(os.path.join(ROOT, p), src / p)
    colcon = os.path.join(os.path.dirname(sys.executable), "colcon")
    r = subprocess.run([colcon, "--log-base", str(tmp_path / "log"), "build", "--base-paths", str(src),
                        "--build-base", str(tmp_path / "build"), "--install-base", str(tmp_path / "install")],
                       capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert os.access(tmp_path / "install" / "parafoil_bringup" / "lib" / "parafoil_bringup" / "montecarlo", os.X_OK)
    assert os.access(tmp_path / "install" / "parafoil_guidance" / "lib" / "parafoil_guidance" / "em_node", os.X_OK)
