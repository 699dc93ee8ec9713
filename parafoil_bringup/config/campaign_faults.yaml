# Fault campaign (issue 16): the default campaign, then each fault alone and all together.
# `ros2 run parafoil_bringup montecarlo --campaign parafoil_bringup/config/campaign_faults.yaml --runs 200`
# runs every case (DIR/<case>/) and writes DIR/cases.md: each case against the first (no_fault).
# faults: [low, high] uniform or a number; brake_jam is the probability of a jam; absent = off.
# Each fault is drawn from the run's seed with a generator of its own, so a case's runs are the
# no-fault runs plus the fault.
cases:
  no_fault: {}
  # 10 s: a canopy-shadowed or jammed GNSS fix; starts anywhere above 50 m
  gnss_outage:
    faults: {gnss_outage_s: 10.0}
  # a jammed line or stalled winch, one side at random, anywhere above 20 m
  brake_jam:
    faults: {brake_jam: 1.0}
  # 0.1 of full deflection, either side: the canopy turns with zero input
  rigging_asymmetry:
    faults: {rigging_asymmetry: 0.1}
  # turn response 30 % off the identified one (after a canopy change)
  turn_rate_scale:
    faults: {turn_rate_scale: [0.7, 1.3]}
  # multipath-like outliers, 10-50 m and 10-40 deg, 0.2 per second
  nav_outliers:
    faults: {nav_outlier_rate_hz: 0.2}
  all:
    faults: {gnss_outage_s: 10.0, brake_jam: 1.0, rigging_asymmetry: 0.1, turn_rate_scale: [0.7, 1.3],
             nav_outlier_rate_hz: 0.2}
