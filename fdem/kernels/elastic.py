"""Constant-strain triangles with finite rotations (St Venant-Kirchhoff) and Munjiza's viscous damping.

Objective: the Green-Lagrange strain E = (F^T F - I)/2 is zero under any rigid rotation; at small
strain the second Piola-Kirchhoff stress S = lam tr(E) I + 2 mu E is Hooke's law.
"""
import numpy as np
from numba import njit, prange


@njit(cache=True)
def lame_parameters(E, nu, plane_stress):
    """(lam, mu) Pa for plane strain, or the plane-stress reduced lam* = 2 lam mu / (lam + 2 mu)."""
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    if plane_stress:
        lam = 2.0 * lam * mu / (lam + 2.0 * mu)
    return lam, mu


@njit(inline="always")
def _green_lagrange(t, node_x, tri_nodes, tri_Dinv0):
    """Current edge matrix (a00, a01, a10, a11) m, deformation gradient F = D D0^-1 (F00, F01, F10, F11) and
    Green-Lagrange strain (E00, E11, E01) of triangle t."""
    i0, i1, i2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    a00 = node_x[i1, 0] - node_x[i0, 0]
    a01 = node_x[i2, 0] - node_x[i0, 0]
    a10 = node_x[i1, 1] - node_x[i0, 1]
    a11 = node_x[i2, 1] - node_x[i0, 1]
    b00, b01, b10, b11 = tri_Dinv0[t, 0, 0], tri_Dinv0[t, 0, 1], tri_Dinv0[t, 1, 0], tri_Dinv0[t, 1, 1]
    F00 = a00 * b00 + a01 * b10
    F01 = a00 * b01 + a01 * b11
    F10 = a10 * b00 + a11 * b10
    F11 = a10 * b01 + a11 * b11
    E00 = 0.5 * (F00 * F00 + F10 * F10 - 1.0)
    E11 = 0.5 * (F01 * F01 + F11 * F11 - 1.0)
    E01 = 0.5 * (F00 * F01 + F10 * F11)
    return a00, a01, a10, a11, F00, F01, F10, F11, E00, E11, E01


@njit(inline="always")
def _triangle_corner_forces(t, node_x, node_v, tri_nodes, tri_Dinv0, tri_lam, tri_mu, tri_visc, tri_sigma0,
                            tri_stress, tri_visc_power, tri_visc_rate):
    """Forces (f1x, f1y, f2x, f2y) N/m on corners 1 and 2 of triangle t (corner 0 takes minus their sum); writes
    its Cauchy stress, the viscous power of the step before and this step's rate of deformation."""
    i0, i1, i2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
    a00, a01, a10, a11, F00, F01, F10, F11, E00, E11, E01 = _green_lagrange(t, node_x, tri_nodes, tri_Dinv0)
    J = F00 * F11 - F01 * F10
    lam, mu = tri_lam[t], tri_mu[t]
    tr = E00 + E11
    S00 = lam * tr + 2.0 * mu * E00
    S11 = lam * tr + 2.0 * mu * E11
    S01 = 2.0 * mu * E01
    # Cauchy sigma = F S F^T / J
    FS00 = F00 * S00 + F01 * S01
    FS01 = F00 * S01 + F01 * S11
    FS10 = F10 * S00 + F11 * S01
    FS11 = F10 * S01 + F11 * S11
    s00 = (FS00 * F00 + FS01 * F01) / J
    s11 = (FS10 * F10 + FS11 * F11) / J
    s01 = (FS00 * F10 + FS01 * F11) / J
    # viscous stress from the rate of deformation D = sym(Fdot F^-1) (Munjiza 2004)
    visc = tri_visc[t]
    if visc > 0.0:
        c00 = node_v[i1, 0] - node_v[i0, 0]
        c01 = node_v[i2, 0] - node_v[i0, 0]
        c10 = node_v[i1, 1] - node_v[i0, 1]
        c11 = node_v[i2, 1] - node_v[i0, 1]
        # L = dV D^-1 with D the current edge matrix
        inv = 1.0 / (a00 * a11 - a01 * a10)
        d00, d01, d10, d11 = a11 * inv, -a01 * inv, -a10 * inv, a00 * inv
        L00 = c00 * d00 + c01 * d10
        L01 = c00 * d01 + c01 * d11
        L10 = c10 * d00 + c11 * d10
        L11 = c10 * d01 + c11 * d11
        D01 = 0.5 * (L01 + L10)
        s00 += visc * L00
        s11 += visc * L11
        s01 += visc * D01
        # the step before's viscous stress, visc p, worked on that step's mean rate of deformation (p + this
        # step's) / 2: its work, not visc p : p, which differs by O(1) in a mode that flips sign every step
        p00, p11, p01 = tri_visc_rate[t, 0], tri_visc_rate[t, 1], tri_visc_rate[t, 2]
        tri_visc_power[t] = 0.25 * (a00 * a11 - a01 * a10) * visc * (
            p00 * (p00 + L00) + p11 * (p11 + L11) + 2.0 * p01 * (p01 + D01))
        tri_visc_rate[t, 0] = L00
        tri_visc_rate[t, 1] = L11
        tri_visc_rate[t, 2] = D01
    s00 += tri_sigma0[t, 0]
    s11 += tri_sigma0[t, 1]
    s01 += tri_sigma0[t, 2]
    tri_stress[t, 0] = s00
    tri_stress[t, 1] = s11
    tri_stress[t, 2] = s01
    # f_a = -A sigma grad N_a in the current configuration; grad N from the current edge matrix
    area = 0.5 * (a00 * a11 - a01 * a10)
    inv = 1.0 / (a00 * a11 - a01 * a10)
    g1x, g1y = a11 * inv, -a01 * inv   # row 0 of D^-1: grad N1
    g2x, g2y = -a10 * inv, a00 * inv   # row 1: grad N2
    f1x = -area * (s00 * g1x + s01 * g1y)
    f1y = -area * (s01 * g1x + s11 * g1y)
    f2x = -area * (s00 * g2x + s01 * g2y)
    f2y = -area * (s01 * g2x + s11 * g2y)
    return f1x, f1y, f2x, f2y


@njit(parallel=True, cache=True)
def triangle_forces(node_x, node_v, tri_nodes, tri_Dinv0, tri_area0, tri_lam, tri_mu, tri_visc, tri_sigma0,
                    node_f, tri_stress, tri_visc_power, tri_visc_rate):
    """Set the elastic + viscous nodal forces node_f (nn,2) N/m (set, not added: each triangle owns its three
    nodes in the FDEM mesh, so this also clears node_f for the step, and the scatter is race-free); write Cauchy
    stress (nt,3) [sxx, syy, sxy] Pa. Where tri_visc > 0: the rate of deformation (nt,3) [Dxx, Dyy, Dxy] 1/s of
    the step before, tri_visc_rate, is read and this step's written, and tri_visc_power (nt,) W/m is the power
    the viscous stress of the step before dissipated on that step's mean velocity (0 at the first step)."""
    for t in prange(tri_nodes.shape[0]):
        f1x, f1y, f2x, f2y = _triangle_corner_forces(t, node_x, node_v, tri_nodes, tri_Dinv0, tri_lam, tri_mu,
                                                     tri_visc, tri_sigma0, tri_stress, tri_visc_power,
                                                     tri_visc_rate)
        i0, i1, i2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
        node_f[i1, 0] = f1x
        node_f[i1, 1] = f1y
        node_f[i2, 0] = f2x
        node_f[i2, 1] = f2y
        node_f[i0, 0] = -(f1x + f2x)
        node_f[i0, 1] = -(f1y + f2y)


@njit(parallel=True, cache=True)
def triangle_corner_forces(node_x, node_v, tri_nodes, tri_Dinv0, tri_lam, tri_mu, tri_visc, tri_sigma0,
                           corner_f, tri_stress, tri_visc_power, tri_visc_rate):
    """The same forces written per corner, corner_f (3 nt, 2) N/m at slot 3 t + k, for meshes whose triangles
    share nodes (model.continuous): a CSR gather then sums them per node without races."""
    for t in prange(tri_nodes.shape[0]):
        f1x, f1y, f2x, f2y = _triangle_corner_forces(t, node_x, node_v, tri_nodes, tri_Dinv0, tri_lam, tri_mu,
                                                     tri_visc, tri_sigma0, tri_stress, tri_visc_power,
                                                     tri_visc_rate)
        corner_f[3 * t, 0] = -(f1x + f2x)
        corner_f[3 * t, 1] = -(f1y + f2y)
        corner_f[3 * t + 1, 0] = f1x
        corner_f[3 * t + 1, 1] = f1y
        corner_f[3 * t + 2, 0] = f2x
        corner_f[3 * t + 2, 1] = f2y


@njit(cache=True)
def triangle_prestress_work(node_x, tri_nodes, tri_Dinv0, tri_area0, tri_sigma0):
    """Work done against the in-situ (pre-)stress since the reference state, sum of A0 sigma0 : E (J per m of
    thickness; E the Green-Lagrange strain): the energy the pre-stressed rock stores beside its strain energy, to
    first order in the strain (sigma0 is a constant Cauchy stress, so its exact work depends on the path)."""
    total = 0.0
    for t in range(tri_nodes.shape[0]):
        E00, E11, E01 = _green_lagrange(t, node_x, tri_nodes, tri_Dinv0)[8:]
        total += tri_area0[t] * (tri_sigma0[t, 0] * E00 + tri_sigma0[t, 1] * E11 + 2.0 * tri_sigma0[t, 2] * E01)
    return total


@njit(cache=True)
def triangle_strain_energy(node_x, tri_nodes, tri_Dinv0, tri_area0, tri_lam, tri_mu):
    """Total St Venant-Kirchhoff strain energy (J per m of thickness)."""
    total = 0.0
    for t in range(tri_nodes.shape[0]):
        E00, E11, E01 = _green_lagrange(t, node_x, tri_nodes, tri_Dinv0)[8:]
        tr = E00 + E11
        total += tri_area0[t] * (0.5 * tri_lam[t] * tr * tr + tri_mu[t] * (E00 * E00 + E11 * E11 + 2.0 * E01 * E01))
    return total
