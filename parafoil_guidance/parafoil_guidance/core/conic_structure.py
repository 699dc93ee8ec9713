"""The SCP subproblem's sparsity pattern and cones for N nodes (built once per node count and
feature set; values are filled per plan and per iteration by subproblem_data). Row order and the
decision vector are described in scp.py."""
import clarabel
import numpy as np
from scipy import sparse


class ConicStructure:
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
