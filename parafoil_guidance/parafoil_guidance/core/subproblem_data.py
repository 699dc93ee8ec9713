"""The SCP subproblem's values: per plan (costs, the heading-rate chord, keep-out and
turn-acceleration data) and per iteration (the linearized lower-bound, trust-region, keep-out and
one-sided turn rows, the defect in the miss rows), in the pattern of conic_structure."""
import math

import numpy as np


def plan_data(problem, disc, cs):
    """Per plan: smoothness weights c, heading-rate chords rho, trapezoid weights beta, P's
    values, and the keep-out and turn-acceleration terms when the structure has them."""
    M = cs.M
    v, dt = disc.v, disc.dt
    eps_max = problem.speed_slack_mps
    c = v[:-1] ** 2 * v[1:] ** 2 / (disc.vt ** 6 * dt)          # smoothness weights (paper)
    half = np.sin(np.minimum(disc.max_dpsi / 2.0, np.pi / 2.0))
    rho = 2.0 * np.minimum(v[:-1], v[1:]) * half
    beta = np.zeros(M + 1)
    beta[:-1] += dt / 2.0
    beta[1:] += dt / 2.0
    pdiag = np.zeros((M, 2))
    cdiag = c.copy()
    cdiag_next = np.append(c[1:], 0.0)
    pdiag[:] = (2.0 * (cdiag + cdiag_next))[:, None]
    poff = np.repeat(-2.0 * c[1:], 2)
    P_vals = np.concatenate([pdiag.ravel(), poff])
    out = dict(c=c, rho=rho, beta=beta, P_vals=P_vals, eps_max=eps_max, acc=None,
               q_acc=0.0, offset_acc=0.0, ko=keep_out_data(problem, disc, cs) if cs.zones else None)
    if cs.band >= 2:   # + 2 D^T G D (same-axis entries within two nodes: the band-2 pattern)
        D, g, const = out["acc"] = turn_accel_terms(problem, disc)
        H = 2.0 * D.T @ (g[:, None] * D)
        out["P_vals"] = np.concatenate([P_vals, np.zeros(len(cs.P_rows) - len(P_vals))]) + H[cs.P_rows, cs.P_cols]
        out["q_acc"] = 2.0 * D.T @ (g * const)
        out["offset_acc"] = float(const @ (g * const))
    return out


def keep_out_data(problem, disc, cs):
    """Per plan: the coefficients B_ki of u_i in node position p_k, the zone centres, and the
    radii the nodes must keep. A zone is only constrained at the nodes, so its radius R is
    inflated per node so that the flown path between two nodes outside cannot cut it: a step
    of length l turning at most dpsi bulges l dpsi / 8 off its chord, and a chord whose ends
    are R + delta from the centre comes within sqrt((R + delta)^2 - l^2/4) of it, hence
    delta = sqrt((R + bulge)^2 + l^2/4) - R (the larger of the two steps at a node)."""
    dt, M = disc.dt, cs.M
    i, k = cs.ko_i, cs.ko_k
    B = 0.5 * dt[i - 1] + np.where(i < k, 0.5 * dt[np.minimum(i, M - 1)], 0.0)
    centre = np.array([[z.x_m, z.y_m] for z in problem.keep_out])
    radius = np.array([z.radius_m for z in problem.keep_out])
    step = disc.vt * dt
    bulge = step * disc.max_dpsi / 8.0
    delta = np.sqrt((radius[:, None] + bulge[None, :]) ** 2 + step[None, :] ** 2 / 4.0) - radius[:, None]
    node_delta = np.maximum(delta, np.append(delta[:, 1:], np.zeros((len(radius), 1)), axis=1))
    return dict(B=B, centre=centre, radius=radius, node_radius=radius[:, None] + node_delta)


def keep_out_rows(cs, ko, disc, pos, defect, u0, beta0):
    """A values and b of the keep-out rows, linearized at the flown path pos (N x 2): the
    half-plane n . (p - c) >= R with n the unit vector from the centre to the flown node,
    inside the disc's complement, so a solution with zero slack keeps every node out."""
    rel = pos[None, 1:, :] - ko["centre"][:, None, :]                    # (Z, M, 2)
    dist = np.hypot(rel[..., 0], rel[..., 1])
    nvec = np.where(dist[..., None] > 1e-9, rel / np.maximum(dist, 1e-9)[..., None], np.array([1.0, 0.0]))
    vals = -nvec[cs.ko_z, cs.ko_k - 1, cs.ko_d] * ko["B"]
    base = disc.x0 + np.cumsum(disc.W + defect, axis=0) + beta0 * u0        # p_k without sum B u, k = 1..M
    b = np.einsum("zkd,zkd->zk", nvec, base[None, :, :] - ko["centre"][:, None, :]) - ko["node_radius"]
    return vals, b


def turn_rows(cs, disc, ubar):
    """A values and b of the one-sided turn rows at ubar: cross(a, b) ~ g_a . a + g_b . b - cbar
    with g_a = (b_y, -b_x), g_b = (-a_y, a_x), bounded by v_k v_k+1 sin(dpsi bounds)."""
    a, bb = ubar[:-1], ubar[1:]
    ga = np.stack([bb[:, 1], -bb[:, 0]], axis=1)
    gb = np.stack([-a[:, 1], a[:, 0]], axis=1)
    cbar = a[:, 0] * bb[:, 1] - a[:, 1] * bb[:, 0]
    vv = disc.v[:-1] * disc.v[1:]
    hi = vv * np.sin(np.clip(disc.hi_dpsi, -np.pi / 2, np.pi / 2))
    lo = vv * np.sin(np.clip(disc.lo_dpsi, -np.pi / 2, np.pi / 2))
    k, dd, side = cs.turn_k, cs.turn_d, cs.turn_side
    vals = side * np.where(cs.turn_is_a, ga[k, dd], gb[k, dd])
    fixed = ga[0] @ ubar[0]                    # u_0's term of step 0, moved to b
    b = np.empty(2 * cs.M)
    b[0::2] = hi + cbar
    b[1::2] = -lo - cbar
    b[0] -= fixed
    b[1] += fixed
    return vals, b


def keep_out_excess(ko, pos):
    """Per zone: how far the deepest node is inside its inflated radius (0 if all are out)."""
    rel = pos[None, 1:, :] - ko["centre"][:, None, :]
    return np.maximum(0.0, (ko["node_radius"] - np.hypot(rel[..., 0], rel[..., 1])).max(axis=1))


def turn_accel_terms(problem, disc):
    """Turn-acceleration penalty w_a * integral of psi_ddot^2 dt (beyond the paper): the 6-DOF
    canopy reaches a turn rate through roll, about a second, so a plan that reverses its turn
    between two nodes is not flown as planned. e_k = (u_k+1 - u_k)/dt_k - (u_k - u_k-1)/dt_k-1
    ~ v_k psi_ddot_k dtbar_k, so the integral is sum ||e_k||^2 / (v_k^2 dtbar_k). With the
    current turn rate r0 known, e_0 = (u_1 - u_0)/dt_0 - v_0 r0 perp(psi_0) makes the plan
    start from the turn being flown. Returns (D, g, const): cost = sum g (D u_1..M + const)^2."""
    dt, v = disc.dt, disc.v
    M = len(dt)
    rows = []   # (weight, [(node j, coefficient)], constant vector)
    for k in range(1, M):
        a, c = 1.0 / dt[k], 1.0 / dt[k - 1]
        rows.append((problem.weights.turn_accel / (v[k] ** 2 * 0.5 * (dt[k] + dt[k - 1])),
                     [(k + 1, a), (k, -(a + c)), (k - 1, c)], np.zeros(2)))
    if problem.turn_rate_rps is not None:
        psi0 = problem.heading_rad
        udot0 = v[0] * problem.turn_rate_rps * np.array([-math.sin(psi0), math.cos(psi0)])
        rows.append((problem.weights.turn_accel / (v[0] ** 2 * 0.5 * dt[0]),
                     [(1, 1.0 / dt[0]), (0, -1.0 / dt[0])], -udot0))
    u0 = v[0] * np.array([math.cos(problem.heading_rad), math.sin(problem.heading_rad)])
    D = np.zeros((2 * len(rows), 2 * M))
    const = np.zeros(2 * len(rows))
    g = np.zeros(2 * len(rows))
    for r, (weight, terms, c0) in enumerate(rows):
        g[2 * r:2 * r + 2] = weight
        const[2 * r:2 * r + 2] = c0
        for j, coef in terms:
            if j == 0:
                const[2 * r:2 * r + 2] += coef * u0
            else:
                D[2 * r, 2 * (j - 1)] = D[2 * r + 1, 2 * (j - 1) + 1] = coef
    return D, g, const


def plan_A(cs, d, disc):
    """A's values (CSC data order) for one plan; the lower-bound rows are set per iteration."""
    vals = cs.A_const.copy()
    vals[cs.idx_beta] = -d["beta"][1:][cs.beta_k]
    vals[cs.idx_head] = -1.0 / disc.v[-1]
    return vals[cs.A_perm]


def iteration_A(cs, A_plan, nhat):
    data = A_plan.copy()
    data[cs.pos_lbx] = -nhat[:, 0]
    data[cs.pos_lby] = -nhat[:, 1]
    if not cs.trust:
        return data
    # trust-region rows +-t . u <= eps_u +- t . ubar, t = perp(n) = (-n_y, n_x), in (+, -) pairs
    data[cs.pos_trx] = np.column_stack([-nhat[:, 1], nhat[:, 1]]).ravel()
    data[cs.pos_try] = np.column_stack([nhat[:, 0], -nhat[:, 0]]).ravel()
    return data


def plan_b(cs, problem, d, disc, u0, e_f):
    """b for one plan; the miss rows (defect) and the trust-region centre are set per iteration."""
    M = cs.M
    b = np.zeros(cs.m)
    b[:M] = -disc.v[1:]
    b[M + 1] = d["eps_max"]
    b[cs.r_head + 1:cs.r_head + 3] = -e_f
    b[cs.r_speed + 3 * np.arange(M)] = disc.v[1:]
    b[cs.r_rate + 3 * np.arange(M)] = d["rho"]
    b[cs.r_rate + 1:cs.r_rate + 3] = -u0
    if cs.trust:
        b[cs.r_tr:cs.r_tr + 2 * M] = problem.trust_region_mps
    return b


def iteration_b(cs, b_plan, miss_const, defect, ubar, nhat):
    b = b_plan.copy()
    start, fixed_input, target = miss_const      # (kept in the original summation order)
    b[cs.r_miss + 1:cs.r_miss + 3] = start + defect.sum(0) + fixed_input - target
    if not cs.trust:
        return b
    tu = nhat[:, 0] * ubar[1:, 1] - nhat[:, 1] * ubar[1:, 0]     # t . ubar (0 unless ||ubar|| ~ 0)
    b[cs.r_tr:cs.r_tr + 2 * cs.M:2] += tu
    b[cs.r_tr + 1:cs.r_tr + 2 * cs.M:2] -= tu
    return b
