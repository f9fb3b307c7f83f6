"""The permeable rock matrix's coupling to the triangles (Biot 1941; Wang 2000, Theory of Linear Poroelasticity, Ch. 4;
Zienkiewicz et al., Computational Geomechanics, Ch. 3): pore pressure p on the mesh vertices (linear in a triangle),
total stress sigma = sigma_CST - alpha (p - p0) I on each triangle, and the fluid content's part alpha eps_v.

Both halves come from the one coupling term alpha (p - p0) dA/dt of each triangle, with the triangle's mean pore
pressure and its current area A (so rigid rotations change nothing): the force on a corner is alpha (p_mean - p0)
dA/dx_i, and the content a vertex gains is alpha dA / 3 of each of its triangles. The two are each other's
transpose, so the coupling neither makes nor loses energy (docs/physics.md, "Permeable matrix").
"""
import numpy as np
from numba import njit


@njit(inline="always")
def _area(node_x, i0, i1, i2):
    return 0.5 * ((node_x[i1, 0] - node_x[i0, 0]) * (node_x[i2, 1] - node_x[i0, 1])
                  - (node_x[i2, 0] - node_x[i0, 0]) * (node_x[i1, 1] - node_x[i0, 1]))


@njit(cache=True)
def vertex_volume_change(node_x, tri_nodes, tri_vertices, tri_area0, tri_alpha, vertex_dA):
    """vertex_dA (nv,) m^2 per m, zeroed here: alpha (A - A0) / 3 of every triangle at each of its vertices, the
    fluid content its volume change makes room for; A the current area from node_x (nn, 2) m, A0 = tri_area0 (nt,)
    m^2, tri_alpha (nt,) the Biot coefficient; tri_nodes and tri_vertices (nt, 3)."""
    for v in range(vertex_dA.shape[0]):
        vertex_dA[v] = 0.0
    for t in range(tri_nodes.shape[0]):
        if tri_alpha[t] == 0.0:
            continue
        third = tri_alpha[t] * (_area(node_x, tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]) - tri_area0[t]) / 3.0
        for k in range(3):
            vertex_dA[tri_vertices[t, k]] += third


@njit(cache=True)
def pore_pressure_forces(node_x, tri_nodes, tri_vertices, tri_alpha, pore_p, pore_p0, node_f):
    """Add to node_f (nn, 2) N/m the forces alpha (p_mean - p0) dA/dx_i of each triangle's pore pressure on its
    corners: p_mean the mean of its vertices' pore_p (nv,) Pa, p0 the initial pore pressure (Pa), tri_alpha (nt,) the
    Biot coefficient. dA/dx of corner 0 is (y1 - y2, x2 - x1) / 2, and cyclically: outward, so a pressure pushes the
    triangle open."""
    for t in range(tri_nodes.shape[0]):
        dp = (pore_p[tri_vertices[t, 0]] + pore_p[tri_vertices[t, 1]] + pore_p[tri_vertices[t, 2]]) / 3.0 - pore_p0
        s = 0.5 * tri_alpha[t] * dp
        if s == 0.0:
            continue
        for k in range(3):
            i = tri_nodes[t, k]
            j = tri_nodes[t, (k + 1) % 3]
            m = tri_nodes[t, (k + 2) % 3]
            node_f[i, 0] += s * (node_x[j, 1] - node_x[m, 1])
            node_f[i, 1] += s * (node_x[m, 0] - node_x[j, 0])


@njit(inline="always")
def _quad(x0, y0, x1, y1, x2, y2, x3, y3):
    """Signed area of the quadrilateral q0 q1 q2 q3 (shoelace, positive counter-clockwise)."""
    return 0.5 * ((x0 * y1 - x1 * y0) + (x1 * y2 - x2 * y1) + (x2 * y3 - x3 * y2) + (x3 * y0 - x0 * y3))


@njit(cache=True)
def joint_gap_volumes(node_x, joint_nodes, joints, gap):
    """gap (nj, 2) m^2 per m, at the rows of joints (k,): the area between a joint's two faces, split at the faces'
    midpoints a = (n0 + n1) / 2, b = (m0 + m1) / 2 into the part at end 0, (n0, m0, b, a), and at end 1,
    (a, b, m1, n1); positive when the joint is open (B's face beyond A's outward normal), negative when overlapped.
    joint_nodes (nj, 4) n0 n1 m0 m1 as in fdem.kernels.joints."""
    for i in range(joints.shape[0]):
        j = joints[i]
        n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
        ax, ay = 0.5 * (node_x[n0, 0] + node_x[n1, 0]), 0.5 * (node_x[n0, 1] + node_x[n1, 1])
        bx, by = 0.5 * (node_x[m0, 0] + node_x[m1, 0]), 0.5 * (node_x[m0, 1] + node_x[m1, 1])
        gap[j, 0] = _quad(node_x[n0, 0], node_x[n0, 1], node_x[m0, 0], node_x[m0, 1], bx, by, ax, ay)
        gap[j, 1] = _quad(ax, ay, bx, by, node_x[m1, 0], node_x[m1, 1], node_x[n1, 0], node_x[n1, 1])


@njit(cache=True)
def joint_gap_change(joints, joint_vertex, gap, gap0, vertex_dA):
    """Add to vertex_dA (nv,) m^2 per m each end's gap change gap - gap0 ((nj, 2) m^2 per m) of the joints (k,), at
    that end's vertex joint_vertex (nj, 2): the fluid content the joints' opening makes room for."""
    for i in range(joints.shape[0]):
        j = joints[i]
        vertex_dA[joint_vertex[j, 0]] += gap[j, 0] - gap0[j, 0]
        vertex_dA[joint_vertex[j, 1]] += gap[j, 1] - gap0[j, 1]


@njit(inline="always")
def _push_end(node_f, p, n_own, n_other, m_own, m_other, gnx, gny, gmx, gmy, gax, gay, gbx, gby):
    """p times the gradient of one end's gap: (gnx, gny) and (gmx, gmy) at the end's own nodes, (gax, gay) and
    (gbx, gby) at the faces' midpoints a and b, which move with half of each of their two nodes."""
    node_f[n_own, 0] += p * (gnx + 0.5 * gax)
    node_f[n_own, 1] += p * (gny + 0.5 * gay)
    node_f[n_other, 0] += p * 0.5 * gax
    node_f[n_other, 1] += p * 0.5 * gay
    node_f[m_own, 0] += p * (gmx + 0.5 * gbx)
    node_f[m_own, 1] += p * (gmy + 0.5 * gby)
    node_f[m_other, 0] += p * 0.5 * gbx
    node_f[m_other, 1] += p * 0.5 * gby


@njit(cache=True)
def joint_pore_forces(node_x, joint_nodes, joints, joint_vertex, pore_q, p_offset, node_f):
    """Add to node_f (nn, 2) N/m the push of the pore pressure inside the joints listed in joints (k,): p_k dV_k/dx
    on each of a joint's four nodes, V_k the gap area at end k (joint_gap_volumes) and p_k = pore_q + p_offset (Pa)
    at that end's vertex (pore_q (nv,), joint_vertex (nj, 2)). It pushes the faces apart, so that the joint's cohesive law
    carries the Terzaghi effective traction sigma + p (docs/physics.md, "Pore pressure in the joints"); it is the
    transpose of the gap's share of the vertices' fluid content, as the triangles' coupling is. Serial: two joints
    share each node."""
    for i in range(joints.shape[0]):
        j = joints[i]
        n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
        p0, p1 = pore_q[joint_vertex[j, 0]] + p_offset, pore_q[joint_vertex[j, 1]] + p_offset
        xn0, yn0, xn1, yn1 = node_x[n0, 0], node_x[n0, 1], node_x[n1, 0], node_x[n1, 1]
        xm0, ym0, xm1, ym1 = node_x[m0, 0], node_x[m0, 1], node_x[m1, 0], node_x[m1, 1]
        ax, ay, bx, by = 0.5 * (xn0 + xn1), 0.5 * (yn0 + yn1), 0.5 * (xm0 + xm1), 0.5 * (ym0 + ym1)
        # d(area)/d(q_i) of a polygon is (y_next - y_prev, x_prev - x_next) / 2; a and b move with half of each
        # of their two nodes. End 0: (n0, m0, b, a)
        gx_n0, gy_n0 = 0.5 * (ym0 - ay), 0.5 * (ax - xm0)
        gx_m0, gy_m0 = 0.5 * (by - yn0), 0.5 * (xn0 - bx)
        gx_b, gy_b = 0.5 * (ay - ym0), 0.5 * (xm0 - ax)
        gx_a, gy_a = 0.5 * (yn0 - by), 0.5 * (bx - xn0)
        _push_end(node_f, p0, n0, n1, m0, m1, gx_n0, gy_n0, gx_m0, gy_m0, gx_a, gy_a, gx_b, gy_b)
        # end 1: (a, b, m1, n1)
        gx_a, gy_a = 0.5 * (by - yn1), 0.5 * (xn1 - bx)
        gx_b, gy_b = 0.5 * (ym1 - ay), 0.5 * (ax - xm1)
        gx_m1, gy_m1 = 0.5 * (yn1 - by), 0.5 * (bx - xn1)
        gx_n1, gy_n1 = 0.5 * (ay - ym1), 0.5 * (xm1 - ax)
        _push_end(node_f, p1, n1, n0, m1, m0, gx_n1, gy_n1, gx_m1, gy_m1, gx_a, gy_a, gx_b, gy_b)



@njit(cache=True)
def _csr_row(indptr, indices, data, x, i):
    """Row i of a CSR matrix times x, summed in storage order from 0.0, as scipy's csr_matvec does."""
    s = 0.0
    for k in range(indptr[i], indptr[i + 1]):
        s += data[k] * x[indices[k]]
    return s


@njit(cache=True)
def backward_euler_rhs(free, held, storage, q_old, dC, Kfh_indptr, Kfh_indices, Kfh_data, pore_q, dt, exchange,
                       vertex_T, vertex_p_net, p0, rhs):
    """rhs (nfree,) m^2 of backward Euler's (S + dt (K + T)) q^(n+1) = rhs on the free vertices free (nfree,): S q^n
    - dC, less dt K_fh q_h (K_fh the CSR block of the flux matrix K, m^2/(Pa s), from the free vertices to the held
    ones, held (nh,), whose q is already of t + dt), plus with the exchange dt T (p_net - p0). storage S (nv,) m^2/Pa;
    q_old, pore_q (nv,) Pa (q = p - p0); dC (nv,) m^2, the content's change over the step; vertex_T (nv,) m^2/(Pa s);
    vertex_p_net (nv,) Pa. Term for term the arithmetic of the NumPy expression it replaced, so the same bits."""
    q_held = pore_q[held]
    for r in range(free.shape[0]):
        v = free[r]
        b = storage[v] * q_old[v] - dC[v]
        if held.shape[0]:
            b -= dt * _csr_row(Kfh_indptr, Kfh_indices, Kfh_data, q_held, r)
        if exchange:
            b += dt * vertex_T[v] * (vertex_p_net[v] - p0)
        rhs[r] = b


@njit(cache=True)
def backward_euler_books(held, storage, pore_q, q_old, dC, K_indptr, K_indices, K_data, dt, exchange,
                         vertex_T, vertex_p_net, vertex_node, p0, exchange_due):
    """After the step's solve: what each network node owes the matrix for the exchange over the step, added to
    exchange_due (nf,) m^2 at vertex_node (nv,), in vertex order; returns (the exchange's volume into the matrix
    m^2, its work J/m, the inflow at the held vertices m^2, their work J/m, the flow's and backward Euler's
    dissipation J/m, the first vertex whose q is not finite or -1). Arrays as backward_euler_rhs, K the whole flux
    matrix (CSR). The sums run in vertex order (NumPy's pairwise sums differ from them at rounding)."""
    ex_in = 0.0
    ex_work = 0.0
    if exchange:
        for v in range(pore_q.shape[0]):
            if vertex_T[v] > 0:
                vol = dt * vertex_T[v] * ((vertex_p_net[v] - p0) - pore_q[v])
                ex_in += vol
                ex_work += pore_q[v] * vol
                exchange_due[vertex_node[v]] += vol
    b_in = 0.0
    b_work = 0.0
    for r in range(held.shape[0]):
        v = held[r]
        inflow = storage[v] * (pore_q[v] - q_old[v]) + dC[v] + dt * _csr_row(K_indptr, K_indices, K_data, pore_q, v)
        b_in += inflow
        b_work += pore_q[v] * inflow
    flow = 0.0
    damp = 0.0
    bad = -1
    for v in range(pore_q.shape[0]):
        q = pore_q[v]
        if bad < 0 and not np.isfinite(q):
            bad = v
        flow += q * _csr_row(K_indptr, K_indices, K_data, pore_q, v)
        dp = q - q_old[v]
        damp += storage[v] * dp * dp
    return ex_in, ex_work, b_in, b_work, dt * flow + 0.5 * damp, bad


@njit(cache=True)
def exchange_state(crack_in_network, crack_v0, crack_v1, crack_T, wall_vertex, wall_T, wall_node, held, active,
                   crack_f0, crack_f1, fluid_p, fluid_s, fluid_V, fluid_Kw, dt, first, T_raw, node_compliance,
                   vertex_T, vertex_p_net, vertex_node, T, T_node, compliance):
    """The exchange's conductance at each vertex now (MatrixFlow._exchange_state): T (nv,) m^2/(Pa s) from the
    network's cracks (crack_T (nc,) at both end vertices crack_v0, crack_v1 where crack_in_network) and the wells'
    walls (wall_T at wall_vertex), nil at the held vertices held (k,) and off the matrix (active (nv,) False); the
    network node each vertex sees (vertex_node (nv,), from crack_f0, crack_f1 (nc,) and wall_node) and its pressure
    vertex_p_net (nv,) Pa from fluid_p (nf,). The conductance in series with the node's own compressibility, T /
    (1 + dt T_node Kw / V) (T_node the node's vertices' sum; a node not saturated, fluid_s <= 0.999, none), goes to
    vertex_T only when the raw T differ from T_raw (nv,) or some node's V / Kw has fallen below half the
    node_compliance (nf,) it was set with (or first): then T_raw and node_compliance take the new values and it
    returns True (the factorisation is redone). T, T_node (nf,) and compliance (nf,) are work arrays. The additions
    run in the order of the NumPy expressions it replaced (np.add.at over the cracks' first ends, their second
    ends, then the walls), so the same bits."""
    nv = T.shape[0]
    for v in range(nv):
        T[v] = 0.0
    nc = crack_in_network.shape[0]
    for c in range(nc):
        if crack_in_network[c]:
            T[crack_v0[c]] += crack_T[c]
    for c in range(nc):
        if crack_in_network[c]:
            T[crack_v1[c]] += crack_T[c]
    for k in range(wall_vertex.shape[0]):
        T[wall_vertex[k]] += wall_T[k]
    for k in range(held.shape[0]):
        T[held[k]] = 0.0
    for v in range(nv):
        if not active[v]:
            T[v] = 0.0
    for c in range(nc):
        if crack_in_network[c]:
            vertex_node[crack_v0[c]] = crack_f0[c]
    for c in range(nc):
        if crack_in_network[c]:
            vertex_node[crack_v1[c]] = crack_f1[c]
    for k in range(wall_vertex.shape[0]):
        vertex_node[wall_vertex[k]] = wall_node[k]
    nf = T_node.shape[0]
    for i in range(nf):
        T_node[i] = 0.0
        compliance[i] = fluid_V[i] / max(fluid_Kw[i], 1e-300) if fluid_s[i] > 0.999 else np.inf
    stale = first
    for v in range(nv):
        vertex_p_net[v] = 0.0
        if T[v] > 0:
            n = vertex_node[v]
            vertex_p_net[v] = fluid_p[n]
            T_node[n] += T[v]
            if compliance[n] < 0.5 * node_compliance[n]:
                stale = True
        if T[v] != T_raw[v]:
            stale = True
    if stale:
        for v in range(nv):
            T_raw[v] = T[v]
        for i in range(nf):
            node_compliance[i] = compliance[i]
        for v in range(nv):
            if T[v] > 0:
                n = vertex_node[v]
                stiff = dt * T_node[n] / compliance[n] if np.isfinite(compliance[n]) else 0.0
                T[v] = T[v] / (1.0 + stiff)
            vertex_T[v] = T[v]
    return stale
