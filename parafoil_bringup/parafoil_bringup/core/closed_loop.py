"""ROS-free closed loop: truth plant + a guidance (SCP replanning or EM baseline) + tracking control.

One function, ``run(scenario)``, used by the Monte-Carlo campaign, the tests and as the reference
for the ROS node set. Both guidances sit behind one interface (``step(nav, wind)``, ``output``,
``landing_heading``) and the controller follows whatever they output. Never emits a NaN command:
every command is checked; bad navigation samples are skipped by the guidance and held over by
the controller.
"""
import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np
from parafoil_common.core import HeadingCommand, NavState, WindProfile, landing_errors
from parafoil_common.core.navigation import SharedNavFilter
from parafoil_common.core.wire import (
    brake_state_as_received,
    heading_command_as_received,
    nav_as_received,
    reference_as_received,
)
from parafoil_control.core import ControllerGains, TrackingController
from parafoil_guidance.core import make_guidance
from parafoil_sim.core.scenario import (
    FlightConditions,
    build_sim,
    conditions_from_parameters,
    known_wind,
    landing_state,
    perfect_wind,
    truth_wind,
)

__all__ = ["Scenario", "known_wind", "run", "scenario_from_sim_yaml", "truth_wind"]


@dataclass
class Scenario(FlightConditions):
    """One flight: the drop's conditions plus the guidance and control that fly it."""

    guidance: str = "scp"             # scp | em
    control_rate_hz: float = 10.0
    inject_nan_at_s: float | None = None    # test hook: one NaN navigation sample at this time
    record_every_s: float = 1.0
    max_time_s: float = 1500.0
    # what the guidance knows of the wind: "forecast" (the known profile; today's behaviour) or
    # "perfect" (the realized wind, gusts included, as a function of altitude: the paper's
    # "known wind distribution"; the drop's turbulence frozen in altitude, parafoil_sim's perfect_wind)
    wind_knowledge: str = "forecast"
    single_reference: bool = False    # SCP: one plan at release, tracked to the ground (the paper's Fig. 'landing')
    replan: dict = field(default_factory=dict)            # ReplanSettings overrides
    gains: dict = field(default_factory=dict)             # ControllerGains overrides
    wind_estimator: dict = field(default_factory=dict)    # WindEstimatorSettings overrides
    em: dict = field(default_factory=dict)                # EmSettings overrides (the EM baseline)


def scenario_from_sim_yaml(path, **overrides):
    """The Scenario a sim_node parameter file describes (so the ROS-free runner flies the same)."""
    import yaml
    params = yaml.safe_load(open(path))["parafoil_sim"]["ros__parameters"]
    kw = conditions_from_parameters(params)
    kw.update(overrides)
    return Scenario(**kw)


def _share_navigation_filter(guidance, ctrl):
    """The guidance's and the controller's navigation filters (one per node in ROS, fed the same
    samples) are one filter here: SharedNavFilter, the same flight to the bit at half the cost."""
    guidance.nav_filter = ctrl.nav_filter = SharedNavFilter()


def run(scn: Scenario, observer=None, guidance_wind: WindProfile | None = None,
        controller: TrackingController | None = None) -> dict:
    """Fly one scenario to touchdown. observer(t, nav, guidance, sim), if given, is called at
    every control step after guidance (diagnostics such as benchmarks/miss_budget.py).
    guidance_wind replaces the wind the guidance knows (studies such as benchmarks/gust_preview.py);
    the landing heading stays the one of the scenario's known wind. controller: a fresh
    TrackingController to fly with (studies read its identified vehicle and turn map after the
    flight); None = one with the scenario's gains."""
    if scn.wind_knowledge not in ("forecast", "perfect"):
        raise ValueError(f"wind_knowledge must be forecast|perfect (got {scn.wind_knowledge!r})")
    if scn.single_reference and scn.guidance == "scp":
        # one plan for the whole descent: it must use all of it (the energy margin is left for
        # replans to spend, and there are none)
        scn = dataclasses.replace(scn, replan={**scn.replan, "time_margin": 0.0})
    wall0 = time.perf_counter()
    truth = truth_wind(scn)
    wind = known_wind(scn, truth)
    # identifies the vehicle first
    ctrl = controller if controller is not None else TrackingController(ControllerGains(**scn.gains))
    plant_scn, plant_wind = scn, truth
    if scn.wind_knowledge == "perfect" and guidance_wind is None:
        # the plant flies the drop's turbulence frozen in altitude and the guidance is given it; the
        # in-flight gust estimate is off (its job is what the knowledge does)
        plant_wind, guidance_wind = perfect_wind(scn, truth, wind, ctrl.g.ds_trim)
        plant_scn = dataclasses.replace(scn, turbulence="none")
        scn = dataclasses.replace(scn, replan={**scn.replan, "estimate_gust": False})
    sim = build_sim(plant_scn, plant_wind)
    guidance = make_guidance(scn.guidance, replan=scn.replan, wind_estimator=scn.wind_estimator, em=scn.em)
    _share_navigation_filter(guidance, ctrl)
    psi_f = guidance.landing_heading(wind)
    if guidance_wind is not None:
        wind = guidance_wind
        if scn.guidance == "scp":
            guidance.s.target_heading_rad = psi_f
    dt = 1.0 / scn.control_rate_hz
    nav = sim.nav()
    flags, rec = set(), []
    next_rec = 0.0
    nan_injected = False
    received = (None, None)    # (guidance output, as the controller node would decode it)
    while sim.touchdown is None and sim.t < scn.max_time_s:
        used = nav_as_received(nav)   # exactly what the nodes decode from the odometry message
        if scn.inject_nan_at_s is not None and not nan_injected and nav.t >= scn.inject_nan_at_s:
            used = NavState(nav.t, np.full(3, np.nan), np.full(3, np.inf), float("nan"), nav.yaw_rate_rps)
            nan_injected = True
            flags.add("nan_nav_injected")
        # single reference: after the first output, the guidance is not asked again
        frozen = scn.single_reference and scn.guidance == "scp" and guidance.output is not None
        new = None if frozen else guidance.step(used, wind)
        if getattr(new, "status", "") == "solver_failure":
            flags.add("solver_failure")
        out = guidance.output
        if out is not received[0]:
            received = (out, None if out is None else heading_command_as_received(out)
                        if isinstance(out, HeadingCommand) else reference_as_received(out))
        cmd = ctrl.follow(used, received[1], brakes=brake_state_as_received(sim.brakes), wind=wind)
        if ctrl.identified_new:            # the vehicle is known: the guidance derives its settings
            guidance.set_vehicle(ctrl.scales)
        if ctrl.jam_new is not None:       # the controller found a jammed brake: plan with what is left
            flags.add(f"jam_detected_{('left', 'right')[ctrl.jam_new]}")
            if hasattr(guidance, "set_turn_authority"):
                guidance.set_turn_authority(*ctrl.turn_authority())
        if observer is not None:
            observer(nav.t, nav, guidance, sim)
        if not (math.isfinite(cmd.left) and math.isfinite(cmd.right)):  # pragma: no cover - guarded
            raise AssertionError("NaN brake command")
        if sim.t >= next_rec:
            tr = sim.truth()
            out = guidance.output
            ref = out.sample(sim.t) if hasattr(out, "sample") else (np.nan, np.nan)
            rec.append([sim.t, *tr["position_m"], tr["heading_rad"], cmd.left, cmd.right, ref[0], ref[1]])
            next_rec += scn.record_every_s
        nav = sim.step(cmd.left, cmd.right, dt)
    land = landing_state(sim)
    if not land.touched_down:
        flags.add("timeout")
    flags.update(sim.fault_flags())
    pos, vel, head = land.position_m, land.velocity_mps, land.heading_rad
    hist = guidance.history
    return {
        "seed": scn.seed, "guidance": scn.guidance, **landing_errors(pos, vel, head, psi_f),
        "touchdown_x_m": float(pos[0]), "touchdown_y_m": float(pos[1]),
        "flight_time_s": float(sim.t), "wall_time_s": time.perf_counter() - wall0,
        "scp_iterations_max": int(max((h.iterations for h in hist), default=0)),
        "solve_time_ms_median": float(np.median([h.solve_time_s for h in hist]) * 1e3) if hist else 0.0,
        "replans": len(hist), "turn_gain_identified": ctrl.map.k if ctrl.map else float("nan"),
        "vehicle_scales": ctrl.scales.as_list() if ctrl.scales else None,
        "flags": sorted(flags), "trajectory": rec,
    }
