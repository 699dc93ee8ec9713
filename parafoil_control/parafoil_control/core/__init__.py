"""ROS-free tracking controllers."""
from .identification import TurnIdentification
from .tracking import (
    BrakeCommand,
    ControllerGains,
    DerivedGains,
    JamDetector,
    TrackingController,
    TurnRateMap,
    mix_brakes,
    path_errors,
)

__all__ = ["BrakeCommand", "ControllerGains", "DerivedGains", "JamDetector", "TrackingController",
           "TurnIdentification", "TurnRateMap", "mix_brakes", "path_errors"]
