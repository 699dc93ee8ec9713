# The forecast-error campaign (campaign_forecast_error.yaml) with the SCP guidance estimating the
# forecast error in flight: the wind estimator's 60 s average of its gust estimate is added to the
# known profile for planning (ReplanSettings.estimate_wind_bias). Fly with --guidance scp.
forecast_bias_mps: 1.0
forecast_random_mps: 0.5
replan:
  estimate_wind_bias: true
