"""The sparse LDL^T of the implicit fluid step (fdem.kernels.sparse_ldl, fdem.sparse.Factor) against scipy's SuperLU on
the same matrices, and the refusal of a matrix that is not positive definite."""
import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from fdem.kernels import sparse_ldl
from fdem.sparse import Factor


def network_matrix(rng, n_lines, n_per_line, extra=0):
    """An SPD matrix shaped as a fracture network: a diagonal storage term (spread over four decades) plus the graph
    Laplacian of chains that cross (a grid of lines) and extra random links, conductances spread over four decades."""
    n = n_lines * n_per_line
    at = lambda i, j: i * n_per_line + j
    pairs = [(at(i, j), at(i, j + 1)) for i in range(n_lines) for j in range(n_per_line - 1)]
    pairs += [(at(i, j), at(i + 1, j)) for i in range(n_lines - 1) for j in range(0, n_per_line, 7)]
    pairs += [tuple(rng.choice(n, 2, replace=False)) for _ in range(extra)]
    a, b = np.array(pairs).T if pairs else (np.zeros(0, int), np.zeros(0, int))
    w = 10.0 ** rng.uniform(-2, 2, len(a))
    d = 10.0 ** rng.uniform(-4, 0, n)
    A = sp.coo_matrix((np.concatenate([d, w, w, -w, -w]),
                       (np.concatenate([np.arange(n), a, b, a, b]), np.concatenate([np.arange(n), a, b, b, a]))),
                      shape=(n, n)).tocsc()
    A.sum_duplicates()
    A.sort_indices()
    return A


def factor_and_solve(A, b):
    n = A.shape[0]
    f = Factor(A.indptr.astype(np.int64), A.indices.astype(np.int64))
    bad = f.numeric(A.data)
    x = np.empty(n)
    if bad == n:
        f.solve(b, x)
    return bad, x, f


@pytest.mark.parametrize("shape", [(1, 1), (1, 2), (1, 40), (3, 60), (10, 30, 25)])
def test_ldl_solves_as_superlu(shape):
    """Relative difference within 1e-10: both are direct solves of matrices whose condition number is below about
    1e8 (storage 1e-4 against conductances up to 1e2 on chains of tens of nodes), so rounding gives ~1e-16 cond."""
    rng = np.random.default_rng(sum(shape))
    A = network_matrix(rng, *shape)
    b = rng.normal(size=A.shape[0])
    bad, x, _ = factor_and_solve(A, b)
    assert bad == A.shape[0]
    ref = spsolve(A, b) if A.shape[0] > 1 else b / A[0, 0]
    assert np.max(np.abs(x - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_the_order_reduces_fill():
    """The minimum-degree order: a chain fills nothing (one entry of L per node) and each crossing of two chains a few,
    so L holds at most about 3 entries per node; the natural row-major numbering of crossing lines fills the band
    between them (200 wide here), far more."""
    A = network_matrix(np.random.default_rng(3), 3, 200)
    _, _, f = factor_and_solve(A, np.ones(A.shape[0]))
    n = A.shape[0]
    natural = sparse_ldl.symbolic(n, f.ptr, f.idx, np.arange(n), np.arange(n), np.empty(n, np.int64),
                                  np.empty(n, np.int64), np.empty(n, np.int64), np.empty(n + 1, np.int64))
    assert len(f.L_idx) <= 3 * n < natural / 3


def test_a_pivot_that_is_not_positive_is_reported():
    """A matrix with a zero storage term on an isolated node (row 2) is singular: the row is named, nothing divided."""
    A = sp.csc_matrix((np.array([2.0, -1.0, -1.0, 2.0, 0.0]), np.array([0, 1, 0, 1, 2]), np.array([0, 2, 4, 5])),
                      shape=(3, 3))
    bad, _, f = factor_and_solve(A, np.ones(3))
    assert f.perm[bad] == 2
