# parafoil_control node parameters (defaults of core.ControllerGains).
parafoil_control:
  ros__parameters:
    target_x_m: 0.0
    target_y_m: 0.0
    k_heading: 0.8
    k_cross: 0.015
    cross_sat_m: 25.0
    max_turn_rate_rps: 0.45
    k_along: 0.02
    k_along_i: 0.002
    ds_trim: 0.2
    ds_max: 0.6
    flare_altitude_m: 4.0
    flare_brake: 1.0
    guidance_timeout_s: 3.0
    stale_after_s: 20.0
    sync_with_guidance: true
    sync_timeout_s: 0.5
