"""Rewrite the nodes' YAML parameter files from their settings dataclasses (the one home of
defaults): `python tools/param_files.py` after a settings change; tests/test_ros_nodes.py checks
that every file equals what its node declares."""
import math
import os

from parafoil_common.core.settings import NONE_AS_NAN, described_fields
from parafoil_control.core import ControllerGains
from parafoil_control.node import ControlNodeSettings
from parafoil_foxglove.node import LiveSettings
from parafoil_guidance.core import EmSettings, ReplanSettings, ScpSettings
from parafoil_guidance.node import GuidanceNodeSettings

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILES = {
    "parafoil_guidance/config/guidance.yaml": (
        "guidance_node parameters (SCP guidance): core.ReplanSettings, core.ScpSettings, node.GuidanceNodeSettings.",
        "parafoil_guidance", [("ReplanSettings", ReplanSettings, ""), ("ScpSettings", ScpSettings, "scp_"),
                              ("GuidanceNodeSettings", GuidanceNodeSettings, "")]),
    "parafoil_guidance/config/em.yaml": (
        "em_node parameters (energy-management baseline): core.EmSettings, node.GuidanceNodeSettings.",
        "parafoil_guidance", [("EmSettings", EmSettings, ""), ("GuidanceNodeSettings", GuidanceNodeSettings, "")]),
    "parafoil_control/config/control.yaml": (
        "control_node parameters: core.ControllerGains, node.ControlNodeSettings.",
        "parafoil_control", [("ControllerGains", ControllerGains, ""),
                             ("ControlNodeSettings", ControlNodeSettings, "")]),
    "parafoil_foxglove/config/live.yaml": (
        "live_node parameters (Foxglove live view): node.LiveSettings.",
        "parafoil_live", [("LiveSettings", LiveSettings, "")]),
}


def _value(f):
    v = f.default
    if v is None and f.metadata.get(NONE_AS_NAN):
        return ".nan"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and math.isnan(v):
        return ".nan"
    return repr(v)


def main():
    for path, (title, node, groups) in FILES.items():
        lines = [f"# {title}",
                 "# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py "
                 "checks).", f"{node}:", "  ros__parameters:"]
        for name, cls, prefix in groups:
            lines.append(f"    # {name}")
            for f in described_fields(cls):
                flight = " [settable in flight]" if f.metadata.get("in_flight") else ""
                lines.append(f"    {prefix}{f.name}: {_value(f)}  # {f.metadata['description']}{flight}")
        with open(os.path.join(ROOT, path), "w") as fh:
            fh.write("\n".join(lines) + "\n")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
