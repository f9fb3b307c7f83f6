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


# Columns of the per-material law table that joint_forces reads (material_law builds it).
SOFTENING_INTEGRAL = softening_integral()     # int_0^1 z(D) dD

# Which of its node's two joint slots each of a joint's nodes (n0, n1, m0, m1) writes: see joint_forces.
SLOT_OF = (0, 1, 1, 0)
LAW_PF, LAW_INV_PF, LAW_FT, LAW_HALF_INV_FT, LAW_C, LAW_HALF_INV_C, LAW_TANPHI, LAW_INV_DOPEN, LAW_INV_DSLIP = range(9)


def material_law(pf, ft, c, tanphi, GI, GII):
    """Per-material law table (nm, 9) for joint_forces from arrays (nm,) of pf Pa, ft Pa, c Pa, tan(phi), GI J/m2
    and GII J/m2: [pf, 1/pf, ft, 1/(2 ft), c, 1/(2 c), tan phi, 1/dopen, 1/dslip] with the residual opening
    dopen = GI / (ft int z) and slip dslip = GII / (c int z) (the energy of the softening branch, docs/physics.md).
    The reciprocals are kept so that the kernel divides twice per joint instead of some fifteen times."""
    pf, ft, c, tanphi, GI, GII = (np.atleast_1d(np.asarray(a, dtype=np.float64)) for a in (pf, ft, c, tanphi, GI, GII))
    zint = SOFTENING_INTEGRAL
    with np.errstate(divide="ignore"):
        return np.column_stack([pf, 1.0 / pf, ft, 0.5 / ft, c, 0.5 / c, tanphi, zint * ft / GI, zint * c / GII])


@njit(fastmath={"contract", "arcp"})
def _peak_slip(o, k_n, c, tanphi, h_inv_pf, sp_t, inv_sp_t):
    """(shear strength fs Pa, peak slip sp m, 1/sp) at opening o: compression (o < 0) raises the strength."""
    if o < 0.0:
        fs = c - k_n * o * tanphi
        return fs, 2.0 * fs * h_inv_pf, 0.5 * k_n / fs
    return c, sp_t, inv_sp_t


@njit(fastmath={"contract", "arcp"})
def _traction(o, sl, D, breakable, k_n, ft, c, tanphi, h_inv_pf, inv_op, sp_t, inv_sp_t):
    """(sigma, tau) Pa at opening o and slip sl (m) with damage D: the linear penalty law of unbreakable joints and
    of compression, else Munjiza's pre-peak curves f (2x - x^2) scaled by the softening multiplier z(D)."""
    if not breakable:
        return k_n * o, k_n * sl
    z = softening_z(D) if D > 0.0 else 1.0
    if o < 0.0:
        sig = k_n * o
    else:
        x = o * inv_op
        sig = ft * (2.0 * x - x * x) * z if x < 1.0 else ft * z
    fs, sp, inv_sp = _peak_slip(o, k_n, c, tanphi, h_inv_pf, sp_t, inv_sp_t)
    y = abs(sl) * inv_sp
    tau = fs * (2.0 * y - y * y) * z if y < 1.0 else fs * z
    return sig, (-tau if sl < 0.0 else tau)


@njit(inline="always")
def _joint_end(dx, dy, tx, ty, inv_L, L, o_off, s_off, D_old, o_old, s_old, breakable, k_n, ft, c, tanphi, h_inv_pf,
               op, inv_op, sp_t, inv_sp_t, inv_dopen, inv_dslip):
    """One end of a joint: (opening m, slip m, damage, sigma Pa, tau Pa, work of the step J/m) from the relative
    position (dx, dy) m of B's node to A's, the chord (tx, ty) of length L, and the end's state at the start."""
    o = (dx * ty - dy * tx) * inv_L + o_off
    sl = (dx * tx + dy * ty) * inv_L + s_off
    D = D_old
    if breakable:
        # damage grows with the distance past both peaks; compression does not damage
        fs, sp, inv_sp = _peak_slip(o, k_n, c, tanphi, h_inv_pf, sp_t, inv_sp_t)
        do = o - op
        ds = abs(sl) - sp
        if do > 0.0 or ds > 0.0:
            ro = do * inv_dopen if do > 0.0 else 0.0
            rs = ds * inv_dslip if ds > 0.0 else 0.0
            d = math.sqrt(ro * ro + rs * rs)
            if d > D:
                D = d if d < 1.0 else 1.0
    sig, tau = _traction(o, sl, D, breakable, k_n, ft, c, tanphi, h_inv_pf, inv_op, sp_t, inv_sp_t)
    sig_old, tau_old = _traction(o_old, s_old, D_old, breakable, k_n, ft, c, tanphi, h_inv_pf, inv_op, sp_t, inv_sp_t)
    dw = 0.25 * L * ((sig + sig_old) * (o - o_old) + (tau + tau_old) * (sl - s_old))
    return o, sl, D, sig, tau, dw


@njit(parallel=True, cache=True, fastmath={"contract", "arcp"})
def joint_forces(node_x, joint_nodes, joint_h, joint_material, material_law, joint_offset, joint_breakable, joint_broken,
                 joint_damage, joint_state, joint_work, joint_soft_work, joint_newly_broken, node_joint_force):
    """Joint forces written to each node's own two joint slots, node_joint_force (nn, 2, 2) N/m: slot 0 for the
    joint on the triangle edge that starts at the node (counter-clockwise), slot 1 for the edge that ends there.
    n0 and m1 start their edge, n1 and m0 end it (SLOT_OF), so no two joints write the same slot: race-free
    without a gather. Updates damage (nj,2), state (nj,2,2) = [opening, slip] m of each end, work (nj,) J/m and
    the work done on the softening branch (nj,) J/m (the energy dissipated in fracture). material_law (nm, 9) is
    the table of material_law() indexed by joint_material (nj,); joint_h (nj,) m the joint's initial length.
    joint_offset (nj,2) m (or an empty array for none) is added to the measured opening and slip: the penalty
    displacement that carries the in-situ traction, so that a pre-stressed model starts in equilibrium and its
    strength applies to the total traction. Broken joints write zeros.

    The work is trapezoidal in the increments of opening and slip; the tractions at the start of the step are
    those of the law at the stored opening and slip with the damage of the start of the step, computed again
    rather than stored (a quarter less memory traffic per joint; the same values). fastmath allows only fused
    multiply-adds and reciprocals: no assumption that values are finite.

    Returns the number of joints that broke in this call; those are flagged in joint_newly_broken.
    """
    nj = joint_nodes.shape[0]
    nbroke = 0
    has_offset = joint_offset.shape[0] > 0    # an empty array: no in-situ stress, and no loads spent on it
    # flat views indexed by unsigned integers: constant strides, and no test for negative indices at every access
    # (numba wraps a signed index around); some 13% of the kernel's time on the bench block
    x = node_x.reshape(-1)
    jn = joint_nodes.reshape(-1)
    law_t = material_law.reshape(-1)
    dmg = joint_damage.reshape(-1)
    st = joint_state.reshape(-1)
    slot = node_joint_force.reshape(-1)
    off = joint_offset.reshape(-1)
    for j in prange(nj):
        joint_newly_broken[j] = False
        u = np.uint64(j)
        n0, n1 = np.uint64(jn[4 * u]), np.uint64(jn[4 * u + 1])
        m0, m1 = np.uint64(jn[4 * u + 2]), np.uint64(jn[4 * u + 3])
        if joint_broken[j]:
            # n0 and m1 start their edge (slot 0), n1 and m0 end it (slot 1): SLOT_OF
            for q in (4 * n0, 4 * m1, 4 * n1 + 2, 4 * m0 + 2):
                slot[q] = 0.0
                slot[q + 1] = 0.0
            continue
        # every load first, every store last: the arrays may alias as far as the compiler knows, so a store in
        # between would force it to load again what it already holds
        x_n0, y_n0, x_n1, y_n1 = x[2 * n0], x[2 * n0 + 1], x[2 * n1], x[2 * n1 + 1]
        x_m0, y_m0, x_m1, y_m1 = x[2 * m0], x[2 * m0 + 1], x[2 * m1], x[2 * m1 + 1]
        # chord of the joint's mid-line: length L times the unit tangent t; L n = (ty, -tx)
        tx = 0.5 * (x_n1 + x_m1 - x_n0 - x_m0)
        ty = 0.5 * (y_n1 + y_m1 - y_n0 - y_m0)
        L = math.sqrt(tx * tx + ty * ty)
        inv_L = 1.0 / L
        lw = np.uint64(9) * np.uint64(joint_material[j])
        h = joint_h[j]
        k_n = law_t[lw + LAW_PF] / h                # penalty stiffness per unit area, Pa/m
        breakable = joint_breakable[j]
        ft = c = h_inv_pf = op = inv_op = sp_t = inv_sp_t = tanphi = inv_dopen = inv_dslip = 0.0
        if breakable:
            ft = law_t[lw + LAW_FT]
            c = law_t[lw + LAW_C]
            h_inv_pf = h * law_t[lw + LAW_INV_PF]
            op = 2.0 * ft * h_inv_pf                # peak opening, m
            inv_op = k_n * law_t[lw + LAW_HALF_INV_FT]
            sp_t = 2.0 * c * h_inv_pf               # peak slip without compression, m
            inv_sp_t = k_n * law_t[lw + LAW_HALF_INV_C]
            tanphi = law_t[lw + LAW_TANPHI]
            inv_dopen = law_t[lw + LAW_INV_DOPEN]
            inv_dslip = law_t[lw + LAW_INV_DSLIP]
        o_off = s_off = 0.0
        if has_offset:
            o_off, s_off = off[2 * u], off[2 * u + 1]
        D0_old, D1_old = dmg[2 * u], dmg[2 * u + 1]
        o0_old, s0_old, o1_old, s1_old = st[4 * u], st[4 * u + 1], st[4 * u + 2], st[4 * u + 3]
        o0, s0, D0, sig0, tau0, dw0 = _joint_end(x_m0 - x_n0, y_m0 - y_n0, tx, ty, inv_L, L, o_off, s_off, D0_old,
                                                 o0_old, s0_old, breakable, k_n, ft, c, tanphi, h_inv_pf, op, inv_op,
                                                 sp_t, inv_sp_t, inv_dopen, inv_dslip)
        o1, s1, D1, sig1, tau1, dw1 = _joint_end(x_m1 - x_n1, y_m1 - y_n1, tx, ty, inv_L, L, o_off, s_off, D1_old,
                                                 o1_old, s1_old, breakable, k_n, ft, c, tanphi, h_inv_pf, op, inv_op,
                                                 sp_t, inv_sp_t, inv_dopen, inv_dslip)
        joint_work[j] += dw0 + dw1
        soft = (dw0 if D0 > 0.0 else 0.0) + (dw1 if D1 > 0.0 else 0.0)
        if soft != 0.0:
            joint_soft_work[j] += soft
        if D0 != D0_old:
            dmg[2 * u] = D0
        if D1 != D1_old:
            dmg[2 * u + 1] = D1
        st[4 * u] = o0
        st[4 * u + 1] = s0
        st[4 * u + 2] = o1
        st[4 * u + 3] = s1
        # traction on B is -(sig n + tau t); on A the opposite; end-point quadrature weight L/2. n0 starts A's
        # edge (slot 0) and m0 ends B's (slot 1); n1 ends A's edge and m1 starts B's
        fx0, fy0 = 0.5 * (sig0 * ty + tau0 * tx), 0.5 * (tau0 * ty - sig0 * tx)
        fx1, fy1 = 0.5 * (sig1 * ty + tau1 * tx), 0.5 * (tau1 * ty - sig1 * tx)
        slot[4 * n0] = fx0
        slot[4 * n0 + 1] = fy0
        slot[4 * m0 + 2] = -fx0
        slot[4 * m0 + 3] = -fy0
        slot[4 * n1 + 2] = fx1
        slot[4 * n1 + 3] = fy1
        slot[4 * m1] = -fx1
        slot[4 * m1 + 1] = -fy1
        if breakable and D0 >= 1.0 and D1 >= 1.0:
            joint_broken[j] = True
            joint_newly_broken[j] = True
            nbroke += 1
            for q in (4 * n0, 4 * m1, 4 * n1 + 2, 4 * m0 + 2):
                slot[q] = 0.0
                slot[q + 1] = 0.0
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
def newly_softening(joint_damage, joint_reported):
    """Indices (k,) of the joints not yet flagged in joint_reported (nj,) whose damage (nj, 2) is positive at either
    end: they passed their peak since the last call, and are flagged now. One read of the damage when none has (the
    common step); NumPy's damage.max(axis=1) over a short axis took more of a fluid-driven run than the joint forces."""
    nj = joint_damage.shape[0]
    n = 0
    for j in range(nj):
        if not joint_reported[j] and (joint_damage[j, 0] > 0.0 or joint_damage[j, 1] > 0.0):
            n += 1
    out = np.empty(n, dtype=np.int64)
    if n:
        k = 0
        for j in range(nj):
            if not joint_reported[j] and (joint_damage[j, 0] > 0.0 or joint_damage[j, 1] > 0.0):
                out[k] = j
                joint_reported[j] = True
                k += 1
    return out


@njit(cache=True)
def joint_mean_opening(x_n0, y_n0, x_n1, y_n1, x_m0, y_m0, x_m1, y_m1):
    """(mean normal opening u_n m, length m) of a joint from its nodes' positions (n0 n1 on triangle A, m0 m1 on B).
    Scalars only: numba passes arrays to a function with reference counting that a hot loop pays for at every call."""
    tx = 0.5 * (x_n1 + x_m1 - x_n0 - x_m0)
    ty = 0.5 * (y_n1 + y_m1 - y_n0 - y_m0)
    L = math.sqrt(tx * tx + ty * ty)
    nx, ny = ty / L, -tx / L
    o0 = (x_m0 - x_n0) * nx + (y_m0 - y_n0) * ny
    o1 = (x_m1 - x_n1) * nx + (y_m1 - y_n1) * ny
    return 0.5 * (o0 + o1), L


@njit(cache=True)
def joint_openings(node_x, joint_nodes):
    """Mean normal opening u_n (nj,) m and length (nj,) m of each joint in the current configuration."""
    nj = joint_nodes.shape[0]
    un = np.zeros(nj)
    ln = np.zeros(nj)
    for j in range(nj):
        n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
        un[j], ln[j] = joint_mean_opening(node_x[n0, 0], node_x[n0, 1], node_x[n1, 0], node_x[n1, 1], node_x[m0, 0],
                                          node_x[m0, 1], node_x[m1, 0], node_x[m1, 1])
    return un, ln
