"""The launch file, run against stand-ins for `launch` / `launch_ros` (not installable here):
it must build, start what `land` starts, with parameter files and executables that exist."""
import ast
import configparser
import os
import sys
import types

PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(PKG)
LAUNCH = os.path.join(PKG, "launch", "land.launch.py")


class _Rec:
    """Records its constructor arguments (a stand-in for every launch action / substitution)."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


def _stub_modules(monkeypatch):
    names = {
        "launch": ["LaunchDescription"], "launch.actions": ["DeclareLaunchArgument", "EmitEvent",
                                                            "RegisterEventHandler"],
        "launch.conditions": ["IfCondition", "UnlessCondition"], "launch.event_handlers": ["OnProcessExit"],
        "launch.events": ["Shutdown"], "launch.substitutions": ["LaunchConfiguration", "PythonExpression"],
        "launch_ros": [], "launch_ros.actions": ["Node"],
    }
    for mod, classes in names.items():
        m = types.ModuleType(mod)
        for c in classes:
            setattr(m, c, type(c, (_Rec,), {}))
        monkeypatch.setitem(sys.modules, mod, m)
    share = types.ModuleType("ament_index_python.packages")
    share.get_package_share_directory = lambda pkg: os.path.join(ROOT, pkg)   # the source tree's config/
    monkeypatch.setitem(sys.modules, "ament_index_python", types.ModuleType("ament_index_python"))
    monkeypatch.setitem(sys.modules, "ament_index_python.packages", share)


def _entry_points(pkg):
    cfg = configparser.ConfigParser()
    cfg.read(os.path.join(ROOT, pkg, "setup.cfg"))
    lines = cfg.get("options.entry_points", "console_scripts", fallback="").strip().splitlines()
    return {line.split("=")[0].strip() for line in lines if line.strip()}


def test_launch_file_starts_what_land_starts(monkeypatch, load_script):
    _stub_modules(monkeypatch)
    mod = load_script(os.path.relpath(LAUNCH, PKG))
    ld = mod.generate_launch_description()
    actions = ld.args[0]
    nodes = [a for a in actions if type(a).__name__ == "Node"]
    started = {(n.kwargs["package"], n.kwargs["executable"]) for n in nodes}
    assert started == {("parafoil_bringup", "recorder"), ("parafoil_guidance", "guidance_node"),
                       ("parafoil_guidance", "em_node"), ("parafoil_control", "control_node"),
                       ("parafoil_sim", "sim_node")}
    from parafoil_bringup.land import GUIDANCE_EXECUTABLES
    assert {e for e, _ in GUIDANCE_EXECUTABLES.values()} == {"guidance_node", "em_node"}
    for n in nodes:
        assert n.kwargs["executable"] in _entry_points(n.kwargs["package"]), n.kwargs
        files = [p for p in n.kwargs["parameters"] if isinstance(p, str)]
        assert all(os.path.exists(f) for f in files), files
        if n.kwargs["executable"] != "sim_node":
            assert {"use_sim_time": True} in n.kwargs["parameters"], n.kwargs["executable"]
    args = {a.args[0] for a in actions if type(a).__name__ == "DeclareLaunchArgument"}
    assert args == {"guidance", "seed", "bag"}
    assert any(type(a).__name__ == "RegisterEventHandler" for a in actions)   # touchdown ends the launch


def test_launch_file_is_valid_python():
    ast.parse(open(LAUNCH).read())
