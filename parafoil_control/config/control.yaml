# control_node parameters: core.ControllerGains, node.ControlNodeSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_control:
  ros__parameters:
    # ControllerGains
    heading_gain_tau: 0.32  # heading gain x turn lag: k_heading = this / tau; 0.32 damps the heading loop (a first-order turn lag) at ~0.9 [settable in flight]
    cross_track_damping: 0.55  # damping ratio of the cross-track loop: k_cross = k_heading^2 / (4 zeta^2 V); a wind the plan did not know holds the vehicle 4 zeta^2 V / k_heading off the path per rad of crab [settable in flight]
    cross_sat_radii: 1.7  # cross-track error clip, in min turn radii: larger errors are the replanner's job [settable in flight]
    feedback_authority: 0.95  # feedback turn-rate limit, fraction of the identified turn gain; the guidance plans with less [settable in flight]
    along_gain_radii: 0.3  # symmetric brake per min turn radius of along-track error, ahead -> brake: k_along = this / R [settable in flight]
    along_integral_turns: 5.0  # along-track integral time in 1 / k (the time to turn 1 rad at full deflection): k_along_i = k_along k / this [settable in flight]
    feedforward_lead_lags: 1.0  # the reference's turn rate is fed forward this many turn lags early: a first-order turn lag tau ends a step of turn rate dr dr tau of heading behind, a command tau early ends it on the reference's heading; 0 = the rate at the reference's own time [settable in flight]
    switch_catch_up: true  # on a new reference, the turn its first lead window asks for beyond the old one's (which the lead skips: those commands were due before the plan existed) is fed forward over that window; false = left to the heading feedback [settable in flight]
    ds_trim: 0.2  # nominal symmetric brake: authority both ways [settable in flight]
    ds_max: 0.6  # max symmetric brake while tracking [settable in flight]
    sink_damping: 1.0  # symmetric brake per unit of the measured sink rate's fractional departure from its low-pass (sink_filter_time_constants): a sink 10 % above its mean adds 0.1 of brake. It damps the canopy's pitch oscillation, which a turn's brake mix excites and the plans' constant sink does not know; 0 = off [settable in flight]
    sink_filter_time_constants: 7.5  # that low-pass's time constant, in turn lags (the guidance's airspeed and sink filter's: ReplanSettings.filter_time_constants) [settable in flight]
    flare_time_constants: 3.3  # flare: the symmetric brake goes to flare_brake over the last this-many turn lags of the descent (the actuator and canopy response), the time to go taken at the measured sink rate (the identified one when the sample has none) [settable in flight]
    flare_ramp_fraction: 0.3  # the flare's brake ramps from the tracking brake to flare_brake as the height falls below the flare line (flare_time_constants x tau x the measured sink) by up to this fraction of the flare height at the identified sink: the sink is held near height / (3.3 tau), an exponential flare, and a brake that slows the sink eases off instead of toggling [settable in flight]
    flare_brake: 1.0  # flare symmetric brake [settable in flight]
    flare_heading_hold: true  # in the flare the lateral loop holds the reference's heading (feedforward + heading feedback, no cross-track term): a turn begun in the flare's flare_time_constants lags is not finished before touchdown, and the canopy lands off the landing heading for the little cross-track error it would take out (docs/history.md, session 29); false = track to the ground [settable in flight]
    terminal_nav_gain: 2.0  # N of the terminal law: over the last N / k_heading s before the flare the lateral loop nulls the zero-effort miss against the reference, cross + (ground velocity - the reference's) across x T_go, with the proportional-navigation gain N / (V T_go^2). The heading term compares headings, so a crosswind gust the plan did not know holds the canopy off the path; the ground velocity shows it. At the window's start the law's heading gain N / T_go is k_heading. 0 = off [settable in flight]
    # ControlNodeSettings
    target_x_m: 0.0  # target east for homing (m, map) [settable in flight]
    target_y_m: 0.0  # target north for homing (m, map) [settable in flight]
    guidance_timeout_s: 3.0  # guidance silent this long = lost (sim s)
    stale_after_s: 20.0  # fly a lost guidance's last output this long, then home (sim s)
    sync_with_guidance: true  # wait for the guidance's acknowledgement of each sample (lockstep)
    sync_timeout_s: 0.5  # max wall wait for that acknowledgement (s)
