"""The pair force of the potential contact (Munjiza & Andrews 2000) against a direct quadrature of its integral.

The target's potential is phi = 3 min(barycentric coordinates) inside it (1 at the centroid, 0 on the edges, linear
on each edge-centroid sub-triangle) and 0 outside; the normal force magnitude of a pair is pn times the integral of
the other triangle's phi along the edges of each. The kernel integrates the piecewise-linear phi along each edge between its break points and skips
pairs and edges that cannot contribute (separating edge lines, edges outside an edge line); the quadrature does
neither, so a skip that dropped a real contribution fails here.
"""
import numpy as np

from fdem.contact import PairScratch


def _phi(tri, q):
    """3 min(barycentric coordinates of q in tri), 0 outside."""
    (x0, y0), (x1, y1), (x2, y2) = tri
    area2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    l1 = ((x2 - x1) * (q[:, 1] - y1) - (y2 - y1) * (q[:, 0] - x1)) / area2
    l2 = ((x0 - x2) * (q[:, 1] - y2) - (y0 - y2) * (q[:, 0] - x2)) / area2
    lmin = np.minimum(np.minimum(l1, l2), 1.0 - l1 - l2)
    return np.maximum(3.0 * lmin, 0.0)


def _quadrature(c, t):
    """Integral of phi_t along the edges of c, exact: phi is linear between the points where an edge crosses the
    target's edge lines (phi = 0) or the lines from its vertices through its centroid (where the smallest
    barycentric coordinate changes), so the trapezoid rule on those break points integrates it exactly."""
    total = 0.0
    g = t.mean(axis=0)
    lines = [(t[k], t[(k + 1) % 3]) for k in range(3)] + [(t[k], g) for k in range(3)]
    for e in range(3):
        a, b = c[e], c[(e + 1) % 3]
        d = b - a
        s = [0.0, 1.0]
        for p, q in lines:
            n = np.array([q[1] - p[1], p[0] - q[0]])        # a normal of the line p-q
            den = n @ d
            if den != 0.0:
                u = n @ (p - a) / den
                if 0.0 < u < 1.0:
                    s.append(u)
        s = np.unique(s)
        phi = _phi(t, a[None, :] + s[:, None] * d[None, :])
        total += np.sum(0.5 * (phi[1:] + phi[:-1]) * np.diff(s)) * np.linalg.norm(d)
    return total


def _kernel_magnitude(c, t, pn=1.0):
    x = np.vstack([c, t]).astype(float)
    tri_nodes = np.array([[0, 1, 2], [3, 4, 5]])
    pairs = np.array([[0, 1]])
    node_force = np.zeros_like(x)
    scratch = PairScratch(1, 2, 6)
    scratch.forces(x, np.zeros_like(x), tri_nodes, pairs, np.array([pn]), np.array([pn]), np.array([0.0]),
                   np.zeros((1, 2)), np.zeros(1, dtype=np.int64), 1, 1e-6, node_force)
    touching, rows = scratch.touching()
    if len(touching) == 0:
        return 0.0, node_force
    return rows[0, 14], node_force


def test_random_overlapping_pairs_match_the_quadrature():
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(300):
        c = rng.random((3, 2))
        t = rng.random((3, 2)) * 0.8 + rng.normal(0, 0.2, 2)
        for tri in (c, t):                                  # counter-clockwise, not degenerate
            if (tri[1, 0] - tri[0, 0]) * (tri[2, 1] - tri[0, 1]) - (tri[2, 0] - tri[0, 0]) * (tri[1, 1] - tri[0, 1]) < 0:
                tri[[1, 2]] = tri[[2, 1]]
        ref = _quadrature(c, t) + _quadrature(t, c)
        got, force = _kernel_magnitude(c, t)
        assert abs(got - ref) <= 1e-12 * max(ref, 1e-3), (got, ref)
        assert np.abs(force.sum(axis=0)).max() < 1e-12 * max(got, 1.0)   # action = reaction
        checked += ref > 0
    assert checked > 100


def test_neighbours_that_only_touch_give_exactly_zero():
    """Two triangles sharing an edge, or only a vertex, without overlap: the separating edge line skips them."""
    a = np.array([[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]])
    b = np.array([[1.0, 0.0], [0.0, 0.0], [0.6, -0.7]])    # across the edge (0,0)-(1,0), counter-clockwise
    v = np.array([[1.0, 0.0], [2.0, 0.1], [1.6, 0.9]])     # at the vertex (1, 0) only
    for other in (b, v):
        got, force = _kernel_magnitude(a, other)
        assert got == 0.0 and not force.any()
    # pushed into each other by a little, the force is there and matches the quadrature
    b_in = b + [0.0, 0.01]
    got, _ = _kernel_magnitude(a, b_in)
    ref = _quadrature(a, b_in) + _quadrature(b_in, a)
    assert got > 0 and abs(got - ref) <= 1e-12 * ref


def test_chunking_changes_no_bit():
    """The pair passes run by chunks of the list (one chunk per quarter thread); a pair's force depends only on its
    own triangles and the scatter runs in key order, so any chunking gives the same bits. Different chunkings also
    put a pair in a different lane of the vectorised loop or in its scalar remainder, so this checks those too."""
    from fdem.bench import block_scene, fragment
    from fdem.simulation import Simulation
    sim = Simulation(block_scene(0.06))
    fragment(sim, seed=1)
    for _ in range(20):
        sim.step()
    co, m = sim.effect("contact"), sim.model
    results = []
    for n_chunks in (1, 3, 7):
        scratch = PairScratch(len(co.pairs), m.n_triangles, m.n_nodes, n_chunks, node_parts=n_chunks)
        if n_chunks > 1:
            scratch.scatter_ranges(co.pairs, m.tri_nodes)
        slip, stamp, force = co.slip.copy(), co.stamp.copy(), np.zeros_like(sim.node_x)
        lost = scratch.forces(sim.node_x, sim.node_v, m.tri_nodes, co.pairs, co.pair_pn, co.pair_pt, co.pair_mu, slip,
                              stamp, co.calls + 1, sim.dt, force)
        results.append((force, slip, stamp, lost, len(scratch.touching()[0])))
    assert results[0][4] > 50                               # enough touching pairs to mean something
    for r in results[1:]:
        assert np.array_equal(r[0], results[0][0]) and np.array_equal(r[1], results[0][1])
        assert np.array_equal(r[2], results[0][2]) and r[3] == results[0][3]


def test_the_passes_link_the_row_kernels_compiled_for_vectorising():
    """compile_row_kernels builds pass 2's and 3's row kernels with LLVM's wider run-time check budget (the only
    builds that vectorise, docs/performance.md); a pass whose call resolved to other argument types would compile a
    second, scalar build of its own. After a contact call each row kernel must hold exactly its one build."""
    import pytest
    from fdem.kernels import contact as ck
    if not hasattr(ck._normal_rows, "overloads"):
        pytest.skip("NUMBA_DISABLE_JIT: no builds to check")
    _kernel_magnitude(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0.2, 0.2], [1.2, 0.2], [0.2, 1.2]]))
    for kernel, sig in ck._ROW_KERNEL_SIGNATURES:
        assert list(kernel.overloads) == [sig], (kernel.py_func.__name__, list(kernel.overloads))
