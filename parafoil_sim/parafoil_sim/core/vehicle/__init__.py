"""Vehicle parameter sets (YAML, validated on load)."""
from .parameters import VehicleParameters, load_vehicle

__all__ = ["VehicleParameters", "load_vehicle"]
