"""Baseline: X-38 / PGNC-style energy-management (EM) guidance, the paper's comparison.

A sequence of heading-command segments switched on altitude/energy: HOMING toward an
energy-management centre (EMC) upwind of the target; ENERGY MANAGEMENT: circling the EMC while
there is excess altitude; then to the final-turn point (FTP) downwind of the target at
(v - w) h_fa / r (target + (v - w)(h/r) along the wind direction, as the X-38 parafoil GNC
descriptions put it), a FINAL TURN of ~180 deg into the wind, FINAL APPROACH toward the target
into the wind, and FLARE (done by the shared controller).

Same interface as the SCP ``Replanner`` (``step(nav, wind)``, ``output``, ``landing_heading``):
its output is a ``HeadingCommand`` instead of a reference trajectory, tracked by the same
controller and plant.
"""
import math
from dataclasses import dataclass

from parafoil_common.core import HeadingCommand, NavFilter, NavState, landing_heading_rad, wrap_pi
from parafoil_common.core.landing import into_wind_rad
from parafoil_common.core.settings import setting
from parafoil_common.core.vehicle_scales import VehicleScales


@dataclass
class EmSettings:
    """Geometry relative to the identified vehicle (VehicleScales): lengths in min turn radii
    R = airspeed / k, times in 1 / k (the time to turn 1 rad at full deflection)."""

    final_approach_turns: float = setting(9.4, "the final approach starts this many 1 / k before touchdown (its "
                                               "height: this / k x the sink rate)", 0.1, 1000.0)
    emc_upwind_radii: float = setting(10.3, "energy-management centre upwind of the target (min turn radii)",
                                      0.0, 1000.0)
    loiter_radius_radii: float = setting(4.1, "loiter radius about the EMC (min turn radii)", 1.0, 1000.0)
    ftp_capture_radii: float = setting(1.7, "the final turn starts within this distance of the final-turn point "
                                            "(min turn radii)", 0.01, 100.0)
    energy_margin: float = setting(1.15, "leave the EMC for the final-turn point when h <= margin x h needed",
                                   1.0, 5.0)
    heading_constraint: bool = setting(True, "fly the final turn into the wind and land on that heading; false: "
                                             "home on the target after the energy management (the paper's EM)")
    target_x_m: float = setting(0.0, "target east (m, map)", -1e5, 1e5, in_flight=True)
    target_y_m: float = setting(0.0, "target north (m, map)", -1e5, 1e5, in_flight=True)


class EnergyManagementGuidance:
    def __init__(self, settings: EmSettings | None = None):
        self.s = settings or EmSettings()
        self.phase = "homing"
        self.output: HeadingCommand | None = None
        self.history = []       # EM makes no plans: kept empty for the shared result schema
        self.last_error = ""
        self.nav_filter = NavFilter()
        self.scales: VehicleScales | None = None   # the identified vehicle (set_vehicle): no command before it

    def set_vehicle(self, scales: VehicleScales):
        self.scales = scales

    def derived(self) -> dict:
        """The geometry flown, in SI units, from the identified vehicle."""
        s, v = self.s, self.scales
        r = v.turn_radius_m
        return {"final_approach_altitude_m": s.final_approach_turns / v.turn_gain_rps * v.sink_rate_mps,
                "emc_upwind_m": s.emc_upwind_radii * r, "loiter_radius_m": s.loiter_radius_radii * r,
                "ftp_capture_m": s.ftp_capture_radii * r}

    def describe_derived(self) -> str:
        return ", ".join(f"{n} {v:.4g}" for n, v in self.derived().items())

    @property
    def target(self):
        return (self.s.target_x_m, self.s.target_y_m)

    def set_target(self, x_m, y_m):
        self.s.target_x_m, self.s.target_y_m = float(x_m), float(y_m)

    def landing_heading(self, wind):
        """EM lands into the surface wind (it has no heading target of its own)."""
        return landing_heading_rad(wind)

    def step(self, nav: NavState, wind) -> HeadingCommand | None:
        """One navigation sample -> the heading command (also kept as ``output``); a non-finite
        sample is ignored (returns None, the last command stands). Through a GNSS outage the
        command is made from dead reckoning (NavFilter)."""
        nav = self.nav_filter.update(nav)
        if self.scales is None:
            self.last_error = "waiting for the vehicle identification"
            return None
        if not nav.is_finite():
            self.last_error = "non-finite navigation sample ignored"
            return None
        pos, vel = nav.position_m, nav.velocity_mps
        w = wind(pos[2])
        air = math.hypot(vel[0] - w[0], vel[1] - w[1])
        w0 = wind(0.0)
        h_des = self.heading_command(pos[0], pos[1], pos[2], nav.heading_rad, air, -vel[2], w0, into_wind_rad(w0))
        self.output = HeadingCommand(t=nav.t, heading_rad=h_des, phase=self.phase)
        return self.output

    def heading_command(self, x, y, z, heading, airspeed, sink, wind_xy, landing_heading_rad):
        """Desired heading (rad, ENU) for the current state; updates the phase. The final approach
        flies the landing heading (into the surface wind, the one rule of parafoil_common)."""
        s, d = self.s, self.derived()
        h_fa, loiter = d["final_approach_altitude_m"], d["loiter_radius_m"]
        wspd = math.hypot(*wind_xy)
        # unit vector along which the final approach is laid out downwind of the target
        ux, uy = -math.cos(landing_heading_rad), -math.sin(landing_heading_rad)
        tx, ty = self.target
        sink = max(sink, 0.3)
        ground_fa = max(airspeed - wspd, 0.5)
        d_fa = ground_fa * h_fa / sink
        ftp = (tx + ux * d_fa, ty + uy * d_fa)                        # downwind of the target
        emc = (tx - ux * d["emc_upwind_m"], ty - uy * d["emc_upwind_m"])     # upwind of the target
        into_wind = landing_heading_rad
        if self.phase in ("homing", "energy_management"):
            # altitude needed to reach the FTP (worst case: flying downwind costs the least time)
            d_ftp = math.hypot(ftp[0] - x, ftp[1] - y)
            h_need = h_fa + sink * d_ftp / max(airspeed, 0.5)
            if not s.heading_constraint:   # no final approach to lay out: the height to reach the target
                h_need = sink * math.hypot(tx - x, ty - y) / max(airspeed, 0.5)
            if z <= s.energy_margin * h_need:
                self.phase = "to_ftp" if s.heading_constraint else "final_approach"
            else:
                d_emc = math.hypot(emc[0] - x, emc[1] - y)
                if d_emc > 2.0 * loiter and self.phase == "homing":
                    return math.atan2(emc[1] - y, emc[0] - x)
                self.phase = "energy_management"
                # circle the EMC: heading tangent to the circle + radial correction
                ang = math.atan2(y - emc[1], x - emc[0])
                radial = (d_emc - loiter) / loiter
                return ang + math.pi / 2 + math.atan(2.0 * radial)
        if self.phase == "to_ftp":
            if math.hypot(ftp[0] - x, ftp[1] - y) < d["ftp_capture_m"] or z < h_fa:
                self.phase = "final_turn"
            else:
                return math.atan2(ftp[1] - y, ftp[0] - x)
        if self.phase == "final_turn":
            if abs(wrap_pi(into_wind - heading)) < math.radians(20):
                self.phase = "final_approach"
            return into_wind
        # final approach: home on the target, crab against the wind
        return math.atan2(ty - y, tx - x)
