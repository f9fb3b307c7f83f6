"""Closed forms for fluid-driven fracture propagation in plane strain (issue #7), apart from every solver.

Notation: E' = E / (1 - nu^2), K_Ic = sqrt(GI E'), K' = 4 sqrt(2 / pi) K_Ic, mu' = 12 mu, Q0 = total injection rate
into both wings (m^2/s), l = half-length. SI units.
"""
import math

import numpy as np


def plane_strain_modulus(E, nu):
    """E' = E / (1 - nu^2), Pa."""
    return E / (1.0 - nu * nu)


def toughness_from_GI(GI, Ep):
    """K_Ic = sqrt(GI E'), Pa m^0.5."""
    return math.sqrt(GI * Ep)


def k_prime(K_Ic):
    """K' = 4 sqrt(2 / pi) K_Ic (Detournay 2004), Pa m^0.5."""
    return 4.0 * math.sqrt(2.0 / math.pi) * K_Ic


def dimensionless_toughness(Kp, Ep, mu, Q0):
    """KGD dimensionless toughness K = K' / (E'^3 mu' Q0)^(1/4); the K-vertex applies for K >= 4 (Detournay 2004)."""
    return Kp / (Ep ** 3 * 12.0 * mu * Q0) ** 0.25


def cohesive_zone_length(Ep, GI, ft):
    """l_cz ~ (pi / 8) E' GI / ft^2 (Rice 1968, Dugdale-Barenblatt estimate), m."""
    return math.pi / 8.0 * Ep * GI / ft ** 2


def cohesive_tip_lag(Ep, GI, ft, z_mean=0.38631):
    """Estimate of how far the tip at D = 1 lies behind the LEFM tip, m: the distance at which the LEFM near-tip
    opening w(r) = (K' / E') r^(1/2) (Rice 1968) reaches the softening opening GI / (z_mean ft) of the joints'
    law (z_mean = the integral of Munjiza's z(D)); with K'^2 = (32 / pi) GI E' it is pi E' GI / (32 z_mean^2 ft^2),
    about 1.7 l_cz. It does not depend on the crack length or the mesh: the relative error of a D = 1 tip is
    about this over the length."""
    return math.pi * Ep * GI / (32.0 * z_mean ** 2 * ft ** 2)


# --- KGD, toughness-dominated (K-vertex; Spence & Sharp 1985, Garagash 2006) -----------------------------
def kgd_k_half_length(t, Ep, Kp, Q0):
    """l(t) = 0.932388 (E' Q0 t / K')^(2/3), m."""
    return 0.932388 * (Ep * Q0 * t / Kp) ** (2.0 / 3.0)


def kgd_k_inlet_opening(t, Ep, Kp, Q0):
    """w(0, t) = 0.682784 (K'^2 Q0 t / E'^2)^(1/3), m."""
    return 0.682784 * (Kp ** 2 * Q0 * t / Ep ** 2) ** (1.0 / 3.0)


def kgd_k_net_pressure(t, Ep, Kp, Q0):
    """p(t) = 0.183074 (K'^4 / (E' Q0 t))^(1/3), uniform net pressure, Pa."""
    return 0.183074 * (Kp ** 4 / (Ep * Q0 * t)) ** (1.0 / 3.0)


# --- KGD, viscosity-dominated (M-vertex; Adachi & Detournay 2002) ------------------------------------------
def kgd_m_half_length(t, Ep, mu, Q0):
    """l(t) = 0.6152 (E' Q0^3 t^4 / mu')^(1/6), m."""
    return 0.6152 * (Ep * Q0 ** 3 * t ** 4 / (12.0 * mu)) ** (1.0 / 6.0)


# --- Griffith crack filled by a volume V (per unit thickness), uniform pressure --------------------------
def griffith_critical_volume(a0, Ep, GI):
    """V_c = (4 pi GI a0^3 / E')^(1/2), m^2: the volume at which the crack of half-length a0 starts to grow."""
    return math.sqrt(4.0 * math.pi * GI * a0 ** 3 / Ep)


def griffith_pressure(V, a0, Ep, GI):
    """p(V) = E' V / (2 pi a0^2) before V_c, (2 E' GI^2 / (pi V))^(1/3) after, Pa."""
    if V <= griffith_critical_volume(a0, Ep, GI):
        return Ep * V / (2.0 * math.pi * a0 ** 2)
    return (2.0 * Ep * GI ** 2 / (math.pi * V)) ** (1.0 / 3.0)


def griffith_half_length(V, a0, Ep, GI):
    """a(V) = a0 before V_c, (E' V^2 / (4 pi GI))^(1/3) after, m."""
    if V <= griffith_critical_volume(a0, Ep, GI):
        return a0
    return (Ep * V ** 2 / (4.0 * math.pi * GI)) ** (1.0 / 3.0)


# M-vertex opening and pressure profiles: the series of Adachi & Detournay (2002), Eqs. for n = 1 (Newtonian),
# in the scaling L_m = (E' Q0^3 t^4 / mu')^(1/6), eps_m = (mu' / (E' t))^(1/3), xi = x / l in [0, 1).
M_VERTEX_GAMMA = 0.61524
M_VERTEX_B = 0.06858
M_VERTEX_A = (1.61750, 0.39650, 1.00297e-2, 1.06179e-2, -2.97947e-3, -0.74268e-3, -1.34675e-3)


def _m_scales(t, Ep, mu, Q0):
    mup = 12.0 * mu
    L = (Ep * Q0 ** 3 * t ** 4 / mup) ** (1.0 / 6.0)
    eps = (mup / (Ep * t)) ** (1.0 / 3.0)
    return L, eps


def kgd_m_opening(xi, t, Ep, mu, Q0):
    """w(x, t) of the M-vertex at xi = x / l (array in [0, 1)), m: eps_m L_m gamma (B W** + sum_j A_j W*_j), with
    W*_j = (1 - xi^2)^(2/3) C^(1/6)_(2j-2)(xi) (Gegenbauer) and W** = 4 s + 2 xi^2 ln((1 - s) / (1 + s)), s = sqrt(1 - xi^2)."""
    from scipy.special import eval_gegenbauer
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    s = np.sqrt(1.0 - xi * xi)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_term = np.where(xi == 0.0, 0.0, 2.0 * xi * xi * np.log(np.abs((1.0 - s) / (1.0 + s))))
    w = M_VERTEX_B * (4.0 * s + log_term)
    for j, A in enumerate(M_VERTEX_A, start=1):
        w = w + A * (1.0 - xi * xi) ** (2.0 / 3.0) * eval_gegenbauer(2 * j - 2, 1.0 / 6.0, xi)
    L, eps = _m_scales(t, Ep, mu, Q0)
    return eps * L * M_VERTEX_GAMMA * w


def kgd_m_inlet_opening(t, Ep, mu, Q0):
    """w(0, t) of the M-vertex, m."""
    return float(kgd_m_opening(0.0, t, Ep, mu, Q0)[0])


def kgd_m_inlet_pressure(t, Ep, mu, Q0):
    """Net pressure at the inlet of the M-vertex, Pa: eps_m E' (2 B + sum_j A_j P*_j(0)), with
    P*_1(0) = (2/3) / (2 pi) B(1/2, 2/3) and, for j > 1, P*_j(0) = -(1/2) (1/3)(2j - 1) / (4 pi (j - 1/3)) B(1/2 - j, 2/3 + j)."""
    from scipy.special import beta
    a = 2.0 / 3.0
    total = 2.0 * M_VERTEX_B + M_VERTEX_A[0] * a / (2.0 * math.pi) * beta(0.5, a)
    for j in range(2, len(M_VERTEX_A) + 1):
        pref = (2 * a - 1) * (2 * j - 1) / (4.0 * math.pi * (j - 1 + a)) * beta(0.5 - j, a + j)
        total += M_VERTEX_A[j - 1] * pref * (-0.5)
    _, eps = _m_scales(t, Ep, mu, Q0)
    return eps * Ep * total
