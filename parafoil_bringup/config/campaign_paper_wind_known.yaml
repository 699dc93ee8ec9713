# The paper's headline condition (issue 14): its experiment (campaign_paper.yaml) with the wind
# known to the guidance, gusts included, as a function of altitude ("perfect knowledge of the
# strong wind"): the drop's turbulence frozen in altitude, flown by the plant and given to the
# guidance (docs/method.md, the plant).
# `ros2 run parafoil_bringup montecarlo --campaign parafoil_bringup/config/campaign_paper_wind_known.yaml --runs 600`
base: campaign_paper.yaml
wind_knowledge: perfect
