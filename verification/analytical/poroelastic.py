"""Closed forms of linear poroelasticity (Biot), kept apart from every solver. Plane strain, SI units; stresses
tension positive, pore pressure compression positive. Parameters: drained E (Pa) and nu, Biot coefficient alpha,
Biot modulus M (Pa), mobility kappa = k / mu_f (m^2 / (Pa s)).

Terzaghi's consolidation (Terzaghi 1923; Wang 2000, Theory of Linear Poroelasticity, Sect. 6.2; Verruijt 2013,
Theory and Problems of Poroelasticity, Ch. 2): a column of height H on an impermeable rigid base, laterally confined,
a load sigma0 applied at t = 0 on its drained top.
"""
from __future__ import annotations

import math

import numpy as np


def constrained_moduli(E, nu, alpha, M):
    """(m_d, m_u): the drained constrained modulus lambda + 2 mu and the undrained one m_d + alpha^2 M (Pa)."""
    m_d = E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))
    return m_d, m_d + alpha ** 2 * M


def terzaghi_parameters(E, nu, alpha, M, kappa, sigma0, H):
    """The scalars of Terzaghi's solution: initial pore pressure p0 = alpha M sigma0 / m_u (Pa), consolidation
    coefficient c_v = kappa M m_d / m_u (m^2/s), initial and final settlements s0 = sigma0 H / m_u and
    s_inf = sigma0 H / m_d (m)."""
    m_d, m_u = constrained_moduli(E, nu, alpha, M)
    return {"p0": alpha * M * sigma0 / m_u, "c_v": kappa * M * m_d / m_u, "s0": sigma0 * H / m_u,
            "s_inf": sigma0 * H / m_d}


def _terms(c_v, t, H, n_terms):
    """Enough odd wavenumbers k = 2n + 1 that the first left out has decayed by exp(-50) (or n_terms if given)."""
    if n_terms is None:
        T = max(c_v * t / (H * H), 1e-12)
        n_terms = int(min(max(200, math.sqrt(200.0 / (math.pi ** 2 * T)) / 2 + 10), 2_000_000))
    return 2 * np.arange(n_terms) + 1


def terzaghi_pressure(depth, t, p0, c_v, H, n_terms=None):
    """Pore pressure (Pa) at the depth below the drained top (m, array) at time t > 0 (s):
    p = p0 sum_n 4 / ((2n+1) pi) sin((2n+1) pi z / (2H)) exp(-(2n+1)^2 pi^2 c_v t / (4 H^2))."""
    z = np.asarray(depth, dtype=float).reshape(-1, 1)
    k = _terms(c_v, t, H, n_terms)
    terms = 4.0 / (k * math.pi) * np.sin(k * math.pi * z / (2.0 * H)) * np.exp(-(k * math.pi) ** 2 * c_v * t / (4.0 * H * H))
    return p0 * terms.sum(axis=1).reshape(np.shape(depth))


def terzaghi_settlement(t, s0, s_inf, c_v, H, n_terms=None):
    """Settlement of the top (m, downward positive) at time t >= 0 (s):
    s = s_inf - (s_inf - s0) sum_n 8 / ((2n+1)^2 pi^2) exp(-(2n+1)^2 pi^2 c_v t / (4 H^2))."""
    if t <= 0:
        return s0
    k = _terms(c_v, t, H, n_terms)
    u = np.sum(8.0 / (k * math.pi) ** 2 * np.exp(-(k * math.pi) ** 2 * c_v * t / (4.0 * H * H)))
    return s_inf - (s_inf - s0) * u
