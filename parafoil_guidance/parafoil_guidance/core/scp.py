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

import numpy as np
from parafoil_common.core import ReferenceTrajectory, ros_time_s, wrap_pi
from parafoil_common.core.settings import setting

from . import subproblem_data as sd
from .conic_solver import ConicSolver
from .conic_structure import ConicStructure
from .discretization import Discretization
from .initial_guess import FAMILIES, excess_path_m, guess_headings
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


class ScpGuidance:
    """Reusable planner: keeps one Clarabel solver per node count and updates its data."""

    def __init__(self, settings: ScpSettings | None = None):
        self.settings = settings or ScpSettings()
        self._structs = {}
        self._conic = ConicSolver()

    def _structure(self, nodes, band=1, zones=0, one_sided=False, trust=True):
        key = (nodes, band, zones, one_sided, trust)
        if key not in self._structs:
            self._structs[key] = ConicStructure(*key)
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

    # seams (tests patch them on an instance): the per-iteration b and the conic solve
    _b_iteration = staticmethod(sd.iteration_b)

    def _solve_conic(self, key, cs, P, q, A_data, b, solver):
        return self._conic.solve(key, cs, P, q, A_data, b, solver, self.settings.fast_solver)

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
            cost += w.keep_out * float(sd.keep_out_excess(d["ko"], pos).sum())
        return cost, pos, miss

    def initial_headings(self, problem, disc, warm_start: Plan | None, turn_sign: float = 0.0):
        """First iterate. Cold: turn (rate-limited) onto the bearing to the target, and onto the
        landing heading for the last 30 % of the nodes: feasible like the paper's zero-input start,
        but already heading for the target (fewer iterations: docs/method.md).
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
            return disc.limited(guess, problem.heading_rad, wrap=False, shrink=0.999)
        guess = np.interp(disc.t, warm_start.t, warm_start.heading)
        # keep the tail of the old plan shape if the new horizon is longer (hold last heading)
        return disc.limited(guess, problem.heading_rad, shrink=0.999)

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
        plan. Distinct local optima are real (docs/method.md). The extra starts stop at the first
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
        disc = Discretization(problem)
        ko = sd.keep_out_data(problem, disc, self._problem_structure(problem, disc))
        return float(np.max(ko["node_radius"][:, -1] - np.hypot(*(ko["centre"] - disc.target).T)))

    def _ranked_starts(self, problem, warm_start=None):
        """Distinct initial headings for the extra starts, cheapest flown guess first. After a poor
        warm replan the first extra start is the warm plan itself solved cold (phase 1, whose
        speed slack lets the iterates leave the local optimum the warm solve settled in): a
        flight is best served by a plan near the one it flies (docs/method.md)."""
        disc = Discretization(problem)
        d = sd.plan_data(problem, disc, self._problem_structure(problem, disc))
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
        disc = Discretization(problem)
        cs = self._problem_structure(problem, disc)
        d = sd.plan_data(problem, disc, cs)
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
        # the conic solver sees the cost in metres of terminal miss (divided by alpha1): fewer
        # interior-point iterations, the same solutions (docs/method.md); obj_val is scaled back
        scale = 1.0 / w.miss
        if d["acc"] is not None:
            q[:2 * cs.M] += d["q_acc"]
            offset += d["offset_acc"]
        P = cs.P(d["P_vals"] * scale)
        A_plan, b_plan = sd.plan_A(cs, d, disc), sd.plan_b(cs, problem, d, disc, u0, e_f)
        miss_const = (disc.x0 + disc.W.sum(0), d["beta"][0] * u0, disc.target)
        solver = None
        # a warm start is already near the previous optimum: go straight to phase 2 (eps_h penalised)
        phase, j_prev, iters, converged = (2 if warm_start is not None else 1), None, 0, False
        cost_prev = best_cost
        status, iter_times = "max_iterations", []
        air_psi = None
        key = cs.key
        settled = lambda a, b: abs(a - b) <= st.rel_tol * abs(b) + st.abs_tol  # noqa: E731
        self._conic.P_current = None   # a new plan: its P must be handed to the solver once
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
            A_data = sd.iteration_A(cs, A_plan, nhat)
            b = self._b_iteration(cs, b_plan, miss_const, defect, ubar, nhat)
            if cs.zones:
                A_data[cs.pos_ko], ko_b = sd.keep_out_rows(cs, d["ko"], disc, pos_lin, defect, u0, d["beta"][0])
                b[cs.r_ko:cs.r_ko + cs.zones * cs.M] = ko_b.ravel()
            if cs.one_sided:
                A_data[cs.pos_turn], b[cs.r_turn:cs.r_turn + 2 * cs.M] = sd.turn_rows(cs, disc, ubar)
            q[cs.i_eps] = alpha5 if phase == 2 else 0.0
            sol, solver = self._solve_conic(key, cs, P, q * scale, A_data, b, solver)
            iters += 1
            if sol is None:
                status = "solver_failure"
                iter_times.append(time.perf_counter() - ti)
                break
            x = np.asarray(sol.x)
            ubar = np.vstack([u0, x[:2 * cs.M].reshape(cs.M, 2)])
            psi = disc.limited(np.arctan2(ubar[:, 1], ubar[:, 0]), problem.heading_rad)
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
                # Phase 2 linearizes at the flight itself (|u| = v), not at the phase-1 solution inside
                # the speed circle, whose push back out the model would credit as distance
                # (docs/method.md, "Evidence behind the SCP's choices").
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
