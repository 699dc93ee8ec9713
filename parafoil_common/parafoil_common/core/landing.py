"""The landing-heading rule and the landing errors: one definition for guidance, sim and reports."""
import math

# Below this surface wind (m/s) "into the wind" is arbitrary: the fallback heading is used.
CALM_WIND_MPS = 0.5


def landing_heading_rad(wind, fallback_rad=0.0, calm_mps=CALM_WIND_MPS):
    """Heading (ENU rad) into the surface wind of a WindProfile, or fallback_rad in calm air."""
    w0 = wind(0.0)
    if math.hypot(w0[0], w0[1]) < calm_mps:
        return fallback_rad
    return math.atan2(-w0[1], -w0[0])


def landing_errors(position, velocity, heading, landing_heading_rad, target_xy=(0.0, 0.0)):
    """Miss from the target, heading error to the landing heading, touchdown speeds."""
    err = (heading - landing_heading_rad + math.pi) % (2 * math.pi) - math.pi
    return {"miss_m": float(math.hypot(position[0] - target_xy[0], position[1] - target_xy[1])),
            "heading_error_deg": float(abs(math.degrees(err))),
            "touchdown_vertical_mps": float(-velocity[2]),
            "touchdown_horizontal_mps": float(math.hypot(velocity[0], velocity[1]))}
