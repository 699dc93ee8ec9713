"""Vehicle parameter sets (YAML, validated on load)."""
from .parameters import VehicleError, VehicleParameters, bundled_vehicles, load_vehicle, resolve_vehicle, vehicle_path

__all__ = ["VehicleError", "VehicleParameters", "bundled_vehicles", "load_vehicle", "resolve_vehicle", "vehicle_path"]
