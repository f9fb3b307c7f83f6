"""Cohesive 4-node joints: pre-peak penalty law, Mohr-Coulomb shear strength, Munjiza/Evans-Marathe
softening with mixed-mode damage, breakage, and the race-free per-node gather of joint forces.

Per end k of joint j: opening o = (x_m - x_n) . n, slip s = (x_m - x_n) . t, with n the outward
normal of triangle A. Peak opening o_p = 2 ft h / pf and slip s_p = 2 fs h / pf, h = joint length
(so the initial normal stiffness is pf / h per unit area). See docs/physics.md.
"""
import math

import numpy as np
from numba import njit, prange

# Munjiza (2004) / Evans & Marathe (1968) softening-curve constants
SOFT_A = 0.63
SOFT_B = 1.8
SOFT_C = 6.0


@njit(cache=True)
def softening_z(D):
    """Munjiza's softening multiplier z(D) for damage D in [0, 1]: z(0) = 1, z(1) = 0."""
    a, b, c = SOFT_A, SOFT_B, SOFT_C
    if D >= 1.0:
        return 0.0
    if D <= 0.0:
        return 1.0
    return (1.0 - (a + b - 1.0) / (a + b) * math.exp(D * (a + c * b) / ((a + b) * (1.0 - a - b)))) * (
        a * (1.0 - D) + b * (1.0 - D) ** c)


def softening_integral(n=200001):
    """Integral of z(D) over [0, 1] (about 0.3863), by the trapezoidal rule on n points."""
    a, b, c = SOFT_A, SOFT_B, SOFT_C
    D = np.linspace(0.0, 1.0, n)
    z = (1.0 - (a + b - 1.0) / (a + b) * np.exp(D * (a + c * b) / ((a + b) * (1.0 - a - b)))) * (
        a * (1.0 - D) + b * (1.0 - D) ** c)
    return float(np.trapz(z, D))


@njit(parallel=True, cache=True)
def joint_forces(node_x, joint_nodes, joint_h, joint_ft, joint_c, joint_tanphi, joint_pf, joint_dopen, joint_dslip,
                 joint_offset, joint_breakable, joint_broken, joint_damage, joint_state, joint_work, joint_soft_work,
                 joint_newly_broken, joint_force):
    """Per-joint slot forces (nj,4,2) N/m; updates damage (nj,2), state (nj,2,4)=[o,s,sig,tau], work (nj,) J/m
    and the work done on the softening branch (nj,) J/m (the energy dissipated in fracture). joint_offset (nj,2) m
    (or an empty array for none) is added to the measured opening and slip: the penalty displacement that carries
    the in-situ traction, so that a pre-stressed model starts in equilibrium and its strength applies to the total
    traction.

    Returns the number of joints that broke in this call; those are flagged in joint_newly_broken.
    """
    nj = joint_nodes.shape[0]
    nbroke = 0
    has_offset = joint_offset.shape[0] > 0    # an empty array: no in-situ stress, and no loads spent on it
    for j in prange(nj):
        joint_newly_broken[j] = False
        for s in range(4):
            joint_force[j, s, 0] = 0.0
            joint_force[j, s, 1] = 0.0
        if joint_broken[j]:
            continue
        n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
        tx = 0.5 * (node_x[n1, 0] + node_x[m1, 0] - node_x[n0, 0] - node_x[m0, 0])
        ty = 0.5 * (node_x[n1, 1] + node_x[m1, 1] - node_x[n0, 1] - node_x[m0, 1])
        L = math.sqrt(tx * tx + ty * ty)
        tx /= L
        ty /= L
        nx, ny = ty, -tx
        h = joint_h[j]
        ft, pf = joint_ft[j], joint_pf[j]
        op = 2.0 * ft * h / pf
        for k in range(2):
            na = n0 if k == 0 else n1
            mb = m0 if k == 0 else m1
            dx = node_x[mb, 0] - node_x[na, 0]
            dy = node_x[mb, 1] - node_x[na, 1]
            o = dx * nx + dy * ny
            sl = dx * tx + dy * ty
            if has_offset:
                o += joint_offset[j, 0]
                sl += joint_offset[j, 1]
            if not joint_breakable[j]:
                sig = pf * o / h
                tau = pf * sl / h
            else:
                # normal stress first: compression does not damage and feeds the shear strength
                if o < 0.0:
                    sig_c = pf * o / h
                else:
                    sig_c = 0.0
                fs = joint_c[j] - sig_c * joint_tanphi[j]
                sp = 2.0 * fs * h / pf
                do = o - op
                if do < 0.0:
                    do = 0.0
                ds = abs(sl) - sp
                if ds < 0.0:
                    ds = 0.0
                d = math.sqrt((do / joint_dopen[j]) ** 2 + (ds / joint_dslip[j]) ** 2)
                D = joint_damage[j, k]
                if d > D:
                    D = d
                if D > 1.0:
                    D = 1.0
                joint_damage[j, k] = D
                z = softening_z(D)
                if o < 0.0:
                    sig = sig_c
                else:
                    x = o / op
                    if x < 1.0:
                        sig = ft * (2.0 * x - x * x) * z
                    else:
                        sig = ft * z
                y = abs(sl) / sp
                if y < 1.0:
                    tau = fs * (2.0 * y - y * y) * z
                else:
                    tau = fs * z
                if sl < 0.0:
                    tau = -tau
            # work done on the joint (trapezoidal in the increments): J/m
            o_old, s_old = joint_state[j, k, 0], joint_state[j, k, 1]
            sig_old, tau_old = joint_state[j, k, 2], joint_state[j, k, 3]
            dw = 0.5 * L * 0.5 * ((sig + sig_old) * (o - o_old) + (tau + tau_old) * (sl - s_old))
            joint_work[j] += dw
            if joint_damage[j, k] > 0.0:
                joint_soft_work[j] += dw
            joint_state[j, k, 0] = o
            joint_state[j, k, 1] = sl
            joint_state[j, k, 2] = sig
            joint_state[j, k, 3] = tau
            # traction on B is -(sig n + tau t); on A the opposite; end-point quadrature weight L/2
            fx = 0.5 * L * (sig * nx + tau * tx)
            fy = 0.5 * L * (sig * ny + tau * ty)
            sa = 0 if k == 0 else 1
            sb = 2 if k == 0 else 3
            joint_force[j, sa, 0] = fx
            joint_force[j, sa, 1] = fy
            joint_force[j, sb, 0] = -fx
            joint_force[j, sb, 1] = -fy
        if joint_breakable[j] and joint_damage[j, 0] >= 1.0 and joint_damage[j, 1] >= 1.0:
            joint_broken[j] = True
            joint_newly_broken[j] = True
            for s in range(4):
                joint_force[j, s, 0] = 0.0
                joint_force[j, s, 1] = 0.0
    for j in range(nj):
        if joint_newly_broken[j]:
            nbroke += 1
    return nbroke


@njit(parallel=True, cache=True)
def gather_slots(node_ptr, node_slot, slot_force, node_f):
    """node_f[n] += sum of slot_force[s] for the slots s listed for node n (CSR); race-free, fixed order."""
    for n in prange(node_ptr.shape[0] - 1):
        fx = 0.0
        fy = 0.0
        for k in range(node_ptr[n], node_ptr[n + 1]):
            s = node_slot[k]
            fx += slot_force[s, 0]
            fy += slot_force[s, 1]
        node_f[n, 0] += fx
        node_f[n, 1] += fy


@njit(cache=True)
def joint_openings(node_x, joint_nodes):
    """Mean normal opening u_n (nj,) m and length (nj,) m of each joint in the current configuration."""
    nj = joint_nodes.shape[0]
    un = np.zeros(nj)
    ln = np.zeros(nj)
    for j in range(nj):
        n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
        tx = 0.5 * (node_x[n1, 0] + node_x[m1, 0] - node_x[n0, 0] - node_x[m0, 0])
        ty = 0.5 * (node_x[n1, 1] + node_x[m1, 1] - node_x[n0, 1] - node_x[m0, 1])
        L = math.sqrt(tx * tx + ty * ty)
        nx, ny = ty / L, -tx / L
        o0 = (node_x[m0, 0] - node_x[n0, 0]) * nx + (node_x[m0, 1] - node_x[n0, 1]) * ny
        o1 = (node_x[m1, 0] - node_x[n1, 0]) * nx + (node_x[m1, 1] - node_x[n1, 1]) * ny
        un[j] = 0.5 * (o0 + o1)
        ln[j] = L
    return un, ln
