"""Closed-form solutions, kept apart from every solver (PyFrac's rule). SI units throughout."""
import math

import numpy as np


def carslaw_jaeger(xi, T, n_terms=400):
    """P/P0 in a sealed crack with P0 applied at xi = 1 (xi = distance from the sealed end / l), Eq. 13."""
    xi = np.asarray(xi, dtype=float)
    n = np.arange(n_terms)
    k = 2 * n + 1
    terms = ((-1.0) ** n / k)[None, :] * np.exp(-(k[None, :] ** 2) * math.pi ** 2 * T / 4.0) * np.cos(k[None, :] * math.pi * xi.reshape(-1, 1) / 2.0)
    return (1.0 - 4.0 / math.pi * terms.sum(axis=1)).reshape(xi.shape)


def crack_diffusion_time(T, length, aperture, bulk_modulus, viscosity):
    """Physical time (s) of the dimensionless time T = Kw (a^2 / 12 mu) t / l^2 (Eq. 14)."""
    return T * length ** 2 * 12.0 * viscosity / (bulk_modulus * aperture ** 2)


def dupuit_height(x, h1, h2, B):
    """Dupuit's free surface h(x) = sqrt(h1^2 - (h1^2 - h2^2) x / B) (Eq. 12), m."""
    return np.sqrt(h1 ** 2 - (h1 ** 2 - h2 ** 2) * np.asarray(x) / B)


def dupuit_charny_discharge(K, h1, h2, B):
    """Exact discharge per unit width q = K (h1^2 - h2^2) / (2 B), K the hydraulic conductivity (m/s), m^2/s."""
    return K * (h1 ** 2 - h2 ** 2) / (2.0 * B)


def conductivity_equilateral_network(a, L, viscosity, rho_g):
    """Hydraulic conductivity (m/s) of a regular equilateral joint network of edge L and aperture a:
    permeability k = sqrt(3) a^3 / (12 L) (m^2 per unit ... as in DESIGN 7), K = k rho g / mu."""
    return math.sqrt(3.0) * a ** 3 / (12.0 * L) * rho_g / viscosity


def conductivity_crisscross_network(a, h, viscosity, rho_g):
    """Hydraulic conductivity (m/s) of a square grid of spacing h with one diagonal per cell, the
    diagonal alternating cell by cell: K = (1 + 1/sqrt(2)) a^3 / (12 mu h) rho g (exact lattice average)."""
    return (1.0 + 1.0 / math.sqrt(2.0)) * a ** 3 / (12.0 * viscosity * h) * rho_g


def sneddon_opening(x, c, p, E, nu, plane="strain"):
    """Total opening w(x) = 4 p / E' sqrt(c^2 - x^2) of a line crack of half-length c under pressure p, m."""
    Ep = E / (1.0 - nu ** 2) if plane == "strain" else E
    x = np.asarray(x, dtype=float)
    return 4.0 * p / Ep * np.sqrt(np.maximum(c ** 2 - x ** 2, 0.0))


def p_wave_speed(E, nu, rho, plane="strain"):
    """P-wave speed (m/s) of a 2D continuum: sqrt((lam + 2 mu) / rho), lam reduced in plane stress."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    if plane == "stress":
        lam = 2 * lam * mu / (lam + 2 * mu)
    return math.sqrt((lam + 2 * mu) / rho)


def kirsch_stresses(r, theta, a, p, sxx, syy):
    """Stresses (srr, stt) Pa around a borehole of radius a with wall pressure p (compression positive) in an
    infinite plate under far-field sxx, syy (tension positive); theta from the x axis (Kirsch + Lame)."""
    r = np.asarray(r, dtype=float)
    s_mean, s_dev = 0.5 * (sxx + syy), 0.5 * (sxx - syy)
    q = (a / r) ** 2
    c2 = np.cos(2 * theta)
    srr = s_mean * (1 - q) + s_dev * (1 - 4 * q + 3 * q * q) * c2 - p * q
    stt = s_mean * (1 + q) - s_dev * (1 + 3 * q * q) * c2 + p * q
    return srr, stt
