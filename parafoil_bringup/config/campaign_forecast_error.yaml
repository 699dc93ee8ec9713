# The default campaign, but the guidance knows the wind only as a forecast with error:
# a constant bias of 1 m/s in a random direction per run, plus a random error of 0.5 m/s
# correlated over ~300 m of altitude (parafoil_sim core/scenario.py known_wind). Forecast-vs-sounding errors
# of 1-2 m/s are typical of mesoscale forecasts in the boundary layer (e.g. JPADS
# mission-planner wind studies), so this is a moderate case.
forecast_bias_mps: 1.0
forecast_random_mps: 0.5
