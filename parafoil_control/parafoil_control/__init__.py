"""parafoil_control: trajectory tracking (lateral: asymmetric brake with turn-rate feedforward;
longitudinal: symmetric brake on the along-track error) plus flare. Core in ``core``."""
