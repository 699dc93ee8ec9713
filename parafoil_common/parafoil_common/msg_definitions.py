"""ROS 2 message definitions from the installed interface files, without rclpy: the full ros2msg
text (root .msg, then each dependency once after a line of 80 '=' and ``MSG: pkg/Type``) that
rosbag2 writes into a bag's schema and Foxglove reads from a live channel's, and the RIHS01 type
hash. The files are found under AMENT_PREFIX_PATH and the venv (share/<pkg>/msg/)."""
import json
import os
import re


class DefinitionError(LookupError):
    """A message type whose interface files are not installed."""


BUILTIN = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
           "int64", "uint64", "string", "wstring"}


def _share_dirs():
    dirs = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    venv = os.environ.get("VIRTUAL_ENV")
    if venv:
        dirs.append(venv)
    return [os.path.join(d, "share") for d in dirs]


def _msg_file(pkg, name, ext):
    for share in _share_dirs():
        p = os.path.join(share, pkg, "msg", f"{name}.{ext}")
        if os.path.exists(p):
            return p
    raise DefinitionError(f"message definition {pkg}/msg/{name}.{ext} not found under AMENT_PREFIX_PATH")


def _dependencies(pkg, text):
    deps = set()
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        if len(parts) < 2:
            continue
        base = re.sub(r"<=\d+$", "", re.sub(r"\[.*\]$", "", parts[0]))
        if base in BUILTIN:   # constants ("byte OK=0") always have builtin types
            continue
        if "/" in base:
            p, n = base.split("/")[0], base.split("/")[-1]
        else:
            p, n = pkg, base
        deps.add((p, n))
    return sorted(deps)


def message_definition(type_name):
    """Full ros2msg definition text of 'pkg/msg/Type', as rosbag2 writes it."""
    pkg, _, name = type_name.split("/")
    root = open(_msg_file(pkg, name, "msg")).read()
    out, seen = [root], {(pkg, name)}

    def walk(p, n, text):
        for dp, dn in _dependencies(p, text):
            if (dp, dn) in seen:
                continue
            seen.add((dp, dn))
            t = open(_msg_file(dp, dn, "msg")).read()
            out.append("=" * 80 + f"\nMSG: {dp}/{dn}\n" + t)
            walk(dp, dn, t)

    walk(pkg, name, root)
    return "\n".join(s.rstrip("\n") for s in out) + "\n"


def type_hash(type_name):
    pkg, _, name = type_name.split("/")
    try:
        data = json.load(open(_msg_file(pkg, name, "json")))
        for h in data.get("type_hashes", []):
            if h.get("type_name") == type_name:
                return h["hash_string"]
    except (DefinitionError, OSError, ValueError):
        pass
    return ""
