#!/usr/bin/env python3
"""What each vehicle flies (issue 14): the identification manoeuvre on the 6-DOF plant in the
default campaign's conditions (light turbulence, navigation noise and latency), the vehicle scales
it reports, and the settings the guidance, control and EM derive from them.
Usage: python parafoil_bringup/benchmarks/derived_settings.py [--vehicles snowflake heavy my.yaml]
[--seed 0]. Prints one block per vehicle, last line JSON."""
import argparse
import dataclasses
import json

from parafoil_bringup.core import closed_loop
from parafoil_bringup.core.campaign import load_campaign, scenario
from parafoil_guidance.core import make_guidance
from parafoil_sim.core.vehicle import bundled_vehicles


def derived(vehicle, seed=0):
    from parafoil_control.core import ControllerGains, TrackingController
    scn = scenario(load_campaign(overrides={"vehicle": vehicle}), seed, "scp")
    ctrl = TrackingController(ControllerGains(**scn.gains))
    seen = {}

    def observe(t, nav, g, sim):
        if ctrl.scales is not None and g.plan is not None and "guidance" not in seen:
            seen["guidance"] = g.derived()
    res = closed_loop.run(scn, controller=ctrl, observer=observe)
    em = make_guidance("em")
    em.set_vehicle(ctrl.scales)
    return {"scales": dataclasses.asdict(ctrl.scales), "control": dataclasses.asdict(ctrl.d),
            "guidance": seen.get("guidance"), "em": em.derived(), "miss_m": res["miss_m"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", nargs="+", default=bundled_vehicles())
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    out = {}
    for v in a.vehicles:
        out[v] = d = derived(v, a.seed)
        print(f"{v}:")
        for part in ("scales", "control", "guidance", "em"):
            print(f"  {part:9s} " + ", ".join(f"{k} {x:.4g}" for k, x in (d[part] or {}).items() if x is not None))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
