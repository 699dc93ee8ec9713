# parafoil_guidance node parameters (defaults of core.ReplanSettings / ScpSettings).
parafoil_guidance:
  ros__parameters:
    target_x_m: 0.0
    target_y_m: 0.0
    target_heading_rad: .nan      # NaN = land into the surface wind
    nodes: 40                     # the paper: ~40 nodes are enough
    replan_period_s: 2.0
    replan_deviation_m: 12.0
    min_replan_altitude_m: 5.0
    max_turn_rate_rps: 0.25
    final_approach_s: 4.0
    final_approach_turn_rate_rps: 0.1
    miss_weight: 100.0
    heading_weight: 1000.0
    time_margin: 0.2
    time_margin_floor_s: 8.0      # no energy margin on the last 8 s
    margin_gust_floor_mps: 0.4    # margin scaled by (gust RMS - 0.4) / (0.8 - 0.4), clipped to [0, 1]
    margin_gust_reference_mps: 0.8
    turn_accel_weight: 0.0        # > 0: penalise turn acceleration, plans start from the current turn
    estimate_gust: true           # plan with the in-flight gust estimate (decaying over the plan)
    estimate_wind_bias: false     # true: correct the known wind by the in-flight forecast-error estimate
    scp_max_iterations: 35        # the paper: < 35 iterations
    scp_time_budget_s: 1.0
