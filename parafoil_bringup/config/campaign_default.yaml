# Default Monte-Carlo campaign: the defaults of every campaign (core/campaign.py reads this file).
# [low, high] = uniform; a single number = fixed. Angles in degrees, ENU, target at the origin.
vehicle: snowflake                 # Yakimenko 2015 Table 5.3 (docs/reference.md)
mass_factor: [0.9, 1.1]            # payload mass dispersion; speeds scale with sqrt(wing loading)
release_altitude_m: [400.0, 600.0] # small-PADS drop heights (Snowflake flight tests: ~300-700 m)
# release point: a computed air release point upwind of the target, dispersed; 60 deg either side
release_distance_m: [100.0, 400.0]
release_bearing_from_upwind_deg: [-60.0, 60.0]
release_reach_spare: null          # a fraction: the distance drawn over release_distance_m is mapped onto the
                                   # part of it inside the landing cone (the mean wind, the vehicle's trim glide)
                                   # with that fraction of the air path to spare; null: the range as drawn
heading_deg: [-180.0, 180.0]       # any heading at canopy opening
# mean wind: 1/7-type power-law shear (exponent 0.1-0.2: unstable to stable surface layer,
# e.g. IEC 61400-1 / ESDU 85020), with veer; 0.5-3 m/s at 10 m keeps the mean wind below the
# Snowflake's ~6.6 m/s airspeed all the way up to 600 m
wind_speed_10m_mps: [0.5, 3.0]
wind_from_deg: [0.0, 360.0]
shear_exponent: [0.10, 0.20]
veer_rad_per_km: [-0.3, 0.3]
turbulence: light                  # MIL-F-8785C Dryden, W20 = 15 kt, on top of the mean wind
# navigation errors (GNSS/AHRS-class, white): the guidance and the controller see these
nav_position_std_m: 0.3
nav_velocity_std_mps: 0.05
nav_heading_std_deg: 1.0
nav_latency_s: 0.1
# the wind the guidance knows: here the true mean profile (a forecast error campaign sets these)
forecast_bias_mps: 0.0
forecast_random_mps: 0.0
wind_knowledge: forecast           # forecast: the known profile above; perfect: the realized wind, gusts
                                   # included, over altitude (the paper's "known wind distribution")
single_reference: false            # true: one SCP plan at release, tracked to the ground, no replanning
replan: {}                         # ReplanSettings overrides (parafoil_guidance/core/replanner.py)
gains: {}                          # ControllerGains overrides (parafoil_control/core/tracking.py)
wind_estimator: {}                 # WindEstimatorSettings overrides (parafoil_guidance/core/wind_estimator.py)
em: {}                             # EmSettings overrides (parafoil_guidance/core/energy_management.py)
faults: {}                         # faults (campaign_faults.yaml): gnss_outage_s, brake_jam, rigging_asymmetry,
                                   # turn_rate_scale, nav_outlier_rate_hz; absent = off
