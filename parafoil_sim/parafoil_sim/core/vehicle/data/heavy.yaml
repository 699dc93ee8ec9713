# Heavy system (Yakimenko 2015, via docs/reference.md: "a heavy system (1555 kg, 100 m^2, span 14.3 m) reusing the
# Snowflake coefficients with CLds 0.21, CDds 0.05"). Geometry/inertia not published there:
# scaled from Snowflake (Yakimenko 2015 Table 5.3) with k = 14.3 / 1.35 = 10.59:
# lengths x k, inertia x (m ratio) k^2, apparent mass x k^3, apparent inertia x k^5 (air volume
# scaling). These scalings are this project's assumption.
name: heavy
mass_kg: 1555.0
span_m: 14.3
chord_m: 7.0
thickness_m: 0.79
area_m2: 100.0
rigging_angle_deg: -12.0
inertia_kgm2: [[30520.0, 0.0, 2180.0], [0.0, 29060.0, 0.0], [2180.0, 0.0, 3850.0]]
apparent_mass_kg: [14.2, 38.0, 499.0]
apparent_inertia_kgm2: [7100.0, 18400.0, 316.0]
cg_to_canopy_m: [0.487, 0.0, -11.76]
max_brake_m: 1.38
published_trim_airspeed_mps: null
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
  Clda: -0.0035
  Cnb: -0.0015
  Cnp: -0.082
  Cnr: -0.27
  Cnda: 0.0115
  CLds: 0.21
  CDds: 0.05
payload:
  drag_area_m2: 0.5   # assumed: 1.2 m x 1.2 m cargo pallet face, CD ~ 0.35
actuator:
  time_constant_s: 0.3   # assumed: large electric winch
  rate_limit_per_s: 0.5  # assumed
