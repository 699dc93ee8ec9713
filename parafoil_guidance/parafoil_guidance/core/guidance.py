"""The interface every guidance of this package implements, and the one place that builds one by name.

A guidance is fed navigation samples and keeps its newest output for the controller:

    step(nav: NavState, wind: WindProfile) -> new output or None
    output          -> ReferenceTrajectory (SCP plan) | HeadingCommand (EM) | None (nothing yet)
    landing_heading(wind) -> the heading (ENU rad) it lands on
    set_target(x_m, y_m)
    history, last_error   (plans made; the last rejected input, for diagnostics)
"""
from .energy_management import EmSettings, EnergyManagementGuidance
from .replanner import Replanner, ReplanSettings
from .scp import ScpSettings
from .wind_estimator import WindEstimatorSettings

GUIDANCES = ("scp", "em")


def make_guidance(name, replan=None, wind_estimator=None, em=None, scp=None):
    """A guidance by name; replan / wind_estimator / em / scp: settings objects or dicts of overrides."""
    def settings(cls, value):
        return value if isinstance(value, cls) else cls(**(value or {}))
    if name == "scp":
        return Replanner(settings(ReplanSettings, replan), settings(ScpSettings, scp),
                         wind_settings=settings(WindEstimatorSettings, wind_estimator))
    if name == "em":
        return EnergyManagementGuidance(settings(EmSettings, em))
    raise ValueError(f"guidance must be one of {GUIDANCES} (got {name!r})")
