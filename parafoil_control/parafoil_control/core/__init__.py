"""ROS-free tracking controllers."""
from .tracking import (
    BrakeCommand,
    ControllerGains,
    JamDetector,
    TrackingController,
    TurnRateMap,
    mix_brakes,
    path_errors,
)

__all__ = ["BrakeCommand", "ControllerGains", "JamDetector", "TrackingController", "TurnRateMap", "mix_brakes",
           "path_errors"]
