# live_node parameters (Foxglove live view): node.LiveSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_live:
  ros__parameters:
    # LiveSettings
    host: '127.0.0.1'  # address the WebSocket server binds to (loopback unless told otherwise)
    port: 8765  # WebSocket port (0: any free port, logged)
    discovery_period_s: 0.5  # topic discovery period (wall s)
    scene_period_s: 0.2  # 3D scene update period (wall s)
    target_marker_m: 5.0  # diameter of the target's disc in the scene (m)
