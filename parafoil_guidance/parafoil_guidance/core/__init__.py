"""ROS-free guidance core (numpy + Clarabel): importable without rclpy."""
from .atmosphere import density_kgpm3
from .model import DescentModel
from .problem import GuidanceProblem, ProblemError, Weights
from .replanner import Replanner, ReplanSettings
from .scp import Plan, ScpGuidance, ScpSettings
from .wind_profile import WindProfile

__all__ = [
    "DescentModel", "GuidanceProblem", "Plan", "ProblemError", "Replanner", "ReplanSettings",
    "ScpGuidance", "ScpSettings", "Weights", "WindProfile", "density_kgpm3",
]
