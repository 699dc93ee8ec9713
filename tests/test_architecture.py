"""The package graph points one way and every manifest lists what its code imports.

common <- {guidance, control, sim} <- bringup (the nav2_common / nav2_bringup habit): a reader
or rosdep on a real ROS install can trust package.xml, and the ROS-free cores stay reusable."""
import ast
import os
import sys
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGES = ("parafoil_common", "parafoil_guidance", "parafoil_control", "parafoil_sim", "parafoil_foxglove",
            "parafoil_bringup")
ALLOWED_SIBLINGS = {
    "parafoil_common": set(),
    "parafoil_foxglove": {"parafoil_common"},
    "parafoil_guidance": {"parafoil_common"},
    "parafoil_control": {"parafoil_common"},
    "parafoil_sim": {"parafoil_common"},
    "parafoil_bringup": set(PACKAGES) - {"parafoil_bringup"},
}
# import name -> rosdep key, for the non-ROS Python dependencies (ROS packages: the same name)
ROSDEP = {"numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml", "clarabel": "python3-clarabel",
          "matplotlib": "python3-matplotlib", "mcap": "python3-mcap", "tqdm": "python3-tqdm",
          "pytest": "python3-pytest", "hypothesis": "python3-hypothesis", "cvxpy": "python3-cvxpy",
          "casadi": "python3-casadi", "dask": "python3-dask", "numba": "python3-numba", "rosbags": "python3-rosbags",
          "mcap_ros2": "python3-mcap-ros2-support", "foxglove": "python3-foxglove-sdk",
          "websockets": "python3-websockets"}
# one package per external protocol (as mavros): the only place that imports its library
PROTOCOL_PACKAGES = {"foxglove": "parafoil_foxglove"}


def _imports(path):
    """Top-level module names imported anywhere in a file (function-level imports included)."""
    names = set()
    for node in ast.walk(ast.parse(open(path).read(), path)):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def _package_imports(pkg, kind):
    """Imports of a package's code (kind 'run': the installed module and launch files; 'test': test/ and
    benchmarks/)."""
    base = os.path.join(ROOT, pkg)
    dirs = [os.path.join(base, d) for d in ((pkg, "launch") if kind == "run" else ("test", "benchmarks"))]
    found, own = set(), set()   # own: the modules of those directories (a test importing a sibling test's helper)
    for d in dirs:
        for dirpath, _, files in os.walk(d):
            for f in files:
                if f.endswith(".py"):
                    found |= _imports(os.path.join(dirpath, f))
                    own.add(f[:-3])
    stdlib = set(sys.stdlib_module_names)
    return {n for n in found if n not in stdlib | own and n != pkg and n not in ("setuptools",)}


def _manifest(pkg):
    root = ET.parse(os.path.join(ROOT, pkg, "package.xml")).getroot()
    run = {e.text for tag in ("depend", "exec_depend") for e in root.iter(tag)}
    test = {e.text for e in root.iter("test_depend")}
    return run, test


def _key(name):
    return ROSDEP.get(name, name)


@pytest.mark.parametrize("pkg", PACKAGES)
def test_siblings_are_imported_in_one_direction(pkg):
    for kind in ("run", "test"):
        siblings = {n for n in _package_imports(pkg, kind) if n in PACKAGES}
        assert siblings <= ALLOWED_SIBLINGS[pkg], (pkg, kind, siblings - ALLOWED_SIBLINGS[pkg])


@pytest.mark.parametrize("pkg", PACKAGES)
def test_manifest_lists_every_import(pkg):
    run, test = _manifest(pkg)
    need_run = {_key(n) for n in _package_imports(pkg, "run")}
    need_test = {_key(n) for n in _package_imports(pkg, "test")}
    assert need_run <= run, f"{pkg}/package.xml misses run dependencies {sorted(need_run - run)}"
    assert need_test <= run | test, f"{pkg}/package.xml misses test dependencies {sorted(need_test - run - test)}"
    unused = run - need_run
    assert not unused, f"{pkg}/package.xml lists {sorted(unused)} that its code does not import"


def test_the_cores_import_only_ros_free_modules():
    """Each package's core/ imports no ROS module (a core is usable without rclpy)."""
    ros = {"rclpy", "rcl_interfaces", "builtin_interfaces", "nav_msgs", "geometry_msgs", "std_msgs", "sensor_msgs",
           "trajectory_msgs", "diagnostic_msgs", "rosgraph_msgs", "ament_index_python"}
    for pkg in PACKAGES:
        core = os.path.join(ROOT, pkg, pkg, "core")
        for dirpath, _, files in os.walk(core):
            for f in files:
                if f.endswith(".py"):
                    bad = _imports(os.path.join(dirpath, f)) & ros
                    assert not bad, (os.path.join(dirpath, f), bad)


def test_each_protocol_library_is_imported_by_its_package_only():
    for lib, owner in PROTOCOL_PACKAGES.items():
        users = {pkg for pkg in PACKAGES for kind in ("run", "test") if lib in _package_imports(pkg, kind)}
        assert users <= {owner}, (lib, users)
