# em_node parameters (defaults of core.EmSettings): the X-38-style energy-management baseline.
parafoil_guidance:
  ros__parameters:
    target_x_m: 0.0
    target_y_m: 0.0
    final_approach_altitude_m: 60.0
    emc_upwind_m: 150.0
    loiter_radius_m: 60.0
    energy_margin: 1.15
