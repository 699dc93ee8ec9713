# Medium system, 200 kg under 30 m^2 (the class between the Snowflake and the heavy system: the
# 100-500 kg guided parafoils of precision airdrop). No complete published parameter set of that
# class is at hand, so it is the Snowflake (Yakimenko 2015 Table 5.3, docs/reference.md) scaled as
# heavy.yaml is: span 7.4 m, k = 7.4 / 1.35 = 5.48; lengths x k, area x k^2, inertia x (m ratio)
# k^2, apparent mass x k^3, apparent inertia x k^5 (air volume scaling); the aerodynamic
# coefficients are the heavy system's (the Snowflake's with CLds 0.21, CDds 0.05). These scalings
# are this project's assumption; the wing loading (6.7 kg/m^2) sits between the two others' (2.4, 15.6).
name: medium
mass_kg: 200.0
span_m: 7.4
chord_m: 4.11
thickness_m: 0.41
area_m2: 30.0
rigging_angle_deg: -12.0
inertia_kgm2: [[1052.0, 0.0, 75.0], [0.0, 1002.0, 0.0], [75.0, 0.0, 133.0]]
apparent_mass_kg: [1.98, 5.27, 69.2]
apparent_inertia_kgm2: [267.0, 693.0, 11.9]
cg_to_canopy_m: [0.252, 0.0, -6.08]
max_brake_m: 0.71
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
  drag_area_m2: 0.14   # assumed: 0.6 m x 0.6 m container face, CD ~ 0.4
actuator:
  time_constant_s: 0.2   # assumed: between the hobby servo (0.1 s) and the heavy winch (0.3 s)
  rate_limit_per_s: 1.0  # assumed
