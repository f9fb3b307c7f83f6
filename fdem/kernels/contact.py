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


@njit(cache=True, inline="always")
def _clip(ax, ay, bx, by, qx, qy, rx, ry, s0, s1):
    """Clip the parameter range [s0, s1] of segment a->b to the left half-plane of q->r; s0 > s1 means empty."""
    fa = (rx - qx) * (ay - qy) - (ry - qy) * (ax - qx)
    fb = (rx - qx) * (by - qy) - (ry - qy) * (bx - qx)
    if fa < 0.0 and fb < 0.0:
        return 1.0, 0.0
    if fa < 0.0:
        s0 = max(s0, fa / (fa - fb))
    elif fb < 0.0:
        s1 = min(s1, fa / (fa - fb))
    return s0, s1


@njit(cache=True)
def _one_way(node_x, tri_nodes, c, t, pn, out, oc, ot, summ, sign):
    """Force of target t's potential on the edges of contactor c; adds to out[oc+k] (c's nodes) and out[ot+k] (t's).

    summ (6,) accumulates, for the pair, the normal force on its first triangle (fx, fy), its magnitude,
    the magnitude-weighted application point (x, y) and the contact length; sign = +1 when c is that
    first triangle, -1 otherwise.
    """
    t0, t1, t2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    X0, Y0 = node_x[t0, 0], node_x[t0, 1]
    X1, Y1 = node_x[t1, 0], node_x[t1, 1]
    X2, Y2 = node_x[t2, 0], node_x[t2, 1]
    cx = (X0 + X1 + X2) / 3.0
    cy = (Y0 + Y1 + Y2) / 3.0
    area2 = (X1 - X0) * (Y2 - Y0) - (X2 - X0) * (Y1 - Y0)
    for e in range(3):
        a = tri_nodes[c, e]
        b = tri_nodes[c, (e + 1) % 3]
        ax, ay = node_x[a, 0], node_x[a, 1]
        bx, by = node_x[b, 0], node_x[b, 1]
        ex, ey = bx - ax, by - ay
        L = math.sqrt(ex * ex + ey * ey)
        if L == 0.0:
            continue
        nx, ny = ey / L, -ex / L   # outward normal of the contactor's CCW edge
        # an edge wholly outside one of the target's edge lines is inside none of its sub-triangles
        if (((X1 - X0) * (ay - Y0) - (Y1 - Y0) * (ax - X0) < 0.0 and (X1 - X0) * (by - Y0) - (Y1 - Y0) * (bx - X0) < 0.0)
                or ((X2 - X1) * (ay - Y1) - (Y2 - Y1) * (ax - X1) < 0.0 and (X2 - X1) * (by - Y1) - (Y2 - Y1) * (bx - X1) < 0.0)
                or ((X0 - X2) * (ay - Y2) - (Y0 - Y2) * (ax - X2) < 0.0 and (X0 - X2) * (by - Y2) - (Y0 - Y2) * (bx - X2) < 0.0)):
            continue
        for k in range(3):
            # sub-triangle k: target edge P_k -> P_k+1 and the centroid
            if k == 0:
                p0x, p0y, p1x, p1y = X0, Y0, X1, Y1
            elif k == 1:
                p0x, p0y, p1x, p1y = X1, Y1, X2, Y2
            else:
                p0x, p0y, p1x, p1y = X2, Y2, X0, Y0
            s0, s1 = _clip(ax, ay, bx, by, p0x, p0y, p1x, p1y, 0.0, 1.0)
            if s1 <= s0:
                continue
            s0, s1 = _clip(ax, ay, bx, by, p1x, p1y, cx, cy, s0, s1)
            if s1 <= s0:
                continue
            s0, s1 = _clip(ax, ay, bx, by, cx, cy, p0x, p0y, s0, s1)
            if s1 <= s0:
                continue
            # phi is linear in the sub-triangle: distance to the target edge over the centroid's distance
            hden = (p1x - p0x) * (cy - p0y) - (p1y - p0y) * (cx - p0x)
            if hden <= 0.0:
                continue
            xa, ya = ax + s0 * ex, ay + s0 * ey
            xb, yb = ax + s1 * ex, ay + s1 * ey
            phia = max(0.0, ((p1x - p0x) * (ya - p0y) - (p1y - p0y) * (xa - p0x)) / hden)
            phib = max(0.0, ((p1x - p0x) * (yb - p0y) - (p1y - p0y) * (xb - p0x)) / hden)
            I = 0.5 * (phia + phib) * (s1 - s0) * L
            if I <= 0.0:
                continue
            # the force acts at the centroid of the trapezoid phi(s) on the clipped part
            sc = s0 + (s1 - s0) * (phia + 2.0 * phib) / (3.0 * (phia + phib))
            fx, fy = -pn * I * nx, -pn * I * ny
            out[oc + e, 0] += (1.0 - sc) * fx
            out[oc + e, 1] += (1.0 - sc) * fy
            out[oc + (e + 1) % 3, 0] += sc * fx
            out[oc + (e + 1) % 3, 1] += sc * fy
            # reaction on the target by the barycentric coordinates of the application point
            qx, qy = ax + sc * ex, ay + sc * ey
            l1 = ((X2 - X1) * (qy - Y1) - (Y2 - Y1) * (qx - X1)) / area2
            l2 = ((X0 - X2) * (qy - Y2) - (Y0 - Y2) * (qx - X2)) / area2
            l3 = 1.0 - l1 - l2
            out[ot + 0, 0] -= l1 * fx
            out[ot + 0, 1] -= l1 * fy
            out[ot + 1, 0] -= l2 * fx
            out[ot + 1, 1] -= l2 * fy
            out[ot + 2, 0] -= l3 * fx
            out[ot + 2, 1] -= l3 * fy
            fm = pn * I
            summ[0] += sign * fx
            summ[1] += sign * fy
            summ[2] += fm
            summ[3] += fm * qx
            summ[4] += fm * qy
            summ[5] += (s1 - s0) * L


@njit(cache=True, inline="always")
def _boxes_overlap(node_x, tri_nodes, c, t):
    """Whether the bounding boxes of triangles c and t overlap (touching counts) at the current positions."""
    a0, a1, a2 = tri_nodes[c, 0], tri_nodes[c, 1], tri_nodes[c, 2]
    b0, b1, b2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    for d in range(2):
        lo_c = min(node_x[a0, d], node_x[a1, d], node_x[a2, d])
        hi_c = max(node_x[a0, d], node_x[a1, d], node_x[a2, d])
        lo_t = min(node_x[b0, d], node_x[b1, d], node_x[b2, d])
        hi_t = max(node_x[b0, d], node_x[b1, d], node_x[b2, d])
        if lo_t > hi_c or lo_c > hi_t:
            return False
    return True


@njit(cache=True, inline="always")
def _separated(node_x, tri_nodes, c, t):
    """Whether the line of some edge of c (counter-clockwise) has all of t's vertices on or beyond its outer side:
    the closed triangles then meet at most on that line, where the target potential is zero, so the pair gives
    no force. Touching neighbours across a broken joint or at a shared vertex are the common case."""
    b0, b1, b2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    for e in range(3):
        a = tri_nodes[c, e]
        b = tri_nodes[c, (e + 1) % 3]
        ax, ay = node_x[a, 0], node_x[a, 1]
        ex, ey = node_x[b, 0] - ax, node_x[b, 1] - ay
        # left of a->b is inside c: a vertex q of t is outside or on the line when cross(e, q - a) <= 0
        if (ex * (node_x[b0, 1] - ay) - ey * (node_x[b0, 0] - ax) <= 0.0
                and ex * (node_x[b1, 1] - ay) - ey * (node_x[b1, 0] - ax) <= 0.0
                and ex * (node_x[b2, 1] - ay) - ey * (node_x[b2, 0] - ax) <= 0.0):
            return True
    return False


@njit(parallel=True, cache=True)
def pair_forces(node_x, tri_nodes, pairs, pair_pn, pair_force, pair_summary):
    """Normal slot forces (npairs, 6, 2) N/m: slots 0-2 the nodes of pairs[:,0], 3-5 those of pairs[:,1].

    pair_summary (npairs, 6): [Fx, Fy on the first triangle, |F| sum, point x, point y, contact length].
    """
    for p in prange(pairs.shape[0]):
        for s in range(6):
            pair_force[p, s, 0] = 0.0
            pair_force[p, s, 1] = 0.0
            pair_summary[p, s] = 0.0
        c, t = pairs[p, 0], pairs[p, 1]
        if not _boxes_overlap(node_x, tri_nodes, c, t):
            continue        # a Verlet-list pair not touching now: exactly zero force, at the cost of a box test
        if _separated(node_x, tri_nodes, c, t) or _separated(node_x, tri_nodes, t, c):
            continue        # boxes overlap but an edge line separates them: zero force, 18 cross products
        _one_way(node_x, tri_nodes, c, t, pair_pn[p], pair_force[p], 0, 3, pair_summary[p], 1.0)
        _one_way(node_x, tri_nodes, t, c, pair_pn[p], pair_force[p], 3, 0, pair_summary[p], -1.0)
        if pair_summary[p, 2] > 0.0:
            pair_summary[p, 3] /= pair_summary[p, 2]
            pair_summary[p, 4] /= pair_summary[p, 2]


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


@njit(parallel=True, cache=True)
def pair_friction(node_x, node_v, tri_nodes, pairs, pair_summary, pair_pt, pair_mu, pair_slip, dt, pair_force,
                  pair_dissipated):
    """Coulomb friction per contact pair with a tangential penalty (elastic stick, then slip at mu |Fn|).

    pair_slip (npairs, 2) is the elastic tangential displacement carried from step to step (m);
    the friction force pt * length * slip, capped at mu |Fn|, acts at the pair's contact point on its
    first triangle and, opposite, on its second. pair_dissipated (npairs,) gets the work lost in sliding (J/m).
    """
    for p in prange(pairs.shape[0]):
        pair_dissipated[p] = 0.0
        Fx, Fy, Fm = pair_summary[p, 0], pair_summary[p, 1], pair_summary[p, 2]
        Fn = math.sqrt(Fx * Fx + Fy * Fy)
        if Fn <= 0.0 or pair_mu[p] <= 0.0:
            pair_slip[p, 0] = 0.0
            pair_slip[p, 1] = 0.0
            continue
        nx, ny = Fx / Fn, Fy / Fn          # normal pushing the first triangle away from the second
        qx, qy = pair_summary[p, 3], pair_summary[p, 4]
        c, t = pairs[p, 0], pairs[p, 1]
        a1, a2, a3 = _barycentric(node_x, tri_nodes, c, qx, qy)
        b1, b2, b3 = _barycentric(node_x, tri_nodes, t, qx, qy)
        vx = (a1 * node_v[tri_nodes[c, 0], 0] + a2 * node_v[tri_nodes[c, 1], 0] + a3 * node_v[tri_nodes[c, 2], 0]
              - b1 * node_v[tri_nodes[t, 0], 0] - b2 * node_v[tri_nodes[t, 1], 0] - b3 * node_v[tri_nodes[t, 2], 0])
        vy = (a1 * node_v[tri_nodes[c, 0], 1] + a2 * node_v[tri_nodes[c, 1], 1] + a3 * node_v[tri_nodes[c, 2], 1]
              - b1 * node_v[tri_nodes[t, 0], 1] - b2 * node_v[tri_nodes[t, 1], 1] - b3 * node_v[tri_nodes[t, 2], 1])
        # tangential part of the carried slip and of the sliding increment
        sx = pair_slip[p, 0] + vx * dt
        sy = pair_slip[p, 1] + vy * dt
        sn = sx * nx + sy * ny
        sx -= sn * nx
        sy -= sn * ny
        k = pair_pt[p] * pair_summary[p, 5]
        ftx, fty = -k * sx, -k * sy
        ft = math.sqrt(ftx * ftx + fty * fty)
        cap = pair_mu[p] * Fn
        if ft > cap:
            scale = cap / ft
            # the part of the slip beyond the elastic limit is sliding: its work is dissipated
            slide = (1.0 - scale) * math.sqrt(sx * sx + sy * sy)
            pair_dissipated[p] = cap * slide
            ftx *= scale
            fty *= scale
            sx *= scale
            sy *= scale
        pair_slip[p, 0] = sx
        pair_slip[p, 1] = sy
        pair_force[p, 0, 0] += a1 * ftx
        pair_force[p, 0, 1] += a1 * fty
        pair_force[p, 1, 0] += a2 * ftx
        pair_force[p, 1, 1] += a2 * fty
        pair_force[p, 2, 0] += a3 * ftx
        pair_force[p, 2, 1] += a3 * fty
        pair_force[p, 3, 0] -= b1 * ftx
        pair_force[p, 3, 1] -= b1 * fty
        pair_force[p, 4, 0] -= b2 * ftx
        pair_force[p, 4, 1] -= b2 * fty
        pair_force[p, 5, 0] -= b3 * ftx
        pair_force[p, 5, 1] -= b3 * fty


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
def slot_csr(pairs, tri_nodes, n_nodes):
    """CSR (ptr (nn+1,), slots) of contact force slots p*6+s per node, for a race-free gather."""
    ptr = np.zeros(n_nodes + 1, dtype=np.int64)
    for p in range(pairs.shape[0]):
        for s in range(6):
            n = tri_nodes[pairs[p, s // 3], s % 3]
            ptr[n + 1] += 1
    for n in range(n_nodes):
        ptr[n + 1] += ptr[n]
    fill = ptr[:-1].copy()
    slots = np.empty(ptr[-1], dtype=np.int64)
    for p in range(pairs.shape[0]):
        for s in range(6):
            n = tri_nodes[pairs[p, s // 3], s % 3]
            slots[fill[n]] = p * 6 + s
            fill[n] += 1
    return ptr, slots
