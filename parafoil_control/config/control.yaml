# control_node parameters: core.ControllerGains, node.ControlNodeSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_control:
  ros__parameters:
    # ControllerGains
    k_heading: 0.8  # turn-rate command per rad of heading error (1/s) [settable in flight]
    k_cross: 0.015  # turn-rate command per m of cross-track error (rad/s/m) [settable in flight]
    cross_sat_m: 25.0  # cross-track error clip: larger errors are the replanner's job (m) [settable in flight]
    max_turn_rate_rps: 0.45  # feedback turn-rate authority; the guidance plans with less (rad/s) [settable in flight]
    k_along: 0.02  # symmetric brake per m of along-track error, ahead -> brake (1/m) [settable in flight]
    k_along_i: 0.002  # along-track integral gain (1/m/s) [settable in flight]
    ds_trim: 0.2  # nominal symmetric brake: authority both ways [settable in flight]
    ds_max: 0.6  # max symmetric brake while tracking [settable in flight]
    flare_altitude_m: 4.0  # flare: full symmetric brake below this height (m) [settable in flight]
    flare_brake: 1.0  # flare symmetric brake [settable in flight]
    # ControlNodeSettings
    target_x_m: 0.0  # target east for homing (m, map) [settable in flight]
    target_y_m: 0.0  # target north for homing (m, map) [settable in flight]
    guidance_timeout_s: 3.0  # guidance silent this long = lost (sim s)
    stale_after_s: 20.0  # fly a lost guidance's last output this long, then home (sim s)
    sync_with_guidance: true  # wait for the guidance's acknowledgement of each sample (lockstep)
    sync_timeout_s: 0.5  # max wall wait for that acknowledgement (s)
