"""The shipped layout is the one the SDK's layout types build (docs/foxglove_layout.json is not
hand-edited), and every topic and message field it shows exists in the node set."""
import json
import os

from parafoil_common.ros_interface import TOPIC, message_class
from parafoil_foxglove.layout import build_layout, layout_json

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TYPES = {TOPIC["odom"]: "nav_msgs/msg/Odometry", TOPIC["brake_cmd"]: "sensor_msgs/msg/JointState",
         TOPIC["brake_state"]: "sensor_msgs/msg/JointState", TOPIC["wind_truth"]: "geometry_msgs/msg/Vector3Stamped"}


def _panels(node):
    if node.get("type") == "panel":
        yield node
    for item in node.get("items", []):
        yield from _panels(item["content"])


def test_the_shipped_layout_is_the_generated_one():
    with open(os.path.join(ROOT, "docs", "foxglove_layout.json")) as f:
        assert json.load(f) == json.loads(layout_json())


def test_every_panel_shows_a_topic_and_field_that_exist():
    panels = list(_panels(json.loads(build_layout().to_json())["content"]))
    assert {p["panelType"] for p in panels} == {"ThreeDee", "Plot", "DiagnosticsDetail"}
    topics = set(TOPIC.values())
    for p in panels:
        cfg = p["config"]
        for t in cfg.get("topics", {}):
            assert t in topics, t
        if "topicToRender" in cfg:
            assert cfg["topicToRender"] in topics
        for series in cfg.get("paths", []):
            topic, _, path = series["value"].partition(".")
            assert topic in TYPES, topic
            obj = message_class(TYPES[topic])()
            for part in path.split("."):
                name, _, index = part.partition("[")
                assert hasattr(obj, name), (series["value"], name)
                obj = getattr(obj, name)
                if index:
                    obj = 0.0    # an array element (JointState.position[i]): a number

