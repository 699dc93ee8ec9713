# The paper's experiment (campaign_paper.yaml) with both of its conditions (issue 14): the wind
# known as a function of altitude, gusts included, and one plan from release to the ground.
# `ros2 run parafoil_bringup montecarlo --campaign parafoil_bringup/config/campaign_paper_wind_known_single_reference.yaml --runs 600 --guidance scp`
base: campaign_paper.yaml
wind_knowledge: perfect
single_reference: true
