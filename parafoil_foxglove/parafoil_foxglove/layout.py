"""`ros2 run parafoil_foxglove foxglove_layout [OUT]`: writes the Foxglove layout of the live view and
of recorded bags (docs/foxglove_layout.json) with the SDK's own layout types, so the file is in the
format the app imports. Panels: 3D (plan against flown, zones, canopy), brakes, wind, and the
guidance's and controller's diagnostics (solve time, iterations, status, mode)."""
import json
import os
import sys

from parafoil_common.ros_interface import TOPIC


def build_layout():
    import foxglove.layouts as L
    three_d = L.ThreeDeePanel(title="plan against flown (map, ENU)", config=L.ThreeDeeConfig(
        follow_tf="map", topics={
            TOPIC["odom"]: L.BaseRendererPoseTopicSettings(visible=True, type="arrow"),
            TOPIC["path"]: L.BaseRendererPosesTopicSettings(visible=True, type="line", line_width=0.5),
            TOPIC["keep_out_outline"]: L.BaseRendererPosesTopicSettings(visible=True, type="line", line_width=0.5),
            TOPIC["scene"]: L.BaseRendererRosMarkerTopicSettings(visible=True),
        }))
    brakes = L.PlotPanel(title="brakes: command and actuator [0..1]", config=L.PlotConfig(show_legend=True, paths=[
        L.PlotSeries(value=f"{TOPIC['brake_cmd']}.position[0]", label="left command", enabled=True),
        L.PlotSeries(value=f"{TOPIC['brake_cmd']}.position[1]", label="right command", enabled=True),
        L.PlotSeries(value=f"{TOPIC['brake_state']}.position[0]", label="left actuator", enabled=True),
        L.PlotSeries(value=f"{TOPIC['brake_state']}.position[1]", label="right actuator", enabled=True)]))
    wind = L.PlotPanel(title="true wind at the canopy (m/s, ENU)", config=L.PlotConfig(show_legend=True, paths=[
        L.PlotSeries(value=f"{TOPIC['wind_truth']}.vector.{a}", label=a, enabled=True) for a in ("x", "y", "z")]))
    altitude = L.PlotPanel(title="altitude (m)", config=L.PlotConfig(paths=[
        L.PlotSeries(value=f"{TOPIC['odom']}.pose.pose.position.z", label="flown", enabled=True)]))
    def diagnostics(title, topic, name):
        return L.DiagnosticsDetailPanel(title=title, config=L.DiagnosticsDetailConfig(
            topic_to_render=topic, selected_name=name, selected_hardware_id=""))
    guidance = diagnostics("guidance: solve time, iterations, status", TOPIC["guidance_diag"], "parafoil/guidance")
    control = diagnostics("control: mode", TOPIC["control_diag"], "parafoil/control")
    right = L.SplitContainer(direction="column", items=[L.SplitItem(content=p) for p in (brakes, wind, altitude)])
    bottom = L.SplitContainer(direction="row", items=[L.SplitItem(content=guidance), L.SplitItem(content=control)])
    left = L.SplitContainer(direction="column", items=[L.SplitItem(proportion=2, content=three_d),
                                                       L.SplitItem(proportion=1, content=bottom)])
    return L.Layout(content=L.SplitContainer(direction="row", items=[L.SplitItem(proportion=3, content=left),
                                                                     L.SplitItem(proportion=2, content=right)]))


def layout_json():
    return json.dumps(json.loads(build_layout().to_json()), indent=1) + "\n"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = argv[0] if argv else os.path.join(os.environ.get("PARAFOIL_ROOT", "."), "docs", "foxglove_layout.json")
    with open(out, "w") as f:
        f.write(layout_json())
    print(f"foxglove_layout: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
