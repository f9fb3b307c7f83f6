"""Contact between triangles: a cell-grid broad phase (linear in the number of triangles) and the
potential contact force of Munjiza & Andrews (2000), and Coulomb friction with a tangential penalty.

Potential of a triangle: phi = 1 at its centroid, 0 on its edges, linear on each of the three
sub-triangles (edge + centroid). For a pair (c, t) the force on c is pn * integral over the edges of c
inside t of phi_t along -n_c (n_c the outward normal of c's edge), and the same with c and t swapped;
reactions go to the other triangle's nodes by barycentric weights, so momentum is conserved exactly.
"""
import math

import numpy as np
from numba import njit, prange


@njit(cache=True)
def broad_phase(node_x, tri_nodes, tri_active, tri_neighbors, tri_neighbor_bonded, cell, margin=0.0):
    """Candidate pairs (k,2) of active triangles whose bounding boxes, each grown by margin / 2 on every side,
    overlap, excluding pairs bonded by intact joints. cell must be at least the largest grown box."""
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
    fill = head[:-1].copy()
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
                    bonded = False
                    for e in range(3):
                        if tri_neighbors[t, e] == u and tri_neighbor_bonded[t, e]:
                            bonded = True
                    if bonded:
                        continue
                    if npairs == cap:
                        new = np.empty((2 * cap, 2), dtype=np.int64)
                        new[:cap] = pairs
                        pairs = new
                        cap *= 2
                    pairs[npairs, 0] = t
                    pairs[npairs, 1] = u
                    npairs += 1
    return pairs[:npairs].copy()


@njit(cache=True)
def _edge_integral(la0, la1, la2, lb0, lb1, lb2):
    """(I, M, s0, s1) of a contactor edge a + s (b - a) against a target whose barycentric coordinates are
    la0..la2 at a and lb0..lb2 at b: I = integral of min(lambda) over the part (s0, s1) of the edge inside the
    target and M = integral of s min(lambda) there; I = 0 when no part is inside.

    Each lambda is linear in s, so min(lambda) is piecewise linear between s0, s1 and the points where two
    lambdas cross: the trapezoid rule on those points is exact.
    """
    # the part inside: every lambda >= 0 (an edge wholly beyond one edge line has none)
    if (la0 < 0.0 and lb0 < 0.0) or (la1 < 0.0 and lb1 < 0.0) or (la2 < 0.0 and lb2 < 0.0):
        return 0.0, 0.0, 0.0, 0.0
    s0, s1 = 0.0, 1.0
    if la0 < 0.0:
        s0 = max(s0, la0 / (la0 - lb0))
    elif lb0 < 0.0:
        s1 = min(s1, la0 / (la0 - lb0))
    if la1 < 0.0:
        s0 = max(s0, la1 / (la1 - lb1))
    elif lb1 < 0.0:
        s1 = min(s1, la1 / (la1 - lb1))
    if la2 < 0.0:
        s0 = max(s0, la2 / (la2 - lb2))
    elif lb2 < 0.0:
        s1 = min(s1, la2 / (la2 - lb2))
    if s1 <= s0:
        return 0.0, 0.0, 0.0, 0.0
    # break points where two lambdas cross inside (s0, s1), sorted; unused ones sit at s1 (zero-width pieces)
    k0, k1, k2 = s1, s1, s1
    nk = 0
    for i in range(3):
        if i == 0:
            da, db = la0 - la1, lb0 - lb1
        elif i == 1:
            da, db = la1 - la2, lb1 - lb2
        else:
            da, db = la2 - la0, lb2 - lb0
        if (da < 0.0 < db) or (db < 0.0 < da):
            u = da / (da - db)
            if s0 < u < s1:
                if nk == 0:
                    k0 = u
                elif nk == 1:
                    k1 = u
                else:
                    k2 = u
                nk += 1
    if k1 < k0:
        k0, k1 = k1, k0
    if k2 < k1:
        k1, k2 = k2, k1
        if k1 < k0:
            k0, k1 = k1, k0
    I = 0.0
    M = 0.0
    sp = s0
    fp = max(0.0, min(la0 + s0 * (lb0 - la0), la1 + s0 * (lb1 - la1), la2 + s0 * (lb2 - la2)))
    for i in range(4):
        if i == 0:
            sq = k0
        elif i == 1:
            sq = k1
        elif i == 2:
            sq = k2
        else:
            sq = s1
        fq = max(0.0, min(la0 + sq * (lb0 - la0), la1 + sq * (lb1 - la1), la2 + sq * (lb2 - la2)))
        ds = sq - sp
        I += 0.5 * ds * (fp + fq)
        M += ds * (fp * (2.0 * sp + sq) + fq * (sp + 2.0 * sq)) / 6.0
        sp, fp = sq, fq
    return I, M, s0, s1


@njit(cache=True, fastmath={"contract"})
def _edge_force(ax, ay, bx, by, la0, la1, la2, lb0, lb1, lb2, pn, out, summ, p, oa, ob, ot, sign):
    """Add the force of the target potential phi = 3 min(lambda) on one contactor edge a -> b (counter-clockwise,
    nodes out[p, oa], out[p, ob]) and its reaction on the target (nodes out[p, ot..ot+2]) by the barycentric coordinates
    of the application point. The force is linear in its distribution along the edge, so it acts, whole, at the
    edge's centroid of phi."""
    I, M, s0, s1 = _edge_integral(la0, la1, la2, lb0, lb1, lb2)
    if I <= 0.0:
        return
    ex, ey = bx - ax, by - ay
    L = math.sqrt(ex * ex + ey * ey)
    sc = M / I
    # the force pushes the edge along -n, n = (ey, -ex) / L its outward normal, with magnitude pn * 3 I L
    g = 3.0 * pn * I
    fx, fy = -g * ey, g * ex
    out[p, oa, 0] += (1.0 - sc) * fx
    out[p, oa, 1] += (1.0 - sc) * fy
    out[p, ob, 0] += sc * fx
    out[p, ob, 1] += sc * fy
    # target vertex 0's coordinate vanishes on its edge 1, vertex 1's on edge 2, vertex 2's on edge 0
    w0 = la1 + sc * (lb1 - la1)
    w1 = la2 + sc * (lb2 - la2)
    w2 = 1.0 - w0 - w1
    out[p, ot, 0] -= w0 * fx
    out[p, ot, 1] -= w0 * fy
    out[p, ot + 1, 0] -= w1 * fx
    out[p, ot + 1, 1] -= w1 * fy
    out[p, ot + 2, 0] -= w2 * fx
    out[p, ot + 2, 1] -= w2 * fy
    fm = g * L
    summ[p, 0] += sign * fx
    summ[p, 1] += sign * fy
    summ[p, 2] += fm
    summ[p, 3] += fm * (ax + sc * ex)
    summ[p, 4] += fm * (ay + sc * ey)
    summ[p, 5] += (s1 - s0) * L


@njit(cache=True, inline="always")
def _cross(px, py, qx, qy, rx, ry):
    """(q - p) x (r - p): twice the signed area of p, q, r (> 0 when r is left of p -> q)."""
    return (qx - px) * (ry - py) - (qy - py) * (rx - px)


@njit(cache=True, inline="always")
def _sides(px, py, qx, qy, ax, ay, bx, by, cx, cy):
    """_cross of the line p -> q with each of the points a, b, c."""
    return _cross(px, py, qx, qy, ax, ay), _cross(px, py, qx, qy, bx, by), _cross(px, py, qx, qy, cx, cy)


@njit(cache=True, fastmath={"contract"})
def _pair_normal(node_x, tri_nodes, c, t, pn, out, summ, p):
    """Normal force of the pair (c, t) (Munjiza & Andrews 2000): each triangle's potential on the other's edges.
    Sets out[p] (6,2) (slots 0-2 c's nodes, 3-5 t's) and summ[p] (6,): [Fx, Fy on c, |F| sum, |F|-weighted point
    x, y, contact length]. Returns False, writing nothing, when the pair cannot touch: boxes apart, or an edge
    line of one with all the other's vertices on or beyond it (the closed triangles then meet at most on that
    line, where the potential is zero: touching neighbours across a broken joint or at a shared vertex)."""
    c0, c1, c2 = tri_nodes[c, 0], tri_nodes[c, 1], tri_nodes[c, 2]
    t0, t1, t2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    A0x, A0y, A1x, A1y, A2x, A2y = node_x[c0, 0], node_x[c0, 1], node_x[c1, 0], node_x[c1, 1], node_x[c2, 0], node_x[c2, 1]
    B0x, B0y, B1x, B1y, B2x, B2y = node_x[t0, 0], node_x[t0, 1], node_x[t1, 0], node_x[t1, 1], node_x[t2, 0], node_x[t2, 1]
    if (min(B0x, B1x, B2x) > max(A0x, A1x, A2x) or min(A0x, A1x, A2x) > max(B0x, B1x, B2x)
            or min(B0y, B1y, B2y) > max(A0y, A1y, A2y) or min(A0y, A1y, A2y) > max(B0y, B1y, B2y)):
        return False
    # twice the areas of c's vertices i with t's edges k (u_ik) and of t's with c's (v_ik), edge by edge so that the
    # separation test stops at the first separating line
    u00, u10, u20 = _sides(B0x, B0y, B1x, B1y, A0x, A0y, A1x, A1y, A2x, A2y)
    if u00 <= 0.0 and u10 <= 0.0 and u20 <= 0.0:
        return False
    u01, u11, u21 = _sides(B1x, B1y, B2x, B2y, A0x, A0y, A1x, A1y, A2x, A2y)
    if u01 <= 0.0 and u11 <= 0.0 and u21 <= 0.0:
        return False
    u02, u12, u22 = _sides(B2x, B2y, B0x, B0y, A0x, A0y, A1x, A1y, A2x, A2y)
    if u02 <= 0.0 and u12 <= 0.0 and u22 <= 0.0:
        return False
    v00, v10, v20 = _sides(A0x, A0y, A1x, A1y, B0x, B0y, B1x, B1y, B2x, B2y)
    if v00 <= 0.0 and v10 <= 0.0 and v20 <= 0.0:
        return False
    v01, v11, v21 = _sides(A1x, A1y, A2x, A2y, B0x, B0y, B1x, B1y, B2x, B2y)
    if v01 <= 0.0 and v11 <= 0.0 and v21 <= 0.0:
        return False
    v02, v12, v22 = _sides(A2x, A2y, A0x, A0y, B0x, B0y, B1x, B1y, B2x, B2y)
    if v02 <= 0.0 and v12 <= 0.0 and v22 <= 0.0:
        return False
    for s in range(6):
        out[p, s, 0] = 0.0
        out[p, s, 1] = 0.0
        summ[p, s] = 0.0
    # barycentric coordinates: divide by twice the area (an inverted triangle exerts no potential)
    at = _cross(B0x, B0y, B1x, B1y, B2x, B2y)
    if at > 0.0:
        r = 1.0 / at
        u00, u01, u02, u10, u11, u12, u20, u21, u22 = u00 * r, u01 * r, u02 * r, u10 * r, u11 * r, u12 * r, u20 * r, u21 * r, u22 * r
        _edge_force(A0x, A0y, A1x, A1y, u00, u01, u02, u10, u11, u12, pn, out, summ, p, 0, 1, 3, 1.0)
        _edge_force(A1x, A1y, A2x, A2y, u10, u11, u12, u20, u21, u22, pn, out, summ, p, 1, 2, 3, 1.0)
        _edge_force(A2x, A2y, A0x, A0y, u20, u21, u22, u00, u01, u02, pn, out, summ, p, 2, 0, 3, 1.0)
    ac = _cross(A0x, A0y, A1x, A1y, A2x, A2y)
    if ac > 0.0:
        r = 1.0 / ac
        v00, v01, v02, v10, v11, v12, v20, v21, v22 = v00 * r, v01 * r, v02 * r, v10 * r, v11 * r, v12 * r, v20 * r, v21 * r, v22 * r
        _edge_force(B0x, B0y, B1x, B1y, v00, v01, v02, v10, v11, v12, pn, out, summ, p, 3, 4, 0, -1.0)
        _edge_force(B1x, B1y, B2x, B2y, v10, v11, v12, v20, v21, v22, pn, out, summ, p, 4, 5, 0, -1.0)
        _edge_force(B2x, B2y, B0x, B0y, v20, v21, v22, v00, v01, v02, pn, out, summ, p, 5, 3, 0, -1.0)
    return True


@njit(cache=True, inline="always")
def _barycentric(node_x, tri_nodes, t, qx, qy):
    a, b, c = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    X0, Y0 = node_x[a, 0], node_x[a, 1]
    X1, Y1 = node_x[b, 0], node_x[b, 1]
    X2, Y2 = node_x[c, 0], node_x[c, 1]
    area2 = (X1 - X0) * (Y2 - Y0) - (X2 - X0) * (Y1 - Y0)
    l1 = ((X2 - X1) * (qy - Y1) - (Y2 - Y1) * (qx - X1)) / area2
    l2 = ((X0 - X2) * (qy - Y2) - (Y0 - Y2) * (qx - X2)) / area2
    return l1, l2, 1.0 - l1 - l2


@njit(cache=True, inline="always")
def _friction(node_x, node_v, tri_nodes, c, t, summ, pt, mu, slip, dt, out):
    """Coulomb friction of one touching pair with a tangential penalty (elastic stick, then slip at mu |Fn|).

    slip (2,) is the elastic tangential displacement carried from step to step (m); the friction force
    pt * length * slip, capped at mu |Fn|, acts at the pair's contact point on its first triangle c (out[0:3])
    and, opposite, on its second t (out[3:6]). Returns the work lost in sliding this step (J/m).
    """
    Fx, Fy = summ[0], summ[1]
    Fn = math.sqrt(Fx * Fx + Fy * Fy)
    if Fn <= 0.0 or mu <= 0.0:
        slip[0] = 0.0
        slip[1] = 0.0
        return 0.0
    nx, ny = Fx / Fn, Fy / Fn          # normal pushing the first triangle away from the second
    qx, qy = summ[3], summ[4]
    a1, a2, a3 = _barycentric(node_x, tri_nodes, c, qx, qy)
    b1, b2, b3 = _barycentric(node_x, tri_nodes, t, qx, qy)
    vx = (a1 * node_v[tri_nodes[c, 0], 0] + a2 * node_v[tri_nodes[c, 1], 0] + a3 * node_v[tri_nodes[c, 2], 0]
          - b1 * node_v[tri_nodes[t, 0], 0] - b2 * node_v[tri_nodes[t, 1], 0] - b3 * node_v[tri_nodes[t, 2], 0])
    vy = (a1 * node_v[tri_nodes[c, 0], 1] + a2 * node_v[tri_nodes[c, 1], 1] + a3 * node_v[tri_nodes[c, 2], 1]
          - b1 * node_v[tri_nodes[t, 0], 1] - b2 * node_v[tri_nodes[t, 1], 1] - b3 * node_v[tri_nodes[t, 2], 1])
    # tangential part of the carried slip and of the sliding increment
    sx = slip[0] + vx * dt
    sy = slip[1] + vy * dt
    sn = sx * nx + sy * ny
    sx -= sn * nx
    sy -= sn * ny
    k = pt * summ[5]
    ftx, fty = -k * sx, -k * sy
    ft = math.sqrt(ftx * ftx + fty * fty)
    cap = mu * Fn
    lost = 0.0
    if ft > cap:
        scale = cap / ft
        # the part of the slip beyond the elastic limit is sliding: its work is dissipated
        lost = cap * (1.0 - scale) * math.sqrt(sx * sx + sy * sy)
        ftx *= scale
        fty *= scale
        sx *= scale
        sy *= scale
    slip[0] = sx
    slip[1] = sy
    out[0, 0] += a1 * ftx
    out[0, 1] += a1 * fty
    out[1, 0] += a2 * ftx
    out[1, 1] += a2 * fty
    out[2, 0] += a3 * ftx
    out[2, 1] += a3 * fty
    out[3, 0] -= b1 * ftx
    out[3, 1] -= b1 * fty
    out[4, 0] -= b2 * ftx
    out[4, 1] -= b2 * fty
    out[5, 0] -= b3 * ftx
    out[5, 1] -= b3 * fty
    return lost


@njit(parallel=True, cache=True, fastmath={"contract"})
def pair_forces(node_x, node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, dt, pair_force,
                pair_summary, pair_touch):
    """Normal and friction forces of each listed pair; returns the work lost in sliding this step (J/m).

    Only the pairs that touch now (pair_touch[p] = 1) get their rows written: pair_force (npairs, 6, 2) N/m,
    slots 0-2 the nodes of pairs[:,0] and 3-5 those of pairs[:,1], and pair_summary (npairs, 6) [Fx, Fy on the
    first triangle, |F| sum, point x, point y, contact length]; gather_pairs reads only those. Most listed pairs
    of a Verlet list do not touch, and writing nothing for them is most of the saving.
    pair_slip (npairs, 2) is the friction's carried slip, reset where a pair does not touch.
    """
    lost = 0.0
    for p in prange(pairs.shape[0]):
        pair_touch[p] = 0
        c, t = pairs[p, 0], pairs[p, 1]
        if not _pair_normal(node_x, tri_nodes, c, t, pair_pn[p], pair_force, pair_summary, p):
            if pair_slip[p, 0] != 0.0 or pair_slip[p, 1] != 0.0:
                pair_slip[p, 0] = 0.0
                pair_slip[p, 1] = 0.0
            continue
        summ = pair_summary[p]
        if summ[2] <= 0.0:
            pair_slip[p, 0] = 0.0
            pair_slip[p, 1] = 0.0
            continue
        summ[3] /= summ[2]
        summ[4] /= summ[2]
        pair_touch[p] = 1
        lost += _friction(node_x, node_v, tri_nodes, c, t, summ, pair_pt[p], pair_mu[p], pair_slip[p], dt, pair_force[p])
    return lost


@njit(parallel=True, cache=True)
def gather_pairs(tri_ptr, tri_entry, pair_touch, pair_force, tri_nodes, node_force):
    """node_force (nn,2) = the contact force on each node, summed per triangle over its touching pairs.

    tri_entry lists, per triangle (CSR tri_ptr), 2 p + side for each pair p it is in (side 0: first, 1:
    second), ordered by the partner triangle, so the sum is race-free and in an order that does not depend on
    which other pairs the list holds. Each FDEM node belongs to one triangle: every node is assigned.
    """
    for t in prange(tri_ptr.shape[0] - 1):
        f0x = f0y = f1x = f1y = f2x = f2y = 0.0
        for k in range(tri_ptr[t], tri_ptr[t + 1]):
            p = tri_entry[k] >> 1
            if pair_touch[p] == 0:
                continue
            o = 3 * (tri_entry[k] & 1)
            f0x += pair_force[p, o, 0]
            f0y += pair_force[p, o, 1]
            f1x += pair_force[p, o + 1, 0]
            f1y += pair_force[p, o + 1, 1]
            f2x += pair_force[p, o + 2, 0]
            f2y += pair_force[p, o + 2, 1]
        a, b, c = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
        node_force[a, 0] = f0x
        node_force[a, 1] = f0y
        node_force[b, 0] = f1x
        node_force[b, 1] = f1y
        node_force[c, 0] = f2x
        node_force[c, 1] = f2y


@njit(parallel=True, cache=True)
def max_displacement(node_x, node_x_ref):
    """Largest |x - x_ref| over the nodes (nn,2), m: how far anything has moved since the pair list was built."""
    n = node_x.shape[0]
    d2 = np.zeros(n)
    for i in prange(n):
        dx = node_x[i, 0] - node_x_ref[i, 0]
        dy = node_x[i, 1] - node_x_ref[i, 1]
        d2[i] = dx * dx + dy * dy
    return math.sqrt(d2.max()) if n else 0.0


@njit(cache=True)
def carry_slip(old_keys, old_slip, new_keys, new_slip):
    """Copy the carried slip of pairs that persist (keys sorted ascending in old_keys); new pairs start at 0."""
    for i in range(new_keys.shape[0]):
        j = np.searchsorted(old_keys, new_keys[i])
        if j < old_keys.shape[0] and old_keys[j] == new_keys[i]:
            new_slip[i, 0] = old_slip[j, 0]
            new_slip[i, 1] = old_slip[j, 1]
        else:
            new_slip[i, 0] = 0.0
            new_slip[i, 1] = 0.0


@njit(cache=True)
def pair_csr(pairs, n_triangles):
    """CSR (ptr (nt+1,), entries 2 p + side) of the pairs of each triangle. With pairs sorted by key
    (first * nt + second, first < second) the fill below orders each triangle's entries by partner."""
    ptr = np.zeros(n_triangles + 1, dtype=np.int64)
    for p in range(pairs.shape[0]):
        ptr[pairs[p, 0] + 1] += 1
        ptr[pairs[p, 1] + 1] += 1
    for t in range(n_triangles):
        ptr[t + 1] += ptr[t]
    fill = ptr[:-1].copy()
    entry = np.empty(ptr[-1], dtype=np.int64)
    for p in range(pairs.shape[0]):
        for side in range(2):
            t = pairs[p, side]
            entry[fill[t]] = 2 * p + side
            fill[t] += 1
    return ptr, entry
