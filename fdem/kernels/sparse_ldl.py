"""Sparse LDL^T factorisation of a symmetric positive definite matrix, and its solve: Davis's up-looking algorithm
(T. A. Davis, "Algorithm 849: A concise sparse Cholesky factorization package", ACM TOMS 31 (2005) 587-591; the
`ldl` package), in Numba so that a small system solved many times a step costs no Python.

The matrix is given in compressed-column form (ptr (n+1,), idx (nnz,), val (nnz,)) holding both triangles (only the
entries on and above the diagonal of the permuted matrix are read), with a fill-reducing order perm (n,) and its
inverse: row/column k of the factorised matrix is perm[k] of the given one. `symbolic` gives the elimination tree and
the column counts of L once per pattern; `numeric` the values of L and D for each new set of values; `solve` x from b.
No pivoting: the caller's matrix must be positive definite (a zero pivot is reported, not divided by).
"""
import numpy as np
from numba import njit


@njit(cache=True)
def symbolic(n, ptr, idx, perm, iperm, parent, col_count, flag, L_ptr):
    """Elimination tree parent (n,), column counts col_count (n,) and column pointers L_ptr (n+1,) of L (the
    strictly lower factor) of the permuted matrix; flag (n,) is workspace. Returns the number of entries of L."""
    for k in range(n):
        parent[k] = -1
        flag[k] = k
        col_count[k] = 0
        kk = perm[k]
        for p in range(ptr[kk], ptr[kk + 1]):
            i = iperm[idx[p]]
            if i < k:
                # walk from i up the tree to the root of the subtree already marked for row k
                while flag[i] != k:
                    if parent[i] == -1:
                        parent[i] = k
                    col_count[i] += 1
                    flag[i] = k
                    i = parent[i]
    L_ptr[0] = 0
    for k in range(n):
        L_ptr[k + 1] = L_ptr[k] + col_count[k]
    return L_ptr[n]


@njit(cache=True)
def numeric(n, ptr, idx, val, perm, iperm, parent, L_ptr, L_idx, L_val, D, y, pattern, flag, count):
    """L (L_idx, L_val, in L_ptr's columns) and the diagonal D (n,) of the permuted matrix = L D L^T, row by row;
    y, pattern, flag, count (n,) are workspace. Returns n, or the row whose pivot is not positive."""
    for k in range(n):
        y[k] = 0.0
        top = n
        flag[k] = k
        count[k] = 0
        kk = perm[k]
        for p in range(ptr[kk], ptr[kk + 1]):
            i = iperm[idx[p]]
            if i <= k:
                y[i] += val[p]
                # the nonzero pattern of row k of L: the path from i up the elimination tree, in topological order
                length = 0
                while flag[i] != k:
                    pattern[length] = i
                    length += 1
                    flag[i] = k
                    i = parent[i]
                while length > 0:
                    top -= 1
                    length -= 1
                    pattern[top] = pattern[length]
        D[k] = y[k]
        y[k] = 0.0
        while top < n:
            i = pattern[top]
            yi = y[i]
            y[i] = 0.0
            end = L_ptr[i] + count[i]
            for p in range(L_ptr[i], end):
                y[L_idx[p]] -= L_val[p] * yi
            l_ki = yi / D[i]
            D[k] -= l_ki * yi
            L_idx[end] = k
            L_val[end] = l_ki
            count[i] += 1
            top += 1
        if not D[k] > 0.0:
            return k
    return n


@njit(cache=True)
def solve(n, perm, L_ptr, L_idx, L_val, D, b, x, work):
    """x (n,) with (L D L^T) in perm's order times x = b (n,); work (n,) is workspace. x may be b."""
    for k in range(n):
        work[k] = b[perm[k]]
    for j in range(n):
        wj = work[j]
        for p in range(L_ptr[j], L_ptr[j + 1]):
            work[L_idx[p]] -= L_val[p] * wj
    for j in range(n):
        work[j] /= D[j]
    for j in range(n - 1, -1, -1):
        s = work[j]
        for p in range(L_ptr[j], L_ptr[j + 1]):
            s -= L_val[p] * work[L_idx[p]]
        work[j] = s
    for k in range(n):
        x[perm[k]] = work[k]
