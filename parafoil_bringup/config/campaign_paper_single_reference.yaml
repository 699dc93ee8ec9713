# The paper's Fig. 'landing' mode (issue 14): its experiment (campaign_paper.yaml) with one plan
# made at release and tracked to the ground, no replanning (SCP only; the EM is as replanned).
# `ros2 run parafoil_bringup montecarlo --campaign parafoil_bringup/config/campaign_paper_single_reference.yaml --runs 600 --guidance scp`
base: campaign_paper.yaml
single_reference: true
