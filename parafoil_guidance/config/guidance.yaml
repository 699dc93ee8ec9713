# guidance_node parameters (SCP guidance): core.ReplanSettings, core.ScpSettings, node.GuidanceNodeSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_guidance:
  ros__parameters:
    # ReplanSettings
    replan_period_turns: 1.0  # replan period, in 1 / k (the time to turn 1 rad at full deflection): replanning faster than the vehicle turns only re-chooses among plans of equal cost, and the flown path zig-zags between them
    replan_deviation_radii: 0.85  # replan when this far off the reference, in min turn radii (airspeed / identified turn gain)
    min_replan_time_constants: 4.2  # below this height, in turn time constants of descent at the measured sink rate, keep tracking the last plan
    authority_fraction: 0.5  # plans turn at most this fraction of the identified turn gain (the rest is the controller's feedback room) in turbulence (estimated gust RMS at or above margin_gust_reference); after a brake jam, of the authority the controller reports left
    authority_fraction_calm: 0.7  # the same in calm air (estimated gust RMS at or below margin_gust_floor), linear in between: the feedback's room is for the gusts
    nodes: 35  # SCP nodes N (the paper: no gain beyond 40; fewer plan as well open loop but land worse: docs/history.md)
    warm_max_iterations: 12  # a warm replan stops after this many SCP iterations; the next replan continues from it (real-time iteration)
    final_approach_turns: 2.0  # final approach: the last this-many 1 / k of a plan (the time to turn 1 rad at full deflection) fly at the lower turn-rate bound below, so plans line up into the wind
    final_approach_turn_fraction: 0.2  # turn-rate bound on the final approach, fraction of the identified turn gain
    final_approach_release_radii: 0.2  # a plan that the final approach's bound leaves missing the target by more than this many min turn radii (V / k) is solved again with the planning bound to the ground, and that plan is flown if it misses by at least 1 m less; NaN = always keep the bound
    authority_fraction_recovery: 0.9  # a plan that still misses by more than recovery_radii is solved again turning at up to this fraction of the identified turn gain before its final approach, and flown if it misses by at least 1 m less; NaN = never
    recovery_radii: 0.1  # ... the miss, in min turn radii (V / k), beyond which that is tried: a surplus the planning bound cannot loop away misses by up to a turn radius, a gust's surplus met late by a fraction of one; the second solve is kept only when it lands nearer (docs/history.md)
    final_approach_replan_cap: false  # replans made inside the final approach keep its turn-rate bound too (false: they steer with the full planning bound; the plans before it made the vehicle line up)
    sink_from_flight_mean: true  # the time to go from the flight's mean sink rate (density-normalized) plus the filtered sink's departure from it, decaying over the gust correlation time; false: the filtered sink alone
    filter_time_constants: 7.5  # low-pass time constant of the measured airspeed and sink rate, in turn time constants
    target_x_m: 0.0  # target east (m, map) [settable in flight]
    target_y_m: 0.0  # target north (m, map) [settable in flight]
    target_heading_rad: .nan  # landing heading (ENU rad); NaN = into the surface wind [settable in flight]
    fallback_heading_rad: 0.0  # landing heading in calm air when target_heading_rad is NaN (rad)
    miss_weight: 100.0  # SCP cost per m of terminal miss (Weights.miss) [settable in flight]
    heading_weight_radii: 0.75  # SCP cost of the final heading error: one radian of it weighs as much as this many min turn radii (airspeed / identified turn gain) of miss (Weights.heading = miss_weight x this x V / k) [settable in flight]
    turn_accel_weight: 0.0  # SCP weight of the integrated turn acceleration; > 0 starts plans from the turn being flown (0 = the paper's cost)
    time_margin: 0.2  # energy margin: plans use this fraction less than the time left, so a headwind gust stays recoverable
    margin_gust_reference: 0.12  # estimated gust RMS, fraction of the airspeed, at which the full margin is kept; NaN = always the full margin
    margin_gust_floor: 0.06  # estimated gust RMS, fraction of the airspeed, below which no margin is kept: what the estimator reports in still air
    time_margin_floor_turns: 4.0  # no energy margin on the last this-many 1 / k of the descent, where a surplus can no longer be spent
    reach_margin_sigmas: 1.0  # plans fly the measured airspeed less this many RMS of the range forecast's jumps between replans (core/range_forecast.py): a surplus seen once is spent, a deficit cannot be recovered; 0 = the measured airspeed
    reach_margin_max: 0.1  # that reach margin is at most this fraction of the airspeed
    reach_margin_below_floor: false  # keep the reach margin below the energy floor (time_margin_floor_turns) too; false: it ends there, as the time margin does, since no replan below can spend the surplus it keeps and it would only land the vehicle long
    estimate_gust: true  # plan with the in-flight gust estimate, decaying over the plan, and the filter's airspeed
    keep_out_margin_radii: 0.2  # plans keep this far outside every keep-out zone, in min turn radii: the room for the tracking error of the flown path
    estimate_wind_bias: false  # plan with the in-flight estimate of the forecast error (the estimator's slow average), held constant over altitude
    shear_glide: true  # plan the final approach's glide in the known wind's gradient (a headwind that weakens towards the ground steepens it); false = the paper's sink
    shear_glide_headings: true  # with shear_glide, a replan plans the glide above the final approach in the gradient too, at the heading the previous plan flies at each height (the new plan mostly flies it again); false = the still-air sink there
    wind_lag_lengths: 0.5  # the known wind is flown lagged over this many lengths V^2 / (2 g) of descent (V the identified airspeed): the drag time constant T = V / (2 g sin gamma) of a point mass is what a canopy's ground velocity takes to follow a change of wind, and the 6-DOF plant loses 0.4-0.55 T of ground per unit of wind step (tests/test_wind_lag.py); 0 = the paper's instant response
    # ScpSettings
    scp_max_iterations: 35  # SCP iteration cap (the paper: < 35)
    scp_time_budget_s: 1.0  # SCP wall-time budget (s): the best feasible iterate is returned
    scp_extra_starts: 4  # SCP starts from energy-aware guesses after a poor first plan (0: single start)
    # GuidanceNodeSettings
    wind_wait_s: 1.0  # wall time to wait for the wind profile on a sample (s)
