# em_node parameters (energy-management baseline): core.EmSettings, node.GuidanceNodeSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_guidance:
  ros__parameters:
    # EmSettings
    final_approach_turns: 9.4  # the final approach starts this many 1 / k before touchdown (its height: this / k x the sink rate)
    emc_upwind_radii: 10.3  # energy-management centre upwind of the target (min turn radii)
    loiter_radius_radii: 4.1  # loiter radius about the EMC (min turn radii)
    ftp_capture_radii: 1.7  # the final turn starts within this distance of the final-turn point (min turn radii)
    energy_margin: 1.15  # leave the EMC for the final-turn point when h <= margin x h needed
    heading_constraint: true  # fly the final turn into the wind and land on that heading; false: home on the target after the energy management (the paper's EM)
    target_x_m: 0.0  # target east (m, map) [settable in flight]
    target_y_m: 0.0  # target north (m, map) [settable in flight]
    # GuidanceNodeSettings
    wind_wait_s: 1.0  # wall time to wait for the wind profile on a sample (s)
