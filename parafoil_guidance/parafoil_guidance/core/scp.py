"""Two-phase successive convexification (paper Sec. 3) with Clarabel, built once per node count.

Decision vector z = [u_1 .. u_M (2M), s_miss, s_head, eps_h], M = N - 1; u_0 is fixed by the
current heading and positions are eliminated through the exact discretization

    x_{k+1} = x_k + dt_k/2 (u_k + u_{k+1}) + W_k + d_k,

where W_k is the wind integrated over the step along z(t) and d_k is a defect correction (below).
Cones, in row order: nonnegative [linearized lower bound n_k . u_k >= v_k - eps_h (M rows),
eps_h >= 0, eps_h <= eps_max]; SOC(3): terminal miss, terminal heading, speed upper bound
||u_k|| <= v_k + eps_h (M), heading rate ||u_{k+1} - u_k|| <= rho_k (M); nonnegative: trust
region |t_k . (u_k - ubar_k)| <= eps_u (2M, t_k perpendicular to n_k), then keep-out and
one-sided turn rows. Only the lower-bound and trust-region rows of A and the defect entries of
b change between iterations, so the solver is set up once and updated in place (Clarabel
``update``).

The trust region bounds the step across the linearization's direction only: along it, the
lower bound and the speed cone already hold ||u_k|| within [v_k - eps_h, v_k + eps_h]. Those two
alone keep every step within sqrt(4 v_k eps + 4 eps^2) of its linearization point (eps the
phase-1 slack): with the defaults (slack 0.02 v, trust region 0.35 v) that is 0.29 v, so the
trust region cannot bind and its rows are left out (`_trust_region_redundant`), which makes a
Clarabel solve ~25 % cheaper. A problem with a smaller eps_u or a larger eps_h keeps them.

Differences from the paper, all documented in docs/method.md:
* heading term alpha2 ||u_N / v_N - e_f||: smallest at the desired heading (erratum), exact penalty;
* heading-rate bound rho_k = 2 min(v_k, v_k+1) sin(psidot_max dt_k / 2): the chord of the turn
  psidot_max dt_k on the speed circle (the paper's psidot_max dt_k vt_k is its small-angle form);
* each iterate's feasible trajectory uses headings atan2(u_k) passed through the turn-rate
  limiter (active only while ||u|| < v, i.e. in phase 1), so every iterate is feasible;
* defect d_k = (air displacement of the feasible trajectory of the previous iterate) minus its
  trapezoid: every iterate is flown at exactly v(z) along headings atan2(u_k) with the heading
  linear in time between nodes, and at convergence the convex model equals that flight.
"""
import math
import time
from dataclasses import dataclass, field

import clarabel
import numpy as np
from parafoil_common.core import ReferenceTrajectory, ros_time_s, wrap_pi
from parafoil_common.core.settings import setting
from scipy import sparse

from .initial_guess import FAMILIES, excess_path_m, guess_headings
from .model import GL_NODES, DescentModel, ShearGlide
from .problem import GuidanceProblem

KEEP_OUT_TOLERANCE_M = 0.01   # intrusion below this is numerical (the nodes keep an inflated radius)


def reachable_miss_bound_m(disc) -> float:
    """Least miss any trajectory can have: the air mass carries the vehicle by the integrated wind,
    and its own path has the length of the integrated airspeed, so the end point lies in the disc of
    that radius about the drifted start (the turn-rate bound only shrinks the set)."""
    return max(0.0, -excess_path_m(disc))


def keep_out_intrusion_m(problem, path):
    """Deepest point of the path (K x 2) inside any keep-out zone (0: the path stays out)."""
    deepest = 0.0
    for z in problem.keep_out:
        deepest = max(deepest, z.radius_m - float(np.hypot(path[:, 0] - z.x_m, path[:, 1] - z.y_m).min()))
    return deepest


def target_in_keep_out(problem):
    return any(z.contains(problem.target_x_m, problem.target_y_m) for z in problem.keep_out)


def first_turn_rad(problem):
    """Heading change, the shorter way round (+ left), onto the bearing to the target."""
    to_target = math.atan2(problem.target_y_m - problem.y_m, problem.target_x_m - problem.x_m)
    return float(wrap_pi(to_target - problem.heading_rad))


@dataclass
class ScpSettings:
    max_iterations: int = setting(35, "SCP iteration cap (the paper: < 35)", 1, 200)
    max_phase1_iterations: int = 28
    time_budget_s: float = setting(1.0, "SCP wall-time budget (s): the best feasible iterate is returned",
                                   0.001, 30.0)
    rel_tol: float = 1e-3          # stop on relative cost change (paper Sec. 3.2) ...
    abs_tol: float = 1e-3          # ... with an absolute floor (1e-3 = 10 um of miss at alpha1 = 100)
    fast_solver: bool = True       # equilibration/iterative refinement off; robust retry on failure
    reach_m: float = 1.0           # a plan missing by more (and by more than the reachable bound) is poor
    extra_starts: int = setting(4, "SCP starts from energy-aware guesses after a poor first plan (0: single start)",
                                0, 10)


@dataclass
class Plan(ReferenceTrajectory):
    """A reference trajectory made by the SCP, with the solve's diagnostics."""

    iterations: int = 0
    solve_time_s: float = 0.0
    iteration_times_s: list = field(default_factory=list)
    cost: float = float("nan")
    terminal_miss_m: float = float("nan")
    terminal_heading_error_rad: float = float("nan")
    converged: bool = False
    status: str = ""
    target_x_m: float = 0.0
    target_y_m: float = 0.0
    target_heading_rad: float | None = None
    # no trajectory of the 4-DOF model can end closer to the target than this (see reachable_miss_bound_m)
    reachable_miss_lower_bound_m: float = 0.0
    starts: int = 1          # SCP starts this plan took (multi-start after a poor first plan)
    keep_out_intrusion_m: float = 0.0   # deepest point of the flown path inside a keep-out zone

    def to_dict(self):
        arr = {k: getattr(self, k).tolist() for k in ("t", "x", "y", "z", "heading", "turn_rate")}
        arr.update(iterations=self.iterations, solve_time_s=self.solve_time_s,
                   iteration_times_s=list(self.iteration_times_s), cost=self.cost,
                   terminal_miss_m=self.terminal_miss_m,
                   terminal_heading_error_rad=self.terminal_heading_error_rad,
                   converged=self.converged, status=self.status,
                   reachable_miss_lower_bound_m=self.reachable_miss_lower_bound_m, starts=self.starts,
                   keep_out_intrusion_m=self.keep_out_intrusion_m)
        return arr


def _ascending_headings(glide_headings):
    """(altitudes ascending, headings unwrapped along the path) for ShearGlide; None passes."""
    if glide_headings is None:
        return None
    z, psi = (np.asarray(a, dtype=float) for a in glide_headings)
    order = np.argsort(z, kind="stable")
    return z[order], np.unwrap(psi)[order]


class _Discretization:
    """Per-plan data: node times, speeds, wind integrals, quadrature for feasible propagation."""

    def __init__(self, problem: GuidanceProblem):
        p = problem
        self.model = DescentModel(p.z_m, p.airspeed_mps, p.sink_rate_mps, p.t0_s)
        final = p.target_heading_rad is not None and p.final_approach_s > 0
        if p.shear_glide and (final or p.glide_headings is not None):
            # the final approach flies the landing heading: its glide in the wind gradient is known;
            # above it, at the headings expected there (glide_headings), when there are some
            below, heading = p.final_altitude_m, 0.0
            if final:
                t_fa = float(self.model.time_at_altitude_s(p.final_altitude_m)) - p.final_approach_s
                below, heading = float(self.model.altitude_at_time_m(max(t_fa, p.t0_s))), p.target_heading_rad
            self.model = DescentModel(p.z_m, p.airspeed_mps, p.sink_rate_mps, p.t0_s,
                                      ShearGlide(p.wind, heading, below, p.final_altitude_m,
                                                 _ascending_headings(p.glide_headings)))
        self.t = self.model.time_grid(p.final_altitude_m, p.nodes)
        self.dt = np.diff(self.t)
        self.z = self.model.altitude_at_time_m(self.t)
        self.v = self.model.airspeed_mps(self.z)
        tq, self.wq = self.model.step_quadrature(self.t)
        zq = self.model.altitude_at_time_m(tq)
        self.vq = self.model.airspeed_mps(zq)
        self.vq_w = self.vq * self.wq
        self.vt = self.vq_w.sum(axis=1) / self.dt
        self.W = np.einsum("mq,mqc->mc", self.wq, p.wind(zq))
        self.x0 = np.array([p.x_m, p.y_m])
        self.target = np.array([p.target_x_m, p.target_y_m])
        # heading change allowed per step: psidot_max, and the final-approach rate over the part of
        # the step inside the last final_approach_s
        inside = np.clip(self.t[1:] - max(self.t[-1] - p.final_approach_s, self.t[0]), 0.0, self.dt)
        lo, hi = p.turn_rate_bounds_rps
        fa = p.final_approach_turn_rate_rps
        hi_fa, lo_fa = min(hi, max(fa, lo)), max(lo, min(-fa, hi))     # (fa, -fa) for the symmetric bounds
        self.hi_dpsi = hi * (self.dt - inside) + hi_fa * inside        # heading change allowed per step, left
        self.lo_dpsi = lo * (self.dt - inside) + lo_fa * inside        # ... and its lower bound (< 0: right)
        self.max_dpsi = np.maximum(self.hi_dpsi, -self.lo_dpsi)        # the symmetric envelope (chord cone)
        self.one_sided = p.min_turn_rate_rps is not None

    def air_displacement(self, psi):
        """Displacement through the air of each step flying at v(z(t)), heading linear in t."""
        dpsi = wrap_pi(np.diff(psi))
        psq = psi[:-1, None] + dpsi[:, None] * GL_NODES[None, :]
        return np.stack([(self.vq_w * np.cos(psq)).sum(1), (self.vq_w * np.sin(psq)).sum(1)], axis=1)

    def propagate(self, psi, air=None):
        disp = (self.air_displacement(psi) if air is None else air) + self.W
        return np.vstack([self.x0, self.x0 + np.cumsum(disp, axis=0)])

    def dense_path(self, psi, pos, samples=16):
        """The flown path between the nodes (samples per step), for checks: heading linear in
        time, the step's mean airspeed and its wind drift spread evenly (both vary < 1 % within a
        step), anchored at the exact node positions pos."""
        tau = np.arange(1, samples + 1) / samples
        dpsi = wrap_pi(np.diff(psi))[:, None]
        ang = psi[:-1, None] + dpsi * tau
        length = (self.vt * self.dt)[:, None]
        small = np.abs(dpsi) < 1e-9
        safe = np.where(small, 1.0, dpsi)
        ex = np.where(small, np.cos(psi[:-1, None]) * tau, (np.sin(ang) - np.sin(psi[:-1, None])) / safe)
        ey = np.where(small, np.sin(psi[:-1, None]) * tau, (np.cos(psi[:-1, None]) - np.cos(ang)) / safe)
        x = pos[:-1, 0:1] + length * ex + self.W[:, 0:1] * tau
        y = pos[:-1, 1:2] + length * ey + self.W[:, 1:2] * tau
        return np.vstack([pos[:1], np.column_stack([x.ravel(), y.ravel()])])

    def unit(self, psi):
        return np.stack([np.cos(psi), np.sin(psi)], axis=-1)


class _ConicStructure:
    """Sparsity pattern and cones for N nodes; values are filled per plan / iteration."""

    def __init__(self, nodes, band=1, zones=0, one_sided=False, trust=True):
        M = nodes - 1
        self.key = (nodes, band, zones, one_sided, trust)   # the planner's cache key (structure and solver)
        self.trust = trust
        self.band = band   # P couples u_k with u_k+1 (turn rate), and u_k+2 with a turn-acceleration term
        self.M = M
        self.zones = zones
        self.n = 2 * M + 3 + zones
        self.i_miss, self.i_head, self.i_eps = 2 * M, 2 * M + 1, 2 * M + 2
        self.i_ko = 2 * M + 3 + np.arange(zones)    # intrusion slack of each keep-out zone
        iu = np.arange(M) * 2  # column of u_k (x), k = 1..M
        rows, cols, tags = [], [], []

        def add(r, c, tag):
            rows.append(r)
            cols.append(c)
            tags.append(tag)

        # tags: ("lbx",k) ("lby",k) ("c",value) ("betax",k) ("betay",k) ("headx",) ("heady",)
        for k in range(M):
            add(k, iu[k], ("lbx", k))
            add(k, iu[k] + 1, ("lby", k))
            add(k, self.i_eps, ("c", -1.0))
        add(M, self.i_eps, ("c", -1.0))
        add(M + 1, self.i_eps, ("c", 1.0))
        self.r_miss = M + 2
        add(self.r_miss, self.i_miss, ("c", -1.0))
        for k in range(M):
            add(self.r_miss + 1, iu[k], ("beta", k))
            add(self.r_miss + 2, iu[k] + 1, ("beta", k))
        self.r_head = self.r_miss + 3
        add(self.r_head, self.i_head, ("c", -1.0))
        add(self.r_head + 1, iu[M - 1], ("head", 0))
        add(self.r_head + 2, iu[M - 1] + 1, ("head", 0))
        self.r_speed = self.r_head + 3
        for k in range(M):
            r = self.r_speed + 3 * k
            add(r, self.i_eps, ("c", -1.0))
            add(r + 1, iu[k], ("c", -1.0))
            add(r + 2, iu[k] + 1, ("c", -1.0))
        self.r_rate = self.r_speed + 3 * M
        for j in range(M):
            r = self.r_rate + 3 * j
            add(r + 1, iu[j], ("c", -1.0))
            add(r + 2, iu[j] + 1, ("c", -1.0))
            if j >= 1:
                add(r + 1, iu[j - 1], ("c", 1.0))
                add(r + 2, iu[j - 1] + 1, ("c", 1.0))
        # trust region (nonnegative rows, after the cones above): the step across the
        # linearization's direction, |t_k . (u_k - ubar_k)| <= eps_u with t_k = perp(n_k)
        self.r_tr = self.r_rate + 3 * M
        for k in range(M if trust else 0):
            for side in (0, 1):
                add(self.r_tr + 2 * k + side, iu[k], ("trx", k, side))
                add(self.r_tr + 2 * k + side, iu[k] + 1, ("try", k, side))
        # keep-out (nonnegative rows): zone z, node k = 1..M:
        # n_zk . (p_k - c_z) + s_z >= R_zk, with p_k = base_k + sum_i<=k B_ki u_i (exact discretization)
        self.r_ko = self.r_tr + (2 * M if trust else 0)
        for z in range(zones):
            for k in range(1, M + 1):
                r = self.r_ko + z * M + (k - 1)
                for i in range(1, k + 1):
                    add(r, iu[i - 1], ("ko", z, k, i, 0))
                    add(r, iu[i - 1] + 1, ("ko", z, k, i, 1))
                add(r, self.i_ko[z], ("c", -1.0))
            add(self.r_ko + zones * M + z, self.i_ko[z], ("c", -1.0))
        # one-sided turn bounds (nonnegative rows, last): the signed turn of step k, the cross
        # product u_k x u_k+1 linearized at ubar, between v_k v_k+1 sin(lo_dpsi_k) and sin(hi_dpsi_k)
        self.one_sided = one_sided
        self.r_turn = self.r_ko + zones * (M + 1)
        if one_sided:
            for k in range(M):               # step k: u_k (fixed for k = 0) -> u_k+1
                for side, r in ((1.0, self.r_turn + 2 * k), (-1.0, self.r_turn + 2 * k + 1)):
                    if k >= 1:
                        add(r, iu[k - 1], ("ta", k, 0, side))
                        add(r, iu[k - 1] + 1, ("ta", k, 1, side))
                    add(r, iu[k], ("tb", k, 0, side))
                    add(r, iu[k] + 1, ("tb", k, 1, side))
        self.m = self.r_turn + (2 * M if one_sided else 0)
        rows, cols = np.array(rows), np.array(cols)
        # CSC ordering permutation of the COO entries
        ids = np.arange(1, len(rows) + 1, dtype=float)
        csc = sparse.csc_matrix((ids, (rows, cols)), shape=(self.m, self.n))
        self.A_perm = csc.data.astype(int) - 1
        self.A_indices, self.A_indptr = csc.indices.copy(), csc.indptr.copy()
        csc_pos = np.empty_like(self.A_perm)     # COO entry -> position in CSC data order
        csc_pos[self.A_perm] = np.arange(self.A_perm.size)
        self.A_const = np.array([t[1] if t[0] == "c" else 0.0 for t in tags])
        self.idx_lbx = np.array([i for i, t in enumerate(tags) if t[0] == "lbx"])
        self.idx_lby = np.array([i for i, t in enumerate(tags) if t[0] == "lby"])
        self.idx_beta = np.array([i for i, t in enumerate(tags) if t[0] == "beta"])
        self.beta_k = np.array([t[1] for t in tags if t[0] == "beta"])
        self.idx_head = np.array([i for i, t in enumerate(tags) if t[0] == "head"])
        self.pos_lbx, self.pos_lby = csc_pos[self.idx_lbx], csc_pos[self.idx_lby]   # change per iteration
        self.pos_trx = csc_pos[np.array([i for i, t in enumerate(tags) if t[0] == "trx"], dtype=int)]
        self.pos_try = csc_pos[np.array([i for i, t in enumerate(tags) if t[0] == "try"], dtype=int)]
        # one nonnegative cone for the rows after the SOCs: trust region, keep-out, one-sided turns
        self.cones = [clarabel.NonnegativeConeT(M + 2)] + [clarabel.SecondOrderConeT(3)] * (2 + 2 * M)
        if self.m > self.r_tr:
            self.cones.append(clarabel.NonnegativeConeT(self.m - self.r_tr))
        if one_sided:
            turn = [(i, t) for i, t in enumerate(tags) if t[0] in ("ta", "tb")]
            self.pos_turn = csc_pos[np.array([i for i, _ in turn])]
            self.turn_is_a = np.array([t[0] == "ta" for _, t in turn])
            self.turn_k, self.turn_d, self.turn_side = (np.array([t[j] for _, t in turn]) for j in (1, 2, 3))
        if zones:
            ko = [(i, t) for i, t in enumerate(tags) if t[0] == "ko"]
            self.pos_ko = csc_pos[np.array([i for i, _ in ko])]
            self.ko_z, self.ko_k, self.ko_i, self.ko_d = (np.array([t[j] for _, t in ko]) for j in (1, 2, 3, 4))
        # P: tridiagonal blocks over u (upper triangle)
        prow, pcol = [], []
        for k in range(M):
            for d in range(2):
                prow.append(2 * k + d)
                pcol.append(2 * k + d)
        for k in range(M - 1):
            for d in range(2):
                prow.append(2 * k + d)
                pcol.append(2 * (k + 1) + d)
        for k in range(M - 2 if band >= 2 else 0):
            for d in range(2):
                prow.append(2 * k + d)
                pcol.append(2 * (k + 2) + d)
        prow, pcol = np.array(prow), np.array(pcol)
        self.P_rows, self.P_cols = prow, pcol
        ids = np.arange(1, len(prow) + 1, dtype=float)
        pcsc = sparse.csc_matrix((ids, (prow, pcol)), shape=(self.n, self.n))
        self.P_perm = pcsc.data.astype(int) - 1
        self.P_indices, self.P_indptr = pcsc.indices.copy(), pcsc.indptr.copy()

    def A(self, data):
        """A from its values in CSC data order."""
        return sparse.csc_matrix((data, self.A_indices, self.A_indptr), shape=(self.m, self.n))

    def P(self, values):
        return sparse.csc_matrix((values[self.P_perm], self.P_indices, self.P_indptr), shape=(self.n, self.n))


def _settings(fast):
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.presolve_enable = False            # required for in-place data updates
    s.input_sparse_dropzeros = False
    if fast:
        # The SCP stops at a 1e-3 relative cost change: 1e-6 interior-point tolerances suffice.
        # 1e-5 saves one interior-point iteration of ~12 (8 % of the solver time) but its noisier
        # subproblem optima stop the SCP early: on the 20 IPOPT optimality cases the converged
        # plans' cost ratio went from a p90 within 2 % to 1.045 (benchmarks/optimality.py).
        s.equilibrate_enable = False
        s.iterative_refinement_enable = False
        s.tol_gap_abs = s.tol_gap_rel = s.tol_feas = 1e-6
        s.tol_ktratio = 1e-5
    return s


class ScpGuidance:
    """Reusable planner: keeps one Clarabel solver per node count and updates its data."""

    def __init__(self, settings: ScpSettings | None = None):
        self.settings = settings or ScpSettings()
        self._structs = {}
        self._solvers = {}
        self._held = {}          # per solver: the A and b data it holds (for partial updates)
        self._P_current = None   # the solver that holds the current plan's P (P is constant within a plan)

    def _structure(self, nodes, band=1, zones=0, one_sided=False, trust=True):
        key = (nodes, band, zones, one_sided, trust)
        if key not in self._structs:
            self._structs[key] = _ConicStructure(*key)
        return self._structs[key]

    def _problem_structure(self, problem, disc):
        """The problem's pattern, the one its solves use: without the trust-region rows when they
        cannot bind."""
        return self._structure(problem.nodes, 2 if problem.weights.turn_accel > 0 else 1, len(problem.keep_out),
                               problem.min_turn_rate_rps is not None, not self._trust_region_redundant(problem, disc))

    @staticmethod
    def _trust_region_redundant(problem, disc):
        """True when the lower bound and the speed cone alone keep every step within the trust
        region: they hold u_k in the lens n_k . u_k >= v_k - eps, ||u_k|| <= v_k + eps, whose
        points lie within 2 sqrt(v_k eps) across n_k and 2 eps along it of any linearization
        point ubar_k in the same band, so ||u_k - ubar_k||^2 <= 4 v_k eps + 4 eps^2 (eps <= the
        phase-1 slack). With the defaults (slack 0.02 v, trust region 0.35 v) that is 0.29 v."""
        eps = problem.speed_slack_mps
        return problem.trust_region_mps ** 2 >= 4.0 * float(disc.v.max()) * eps + 4.0 * eps * eps

    # ------------------------------------------------------------------ data
    def _plan_data(self, problem, disc, cs):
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
                   q_acc=0.0, offset_acc=0.0, ko=self._keep_out_data(problem, disc, cs) if cs.zones else None)
        if cs.band >= 2:   # + 2 D^T G D (same-axis entries within two nodes: the band-2 pattern)
            D, g, const = out["acc"] = self._turn_accel_terms(problem, disc)
            H = 2.0 * D.T @ (g[:, None] * D)
            out["P_vals"] = np.concatenate([P_vals, np.zeros(len(cs.P_rows) - len(P_vals))]) + H[cs.P_rows, cs.P_cols]
            out["q_acc"] = 2.0 * D.T @ (g * const)
            out["offset_acc"] = float(const @ (g * const))
        return out

    @staticmethod
    def _keep_out_data(problem, disc, cs):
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

    @staticmethod
    def _keep_out_rows(cs, ko, disc, pos, defect, u0, beta0):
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

    @staticmethod
    def _turn_rows(cs, disc, ubar):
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

    @staticmethod
    def _keep_out_excess(ko, pos):
        """Per zone: how far the deepest node is inside its inflated radius (0 if all are out)."""
        rel = pos[None, 1:, :] - ko["centre"][:, None, :]
        return np.maximum(0.0, (ko["node_radius"] - np.hypot(rel[..., 0], rel[..., 1])).max(axis=1))

    @staticmethod
    def _turn_accel_terms(problem, disc):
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

    def _A_plan(self, cs, d, disc):
        """A's values (CSC data order) for one plan; the lower-bound rows are set per iteration."""
        vals = cs.A_const.copy()
        vals[cs.idx_beta] = -d["beta"][1:][cs.beta_k]
        vals[cs.idx_head] = -1.0 / disc.v[-1]
        return vals[cs.A_perm]

    @staticmethod
    def _A_iteration(cs, A_plan, nhat):
        data = A_plan.copy()
        data[cs.pos_lbx] = -nhat[:, 0]
        data[cs.pos_lby] = -nhat[:, 1]
        if not cs.trust:
            return data
        # trust-region rows +-t . u <= eps_u +- t . ubar, t = perp(n) = (-n_y, n_x), in (+, -) pairs
        data[cs.pos_trx] = np.column_stack([-nhat[:, 1], nhat[:, 1]]).ravel()
        data[cs.pos_try] = np.column_stack([nhat[:, 0], -nhat[:, 0]]).ravel()
        return data

    def _b_plan(self, cs, problem, d, disc, u0, e_f):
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

    @staticmethod
    def _b_iteration(cs, b_plan, miss_const, defect, ubar, nhat):
        b = b_plan.copy()
        start, fixed_input, target = miss_const      # (kept in the original summation order)
        b[cs.r_miss + 1:cs.r_miss + 3] = start + defect.sum(0) + fixed_input - target
        if not cs.trust:
            return b
        tu = nhat[:, 0] * ubar[1:, 1] - nhat[:, 1] * ubar[1:, 0]     # t . ubar (0 unless ||ubar|| ~ 0)
        b[cs.r_tr:cs.r_tr + 2 * cs.M:2] += tu
        b[cs.r_tr + 1:cs.r_tr + 2 * cs.M:2] -= tu
        return b

    # ------------------------------------------------------------- feasible
    def _true_cost(self, problem, disc, d, psi, e_f, air=None):
        pos = disc.propagate(psi, air)
        miss = math.hypot(pos[-1, 0] - disc.target[0], pos[-1, 1] - disc.target[1])
        ux, uy = disc.v * np.cos(psi), disc.v * np.sin(psi)
        dux, duy = ux[1:] - ux[:-1], uy[1:] - uy[:-1]
        smooth = float(d["c"] @ (dux * dux + duy * duy))
        if d["acc"] is not None:
            D, g, const = d["acc"]
            e = D @ np.column_stack([ux[1:], uy[1:]]).ravel() + const
            smooth += float(g @ (e * e))
        head = (math.hypot(math.cos(psi[-1]) - e_f[0], math.sin(psi[-1]) - e_f[1])
                if problem.target_heading_rad is not None else 0.0)
        w = problem.weights
        cost = w.miss * miss + w.heading * head + smooth
        if d["ko"] is not None:
            cost += w.keep_out * float(self._keep_out_excess(d["ko"], pos).sum())
        return cost, pos, miss

    @staticmethod
    def _rate_limited(psi_guess, psi0, hi_dpsi, wrap=True, lo_dpsi=None):
        """Headings through the turn-rate limiter (sequential: pure floats, 10x numpy's per-element cost),
        each step's change within [lo_dpsi, hi_dpsi] (lo_dpsi default -hi_dpsi).
        wrap: follow each guessed heading the shorter way round (atan2 headings); False: follow
        the unwrapped guess as given (a cold guess that turns a chosen way)."""
        guess, his = psi_guess.tolist(), hi_dpsi.tolist()
        los = [-m for m in his] if lo_dpsi is None else lo_dpsi.tolist()
        out = [float(psi0)]
        two_pi, pi = 2.0 * math.pi, math.pi
        prev = out[0]
        for k in range(len(guess) - 1):
            d = (guess[k + 1] - prev + pi) % two_pi - pi if wrap else guess[k + 1] - prev
            h, lo = his[k], los[k]
            prev = prev + (h if d > h else lo if d < lo else d)
            out.append(prev)
        return np.array(out)

    @staticmethod
    def _limited(disc, psi_guess, psi0, wrap=True, shrink=1.0):
        return ScpGuidance._rate_limited(psi_guess, psi0, disc.hi_dpsi * shrink, wrap, disc.lo_dpsi * shrink)

    def initial_headings(self, problem, disc, warm_start: Plan | None, turn_sign: float = 0.0):
        """First iterate. Cold: turn (rate-limited) onto the bearing to the target, and onto the
        landing heading for the last 30 % of the nodes; a feasible flight like the paper's
        zero-input start (constant heading), but one that already heads for the target: on 80
        benchmark cases the median SCP iterations fell from 20 to 14 and 75 instead of 67 converged,
        median cost unchanged; one case the zero-input start left 526 m further from the target.
        turn_sign (+1 left, -1 right) forces the direction of the first turn; 0: the shorter way.
        Warm: the previous plan re-anchored at the current heading."""
        n = problem.nodes
        if warm_start is None or len(warm_start.t) < 2:
            turn = first_turn_rad(problem)
            if turn_sign * turn < 0:
                turn += math.copysign(2.0 * math.pi, turn_sign)
            psi = problem.heading_rad + turn
            guess = np.full(n, psi)
            if problem.target_heading_rad is not None:
                guess[int(0.7 * n):] = psi + float(wrap_pi(problem.target_heading_rad - psi))
            return self._limited(disc, guess, problem.heading_rad, wrap=False, shrink=0.999)
        guess = np.interp(disc.t, warm_start.t, warm_start.heading)
        # keep the tail of the old plan shape if the new horizon is longer (hold last heading)
        return self._limited(disc, guess, problem.heading_rad, shrink=0.999)

    # ------------------------------------------------------------------ solve
    def solve(self, problem: GuidanceProblem, warm_start: Plan | None = None,
              max_iterations: int | None = None) -> Plan:
        """Plan from the current state; never raises on numerical trouble (status says why).
        max_iterations overrides the settings' cap for the first solve (in-flight warm replans).

        Multi-start: when the first solve (cold guess, or the warm start) ends poorly by the cheap
        global check `_poor` (it misses a target the reachable set says it could reach, or misses
        an unreachable one by more than a turn's loss beyond the bound), the planner solves again
        from energy-aware guesses (core/initial_guess.py: direct homing, loops and S-turns each
        way, and the cold guess turning the other way), best guess first, and keeps the cheapest
        plan. Distinct local optima are real: released overhead, the single-start plan never
        turns and misses by the 2.3 km it had to burn; on 40 optimality cases one plan missed by
        52 m turning right where turning left misses by 29 m. The extra starts stop at the first
        plan that is not poor, after settings.extra_starts, or when the time budget is
        spent; each is a cold solve with the settings' iteration cap. The plan's diagnostics
        cover every start. The common case (the first plan reaches the target) stays single-start."""
        st = self.settings
        t_start = time.perf_counter()
        plan = self._solve(problem, warm_start, self._iteration_cap(max_iterations))
        if plan.status == "solver_failure" or not self._poor(problem, plan, warm=warm_start is not None):
            return self._verdict(problem, plan)
        plans = [plan]
        for psi in self._ranked_starts(problem, warm_start):
            time_left = st.time_budget_s - (time.perf_counter() - t_start)
            if len(plans) > st.extra_starts or time_left <= 0.0:
                break
            other = self._solve(problem, None, st.max_iterations, time_budget_s=time_left, initial_psi=psi)
            plans.append(other)
            if other.status != "solver_failure" and not self._poor(problem, other):
                break
        solved = [p for p in plans if p.status != "solver_failure"]
        best = min(solved or plans, key=lambda p: p.cost)
        best.iterations = sum(p.iterations for p in plans)
        best.solve_time_s = time.perf_counter() - t_start
        best.iteration_times_s = [t for p in plans for t in p.iteration_times_s]
        best.starts = len(plans)
        return self._verdict(problem, best)

    def _poor(self, problem, plan, warm=False):
        """The cheap global check: the plan enters a keep-out zone, or misses by more than reach_m
        and by more than the larger of the reachable-set bound and the keep-out floor (the target
        in a zone), plus, when the target is out of reach, the loss of a half turn, pi turn radii:
        the most that turning onto the best direction can cost (and, for a warm replan, plus a
        turn radius)."""
        start_depth = keep_out_intrusion_m(problem, np.array([[problem.x_m, problem.y_m]]))
        if plan.keep_out_intrusion_m > KEEP_OUT_TOLERANCE_M + start_depth:   # (a start inside is not the plan's)
            return True
        bound = max(plan.reachable_miss_lower_bound_m, self._keep_out_miss_floor_m(problem))
        # the turn radius of the turn rate envelope: after a jam one side may keep only a sliver
        # of turn rate, and the turns are flown on the other side
        rate = max(problem.max_turn_rate_rps, abs(problem.min_turn_rate_rps or 0.0))
        turn_loss = math.pi * problem.airspeed_mps / rate if bound > self.settings.reach_m else 0.0
        # a warm replan is a real-time iteration: capped at a few iterations, it may still be
        # converging (the next replan continues it), so it is poor only when it ends more than a
        # turn radius further away than it must: it settled in the wrong basin
        radius = problem.airspeed_mps / rate if warm else 0.0
        return plan.terminal_miss_m > self.settings.reach_m + bound + turn_loss + radius

    def _keep_out_miss_floor_m(self, problem):
        """Least miss of a plan that keeps its last node out of the zones (inflated radius) the
        target lies in; 0 when the target is in none."""
        if not target_in_keep_out(problem):
            return 0.0
        disc = _Discretization(problem)
        ko = self._keep_out_data(problem, disc, self._problem_structure(problem, disc))
        return float(np.max(ko["node_radius"][:, -1] - np.hypot(*(ko["centre"] - disc.target).T)))

    def _ranked_starts(self, problem, warm_start=None):
        """Distinct initial headings for the extra starts, cheapest flown guess first. After a poor
        warm replan the first extra start is the warm plan itself solved cold (phase 1, whose
        speed slack lets the iterates leave the local optimum the warm solve settled in): a
        flight is best served by a plan near the one it flies. On the `make land` mission one warm
        replan (t = 122 s) converged 30 m off: the best-ranked guess, a left loop against the
        right turn being flown, reached the target and the flight landed 15.3 m off (34 deg);
        starting from the warm plan it lands 11.2 m off (7 deg); single-start, 8.7 m. On 150
        noise-free default-campaign flights (7 with a multi-start) the median and p95 are the
        same either way."""
        disc = _Discretization(problem)
        d = self._plan_data(problem, disc, self._problem_structure(problem, disc))
        psi_f = problem.target_heading_rad
        e_f = np.array([math.cos(psi_f), math.sin(psi_f)]) if psi_f is not None else np.zeros(2)
        guesses = [guess_headings(disc, problem.heading_rad, psi_f, pattern, sign) for pattern, sign in FAMILIES]
        turn = first_turn_rad(problem)
        if abs(turn) > 0.5 * math.pi:   # the cold guess, turning the long way round
            guesses.append(self.initial_headings(problem, disc, None, turn_sign=-math.copysign(1.0, turn)))
        ranked = sorted(guesses, key=lambda psi: self._true_cost(problem, disc, d, psi, e_f)[0])
        if warm_start is not None and len(warm_start.t) >= 2:
            ranked.insert(0, self.initial_headings(problem, disc, warm_start))
        distinct = []
        for psi in ranked:
            if not any(np.allclose(psi, q, atol=1e-9) for q in distinct):
                distinct.append(psi)
        return distinct

    def _verdict(self, problem, plan):
        """Status `keep_out_violation` when the flown path enters a keep-out zone or the target
        lies in one (the plan is the one with the least intrusion: the penalty prefers a miss);
        `unreachable` when the reachable-set bound itself misses the target (the plan is the best
        one found, and the bound says how far from the target any plan must end)."""
        reach = self.settings.reach_m
        if plan.status == "solver_failure":
            return plan
        if plan.keep_out_intrusion_m > KEEP_OUT_TOLERANCE_M or target_in_keep_out(problem):
            plan.status = "keep_out_violation"
        elif plan.reachable_miss_lower_bound_m > reach and plan.terminal_miss_m > reach:
            plan.status = "unreachable"
        return plan

    def _iteration_cap(self, max_iterations):
        """SCP iterations allowed: the settings' cap unless overridden (at least 1)."""
        return self.settings.max_iterations if max_iterations is None else max(1, max_iterations)

    def _solve(self, problem, warm_start, max_iterations, turn_sign=0.0, time_budget_s=None, initial_psi=None):
        t_start = time.perf_counter()
        st = self.settings
        budget_s = st.time_budget_s if time_budget_s is None else time_budget_s
        disc = _Discretization(problem)
        cs = self._problem_structure(problem, disc)
        d = self._plan_data(problem, disc, cs)
        psi_f = problem.target_heading_rad
        e_f = np.array([math.cos(psi_f), math.sin(psi_f)]) if psi_f is not None else np.zeros(2)
        w = problem.weights
        alpha2 = w.heading if psi_f is not None else 0.0
        u0 = disc.v[0] * np.array([math.cos(problem.heading_rad), math.sin(problem.heading_rad)])

        psi = (self.initial_headings(problem, disc, warm_start, turn_sign) if initial_psi is None
               else np.asarray(initial_psi, dtype=float))
        ubar = disc.v[:, None] * disc.unit(psi)
        best_cost, best_pos, best_miss = self._true_cost(problem, disc, d, psi, e_f)
        best_psi = psi.copy()
        pos_lin = best_pos      # flown path of the current iterate: the keep-out linearization point

        q = np.zeros(cs.n)
        q[0:2] = -2.0 * d["c"][0] * u0
        q[cs.i_miss], q[cs.i_head] = w.miss, alpha2
        q[cs.i_ko] = w.keep_out
        offset = float(d["c"][0] * u0 @ u0)
        alpha5 = w.eps_h if w.eps_h is not None else 2.0 * w.miss * (disc.t[-1] - disc.t[0])
        # The conic solver sees the cost in metres of terminal miss (divided by alpha1): with
        # alpha1 = 100 its interior point needs 12 instead of 14 iterations (median, 457 captured
        # subproblems) for the same solutions; obj_val is scaled back below.
        scale = 1.0 / w.miss
        if d["acc"] is not None:
            q[:2 * cs.M] += d["q_acc"]
            offset += d["offset_acc"]
        P = cs.P(d["P_vals"] * scale)
        A_plan, b_plan = self._A_plan(cs, d, disc), self._b_plan(cs, problem, d, disc, u0, e_f)
        miss_const = (disc.x0 + disc.W.sum(0), d["beta"][0] * u0, disc.target)
        solver = None
        # a warm start is already near the previous optimum: go straight to phase 2 (eps_h penalised)
        phase, j_prev, iters, converged = (2 if warm_start is not None else 1), None, 0, False
        cost_prev = best_cost
        status, iter_times = "max_iterations", []
        air_psi = None
        key = cs.key
        settled = lambda a, b: abs(a - b) <= st.rel_tol * abs(b) + st.abs_tol  # noqa: E731
        self._P_current = None   # a new plan: its P must be handed to the solver once
        for it in range(self._iteration_cap(max_iterations)):
            if time.perf_counter() - t_start > budget_s:
                status = "time_budget"
                break
            ti = time.perf_counter()
            # ubar / ||ubar|| (ubar is on the speed circle or inside it; the heading if ||ubar|| ~ 0)
            nrm = np.linalg.norm(ubar[1:], axis=1)
            nhat = ubar[1:] / np.maximum(nrm, 1e-9)[:, None]
            if nrm.min() <= 1e-9:
                nhat = np.where(nrm[:, None] > 1e-9, nhat, disc.unit(psi[1:]))
            air = disc.air_displacement(psi) if air_psi is None else air_psi
            defect = air - 0.5 * disc.dt[:, None] * (ubar[:-1] + ubar[1:])
            A_data = self._A_iteration(cs, A_plan, nhat)
            b = self._b_iteration(cs, b_plan, miss_const, defect, ubar, nhat)
            if cs.zones:
                A_data[cs.pos_ko], ko_b = self._keep_out_rows(cs, d["ko"], disc, pos_lin, defect, u0, d["beta"][0])
                b[cs.r_ko:cs.r_ko + cs.zones * cs.M] = ko_b.ravel()
            if cs.one_sided:
                A_data[cs.pos_turn], b[cs.r_turn:cs.r_turn + 2 * cs.M] = self._turn_rows(cs, disc, ubar)
            q[cs.i_eps] = alpha5 if phase == 2 else 0.0
            sol, solver = self._solve_conic(key, cs, P, q * scale, A_data, b, solver)
            iters += 1
            if sol is None:
                status = "solver_failure"
                iter_times.append(time.perf_counter() - ti)
                break
            x = np.asarray(sol.x)
            ubar = np.vstack([u0, x[:2 * cs.M].reshape(cs.M, 2)])
            psi = self._limited(disc, np.arctan2(ubar[:, 1], ubar[:, 0]), problem.heading_rad)
            j = float(sol.obj_val) / scale + offset
            air_psi = disc.air_displacement(psi)   # reused by the next iteration's defect
            cost, pos, miss = self._true_cost(problem, disc, d, psi, e_f, air_psi)
            pos_lin = pos
            # the plan is the cheapest flight seen, in either phase: a phase-2 iterate can fly worse
            # than the one before it (its convex model is exact only to first order in the heading
            # change), and a warm replan capped at a few iterations then handed the controller a plan
            # worse than its own warm start
            if cost <= best_cost:
                best_cost, best_pos, best_miss, best_psi = cost, pos, miss, psi.copy()
            iter_times.append(time.perf_counter() - ti)
            if phase == 1 and j_prev is not None and settled(j, j_prev):
                phase, j_prev, cost_prev = 2, None, cost
                # Phase 2 linearizes at the flight itself (|u| = v at the flown headings), not at
                # the phase-1 solution, which the slack left inside the speed circle: linearized
                # there, the model credits the push back out to |u| = v with extra distance the
                # flight does not get, and the first phase-2 plans overshoot (flown cost 8.8 ->
                # 1633 -> 7.9 -> 2.8 -> 0.52 on one case). 120 benchmark cases: median iterations
                # 16 -> 12.5, 88 -> 93 % converged, same median cost.
                ubar = disc.v[:, None] * disc.unit(psi)
                continue
            # phase 2 converged: the flown (feasible) cost has settled, and the convex model has
            # settled too or already equals the flight. The model's cost alone settles first in
            # phase 1 while the flown miss still shrinks linearly (the slack lets ||u|| < v).
            if phase == 2 and settled(cost, cost_prev) and (
                    settled(j, cost) or (j_prev is not None and settled(j, j_prev))):
                converged, status = True, "converged"
                break
            j_prev, cost_prev = j, cost
            if phase == 1 and it + 1 >= st.max_phase1_iterations:
                phase, j_prev = 2, None
        return self._make_plan(problem, disc, best_psi, best_pos, best_cost, best_miss, iters,
                               time.perf_counter() - t_start, iter_times, converged, status)

    def _solve_conic(self, key, cs, P, q, A_data, b, solver):
        """Solve with the cached solver (update in place); retry once with robust settings."""
        st = self.settings
        for fast in ((True, False) if st.fast_solver else (False,)):
            skey = (key, fast)
            s = self._solvers.get(skey)
            try:
                if s is None:
                    s = clarabel.DefaultSolver(P, q, cs.A(A_data), b, cs.cones, _settings(fast))
                    self._solvers[skey] = s
                else:
                    held_A, held_b = self._held[skey]
                    # only the entries that changed (the lower-bound rows of A, the defect and
                    # trust-region rows of b within a plan): 4x less update time, same solution bits
                    ai, bi = np.flatnonzero(A_data != held_A), np.flatnonzero(b != held_b)
                    new_P = {} if self._P_current is s else {"P": P.data}
                    s.update(q=q, A=(ai, A_data[ai]), b=(bi, b[bi]), **new_P)
                self._held[skey] = (A_data, b)
                sol = s.solve()
            except Exception:  # noqa: BLE001 - solver errors become a status, never a crash
                self._solvers.pop(skey, None)
                self._held.pop(skey, None)
                continue
            self._P_current = s
            if str(sol.status) in ("Solved", "AlmostSolved") and np.all(np.isfinite(sol.x)):
                return sol, s
        return None, solver

    def _make_plan(self, problem, disc, psi, pos, cost, miss, iters, elapsed, iter_times, converged, status):
        dpsi = np.diff(psi)
        rate = dpsi / disc.dt
        turn_rate = np.append(rate, rate[-1])
        head_err = (abs(float(wrap_pi(psi[-1] - problem.target_heading_rad)))
                    if problem.target_heading_rad is not None else float("nan"))
        # node times on the ns grid of ROS stamps: a plan sent as a message is received bit-identical
        return Plan(t=ros_time_s(disc.t), x=pos[:, 0].copy(), y=pos[:, 1].copy(), z=disc.z.copy(),
                    heading=psi.copy(), turn_rate=turn_rate, airspeed=disc.v.copy(),
                    iterations=iters, solve_time_s=elapsed, iteration_times_s=iter_times,
                    cost=float(cost), terminal_miss_m=float(miss), terminal_heading_error_rad=head_err,
                    converged=converged, status=status, target_x_m=problem.target_x_m,
                    target_y_m=problem.target_y_m, target_heading_rad=problem.target_heading_rad,
                    reachable_miss_lower_bound_m=reachable_miss_bound_m(disc),
                    keep_out_intrusion_m=(keep_out_intrusion_m(problem, disc.dense_path(psi, pos))
                                          if problem.keep_out else 0.0))
