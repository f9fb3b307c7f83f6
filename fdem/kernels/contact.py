"""Contact between triangles: a cell-grid broad phase (linear in the number of triangles) and the
potential contact force of Munjiza & Andrews (2000), and Coulomb friction with a tangential penalty.

Potential of a triangle: phi = 1 at its centroid, 0 on its edges, linear on each of the three
sub-triangles (edge + centroid). For a pair (c, t) the force on c is pn * integral over the edges of c
inside t of phi_t along -n_c (n_c the outward normal of c's edge), and the same with c and t swapped;
reactions go to the other triangle's nodes by barycentric weights, so momentum is conserved exactly.
"""
import math

import llvmlite.binding as _llvm
import numpy as np
from numba import float64, int64, njit, prange, uint8

# The row kernels of passes 2 and 3 (_separated_rows, _normal_rows) are straight-line code over flat rows; LLVM
# vectorises them (4 rows per AVX2 instruction, about 3x faster, docs/performance.md) only when it may check more
# run-time assumptions on the row indices than its default of 16. The option changes which loops vectorise, not what
# any loop computes (no fast-math reassociation). LLVM's options are global to the process, so it is raised only
# while those two compile (compile_row_kernels) and put back at once: no other kernel, and nothing else the process
# compiles with LLVM, sees it. An LLVM that lacks the option ignores it (llvmlite parses options without exiting on
# errors; checked with a made-up option): the kernels then run scalar.
_SCEV_CHECKS_ROWS = "-vectorize-scev-check-threshold=512"
_SCEV_CHECKS_DEFAULT = "-vectorize-scev-check-threshold=16"


@njit(cache=True)
def broad_phase(node_x, tri_nodes, tri_active, tri_neighbors, tri_neighbor_bonded, tri_fan, cell, margin=0.0):
    """Candidate pairs (k,2) of active triangles whose bounding boxes, each grown by margin / 2 on every side,
    overlap, excluding pairs bonded by intact joints: edge neighbours whose joint is intact, and triangles that
    share only a vertex and are joined around it by intact joints (the same fan label at one of their corners,
    tri_fan (nt, 3): see fdem.contact.fan_labels). cell must be at least the largest grown box."""
    nt = tri_nodes.shape[0]
    xmin, ymin = np.inf, np.inf
    xmax, ymax = -np.inf, -np.inf
    bb = np.empty((nt, 4))
    half = 0.5 * margin
    for t in range(nt):
        if not tri_active[t]:
            continue
        a, b, c = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
        bb[t, 0] = min(node_x[a, 0], node_x[b, 0], node_x[c, 0]) - half
        bb[t, 1] = min(node_x[a, 1], node_x[b, 1], node_x[c, 1]) - half
        bb[t, 2] = max(node_x[a, 0], node_x[b, 0], node_x[c, 0]) + half
        bb[t, 3] = max(node_x[a, 1], node_x[b, 1], node_x[c, 1]) + half
        xmin = min(xmin, bb[t, 0])
        ymin = min(ymin, bb[t, 1])
        xmax = max(xmax, bb[t, 2])
        ymax = max(ymax, bb[t, 3])
    if not np.isfinite(xmin):
        return np.zeros((0, 2), dtype=np.int64)
    nx = int((xmax - xmin) / cell) + 1
    ny = int((ymax - ymin) / cell) + 1
    # counting sort of active triangles into cells by their bounding-box lower corner
    head = np.zeros(nx * ny + 1, dtype=np.int64)
    cid = -np.ones(nt, dtype=np.int64)
    for t in range(nt):
        if tri_active[t]:
            i = int((bb[t, 0] - xmin) / cell)
            j = int((bb[t, 1] - ymin) / cell)
            cid[t] = j * nx + i
            head[cid[t] + 1] += 1
    for k in range(nx * ny):
        head[k + 1] += head[k]
    fill = np.empty(nx * ny, dtype=np.int64)
    for k in range(nx * ny):
        fill[k] = head[k]
    items = np.empty(head[-1], dtype=np.int64)
    for t in range(nt):
        if cid[t] >= 0:
            items[fill[cid[t]]] = t
            fill[cid[t]] += 1
    cap = 16 * max(1, head[-1])
    pairs = np.empty((cap, 2), dtype=np.int64)
    npairs = 0
    for t in range(nt):
        if cid[t] < 0:
            continue
        i0 = cid[t] % nx
        j0 = cid[t] // nx
        for dj in range(-1, 2):
            j = j0 + dj
            if j < 0 or j >= ny:
                continue
            for di in range(-1, 2):
                i = i0 + di
                if i < 0 or i >= nx:
                    continue
                c = j * nx + i
                for k in range(head[c], head[c + 1]):
                    u = items[k]
                    if u <= t:
                        continue
                    if bb[u, 0] > bb[t, 2] or bb[t, 0] > bb[u, 2] or bb[u, 1] > bb[t, 3] or bb[t, 1] > bb[u, 3]:
                        continue
                    neighbor = False
                    bonded = False
                    for e in range(3):
                        if tri_neighbors[t, e] == u:
                            neighbor = True
                            bonded = tri_neighbor_bonded[t, e]
                    if not neighbor:
                        # a label is one vertex's fan piece: equal labels mean the shared vertex, joined intact
                        for q in range(3):
                            for r in range(3):
                                if tri_fan[t, q] == tri_fan[u, r]:
                                    bonded = True
                    if bonded:
                        continue
                    if npairs == cap:
                        # element by element: a slice assignment compiles numba's general setitem (with its
                        # shape-mismatch message formatting), seconds of compile for one copy
                        new = np.empty((2 * cap, 2), dtype=np.int64)
                        for q in range(cap):
                            new[q, 0] = pairs[q, 0]
                            new[q, 1] = pairs[q, 1]
                        pairs = new
                        cap *= 2
                    pairs[npairs, 0] = t
                    pairs[npairs, 1] = u
                    npairs += 1
    out = np.empty((npairs, 2), dtype=np.int64)
    for q in range(npairs):
        out[q, 0] = pairs[q, 0]
        out[q, 1] = pairs[q, 1]
    return out


# -- the pair kernels -------------------------------------------------------------------------------------------
# A step's pairs go through passes over chunks of the list (chunk_lo, chunk_n), so that the passes run in parallel
# and the expensive one reads contiguous rows: (1) boxes: each pair whose triangles' boxes overlap is kept, as an
# index in cand; (2) edges: the kept pairs' coordinates are copied to flat rows of EDGE_W, a tile at a time, and
# the pairs that an edge line separates are dropped; (3) the potential's normal force and the friction of every
# pair left, straight-line code over tiles of flat rows of CAND_W, which LLVM vectorises; (4) a scatter in the
# list's order (ascending key), in parallel over ranges of nodes, which sums each node's pairs in the order of their
# partner triangle whatever other pairs the list holds. A pair's result depends on nothing but its own triangles,
# so chunking, tiles and threads change no bit.
EDGE_W = 12     # a row of pass 2: c's vertices x0 y0 x1 y1 x2 y2, t's
CAND_W = 29     # a candidate's row of pass 3: c's vertices x0 y0 x1 y1 x2 y2, t's, pn, the six nodes' velocities, pt, mu,
                # the carried slip x y
TILE = 64       # pairs per tile of rows in passes 2 and 3: the rows of a tile stay in the first-level cache
ROW_W = 22      # a result row: forces on c's nodes (x, y) x 3, on t's x 3, Fx Fy on c, |F| sum, point x y, length,
                # the slip x y after this step, the work lost in sliding, 1 where friction acted


# The smallest helpers are left to LLVM's inliner (plain @njit): numba's own inlining (inline="always") copies IR at
# each of their some 200 call sites in pass 3, which took 20 of its 32 s of compile; LLVM inlines them all the same
# (the row kernels still vectorise, and give the same bits).
@njit
def _mn(a, b):
    return a if a < b else b


@njit
def _mx(a, b):
    return a if a > b else b


@njit
def _nz(d):
    return d if d != 0.0 else 1.0


@njit(inline="always", fastmath={"contract"}, error_model="numpy")
def _edge_integral(la0, la1, la2, lb0, lb1, lb2):
    """(I, M, s1 - s0) of a contactor edge a + s (b - a) against a target whose barycentric coordinates are la0..la2
    at a and lb0..lb2 at b: I = integral of min(lambda) over the part (s0, s1) of the edge inside the target, M =
    integral of s min(lambda) there; all zero when no part is inside.

    Each lambda is linear in s, so min(lambda) is piecewise linear between s0, s1 and the points where two lambdas
    cross: the trapezoid rule on those points is exact. Written without branches (selects only, every quotient
    guarded) so that a loop over rows vectorises: crossings outside (s0, s1), or of parallel lambdas, are clamped to
    s0 or s1 and add pieces of zero width.
    """
    n0, n1, n2 = la0 < 0.0, la1 < 0.0, la2 < 0.0
    m0, m1, m2 = lb0 < 0.0, lb1 < 0.0, lb2 < 0.0
    r0, r1, r2 = la0 / _nz(la0 - lb0), la1 / _nz(la1 - lb1), la2 / _nz(la2 - lb2)
    # the part inside: enter where a lambda rises through 0, leave where one falls through 0
    s0 = _mx(_mx(_mx(0.0, r0 if n0 else 0.0), r1 if n1 else 0.0), r2 if n2 else 0.0)
    s1 = _mn(_mn(_mn(1.0, r0 if m0 else 1.0), r1 if m1 else 1.0), r2 if m2 else 1.0)
    s1 = _mx(s1, s0)
    s1 = s0 if (n0 & m0) | (n1 & m1) | (n2 & m2) else s1        # wholly beyond one edge line
    ea, eb = la0 - la1, lb0 - lb1
    fa, fb = la1 - la2, lb1 - lb2
    ga, gb = la2 - la0, lb2 - lb0
    k0 = _mn(_mx(ea / _nz(ea - eb), s0), s1)
    k1 = _mn(_mx(fa / _nz(fa - fb), s0), s1)
    k2 = _mn(_mx(ga / _nz(ga - gb), s0), s1)
    lo, hi = _mn(k0, k1), _mx(k0, k1)
    k2, hi = _mx(hi, k2), _mn(hi, k2)
    k0, k1 = _mn(lo, hi), _mx(lo, hi)
    q0, q1, q2 = lb0 - la0, lb1 - la1, lb2 - la2
    f0 = _mx(0.0, _mn(_mn(la0 + s0 * q0, la1 + s0 * q1), la2 + s0 * q2))
    f1 = _mx(0.0, _mn(_mn(la0 + k0 * q0, la1 + k0 * q1), la2 + k0 * q2))
    f2 = _mx(0.0, _mn(_mn(la0 + k1 * q0, la1 + k1 * q1), la2 + k1 * q2))
    f3 = _mx(0.0, _mn(_mn(la0 + k2 * q0, la1 + k2 * q1), la2 + k2 * q2))
    f4 = _mx(0.0, _mn(_mn(la0 + s1 * q0, la1 + s1 * q1), la2 + s1 * q2))
    h1, h2, h3, h4 = k0 - s0, k1 - k0, k2 - k1, s1 - k2
    I = 0.5 * (h1 * (f0 + f1) + h2 * (f1 + f2) + h3 * (f2 + f3) + h4 * (f3 + f4))
    M = (h1 * (f0 * (2.0 * s0 + k0) + f1 * (s0 + 2.0 * k0)) + h2 * (f1 * (2.0 * k0 + k1) + f2 * (k0 + 2.0 * k1))
         + h3 * (f2 * (2.0 * k1 + k2) + f3 * (k1 + 2.0 * k2)) + h4 * (f3 * (2.0 * k2 + s1) + f4 * (k2 + 2.0 * s1))) / 6.0
    return I, M, s1 - s0


@njit(inline="always", fastmath={"contract"}, error_model="numpy")
def _edge_force(ax, ay, bx, by, la0, la1, la2, lb0, lb1, lb2, pn):
    """The force of the target potential phi = 3 min(lambda) on one contactor edge a -> b (counter-clockwise):
    (fx, fy, sc, w0, w1, w2, |f|, length inside, point x, point y). It pushes the edge along -n, n = (ey, -ex) / L
    its outward normal, with magnitude pn 3 I L, and acts, whole, at the edge's centroid of phi (parameter sc): the
    edge's nodes take (1 - sc, sc) of it and the target's nodes, opposite, the point's barycentric weights w0..w2.
    All zero when the edge is outside."""
    I, M, inside = _edge_integral(la0, la1, la2, lb0, lb1, lb2)
    pos = I > 0.0
    ex, ey = bx - ax, by - ay
    L = math.sqrt(ex * ex + ey * ey)
    sc = M / (I if pos else 1.0)
    g = 3.0 * pn * I if pos else 0.0
    # target vertex 0's coordinate vanishes on its edge 1, vertex 1's on edge 2, vertex 2's on edge 0
    w0 = la1 + sc * (lb1 - la1)
    w1 = la2 + sc * (lb2 - la2)
    return (-g * ey, g * ex, sc, w0, w1, 1.0 - w0 - w1, g * L, inside * L if pos else 0.0,
            ax + sc * ex, ay + sc * ey)


@njit(fastmath={"contract"})
def _cross(px, py, qx, qy, rx, ry):
    """(q - p) x (r - p): twice the signed area of p, q, r (> 0 when r is left of p -> q)."""
    return (qx - px) * (ry - py) - (qy - py) * (rx - px)


@njit(inline="always", fastmath={"contract"})
def _in_triangle(p0x, p0y, p1x, p1y, p2x, p2y, q0x, q0y, q1x, q1y, q2x, q2y, r):
    """The cross products of each vertex q_i with each edge line k of p (p_k -> p_k+1), times r = 1 / (twice p's
    area): the barycentric coordinate of q_i in p that vanishes on edge k. In the order (i, k) = 00 10 20 01 11 21
    02 12 22."""
    return (_cross(p0x, p0y, p1x, p1y, q0x, q0y) * r, _cross(p0x, p0y, p1x, p1y, q1x, q1y) * r,
            _cross(p0x, p0y, p1x, p1y, q2x, q2y) * r, _cross(p1x, p1y, p2x, p2y, q0x, q0y) * r,
            _cross(p1x, p1y, p2x, p2y, q1x, q1y) * r, _cross(p1x, p1y, p2x, p2y, q2x, q2y) * r,
            _cross(p2x, p2y, p0x, p0y, q0x, q0y) * r, _cross(p2x, p2y, p0x, p0y, q1x, q1y) * r,
            _cross(p2x, p2y, p0x, p0y, q2x, q2y) * r)


@njit(inline="always", fastmath={"contract"})
def _beyond(px, py, qx, qy, ax, ay, bx, by, cx, cy):
    """True when a, b and c all lie on or right of the line p -> q."""
    return _mx(_mx(_cross(px, py, qx, qy, ax, ay), _cross(px, py, qx, qy, bx, by)), _cross(px, py, qx, qy, cx, cy)) <= 0.0


@njit(parallel=True, cache=True)
def triangle_boxes(node_x, tri_nodes, tri_box, tri_xy, node_x_ref, tris):
    """tri_box (nt, 4) = xmin, ymin, xmax, ymax of each triangle listed in tris (k,) now, and tri_xy (nt, 6) its
    vertices x0 y0 x1 y1 x2 y2, m (the later passes read a triangle's coordinates as one row, and only those of the
    pair list's triangles, which tris lists). Returns the largest |x - x_ref| over every node, m: how far anything
    has moved since the pair list was built (node_x_ref, (nn, 2))."""
    for k in prange(tris.shape[0]):
        t = tris[k]
        a, b, c = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
        x0, y0, x1, y1, x2, y2 = node_x[a, 0], node_x[a, 1], node_x[b, 0], node_x[b, 1], node_x[c, 0], node_x[c, 1]
        tri_xy[t, 0], tri_xy[t, 1], tri_xy[t, 2], tri_xy[t, 3], tri_xy[t, 4], tri_xy[t, 5] = x0, y0, x1, y1, x2, y2
        tri_box[t, 0] = _mn(_mn(x0, x1), x2)
        tri_box[t, 1] = _mn(_mn(y0, y1), y2)
        tri_box[t, 2] = _mx(_mx(x0, x1), x2)
        tri_box[t, 3] = _mx(_mx(y0, y1), y2)
    d2 = 0.0
    for i in prange(node_x.shape[0]):
        d2 = max(d2, (node_x[i, 0] - node_x_ref[i, 0]) ** 2 + (node_x[i, 1] - node_x_ref[i, 1]) ** 2)
    return math.sqrt(d2)


@njit(inline="always")
def _load_rows(tri_xy, pairs, cand, rows, W, lo, hi):
    """Copy the coordinates of the pairs cand[lo:hi] (c's vertices, then t's) to the first 12 values of their rows
    of rows (W values a row)."""
    for i in range(lo, hi):
        p = cand[i]
        c, t = pairs[p, 0], pairs[p, 1]
        for j in range(6):
            rows[W * i + j] = tri_xy[c, j]
            rows[W * i + 6 + j] = tri_xy[t, j]


@njit(inline="always")
def _load_full_rows(tri_xy, node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp, stamp, cand,
                    cand_x, lo, hi):
    """The whole rows of the pairs cand[lo:hi]: coordinates, pn, the nodes' velocities, pt, mu, and the carried slip
    (valid where the pair touched in the previous call, pair_stamp == stamp - 1; 0 otherwise)."""
    W = CAND_W
    _load_rows(tri_xy, pairs, cand, cand_x, W, lo, hi)
    for i in range(lo, hi):
        p = cand[i]
        c, t = pairs[p, 0], pairs[p, 1]
        cand_x[W * i + 12] = pair_pn[p]
        for j in range(3):
            cand_x[W * i + 13 + 2 * j] = node_v[tri_nodes[c, j], 0]
            cand_x[W * i + 14 + 2 * j] = node_v[tri_nodes[c, j], 1]
            cand_x[W * i + 19 + 2 * j] = node_v[tri_nodes[t, j], 0]
            cand_x[W * i + 20 + 2 * j] = node_v[tri_nodes[t, j], 1]
        cand_x[W * i + 25] = pair_pt[p]
        cand_x[W * i + 26] = pair_mu[p]
        carried = pair_stamp[p] == stamp - 1
        cand_x[W * i + 27] = pair_slip[p, 0] if carried else 0.0
        cand_x[W * i + 28] = pair_slip[p, 1] if carried else 0.0


@njit(parallel=True, cache=True)
def screen_boxes(pairs, tri_box, chunk_lo, chunk_n, cand):
    """Pass 1: cand[chunk_lo[k]:][:chunk_n[k]] = the pairs of chunk k whose boxes overlap (touching boxes count)."""
    for k in prange(chunk_n.shape[0]):
        lo = chunk_lo[k]
        m = 0
        for p in range(lo, chunk_lo[k + 1]):
            a, b = pairs[p, 0], pairs[p, 1]
            apart = ((tri_box[b, 0] > tri_box[a, 2]) | (tri_box[a, 0] > tri_box[b, 2])
                     | (tri_box[b, 1] > tri_box[a, 3]) | (tri_box[a, 1] > tri_box[b, 3]))
            cand[lo + m] = p
            m += 0 if apart else 1
        chunk_n[k] = m


@njit(cache=True, fastmath={"contract"})
def _separated_rows(edge_x, keep, n):
    """keep[i] = 0 where an edge line of one triangle of row i has all the other's vertices on or beyond it, else 1
    (the first n rows of edge_x, EDGE_W a row; straight-line code, vectorised)."""
    W = EDGE_W
    for i in range(n):
        A0x, A0y, A1x, A1y = edge_x[W * i], edge_x[W * i + 1], edge_x[W * i + 2], edge_x[W * i + 3]
        A2x, A2y, B0x, B0y = edge_x[W * i + 4], edge_x[W * i + 5], edge_x[W * i + 6], edge_x[W * i + 7]
        B1x, B1y, B2x, B2y = edge_x[W * i + 8], edge_x[W * i + 9], edge_x[W * i + 10], edge_x[W * i + 11]
        sep = (_beyond(B0x, B0y, B1x, B1y, A0x, A0y, A1x, A1y, A2x, A2y)
               | _beyond(B1x, B1y, B2x, B2y, A0x, A0y, A1x, A1y, A2x, A2y)
               | _beyond(B2x, B2y, B0x, B0y, A0x, A0y, A1x, A1y, A2x, A2y)
               | _beyond(A0x, A0y, A1x, A1y, B0x, B0y, B1x, B1y, B2x, B2y)
               | _beyond(A1x, A1y, A2x, A2y, B0x, B0y, B1x, B1y, B2x, B2y)
               | _beyond(A2x, A2y, A0x, A0y, B0x, B0y, B1x, B1y, B2x, B2y))
        keep[i] = 0 if sep else 1


@njit(parallel=True, cache=True)
def screen_edges(tri_xy, pairs, chunk_lo, chunk_n, cand, edge_x, keep):
    """Pass 2: drop the pairs where an edge line of one triangle has all the other's vertices on or beyond it (the
    closed triangles then meet at most on that line, where the potential is zero: touching neighbours across a
    broken joint or at a shared vertex), and compact cand. edge_x (n_chunks, EDGE_W TILE) holds each chunk's tile of
    rows (TILE pairs at a time, so that the rows stay in cache), keep (npairs,) uint8 the flags; both scratch."""
    T = edge_x.shape[1] // EDGE_W
    for k in prange(chunk_n.shape[0]):
        lo = chunk_lo[k]
        hi = lo + chunk_n[k]
        tile = edge_x[k]
        for a in range(lo, hi, T):
            b = min(a + T, hi)
            _load_rows(tri_xy, pairs, cand[a:b], tile, EDGE_W, 0, b - a)
            _separated_rows(tile, keep[a:b], b - a)
        m = lo
        for i in range(lo, hi):
            cand[m] = cand[i]
            m += keep[i]
        chunk_n[k] = m - lo


@njit(cache=True, fastmath={"contract"}, error_model="numpy")
def _normal_rows(cand_x, cand_row, n, dt):
    """The normal force of the first n candidate rows of cand_x (Munjiza & Andrews 2000), each triangle's potential on the
    other's edges, into their rows of cand_row (ROW_W a row: forces N/m on c's nodes, on t's, Fx Fy on c, |F| sum,
    the |F|-weighted point x y, contact length m), and the Coulomb friction of each touching row with a tangential
    penalty: elastic stick, then slip at mu |Fn|. Its force, pt * contact length * slip capped at mu |Fn|, acts at
    the pair's contact point on c's nodes and, opposite, on t's, and is added to the row, with the slip after this
    step (m), the work lost in sliding (J/m) and a 1 where friction acted. An inverted triangle exerts no potential.
    (A function of its own: numba's parallel analysis of this body inside a prange took minutes to compile.)"""
    W, R = CAND_W, ROW_W
    for i in range(n):
        A0x, A0y, A1x, A1y = cand_x[W * i], cand_x[W * i + 1], cand_x[W * i + 2], cand_x[W * i + 3]
        A2x, A2y, B0x, B0y = cand_x[W * i + 4], cand_x[W * i + 5], cand_x[W * i + 6], cand_x[W * i + 7]
        B1x, B1y, B2x, B2y = cand_x[W * i + 8], cand_x[W * i + 9], cand_x[W * i + 10], cand_x[W * i + 11]
        pn = cand_x[W * i + 12]
        at = _cross(B0x, B0y, B1x, B1y, B2x, B2y)
        ac = _cross(A0x, A0y, A1x, A1y, A2x, A2y)
        rt = 1.0 / _nz(at) if at > 0.0 else 0.0
        rc = 1.0 / _nz(ac) if ac > 0.0 else 0.0
        # barycentric coordinates of c's vertex i in t, u_ik (k: t's edge k, so the coordinate of t's vertex
        # k + 2), and of t's vertices in c, v_ik
        u00, u10, u20, u01, u11, u21, u02, u12, u22 = _in_triangle(B0x, B0y, B1x, B1y, B2x, B2y,
                                                                   A0x, A0y, A1x, A1y, A2x, A2y, rt)
        v00, v10, v20, v01, v11, v21, v02, v12, v22 = _in_triangle(A0x, A0y, A1x, A1y, A2x, A2y,
                                                                   B0x, B0y, B1x, B1y, B2x, B2y, rc)
        # c's edges in t: c's nodes take the action, t's the reaction
        fx, fy, sc, w0, w1, w2, g, ln, px, py = _edge_force(A0x, A0y, A1x, A1y, u00, u01, u02, u10, u11, u12, pn)
        c0x, c0y, c1x, c1y, c2x, c2y = (1.0 - sc) * fx, (1.0 - sc) * fy, sc * fx, sc * fy, 0.0, 0.0
        t0x, t0y, t1x, t1y, t2x, t2y = -w0 * fx, -w0 * fy, -w1 * fx, -w1 * fy, -w2 * fx, -w2 * fy
        Fx, Fy, Fm, Qx, Qy, Ln = fx, fy, g, g * px, g * py, ln
        fx, fy, sc, w0, w1, w2, g, ln, px, py = _edge_force(A1x, A1y, A2x, A2y, u10, u11, u12, u20, u21, u22, pn)
        c1x, c1y, c2x, c2y = c1x + (1.0 - sc) * fx, c1y + (1.0 - sc) * fy, c2x + sc * fx, c2y + sc * fy
        t0x, t0y, t1x, t1y, t2x, t2y = t0x - w0 * fx, t0y - w0 * fy, t1x - w1 * fx, t1y - w1 * fy, t2x - w2 * fx, t2y - w2 * fy
        Fx, Fy, Fm, Qx, Qy, Ln = Fx + fx, Fy + fy, Fm + g, Qx + g * px, Qy + g * py, Ln + ln
        fx, fy, sc, w0, w1, w2, g, ln, px, py = _edge_force(A2x, A2y, A0x, A0y, u20, u21, u22, u00, u01, u02, pn)
        c2x, c2y, c0x, c0y = c2x + (1.0 - sc) * fx, c2y + (1.0 - sc) * fy, c0x + sc * fx, c0y + sc * fy
        t0x, t0y, t1x, t1y, t2x, t2y = t0x - w0 * fx, t0y - w0 * fy, t1x - w1 * fx, t1y - w1 * fy, t2x - w2 * fx, t2y - w2 * fy
        Fx, Fy, Fm, Qx, Qy, Ln = Fx + fx, Fy + fy, Fm + g, Qx + g * px, Qy + g * py, Ln + ln
        # t's edges in c
        fx, fy, sc, w0, w1, w2, g, ln, px, py = _edge_force(B0x, B0y, B1x, B1y, v00, v01, v02, v10, v11, v12, pn)
        t0x, t0y, t1x, t1y = t0x + (1.0 - sc) * fx, t0y + (1.0 - sc) * fy, t1x + sc * fx, t1y + sc * fy
        c0x, c0y, c1x, c1y, c2x, c2y = c0x - w0 * fx, c0y - w0 * fy, c1x - w1 * fx, c1y - w1 * fy, c2x - w2 * fx, c2y - w2 * fy
        Fx, Fy, Fm, Qx, Qy, Ln = Fx - fx, Fy - fy, Fm + g, Qx + g * px, Qy + g * py, Ln + ln
        fx, fy, sc, w0, w1, w2, g, ln, px, py = _edge_force(B1x, B1y, B2x, B2y, v10, v11, v12, v20, v21, v22, pn)
        t1x, t1y, t2x, t2y = t1x + (1.0 - sc) * fx, t1y + (1.0 - sc) * fy, t2x + sc * fx, t2y + sc * fy
        c0x, c0y, c1x, c1y, c2x, c2y = c0x - w0 * fx, c0y - w0 * fy, c1x - w1 * fx, c1y - w1 * fy, c2x - w2 * fx, c2y - w2 * fy
        Fx, Fy, Fm, Qx, Qy, Ln = Fx - fx, Fy - fy, Fm + g, Qx + g * px, Qy + g * py, Ln + ln
        fx, fy, sc, w0, w1, w2, g, ln, px, py = _edge_force(B2x, B2y, B0x, B0y, v20, v21, v22, v00, v01, v02, pn)
        t2x, t2y, t0x, t0y = t2x + (1.0 - sc) * fx, t2y + (1.0 - sc) * fy, t0x + sc * fx, t0y + sc * fy
        c0x, c0y, c1x, c1y, c2x, c2y = c0x - w0 * fx, c0y - w0 * fy, c1x - w1 * fx, c1y - w1 * fy, c2x - w2 * fx, c2y - w2 * fy
        Fx, Fy, Fm, Qx, Qy, Ln = Fx - fx, Fy - fy, Fm + g, Qx + g * px, Qy + g * py, Ln + ln
        inv = 1.0 / _nz(Fm)
        qx, qy = Qx * inv, Qy * inv
        # friction, at the contact point q: the relative velocity there, its tangential slip, the capped spring
        Fn = math.sqrt(Fx * Fx + Fy * Fy)
        mu = cand_x[W * i + 26]
        on = (Fm > 0.0) & (Fn > 0.0) & (mu > 0.0)
        iFn = 1.0 / _nz(Fn)
        nx, ny = Fx * iFn, Fy * iFn          # normal pushing c away from t
        ic, it = 1.0 / _nz(ac), 1.0 / _nz(at)
        a1, a2 = _cross(A1x, A1y, A2x, A2y, qx, qy) * ic, _cross(A2x, A2y, A0x, A0y, qx, qy) * ic
        b1, b2 = _cross(B1x, B1y, B2x, B2y, qx, qy) * it, _cross(B2x, B2y, B0x, B0y, qx, qy) * it
        a3, b3 = 1.0 - a1 - a2, 1.0 - b1 - b2
        V = W * i + 13
        vx = (a1 * cand_x[V] + a2 * cand_x[V + 2] + a3 * cand_x[V + 4]
              - b1 * cand_x[V + 6] - b2 * cand_x[V + 8] - b3 * cand_x[V + 10])
        vy = (a1 * cand_x[V + 1] + a2 * cand_x[V + 3] + a3 * cand_x[V + 5]
              - b1 * cand_x[V + 7] - b2 * cand_x[V + 9] - b3 * cand_x[V + 11])
        sx = cand_x[W * i + 27] + vx * dt
        sy = cand_x[W * i + 28] + vy * dt
        sn = sx * nx + sy * ny
        sx -= sn * nx
        sy -= sn * ny
        kt = cand_x[W * i + 25] * Ln
        ftx, fty = -kt * sx, -kt * sy
        ft = math.sqrt(ftx * ftx + fty * fty)
        cap = mu * Fn
        over = ft > cap
        scale = cap / _nz(ft) if over else 1.0
        # the part of the slip beyond the elastic limit is sliding: its work is dissipated
        lost = cap * (1.0 - scale) * math.sqrt(sx * sx + sy * sy) if over else 0.0
        ftx, fty, sx, sy = ftx * scale, fty * scale, sx * scale, sy * scale
        ftx, fty = (ftx, fty) if on else (0.0, 0.0)
        o = R * i
        cand_row[o], cand_row[o + 1], cand_row[o + 2] = c0x + a1 * ftx, c0y + a1 * fty, c1x + a2 * ftx
        cand_row[o + 3], cand_row[o + 4], cand_row[o + 5] = c1y + a2 * fty, c2x + a3 * ftx, c2y + a3 * fty
        cand_row[o + 6], cand_row[o + 7], cand_row[o + 8] = t0x - b1 * ftx, t0y - b1 * fty, t1x - b2 * ftx
        cand_row[o + 9], cand_row[o + 10], cand_row[o + 11] = t1y - b2 * fty, t2x - b3 * ftx, t2y - b3 * fty
        cand_row[o + 12], cand_row[o + 13], cand_row[o + 14] = Fx, Fy, Fm
        cand_row[o + 15], cand_row[o + 16], cand_row[o + 17] = qx, qy, Ln
        cand_row[o + 18], cand_row[o + 19] = sx, sy
        cand_row[o + 20] = lost if on else 0.0
        cand_row[o + 21] = 1.0 if on else 0.0


_rows_compiled = False      # compile_row_kernels has found or made both builds in this process

_ROW_KERNEL_SIGNATURES = ((_separated_rows, (float64[::1], uint8[::1], int64)),
                         (_normal_rows, (float64[::1], float64[::1], int64, float64)))


def compile_row_kernels():
    """Compile the row kernels of passes 2 and 3 (or load them from the cache) with LLVM allowed the run-time checks
    that vectorise them, and restore LLVM's default before any other kernel compiles. Call it before the first call
    of screen_edges or normal_forces, which then link these builds; without it they run scalar (the same bits).
    A plain Python function: it compiles, it computes nothing."""
    global _rows_compiled
    if _rows_compiled:
        return      # every step calls this: a test of numba's overloads hashes their types, some microseconds
    if not all(hasattr(k, "overloads") for k, _ in _ROW_KERNEL_SIGNATURES):
        return      # NUMBA_DISABLE_JIT: plain Python functions, nothing to compile
    if all(sig in k.overloads for k, sig in _ROW_KERNEL_SIGNATURES):
        _rows_compiled = True
        return
    _llvm.set_option("fdem", _SCEV_CHECKS_ROWS)
    try:
        for kernel, sig in _ROW_KERNEL_SIGNATURES:
            kernel.compile(sig)
    finally:
        _llvm.set_option("fdem", _SCEV_CHECKS_DEFAULT)
    _rows_compiled = True


@njit(parallel=True, cache=True)
def normal_forces(tri_xy, node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp, stamp, dt,
                  chunk_lo, chunk_n, cand, cand_x, cand_row):
    """Pass 3: the whole rows of the pairs left, a tile of TILE at a time in cand_x (n_chunks, CAND_W TILE), and
    their normal force and friction (_normal_rows) into their rows of cand_row."""
    T = cand_x.shape[1] // CAND_W
    for k in prange(chunk_n.shape[0]):
        lo, hi = chunk_lo[k], chunk_lo[k] + chunk_n[k]
        tile = cand_x[k]
        for a in range(lo, hi, T):
            b = min(a + T, hi)
            _load_full_rows(tri_xy, node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp, stamp,
                            cand[a:b], tile, 0, b - a)
            _normal_rows(tile, cand_row[ROW_W * a:ROW_W * b], b - a, dt)


@njit
def _lower_bound(a, lo, hi, x):
    """The first index i in [lo, hi) with a[i] >= x (hi if none), a ascending there: np.searchsorted's 'left', written
    out because numba's searchsorted compiles for seconds."""
    while lo < hi:
        mid = (lo + hi) // 2
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(parallel=True, cache=True)
def scatter_forces(tri_nodes, pairs, pair_slip, pair_stamp, stamp, chunk_lo, chunk_n, cand, cand_row, node_lo,
                   part_pairs, row_lost, node_force):
    """Pass 4: node_force (nn, 2) = the contact force on each node (N/m), the touching rows summed in the list's order
    (ascending key: each triangle's pairs in the order of its partner); the slip of the pairs where friction acted
    is carried (pair_slip, pair_stamp = stamp). Returns the work lost in sliding (J/m).

    In parallel over ranges of nodes (node_lo, ascending from 0 to nn): range q reads the touching rows of the pairs
    part_pairs[q, 0] <= p < part_pairs[q, 1] (those with a node in it, or more) and adds only to its own nodes, so
    each node still sums its rows in the list's order, whatever the ranges or threads. The range that holds a pair's
    first node writes its slip and its lost work to row_lost (npairs,), summed afterwards in the list's order."""
    R = ROW_W
    for q in prange(node_lo.shape[0] - 1):
        n_lo, n_hi = node_lo[q], node_lo[q + 1]
        p_lo, p_hi = part_pairs[q, 0], part_pairs[q, 1]
        for n in range(n_lo, n_hi):
            node_force[n, 0] = 0.0
            node_force[n, 1] = 0.0
        for k in range(chunk_n.shape[0]):
            lo = chunk_lo[k]
            if chunk_lo[k + 1] <= p_lo or lo >= p_hi:
                continue
            # cand[lo:lo + chunk_n[k]] holds ascending pair indices
            hi = lo + chunk_n[k]
            for i in range(_lower_bound(cand, lo, hi, p_lo), _lower_bound(cand, lo, hi, p_hi)):
                o = R * i
                p = cand[i]
                c, t = pairs[p, 0], pairs[p, 1]
                n = tri_nodes[c, 0]
                if n >= n_lo and n < n_hi:
                    on = cand_row[o + 14] > 0.0 and cand_row[o + 21] != 0.0
                    row_lost[i] = cand_row[o + 20] if on else 0.0
                    if on:
                        pair_slip[p, 0] = cand_row[o + 18]
                        pair_slip[p, 1] = cand_row[o + 19]
                        pair_stamp[p] = stamp
                if cand_row[o + 14] <= 0.0:
                    continue
                for j in range(3):
                    n = tri_nodes[c, j]
                    if n >= n_lo and n < n_hi:
                        node_force[n, 0] += cand_row[o + 2 * j]
                        node_force[n, 1] += cand_row[o + 2 * j + 1]
                for j in range(3):
                    n = tri_nodes[t, j]
                    if n >= n_lo and n < n_hi:
                        node_force[n, 0] += cand_row[o + 6 + 2 * j]
                        node_force[n, 1] += cand_row[o + 7 + 2 * j]
    lost = 0.0
    for k in range(chunk_n.shape[0]):
        for i in range(chunk_lo[k], chunk_lo[k] + chunk_n[k]):
            lost += row_lost[i]
    return lost


@njit(cache=True)
def pair_forces(node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp, stamp, dt, tri_box,
                tri_xy, chunk_lo, chunk_n, cand, edge_x, cand_x, cand_row, keep, node_lo, part_pairs, row_lost,
                node_force):
    """The contact force of the listed pairs on every node, node_force (nn, 2) N/m: passes 1-4 (see above); returns
    the work lost in sliding this step (J/m). The arrays after dt are scratch sized by fdem.contact.PairScratch;
    after the call cand[chunk_lo[k]:][:chunk_n[k]] holds the pairs that overlap and cand_row their rows. tri_box and
    tri_xy must hold the triangles now (triangle_boxes)."""
    screen_boxes(pairs, tri_box, chunk_lo, chunk_n, cand)
    screen_edges(tri_xy, pairs, chunk_lo, chunk_n, cand, edge_x, keep)
    normal_forces(tri_xy, node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp, stamp, dt, chunk_lo,
                  chunk_n, cand, cand_x, cand_row)
    return scatter_forces(tri_nodes, pairs, pair_slip, pair_stamp, stamp, chunk_lo, chunk_n, cand, cand_row, node_lo,
                          part_pairs, row_lost, node_force)


@njit(parallel=True, cache=True)
def add_forces(node_f, node_force, node_v, nodes):
    """node_f += node_force (nn, 2), N/m, at the nodes listed in nodes (k,) ascending (the nodes of the pair list's
    triangles: node_force is zero elsewhere); returns the power of node_force at the velocities node_v, W/m. Over the
    listed nodes only: a crack's pairs touch a small part of a large mesh, whose every node this pass read before."""
    s = 0.0
    for k in prange(nodes.shape[0]):
        i = nodes[k]
        node_f[i, 0] += node_force[i, 0]
        node_f[i, 1] += node_force[i, 1]
        s += node_force[i, 0] * node_v[i, 0] + node_force[i, 1] * node_v[i, 1]
    return s


@njit(parallel=True, cache=True)
def power(node_force, node_v, nodes):
    """Sum of node_force . node_v (nn, 2) over the nodes listed in nodes (k,), those where node_force may be
    nonzero: W/m."""
    s = 0.0
    for k in prange(nodes.shape[0]):
        i = nodes[k]
        s += node_force[i, 0] * node_v[i, 0] + node_force[i, 1] * node_v[i, 1]
    return s


@njit(cache=True)
def carry_slip(old_keys, old_slip, new_keys, new_slip):
    """Copy the carried slip of pairs that persist (keys sorted ascending in old_keys); new pairs start at 0."""
    for i in range(new_keys.shape[0]):
        j = _lower_bound(old_keys, 0, old_keys.shape[0], new_keys[i])
        if j < old_keys.shape[0] and old_keys[j] == new_keys[i]:
            new_slip[i, 0] = old_slip[j, 0]
            new_slip[i, 1] = old_slip[j, 1]
        else:
            new_slip[i, 0] = 0.0
            new_slip[i, 1] = 0.0
