"""Clarabel as the SCP's subproblem solver: one solver per structure, set up once and updated in
place (only the changed entries), with a robust retry; solver errors become None, never a raise."""
import clarabel
import numpy as np


def solver_settings(fast):
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.presolve_enable = False            # required for in-place data updates
    s.input_sparse_dropzeros = False
    if fast:
        # the SCP stops at a 1e-3 relative cost change: 1e-6 suffices, and 1e-5's noisier optima
        # stop it early (docs/method.md)
        s.equilibrate_enable = False
        s.iterative_refinement_enable = False
        s.tol_gap_abs = s.tol_gap_rel = s.tol_feas = 1e-6
        s.tol_ktratio = 1e-5
    return s


class ConicSolver:
    """The cached solvers and the data each holds (for partial updates)."""

    def __init__(self):
        self.solvers = {}
        self.held = {}            # per solver: the A and b data it holds (for partial updates)
        self.P_current = None     # the solver that holds the current plan's P (P is constant within a plan)

    def solve(self, key, cs, P, q, A_data, b, solver, fast_solver=True):
        """Solve with the cached solver (update in place); retry once with robust settings.
        fast_solver: equilibration and iterative refinement off first (ScpSettings.fast_solver)."""
        for fast in ((True, False) if fast_solver else (False,)):
            skey = (key, fast)
            s = self.solvers.get(skey)
            try:
                if s is None:
                    s = clarabel.DefaultSolver(P, q, cs.A(A_data), b, cs.cones, solver_settings(fast))
                    self.solvers[skey] = s
                else:
                    held_A, held_b = self.held[skey]
                    # only the entries that changed (the lower-bound rows of A, the defect and
                    # trust-region rows of b within a plan): less update time, the same solution bits
                    ai, bi = np.flatnonzero(A_data != held_A), np.flatnonzero(b != held_b)
                    new_P = {} if self.P_current is s else {"P": P.data}
                    s.update(q=q, A=(ai, A_data[ai]), b=(bi, b[bi]), **new_P)
                self.held[skey] = (A_data, b)
                sol = s.solve()
            except Exception:  # noqa: BLE001 - solver errors become a status, never a crash
                self.solvers.pop(skey, None)
                self.held.pop(skey, None)
                continue
            self.P_current = s
            if str(sol.status) in ("Solved", "AlmostSolved") and np.all(np.isfinite(sol.x)):
                return sol, s
        return None, solver
