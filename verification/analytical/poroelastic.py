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


# --- Mandel's problem (Mandel 1953; Abousleiman, Cheng, Cui, Detournay, Roegiers 1996, Geotechnique 46(2) 187-195) --
# A long specimen -a <= x <= a between rigid, frictionless, impermeable plates at y = +-b that press on it with the
# force 2F (N per m of thickness) from t = 0; its sides x = +-a are free and drained. Plane strain. The pore
# pressure first rises above its undrained value at the centre (the Mandel-Cryer effect), then falls to zero.

def mandel_parameters(E, nu, alpha, M, kappa, force, a):
    """Skempton's B, the undrained Poisson ratio nu_u, the shear modulus G, the consolidation coefficient
    c = 2 kappa B^2 G (1 - nu) (1 + nu_u)^2 / (9 (1 - nu_u) (nu_u - nu)) (m^2/s) and the undrained pore pressure
    p0 = F B (1 + nu_u) / (3 a) (Pa); B and nu_u from the 3D bulk moduli K = E / (3 (1 - 2 nu)), K_u = K + alpha^2 M."""
    G = E / (2.0 * (1.0 + nu))
    K = E / (3.0 * (1.0 - 2.0 * nu))
    K_u = K + alpha ** 2 * M
    B = alpha * M / K_u
    nu_u = (3.0 * K_u - 2.0 * G) / (2.0 * (3.0 * K_u + G))
    c = 2.0 * kappa * B ** 2 * G * (1.0 - nu) * (1.0 + nu_u) ** 2 / (9.0 * (1.0 - nu_u) * (nu_u - nu))
    return {"G": G, "B": B, "nu_u": nu_u, "c": c, "p0": force * B * (1.0 + nu_u) / (3.0 * a)}


def mandel_roots(nu, nu_u, n):
    """The first n positive roots of tan(x) = (1 - nu) / (nu_u - nu) x: one in (0, pi/2), then one in each
    ((k - 1) pi, (k - 1/2) pi)."""
    from scipy.optimize import brentq
    k = (1.0 - nu) / (nu_u - nu)
    eps = 1e-12
    roots = []
    for j in range(1, n + 1):
        lo, hi = (j - 1) * math.pi + eps, (j - 0.5) * math.pi - eps
        roots.append(brentq(lambda x: math.sin(x) - k * x * math.cos(x), lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200))
    return np.array(roots)


def _mandel_terms(par, t, a, nu, n_terms):
    c = par["c"]
    if n_terms is None:
        T = max(c * t / (a * a), 1e-12)
        n_terms = int(min(max(100, math.sqrt(50.0 / T) / math.pi + 10), 200_000))
    r = mandel_roots(nu, par["nu_u"], n_terms)
    return r, np.exp(-r ** 2 * c * t / (a * a))


def mandel_pressure(x, t, par, a, nu, n_terms=None):
    """p(x, t) (Pa) at t > 0: 2 F B (1 + nu_u) / (3 a) sum sin(r) / (r - sin r cos r) (cos(r x / a) - cos r)
    exp(-r^2 c t / a^2), over the roots r of mandel_roots; 2 F B (1 + nu_u) / (3 a) = 2 p0."""
    r, decay = _mandel_terms(par, t, a, nu, n_terms)
    xs = np.asarray(x, dtype=float).reshape(-1, 1)
    w = np.sin(r) / (r - np.sin(r) * np.cos(r)) * decay
    return (2.0 * par["p0"] * (w * (np.cos(r * xs / a) - np.cos(r))).sum(axis=1)).reshape(np.shape(x))


def mandel_top_displacement(t, par, a, b, nu, force, n_terms=None):
    """Vertical displacement of the plate at y = b (m, negative: compressed):
    [-F (1 - nu) / (2 G a) + F (1 - nu_u) / (G a) sum sin r cos r / (r - sin r cos r) exp(-r^2 c t / a^2)] b."""
    G, nu_u = par["G"], par["nu_u"]
    if t <= 0:
        return -force * (1.0 - nu_u) / (2.0 * G * a) * b
    r, decay = _mandel_terms(par, t, a, nu, n_terms)
    s = np.sum(np.sin(r) * np.cos(r) / (r - np.sin(r) * np.cos(r)) * decay)
    return (-force * (1.0 - nu) / (2.0 * G * a) + force * (1.0 - nu_u) / (G * a) * s) * b


# --- A borehole pressurised in a permeable matrix (Carslaw & Jaeger 1959, Sect. 13.3; Detournay & Cheng 1988) ------
# In an infinite plane-strain medium, a borehole of radius a whose wall is held at the pore pressure p_w from t = 0
# (and loaded by it, sigma_rr = -p_w): the displacement is irrotational, so eps_v = alpha p / m_d and the pore pressure
# diffuses alone, with the consolidation coefficient c = kappa M m_d / m_u of Terzaghi's problem.

def stehfest_weights(n=14):
    """The n (even) weights V_k of the Gaver-Stehfest inversion f(t) = ln 2 / t sum_k V_k F(k ln 2 / t)."""
    from math import factorial
    h = n // 2
    v = np.zeros(n)
    for k in range(1, n + 1):
        s = 0.0
        for j in range((k + 1) // 2, min(k, h) + 1):
            s += j ** h * factorial(2 * j) / (factorial(h - j) * factorial(j) * factorial(j - 1) * factorial(k - j)
                                              * factorial(2 * j - k))
        v[k - 1] = (-1) ** (k + h) * s
    return v


def radial_diffusion_pressure(r, t, a, c, p_w, n=14):
    """Pore pressure (Pa) at radii r >= a (m, array) at t > 0 (s) around a borehole of radius a held at p_w from t = 0,
    initially 0, in an infinite medium of diffusivity c (m^2/s): the Laplace transform p_w K0(r q) / (s K0(a q)),
    q = sqrt(s / c), inverted by Gaver-Stehfest with n terms (scaled Bessel functions: no overflow far out)."""
    from scipy.special import k0e
    r = np.asarray(r, dtype=float)
    v = stehfest_weights(n)
    ln2t = math.log(2.0) / t
    out = np.zeros_like(r)
    for k in range(1, n + 1):
        s = k * ln2t
        q = math.sqrt(s / c)
        out += v[k - 1] * k0e(r * q) / k0e(a * q) * np.exp(-(r - a) * q) / s
    return p_w * ln2t * out
