#!/usr/bin/env python3
"""Independent optimality check (issue 3): converged SCP cost vs a direct-collocation solve of
the same discretized non-convex problem by IPOPT (CasADi; test/benchmark-only dependency).

NLP: decision = node headings psi_1..psi_M (psi_0 fixed), the same flown model as the SCP's
feasible trajectories (heading linear in time between nodes, speed v(z(t)), wind integrated
along z(t), same 8-point quadrature), cost alpha1 ||p_N - p_f|| + alpha2 ||e(psi_N) - e_f|| +
sum_k c_k ||v_k+1 e(psi_k+1) - v_k e(psi_k)||^2, constraint |psi_k+1 - psi_k| <= psidot_max dt_k.
IPOPT is started from the SCP solution and from a straight-line guess; the better local optimum
is the reference. Prints the ratio distribution (converged SCP plans, and all) and one JSON line.
Usage: python parafoil_guidance/benchmarks/optimality.py [cases=20] [seed=11] [nodes: the replanner's]
"""
import json
import os
import sys

import numpy as np

_here = os.path.dirname(__file__)
sys.path[:0] = [os.path.join(_here, ".."), os.path.join(_here, "..", "..", "parafoil_common")]
from parafoil_guidance.core import ScpGuidance  # noqa: E402
from parafoil_guidance.core.cases import random_problem  # noqa: E402
from parafoil_guidance.core.discretization import Discretization  # noqa: E402
from parafoil_guidance.core.model import GL_NODES  # noqa: E402
from parafoil_guidance.core.subproblem_data import plan_data  # noqa: E402


def nlp_cost(problem, psi0_guesses, reach=False):
    """Best IPOPT local optimum. reach=True (the SCP plan reaches the target): the miss is a
    terminal equality constraint instead of a cost term; the norm's kink at zero miss otherwise
    makes IPOPT fail (measured: 7 of 7 reachable cases), and the optimum has zero miss anyway."""
    import casadi as ca

    g = ScpGuidance()
    disc = Discretization(problem)
    d = plan_data(problem, disc, g._structure(problem.nodes))
    M = problem.nodes - 1
    X = ca.SX.sym("psi", M)
    s_miss = ca.SX.sym("s", 1)
    psi = ca.vertcat(problem.heading_rad, X)
    pos = ca.DM(disc.x0 + disc.W.sum(0))
    dpsi = psi[1:] - psi[:-1]
    for k in range(M):
        for q in range(len(GL_NODES)):
            ang = psi[k] + dpsi[k] * GL_NODES[q]
            pos = pos + disc.vq_w[k, q] * ca.vertcat(ca.cos(ang), ca.sin(ang))
    miss_vec = pos - ca.DM(disc.target)
    e_f = np.array([np.cos(problem.target_heading_rad), np.sin(problem.target_heading_rad)])
    head_vec = ca.vertcat(ca.cos(psi[-1]), ca.sin(psi[-1])) - ca.DM(e_f)
    u = ca.horzcat(disc.v * ca.cos(psi), disc.v * ca.sin(psi))
    du = u[1:, :] - u[:-1, :]
    smooth = ca.sum1(ca.DM(d["c"]) * ca.sum2(du ** 2))
    w = problem.weights
    head = w.heading * ca.sqrt(ca.sumsqr(head_vec) + 1e-12)
    if reach:
        J = head + smooth + 0 * s_miss
        gcons = ca.vertcat(dpsi, miss_vec)
        lbg = np.concatenate([-disc.max_dpsi, [0.0, 0.0]])
        ubg = np.concatenate([disc.max_dpsi, [0.0, 0.0]])
    else:
        J = w.miss * s_miss + head + smooth
        # epigraph of the miss norm, smoothed at 0 by 1e-12 m^2 (1e-4 in cost at alpha1 = 100)
        gcons = ca.vertcat(dpsi, s_miss - ca.sqrt(ca.sumsqr(miss_vec) + 1e-12))
        lbg = np.concatenate([-disc.max_dpsi, [0.0]])
        ubg = np.concatenate([disc.max_dpsi, [np.inf]])
    solver = ca.nlpsol("s", "ipopt", {"x": ca.vertcat(X, s_miss), "f": J, "g": gcons},
                       {"ipopt.print_level": 0, "print_time": 0, "ipopt.tol": 1e-8, "ipopt.max_iter": 3000,
                        "ipopt.mu_strategy": "adaptive"})
    best = np.inf
    for guess in psi0_guesses:
        p = disc.propagate(guess)
        s0 = np.linalg.norm(p[-1] - disc.target) + 1e-3
        r = solver(x0=np.concatenate([guess[1:], [s0]]), lbg=lbg, ubg=ubg, lbx=np.r_[-np.inf * np.ones(M), 0.0])
        if os.environ.get("OPT_DEBUG"):
            print(solver.stats()["return_status"], float(r["f"]))
        if solver.stats()["return_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            best = min(best, float(r["f"]))
    return best


def main(cases=20, seed=11, nodes=None):
    from parafoil_guidance.core import ReplanSettings
    nodes = nodes or ReplanSettings().nodes
    rng = np.random.default_rng(seed)
    g = ScpGuidance()
    ratios, conv = [], []
    for _ in range(cases):
        p = random_problem(rng, nodes=nodes)
        plan = g.solve(p)
        straight = np.full(p.nodes, p.heading_rad)
        ref = nlp_cost(p, [plan.heading, straight], reach=plan.terminal_miss_m < 0.05)
        ratio = plan.cost / ref if np.isfinite(ref) else float("nan")   # nan: IPOPT found no solution
        ratios.append(ratio)
        conv.append(plan.converged)
        print(f"scp {plan.cost:10.4f}  ipopt {ref:10.4f}  ratio {ratio:.4f}  "
              f"miss {plan.terminal_miss_m:8.2f} m  converged {plan.converged}", flush=True)
    r, c = np.array(ratios), np.array(conv)
    ok = np.isfinite(r)
    res = {"cases": cases, "seed": seed, "nodes": nodes, "reference_solved": int(ok.sum()),
           "reference_failed": int(cases - ok.sum()),
           "scp_converged": int(c.sum())}
    # the check is on converged SCP plans; plans stopped by the iteration cap are listed apart
    for name, sel in (("converged", ok & c), ("all", ok)):
        if sel.any():
            x = r[sel]
            res.update({f"{name}_cases": int(sel.sum()), f"{name}_ratio_median": float(np.median(x)),
                        f"{name}_ratio_p90": float(np.percentile(x, 90)), f"{name}_ratio_max": float(x.max()),
                        f"{name}_ratio_min": float(x.min()), f"{name}_within_2pct": float(np.mean(x <= 1.02))})
    if (ok & c).any():
        x = r[ok & c]
        print(f"converged SCP plans: {x.size}; cost / IPOPT median {np.median(x):.4f}, p90 "
              f"{np.percentile(x, 90):.4f}, max {x.max():.4f}; within 2 %: {np.mean(x <= 1.02):.0%}")
    print(json.dumps(res))
    return res


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:4]]
    main(*args)
