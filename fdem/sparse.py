"""The symbolic side of a sparse LDL^T solve (fdem.kernels.sparse_ldl): a fill-reducing order of a pattern and the
arrays the numeric factorisation and the solve write into, made once per pattern."""
import numpy as np

from .kernels import sparse_ldl


class Factor:
    """The symbolic factorisation of one pattern (CSC ptr, idx of an n x n symmetric matrix) in a fill-reducing
    order, with the arrays `numeric` and `solve` write into. The order is SuperLU's minimum degree on A^T + A
    (scipy.sparse.linalg.splu, permc_spec='MMD_AT_PLUS_A'), computed once per pattern."""

    def __init__(self, ptr, idx):
        import scipy.sparse as sp
        from scipy.sparse.linalg import splu
        n = len(ptr) - 1
        self.n = n
        self.ptr, self.idx = ptr, idx
        if n > 1:
            # any positive definite values on the pattern: the order depends on the pattern only
            degree = np.diff(ptr).astype(np.float64)
            col = np.repeat(np.arange(n), np.diff(ptr))
            dummy = np.where(idx == col, degree[col] + 1.0, -1.0)
            lu = splu(sp.csc_matrix((dummy, idx, ptr), shape=(n, n)), permc_spec="MMD_AT_PLUS_A",
                      diag_pivot_thresh=0.0, options={"SymmetricMode": True})
            # perm_c[i] is the position column i is eliminated at; the factorisation wants the column at each position
            self.perm = np.argsort(lu.perm_c).astype(np.int64)
        else:
            self.perm = np.arange(n, dtype=np.int64)
        self.iperm = np.empty(n, np.int64)
        self.iperm[self.perm] = np.arange(n)
        self.parent = np.empty(n, np.int64)
        count = np.empty(n, np.int64)
        self.L_ptr = np.empty(n + 1, np.int64)
        nnz = sparse_ldl.symbolic(n, ptr, idx, self.perm, self.iperm, self.parent, count, np.empty(n, np.int64), self.L_ptr)
        self.L_idx = np.empty(nnz, np.int64)
        self.L_val = np.empty(nnz)
        self.D = np.empty(n)
        self.work = np.empty(n)
        self.pattern = np.empty(n, np.int64)
        self.flag = np.empty(n, np.int64)
        self.count = count
        # what the kernels that factorise and solve inside a loop take (kernels.fluid.implicit_active_set)
        self.arrays = (self.perm, self.iperm, self.parent, self.L_ptr, self.L_idx, self.L_val, self.D, self.work,
                       self.pattern, self.flag, self.count)

    def numeric(self, val):
        """Factorise the values val (nnz,) on this pattern; returns n, or the (permuted) row of a pivot that is not
        positive (sparse_ldl.numeric)."""
        return sparse_ldl.numeric(self.n, self.ptr, self.idx, val, self.perm, self.iperm, self.parent, self.L_ptr,
                                  self.L_idx, self.L_val, self.D, self.work, self.pattern, self.flag, self.count)

    def solve(self, b, x):
        """x (n,) from b (n,) with the factors of the latest `numeric`."""
        sparse_ldl.solve(self.n, self.perm, self.L_ptr, self.L_idx, self.L_val, self.D, b, x, self.work)
