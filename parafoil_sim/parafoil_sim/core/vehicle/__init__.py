"""Vehicle parameter sets (YAML, validated on load)."""
from .parameters import (
    VehicleError,
    VehicleParameters,
    bundled_vehicles,
    geometric_scaling,
    load_vehicle,
    parse_vehicle,
    read_vehicle_file,
    resolve_vehicle,
    vehicle_path,
)

__all__ = ["VehicleError", "VehicleParameters", "bundled_vehicles", "geometric_scaling", "load_vehicle",
           "parse_vehicle", "read_vehicle_file", "resolve_vehicle", "vehicle_path"]
