"""The landing-heading rule and the landing errors: one definition for guidance, sim and reports."""
import math

from .angles import path_errors, wrap_pi

# Below this surface wind (m/s) "into the wind" is arbitrary: the fallback heading is used.
CALM_WIND_MPS = 0.5


def into_wind_rad(surface_wind_en, fallback_rad=0.0, calm_mps=CALM_WIND_MPS):
    """Heading (ENU rad) into a surface wind (east, north m/s), or fallback_rad in calm air."""
    we, wn = surface_wind_en[0], surface_wind_en[1]
    if math.hypot(we, wn) < calm_mps:
        return fallback_rad
    return math.atan2(-wn, -we)


def landing_heading_rad(wind, fallback_rad=0.0, calm_mps=CALM_WIND_MPS):
    """Heading (ENU rad) into the surface wind of a WindProfile, or fallback_rad in calm air."""
    return into_wind_rad(wind(0.0), fallback_rad, calm_mps)


def landing_errors(position, velocity, heading, psi_f_rad, target_xy=(0.0, 0.0)):
    """Miss from the target, heading error to the landing heading psi_f_rad, touchdown speeds, and
    the touchdown in the landing heading's frame: along (+ = long, past the target) and across
    (+ = left of the landing line), the range / cross-range split dispersion is reported in."""
    along, across = path_errors(position[0], position[1], target_xy[0], target_xy[1], psi_f_rad)
    return {"miss_m": float(math.hypot(position[0] - target_xy[0], position[1] - target_xy[1])),
            "heading_error_deg": float(abs(math.degrees(wrap_pi(heading - psi_f_rad)))),
            "touchdown_vertical_mps": float(-velocity[2]),
            "touchdown_horizontal_mps": float(math.hypot(velocity[0], velocity[1])),
            "touchdown_along_m": float(along), "touchdown_across_m": float(across)}
