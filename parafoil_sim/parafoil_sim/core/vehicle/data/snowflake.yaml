# Snowflake PADS, Yakimenko (ed.), "Precision Aerial Delivery Systems", AIAA 2015, Table 5.3
# (values as listed in docs/reference.md) unless a line says otherwise.
name: snowflake
mass_kg: 2.4
span_m: 1.35
chord_m: 0.75
thickness_m: 0.075
area_m2: 1.0
rigging_angle_deg: -12.0
inertia_kgm2: [[0.42, 0.0, 0.03], [0.0, 0.40, 0.0], [0.03, 0.0, 0.053]]
apparent_mass_kg: [0.012, 0.032, 0.42]
apparent_inertia_kgm2: [0.054, 0.14, 0.0024]
cg_to_canopy_m: [0.046, 0.0, -1.11]       # CG to apparent-mass centre; also used as the aero centre
max_brake_m: 0.13
published_trim_airspeed_mps: 7.3           # Table 5.3 (~7.3 m/s)
aero:
  CD0: 0.25
  CDa2: 0.12
  CYb: -0.23
  CL0: 0.091
  CLa: 0.90
  Cm0: 0.35
  Cma: -0.72
  Cmq: -1.49
  Clb: -0.036
  Clp: -0.84
  Clr: -0.082
  Clda: -0.0035   # per unit normalised asymmetric brake (fraction of max_brake_m)
  Cnb: -0.0015
  Cnp: -0.082
  Cnr: -0.27
  Cnda: 0.0115    # per unit normalised asymmetric brake
  CLds: 0.21      # symmetric brake: heavy-system values reused (Yakimenko 2015, heavy system; docs/reference.md)
  CDds: 0.05
payload:
  drag_area_m2: 0.0   # Table 5.3 coefficients are system-level (identified from flight): no separate payload drag
actuator:
  time_constant_s: 0.1     # assumed: small hobby-servo winch (no published value)
  rate_limit_per_s: 2.0    # assumed: full travel in 0.5 s
