# em_node parameters (energy-management baseline): core.EmSettings, node.GuidanceNodeSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_guidance:
  ros__parameters:
    # EmSettings
    final_approach_altitude_m: 60.0  # height at the start of the final approach (m)
    emc_upwind_m: 150.0  # energy-management centre upwind of the target (m)
    loiter_radius_m: 60.0  # loiter radius about the EMC (m)
    energy_margin: 1.15  # leave the EMC for the final-turn point when h <= margin x h needed
    target_x_m: 0.0  # target east (m, map) [settable in flight]
    target_y_m: 0.0  # target north (m, map) [settable in flight]
    # GuidanceNodeSettings
    wind_wait_s: 1.0  # wall time to wait for the wind profile on a sample (s)
