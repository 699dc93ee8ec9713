# The paper's experiment (issue 14): a vehicle of the X-38 parafoil's class, 1200 m release, wide
# initial positions and headings, a strong sheared mean wind plus Dryden turbulence.
# `ros2 run parafoil_bringup montecarlo --campaign parafoil_bringup/config/campaign_paper.yaml --runs 600`
# with `wind_knowledge: perfect` and/or `single_reference: true` for the paper's conditions
# (its headline figures are with the wind known). What the paper does not state is our choice,
# said so beside it.
vehicle: heavy                     # the bundled 1555 kg class (heavy.yaml states its scaling)
release_altitude_m: 1200.0         # the paper's H (the public notebook: H = 1200 m)
release_distance_m: [300.0, 1500.0]         # our choice: up to the still-air glide range (L/D ~ 2.3 from 1200 m)
release_reach_spare: 0.2           # ... mapped into the paper's "landing cone" (the positions from which a feasible
                                   # trajectory exists) with 20 % of the air path to spare: releases with less lose
                                   # their reach in the identification manoeuvre and the turn to face the target
                                   # (docs/results.md, 2026-12-17); null: the range as drawn, 3.8 % beyond any reach
release_bearing_from_upwind_deg: [-180.0, 180.0]   # any bearing ("wide initial positions")
heading_deg: [-180.0, 180.0]       # any heading
wind_speed_10m_mps: [3.0, 6.0]     # our choice: "strong" against the ~18 m/s airspeed, with shear
shear_exponent: [0.10, 0.20]
turbulence: light                  # MIL-F-8785C light, as in every campaign here
em: {heading_constraint: false}    # the paper's EM: homing on the target after the energy management, no final turn
