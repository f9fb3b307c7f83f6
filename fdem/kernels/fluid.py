"""Fracture flow (Yan et al. 2016, Sect. 3): cubic law with gravity, upstream saturation weight, the
pressure/saturation update written in conservative (mass) form, and the explicit stable step.

Fluid node n stores the excess e_n of its fluid volume over its pore volume V_n (m^2 per m of
thickness), so the stored fluid is m_n = V_n + e_n. An update adds Q_n dt - (V_n - V_n,prev) exactly
and recovers (p, s): e >= 0 gives s = 1, p = Kw e / V (Eq. 7, including the -Kw dV/V term, to first
order); e < 0 gives p = 0, s = 1 + e / V (Eq. 9). Mass is conserved to rounding, which the
mass-balance monitor checks; keeping e rather than m avoids cancellation in p.
"""
import math

import numpy as np
from numba import njit

from . import sparse_ldl
from .integrate import add_face_pressure
from .joints import joint_mean_opening


@njit(cache=True)
def saturation_weight(s):
    """fs = s^2 (3 - 2 s), Eq. 5; s clipped to [0, 1]."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return 1.0
    return s * s * (3.0 - 2.0 * s)


@njit(cache=True)
def cubic_law_conductance(a, length, viscosity):
    """The cubic law's conductance a^3 / (12 mu L) (m^2/(Pa s)) of a crack of aperture a (m), length L (m), fluid
    viscosity mu (Pa s): flow between parallel plates (Yan et al. 2016, Eqs. 2-3; Witherspoon et al. 1980). The one
    place the law is written; scalars or arrays alike."""
    return a * a * a / (12.0 * viscosity * length)


@njit(cache=True)
def cubic_law_flow(a, length, viscosity, p_i, p_j, y_i, y_j, rho_g, s_i, s_j):
    """Flow (m^2/s) from end i to end j of a crack of aperture a and length m: fs(upstream) a^3 / (12 mu L)
    (p_i - p_j + rho g (y_i - y_j)), Eqs. 2-5. Scalars only: numba passes an array to a function with reference
    counting that a hot loop pays for at every call."""
    k = cubic_law_conductance(a, length, viscosity)
    q = k * (p_i - p_j + rho_g * (y_i - y_j))
    if q > 0.0:
        return q * saturation_weight(s_i)
    return q * saturation_weight(s_j)


# serial, as the sub-steps are: they run over the network only, which is small beside the mesh (a parallel loop's
# launch and its compile cost more than it saves there)
@njit(cache=True)
def crack_flows(net_cracks, crack_f0, crack_f1, crack_aperture, crack_length, fluid_p, fluid_s, fluid_y, rho_g,
                viscosity, crack_q):
    """Flow from end 0 to end 1 of each in-network crack net_cracks (k,) into crack_q (nc,) m^2/s (cubic_law_flow); the
    others keep theirs, zero (a crack never leaves the network, and none flows before it joins)."""
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        i, j = crack_f0[c], crack_f1[c]
        crack_q[c] = cubic_law_flow(crack_aperture[c], crack_length[c], viscosity, fluid_p[i], fluid_p[j], fluid_y[i],
                                    fluid_y[j], rho_g, fluid_s[i], fluid_s[j])


@njit(cache=True)
def node_volumes_and_inflow(net_nodes, fluid_ptr, fluid_crack, fluid_sign, crack_q, crack_in_network, crack_aperture,
                            crack_length, viscosity, fluid_V, fluid_Q, fluid_ksum):
    """Per in-network fluid node net_nodes (m,): volume V (Eq. 8, m^2), net inflow Q (Eq. 6, m^2/s) and the sum of
    a^3/(12 mu L) (for Eq. 10); the other nodes keep theirs, zero (all their cracks are off the network)."""
    for i in range(net_nodes.shape[0]):
        n = net_nodes[i]
        V = 0.0
        Q = 0.0
        ks = 0.0
        for k in range(fluid_ptr[n], fluid_ptr[n + 1]):
            c = fluid_crack[k]
            if crack_in_network[c]:
                a = crack_aperture[c]
                V += 0.5 * a * crack_length[c]
                Q += fluid_sign[k] * crack_q[c]
                ks += cubic_law_conductance(a, crack_length[c], viscosity)
        fluid_V[n] = V
        fluid_Q[n] = Q
        fluid_ksum[n] = ks


@njit(cache=True)
def stable_step(fluid_V, fluid_ksum, fluid_in_network, fluid_Kw):
    """Eq. 10: min over network nodes of V / (Kw sum k_i) (s), Kw per node (nf,); inf when no node has a flow path."""
    dt = np.inf
    for n in range(fluid_V.shape[0]):
        if fluid_in_network[n] and fluid_ksum[n] > 0.0 and fluid_V[n] > 0.0:
            d = fluid_V[n] / (fluid_Kw[n] * fluid_ksum[n])
            if d < dt:
                dt = d
    return dt


@njit(cache=True)
def coupling_limit(net_cracks, net_nodes, crack_f0, crack_f1, crack_length, node_min_mass, fluid_V, Kw, dt, face_length,
                   fluid_Kw):
    """The coupling limiter (FluidFlow.limit_coupling_stiffness): each network node's bulk modulus fluid_Kw (nf,) Pa
    = min(Kw, m V / (dt^2 l^2)), l its cracks' half lengths summed (into face_length (nf,), scratch, zeroed here on
    the network), m the least mass (kg/m) of the solid nodes at its vertex; a node with no crack of the network has
    no face and no limit. Returns (the nodes limited, the least cap / Kw)."""
    for k in range(net_nodes.shape[0]):
        face_length[net_nodes[k]] = 0.0
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        face_length[crack_f0[c]] += 0.5 * crack_length[c]
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        face_length[crack_f1[c]] += 0.5 * crack_length[c]
    limited = 0
    least = np.inf
    for k in range(net_nodes.shape[0]):
        n = net_nodes[k]
        ell = face_length[n]
        cap = node_min_mass[n] * fluid_V[n] / (dt * dt * (ell * ell)) if ell > 0.0 else np.inf
        fluid_Kw[n] = min(Kw, cap)
        if cap < Kw:
            limited += 1
        least = min(least, cap)
    return limited, least / Kw


@njit(cache=True)
def network_trouble(net_nodes, fluid_p, fluid_V, fluid_e):
    """The first network node (in net_nodes' order) whose pressure is not finite or whose stored fluid V + e (m^2) is
    below -1e-12 of the network's largest pore volume, else -1; and the largest |p| (Pa) on the network."""
    vmax = 0.0
    for k in range(net_nodes.shape[0]):
        vmax = max(vmax, fluid_V[net_nodes[k]])
    tol = -1e-12 * max(vmax, 1e-30)
    pmax = 0.0
    for k in range(net_nodes.shape[0]):
        n = net_nodes[k]
        p = fluid_p[n]
        if not np.isfinite(p) or fluid_V[n] + fluid_e[n] < tol:
            return n, pmax
        pmax = max(pmax, abs(p))
    return -1, pmax


@njit(cache=True)
def node_update(e_old, inflow, dt, V, V_prev, bc_kind, bc_p, Kw):
    """A node's excess volume advanced by inflow dt - dV (inflow m^2/s: the cracks' and the injection), its boundary
    held, and its pressure and saturation recovered (Eqs. 7, 9): (e m^2, the volume the boundary added (positive) or
    removed (negative) m^2, p Pa, s). bc_kind: 0 free, 1 prescribed pressure bc_p, 2 seepage face (drains: p <= 0).
    Scalars only (see cubic_law_flow)."""
    e = e_old + inflow * dt - (V - V_prev)
    supply = 0.0
    if bc_kind == 1:
        target = V * bc_p / Kw
        supply = target - e
        e = target
    elif bc_kind == 2 and e > 0.0:
        supply = -e
        e = 0.0
    if V + e < 0.0:
        # more left than was there: a time step above the stable one (the guard reports it)
        return e, supply, 0.0, 0.0
    if V <= 0.0:
        return e, supply, 0.0, (1.0 if e > 0.0 else 0.0)
    if e >= 0.0:
        return e, supply, Kw * e / V, 1.0
    return e, supply, 0.0, 1.0 + e / V


@njit(cache=True)
def network_csr(net_nodes, net_cracks, crack_f0, crack_f1, fluid_ptr, fluid_crack, fluid_sign, crack_in_network,
                fluid_local, crack_local):
    """The network as a compact graph for the sub-steps: each in-network crack's ends as positions in net_nodes
    (net_f0, net_f1 (k,)), and each network node's in-network cracks as positions in net_cracks with their signs, in
    the order of the full CSR (net_ptr (m+1,), net_crack, net_sign), so that a node sums its inflow in the same order
    as node_volumes_and_inflow. fluid_local (nf,) and crack_local (nc,) are scratch."""
    m, k = net_nodes.shape[0], net_cracks.shape[0]
    for i in range(m):
        fluid_local[net_nodes[i]] = i
    for i in range(k):
        crack_local[net_cracks[i]] = i
    net_f0 = np.empty(k, np.int64)
    net_f1 = np.empty(k, np.int64)
    for i in range(k):
        net_f0[i] = fluid_local[crack_f0[net_cracks[i]]]
        net_f1[i] = fluid_local[crack_f1[net_cracks[i]]]
    net_ptr = np.zeros(m + 1, np.int64)
    for i in range(m):
        n = net_nodes[i]
        count = 0
        for q in range(fluid_ptr[n], fluid_ptr[n + 1]):
            if crack_in_network[fluid_crack[q]]:
                count += 1
        net_ptr[i + 1] = net_ptr[i] + count
    net_crack = np.empty(net_ptr[m], np.int64)
    net_sign = np.empty(net_ptr[m])
    for i in range(m):
        n = net_nodes[i]
        w = net_ptr[i]
        for q in range(fluid_ptr[n], fluid_ptr[n + 1]):
            c = fluid_crack[q]
            if crack_in_network[c]:
                net_crack[w] = crack_local[c]
                net_sign[w] = fluid_sign[q]
                w += 1
    return net_f0, net_f1, net_ptr, net_crack, net_sign


@njit(cache=True)
def update_nodes(net_nodes, dt, fluid_V, fluid_Vprev, fluid_Q, fluid_inject, fluid_bc_kind, fluid_bc_p, fluid_Kw,
                 fluid_e, fluid_p, fluid_s):
    """One node update (node_update) of every network node net_nodes (m,) with the inflow fluid_Q; returns the
    boundary volumes (added, removed) (m^2)."""
    added = 0.0
    removed = 0.0
    for k in range(net_nodes.shape[0]):
        n = net_nodes[k]
        V = fluid_V[n]
        e, sup, p, s = node_update(fluid_e[n], fluid_Q[n] + fluid_inject[n], dt, V, fluid_Vprev[n], fluid_bc_kind[n],
                                   fluid_bc_p[n], fluid_Kw[n])
        fluid_Vprev[n] = V
        fluid_e[n] = e
        fluid_p[n] = p
        fluid_s[n] = s
        if sup > 0.0:
            added += sup
        else:
            removed -= sup
    return added, removed


@njit(cache=True)
def advance_network(nsub, dt, net_cracks, net_nodes, net_f0, net_f1, net_ptr, net_crack, net_sign, crack_aperture,
                    crack_length, fluid_y, rho_g, viscosity, fluid_V, fluid_Vprev, fluid_inject, fluid_bc_kind,
                    fluid_bc_p, fluid_Kw, fluid_e, fluid_p, fluid_s, crack_q, fluid_Q):
    """nsub explicit sub-steps of dt (s) on the network alone (net_cracks (k,), net_nodes (m,) and the compact graph
    of network_csr), so the cost is that of the network, not of every candidate crack. The network's values are
    gathered into compact arrays first and scattered back at the end: the network's cracks and nodes lie scattered
    over arrays as long as the mesh, and each sub-step would otherwise miss the cache at every one of them. The same
    arithmetic in the same order as sub-steps on the full arrays.

    crack_q and fluid_Q must hold the flows of the current state on entry (refresh). Returns the boundary
    volumes (added, removed) over the sub-steps (m^2). Serial: the sub-steps are sequential and small.
    """
    if nsub == 1:
        return update_nodes(net_nodes, dt, fluid_V, fluid_Vprev, fluid_Q, fluid_inject, fluid_bc_kind, fluid_bc_p,
                            fluid_Kw, fluid_e, fluid_p, fluid_s)
    m, k = net_nodes.shape[0], net_cracks.shape[0]
    a, L, q = np.empty(k), np.empty(k), np.empty(k)
    for i in range(k):
        c = net_cracks[i]
        a[i], L[i] = crack_aperture[c], crack_length[c]
    y, V, Vp, Q, inj, kind, bcp, Kw = (np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m),
                                       np.empty(m, np.int64), np.empty(m), np.empty(m))
    e, p, s = np.empty(m), np.empty(m), np.empty(m)
    for i in range(m):
        n = net_nodes[i]
        y[i], V[i], Vp[i], Q[i], inj[i] = fluid_y[n], fluid_V[n], fluid_Vprev[n], fluid_Q[n], fluid_inject[n]
        kind[i], bcp[i], Kw[i] = fluid_bc_kind[n], fluid_bc_p[n], fluid_Kw[n]
        e[i], p[i], s[i] = fluid_e[n], fluid_p[n], fluid_s[n]
    added = 0.0
    removed = 0.0
    for it in range(nsub):
        if it > 0:
            for i in range(k):
                u, w = net_f0[i], net_f1[i]
                q[i] = cubic_law_flow(a[i], L[i], viscosity, p[u], p[w], y[u], y[w], rho_g, s[u], s[w])
            for i in range(m):
                inflow = 0.0
                for r in range(net_ptr[i], net_ptr[i + 1]):
                    inflow += net_sign[r] * q[net_crack[r]]
                Q[i] = inflow
        for i in range(m):
            e[i], sup, p[i], s[i] = node_update(e[i], Q[i] + inj[i], dt, V[i], Vp[i], kind[i], bcp[i], Kw[i])
            Vp[i] = V[i]
            if sup > 0.0:
                added += sup
            else:
                removed -= sup
    for i in range(m):
        n = net_nodes[i]
        fluid_Vprev[n], fluid_Q[n], fluid_e[n], fluid_p[n], fluid_s[n] = Vp[i], Q[i], e[i], p[i], s[i]
    for i in range(k):
        crack_q[net_cracks[i]] = q[i]
    return added, removed


@njit(cache=True)
def crack_pressure_forces(node_x, joint_nodes, net_cracks, crack_joint, crack_fluid_n0, crack_fluid_n1, fluid_p,
                          node_f):
    """Fluid pressure on both faces of each in-network crack net_cracks (k,) as consistent nodal forces (Eq. 11);
    serial.

    crack_fluid_n0 / crack_fluid_n1 (nc,) are the fluid nodes at the vertices of the crack's joint nodes n0 and n1
    (not the crack's own end order, which follows the edge's sorted vertices), so that a pressure varying along
    the crack is laid on the face the right way round."""
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        j = crack_joint[c]
        if j < 0:
            continue
        pa, pb = fluid_p[crack_fluid_n0[c]], fluid_p[crack_fluid_n1[c]]
        if pa == 0.0 and pb == 0.0:
            continue
        n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
        for side in range(2):
            if side == 0:
                a, b, p0, p1 = n0, n1, pa, pb       # face of triangle A, CCW
            else:
                a, b, p0, p1 = m1, m0, pb, pa       # face of triangle B, CCW
            add_face_pressure(node_x, a, b, p0, p1, node_f)


@njit(inline="always")
def mechanical_aperture(u_n, a0, ares, amax):
    """Hydraulic aperture a = a0 + u_n bounded to [ares, amax] (m), Fig. 5."""
    a = a0 + u_n
    if a < ares:
        return ares
    if a > amax:
        return amax
    return a


@njit(cache=True)
def mechanical_apertures(node_x, joint_nodes, cracks, crack_joint, a0, ares, amax, crack_aperture):
    """crack_aperture of the cracks listed in cracks (k,): mechanical_aperture of the joint's opening for cracks on
    joints, of zero opening (a0, bounded) for the others."""
    for k in range(cracks.shape[0]):
        c = cracks[k]
        j = crack_joint[c]
        u_n = 0.0
        if j >= 0:
            n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
            u_n = joint_mean_opening(node_x[n0, 0], node_x[n0, 1], node_x[n1, 0], node_x[n1, 1], node_x[m0, 0],
                                     node_x[m0, 1], node_x[m1, 0], node_x[m1, 1])[0]
        crack_aperture[c] = mechanical_aperture(u_n, a0, ares, amax)


# --- implicit (backward Euler) network step ------------------------------------------------------------
# One step solves, on the nodes that end the step saturated (set S), the linear system
#   (V_i / Kw) p_i + dt sum_c w_c (p_i - p_j) = e_i - (V_i - V_i,prev) + dt (inj_i + gravity flows_i)
# with p = 0 on unsaturated nodes and the boundary's p on held nodes; the flows then update every node's
# excess e exactly as the explicit scheme does, so mass is conserved to rounding whatever the solve's
# residual. S is found by an active-set loop (Eq. 7 where e >= 0, Eq. 9 where e < 0).

@njit(cache=True)
def implicit_weights(net_cracks, crack_f0, crack_f1, crack_aperture, crack_length, fluid_p, fluid_s, node_sat, fluid_y,
                     rho_g, viscosity, crack_w):
    """Crack conductance a^3 / (12 mu L) times fs of its upstream node (m^2/(Pa s)), upstream by the current
    potentials; a node in the saturated set (node_sat) counts as s = 1."""
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        i, j = crack_f0[c], crack_f1[c]
        a = crack_aperture[c]
        g = cubic_law_conductance(a, crack_length[c], viscosity)
        up = i if fluid_p[i] + rho_g * fluid_y[i] >= fluid_p[j] + rho_g * fluid_y[j] else j
        s = 1.0 if node_sat[up] else fluid_s[up]
        crack_w[c] = g * saturation_weight(s)


@njit(cache=True)
def implicit_assemble(dt, net_cracks, net_nodes, local, crack_f0, crack_f1, crack_w, fluid_y, rho_g, node_sat,
                      fluid_p, fluid_V, fluid_Vprev, fluid_e, fluid_inject, fluid_Kw, diag_pos, crack_pos, val, rhs):
    """Values val (nnz,) of the system above on the network's fixed pattern (one row per network node, in net_nodes'
    order; local: fluid node -> row, -1 off the network) and its right side rhs (n,). A row whose node is not in the
    saturated set node_sat (n,) reads 1 x = its known pressure, and its couplings go to the right side of the
    unknown rows, so the matrix stays symmetric; crack_pos (k, 2) are the positions of (row of end 0, row of end 1)
    and the transposed entry of each network crack, -1 where an end is off the network."""
    val[:] = 0.0
    for k in range(net_nodes.shape[0]):
        n = net_nodes[k]
        if node_sat[k]:
            val[diag_pos[k]] = fluid_V[n] / fluid_Kw[n]
            rhs[k] = fluid_e[n] - (fluid_V[n] - fluid_Vprev[n]) + dt * fluid_inject[n]
        else:
            val[diag_pos[k]] = 1.0
            rhs[k] = fluid_p[n]
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        i, j = crack_f0[c], crack_f1[c]
        w = dt * crack_w[c]
        if w == 0.0:
            continue
        grav = w * rho_g * (fluid_y[i] - fluid_y[j])   # gravity flow i -> j times dt
        li, lj = local[i], local[j]
        ui = li >= 0 and node_sat[li]
        uj = lj >= 0 and node_sat[lj]
        if ui:
            val[diag_pos[li]] += w
            rhs[li] -= grav
            if uj:
                val[crack_pos[k, 0]] -= w
            else:
                rhs[li] += w * fluid_p[j]
        if uj:
            val[diag_pos[lj]] += w
            rhs[lj] += grav
            if ui:
                val[crack_pos[k, 1]] -= w
            else:
                rhs[lj] += w * fluid_p[i]


@njit(cache=True)
def implicit_active_set(dt, max_passes, net_cracks, net_nodes, local, crack_f0, crack_f1, crack_aperture, crack_length,
                        viscosity, fluid_y, rho_g, fluid_V, fluid_Vprev, fluid_e, fluid_inject, fluid_Kw, fluid_bc_kind,
                        fluid_bc_p, fluid_s, fluid_p, crack_w, crack_q, fluid_Q, node_sat, fluid_sat,
                        system, factor):
    """The active-set loop of one backward-Euler step: pressures fluid_p, weights crack_w, flows crack_q and node
    inflows fluid_Q at the end of the step, the excesses not yet updated. system = (ptr, idx, val, diag_pos,
    crack_pos, rhs, x) on the network's pattern, factor = (perm, iperm, parent, L_ptr, L_idx, L_val, D, y, pattern,
    flag, count) of its symbolic LDL^T (fdem.sparse.Factor.arrays); node_sat (n,) workspace (n network nodes), fluid_sat
    (fluid nodes,) workspace, False off the network. Returns the passes taken, 0 if the set did not settle in
    max_passes, or -(row + 1) of a pivot that is not positive."""
    ptr, idx, val, diag_pos, crack_pos, rhs, x = system
    perm, iperm, parent, L_ptr, L_idx, L_val, D, y, pattern, flag, count = factor
    n = net_nodes.shape[0]
    for k in range(n):
        m = net_nodes[k]
        kind = fluid_bc_kind[m]
        if kind == 1:
            fluid_p[m] = fluid_bc_p[m]
        elif kind == 2:
            fluid_p[m] = 0.0
        node_sat[k] = kind == 0 and fluid_e[m] >= 0.0 and fluid_V[m] > 0.0
    for it in range(1, max_passes + 1):
        for k in range(n):
            m = net_nodes[k]
            fluid_sat[m] = node_sat[k] or fluid_bc_kind[m] == 1   # the weights' upstream test: held counts as s = 1
            if fluid_bc_kind[m] == 0 and not node_sat[k]:
                fluid_p[m] = 0.0
        implicit_weights(net_cracks, crack_f0, crack_f1, crack_aperture, crack_length, fluid_p, fluid_s, fluid_sat,
                         fluid_y, rho_g, viscosity, crack_w)
        implicit_assemble(dt, net_cracks, net_nodes, local, crack_f0, crack_f1, crack_w, fluid_y, rho_g, node_sat,
                          fluid_p, fluid_V, fluid_Vprev, fluid_e, fluid_inject, fluid_Kw, diag_pos, crack_pos, val, rhs)
        bad = sparse_ldl.numeric(n, ptr, idx, val, perm, iperm, parent, L_ptr, L_idx, L_val, D, y, pattern, flag, count)
        if bad < n:
            return -(perm[bad] + 1)
        sparse_ldl.solve(n, perm, L_ptr, L_idx, L_val, D, rhs, x, y)
        for k in range(n):
            if node_sat[k]:
                fluid_p[net_nodes[k]] = x[k]
        implicit_flows(net_cracks, net_nodes, crack_f0, crack_f1, crack_w, fluid_y, rho_g, fluid_p, crack_q, fluid_Q)
        changed = False
        for k in range(n):
            m = net_nodes[k]
            if fluid_bc_kind[m] != 0:
                continue
            if node_sat[k]:
                if fluid_p[m] < 0.0:
                    node_sat[k] = False
                    changed = True
            else:
                e_new = fluid_e[m] + (fluid_Q[m] + fluid_inject[m]) * dt - (fluid_V[m] - fluid_Vprev[m])
                if e_new > 0.0 and fluid_V[m] > 0.0:
                    node_sat[k] = True
                    changed = True
        if not changed:
            return it
    return 0


@njit(cache=True)
def implicit_flows(net_cracks, net_nodes, crack_f0, crack_f1, crack_w, fluid_y, rho_g, fluid_p, crack_q, fluid_Q):
    """Flows crack_q (m^2/s, end 0 -> end 1) and net node inflows fluid_Q from the pressures fluid_p and weights crack_w."""
    for k in range(net_nodes.shape[0]):
        fluid_Q[net_nodes[k]] = 0.0
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        i, j = crack_f0[c], crack_f1[c]
        q = crack_w[c] * (fluid_p[i] - fluid_p[j] + rho_g * (fluid_y[i] - fluid_y[j]))
        crack_q[c] = q
        fluid_Q[i] -= q
        fluid_Q[j] += q
