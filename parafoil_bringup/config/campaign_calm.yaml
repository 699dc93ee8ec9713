# Calm-air campaign: the default campaign (campaign_default.yaml) without turbulence, to show how
# much of the miss the gusts cause. Only the mean wind (shear, veer); navigation noise as default.
turbulence: none
