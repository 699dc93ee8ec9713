"""ROS-free guidance core (numpy + Clarabel): importable without rclpy."""
from parafoil_common.core import WindProfile

from .atmosphere import density_kgpm3
from .energy_management import EmSettings, EnergyManagementGuidance
from .guidance import GUIDANCES, make_guidance
from .model import DescentModel
from .problem import GuidanceProblem, ProblemError, Weights
from .replanner import Replanner, ReplanSettings
from .scp import Plan, ScpGuidance, ScpSettings

__all__ = [
    "GUIDANCES", "DescentModel", "EmSettings", "EnergyManagementGuidance", "GuidanceProblem", "Plan", "ProblemError",
    "Replanner", "ReplanSettings", "ScpGuidance", "ScpSettings", "Weights", "WindProfile", "density_kgpm3",
    "make_guidance",
]
