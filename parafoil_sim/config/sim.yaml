# sim_node parameters: the default mission of `make land` (core.scenario.FlightConditions, ENU, SI, target at the origin) and node.SimNodeSettings.
# Every value is its settings dataclass default (the one home of defaults; tests/test_ros_nodes.py checks).
parafoil_sim:
  ros__parameters:
    # FlightConditions
    seed: 1  # turbulence / navigation noise / forecast error seed
    vehicle: snowflake  # vehicle: a bundled name (snowflake, heavy) or a vehicle YAML file
    mass_factor: 1.0  # payload mass scale
    initial_x_m: 350.0  # release east of the target (m)
    initial_y_m: 120.0  # release north of the target (m)
    initial_z_m: 500.0  # release altitude above the target (m)
    initial_heading_rad: 2.0  # heading at release, CCW from east (rad)
    wind_speed_10m_mps: 2.5  # mean wind at 10 m (m/s)
    wind_from_rad: 0.0  # direction the wind blows FROM (ENU rad)
    shear_exponent: 0.14285714285714285  # power-law shear exponent (1/7: neutral boundary layer)
    veer_rad_per_km: 0.3  # wind veer with altitude (rad/km)
    turbulence: light  # MIL-F-8785C turbulence level
    nav_position_std_m: 0.0  # navigation position noise (m)
    nav_velocity_std_mps: 0.0  # navigation velocity noise (m/s)
    nav_heading_std_rad: 0.0  # navigation heading noise (rad)
    nav_latency_s: 0.0  # navigation latency; odometry is stamped with the measurement time (s)
    forecast_random_mps: 0.0  # random error of the known wind profile (m/s)
    gnss_outage_s: 0.0  # fault: GNSS outage, position and velocity unavailable for this long (s)
    gnss_outage_altitude_m: 0.0  # fault: the GNSS outage starts at this altitude on the way down (m)
    brake_jam: none  # fault: this brake freezes where it is
    brake_jam_altitude_m: 0.0  # fault: the brake jams at this altitude on the way down (m)
    rigging_asymmetry: 0.0  # fault: asymmetric brake offset the G&C do not know (normalized deflection, + = right turn)
    turn_rate_scale: 1.0  # fault: scale of the plant's turn response (Clda, Cnda)
    nav_outlier_rate_hz: 0.0  # fault: navigation outliers (10-50 m, 10-40 deg) per second
    # SimNodeSettings
    nav_rate_hz: 10.0  # navigation / control rate (Hz)
    rate_factor: 0.0  # x real time; 0 = as fast as the other nodes answer
    lockstep_timeout_s: 1.0  # wall time to wait for a brake command before holding the last (s)
    max_time_s: 1500.0  # end the run after this sim time (s)
    exit_on_touchdown: false  # stop spinning after touchdown
    start_when_subscribers: 0  # start the flight when this many nodes subscribe to the odometry and a brake publisher is matched
    start_timeout_s: 10.0  # start anyway after this wall time (s)
    start_settle_s: 0.5  # wall time between the subscribers matching and the first step (s): every endpoint of theirs finishes matching
    nav_drop_rate: 0.0  # fraction of navigation messages lost on the link (the sample is not published; the sim holds the last command and steps on)
