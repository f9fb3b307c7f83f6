"""The viscosity-dominated KGD fracture (M-vertex: zero toughness, no leak-off, no fluid lag) solved from its
similarity equations, apart from every fdem solver and from the tabulated series in propagation.py, which it
checks and is checked against.

Scaling (Adachi & Detournay 2002; Detournay 2004), Newtonian fluid, mu' = 12 mu, Q0 the total injection rate:
L = (E' Q0^3 t^4 / mu')^(1/6), eps = (mu' / (E' t))^(1/3), xi = x / l, l = gamma L,

    w(x, t) = eps L gamma Omega(xi),    p(x, t) = eps E' Pi(xi).

Put into the lubrication equation dw/dt + dq/dx = 0, q = -(w^3 / mu') dp/dx, integrated from xi to the tip (where
the flux vanishes), into the elasticity of a line crack p(x) = (E' / 4 pi) PV int_-l^l dw/ds ds / (x - s), and into
the global volume int_-l^l w dx = Q0 t, gamma drops out of the first two:

    Omega^3 dPi/dxi + int_xi^1 Omega dxi' + (2/3) xi Omega = 0,                          (lubrication)
    Pi(xi) = (1 / 4 pi) PV int_-1^1 Omega'(s) ds / (xi - s),                            (elasticity)
    gamma = (2 int_0^1 Omega dxi)^(-1/2).                                               (volume)

Omega is sought as B W**(xi) + sum_j A_j (1 - xi^2)^(2/3) C^(1/6)_(2j-2)(xi): the Gegenbauer terms carry the
M-vertex tip, w ~ (1 - xi)^(2/3); W** = 4 s + 2 xi^2 ln((1 - s) / (1 + s)), s = sqrt(1 - xi^2), is the opening
under the pressure 2 - pi |xi|, whose kink at the inlet is the source. The pressure of each Gegenbauer term is
computed here by quadrature of the Cauchy integral (QUADPACK's QAWC near xi, QAWS at the tips). The lubrication
equation is imposed in its integrated form, Pi(xi) - Pi(0) + int_0^xi G = 0, G = (int_eta^1 Omega + (2/3) eta
Omega) / Omega^3, at collocation points, and the coefficients found by least squares (scipy), from a start that
knows nothing of the published ones.
"""
from __future__ import annotations

import functools
import math

import numpy as np
from scipy import integrate, optimize
from scipy.special import gegenbauer, roots_jacobi, roots_legendre

TIP_EXPONENT = 2.0 / 3.0
GEGENBAUER_LAMBDA = 1.0 / 6.0       # (1 - xi^2)^(lambda - 1/2) is the weight of C^lambda; lambda - 1/2 = -1/3
SPEED_TERM = 2.0 / 3.0              # l ~ t^(2/3): a point at fixed xi moves with x (dl/dt) / l = (2/3) xi / t


def _quad(f, a, b, **kw):
    val, _ = integrate.quad(f, a, b, epsabs=1e-13, epsrel=1e-12, limit=400, **kw)
    return val


def hilbert(weighted, xi, a=-1.0 / 3.0):
    """PV int_-1^1 (1 - s^2)^a g(s) / (xi - s) ds for a function g smooth on [-1, 1] (weighted = g), |xi| < 1.

    The interval is cut at xi -/+ d: the middle part by QAWC (the Cauchy weight at xi, (1 - s^2)^a smooth there),
    the outer parts by QAWS (the algebraic weight at the tip, 1 / (xi - s) smooth there)."""
    d = min(0.5 * (1.0 - abs(xi)), 0.25)
    lo, hi = xi - d, xi + d
    mid = -_quad(lambda s: (1.0 - s * s) ** a * weighted(s), lo, hi, weight="cauchy", wvar=xi)
    left = _quad(lambda s: (1.0 - s) ** a * weighted(s) / (xi - s), -1.0, lo, weight="alg", wvar=(a, 0.0))
    right = _quad(lambda s: (1.0 + s) ** a * weighted(s) / (xi - s), hi, 1.0, weight="alg", wvar=(0.0, a))
    return mid + left + right


@functools.lru_cache(maxsize=None)
def _gegenbauer(n):
    """C^(1/6)_n and the polynomial g_n with d/dxi [(1 - xi^2)^(2/3) C_n] = (1 - xi^2)^(-1/3) g_n (numpy poly1d)."""
    c = np.poly1d(gegenbauer(n, GEGENBAUER_LAMBDA).coeffs)
    g = np.poly1d([-2.0 * TIP_EXPONENT, 0.0]) * c + np.poly1d([-1.0, 0.0, 1.0]) * c.deriv()
    return c, g


def tip_term(j, xi):
    """W*_j(xi) = (1 - xi^2)^(2/3) C^(1/6)_(2j-2)(xi), j >= 1."""
    c, _ = _gegenbauer(2 * j - 2)
    xi = np.asarray(xi, dtype=float)
    return (1.0 - xi * xi) ** TIP_EXPONENT * c(xi)


def tip_term_integral(j, xi):
    """int_xi^1 W*_j, by Gauss-Jacobi with the tip weight (1 - s)^(2/3) (exact to rounding for these degrees)."""
    c, _ = _gegenbauer(2 * j - 2)
    s, wts = roots_jacobi(40, TIP_EXPONENT, 0.0)
    out = []
    for x in np.atleast_1d(xi):
        half = 0.5 * (1.0 - x)
        t = x + half * (s + 1.0)                 # s in [-1, 1] -> t in [x, 1]; 1 - t = half (1 - s)
        f = (1.0 + t) ** TIP_EXPONENT * c(t)
        out.append(half ** (1.0 + TIP_EXPONENT) * np.dot(wts, f))
    return np.array(out)


def weight_hilbert(xi):
    """h(xi) = PV int_-1^1 (1 - s^2)^(-1/3) / (xi - s) ds (the Cauchy integral of the Gegenbauer weight)."""
    return np.array([hilbert(lambda s: 1.0, x) for x in np.atleast_1d(xi)])


def tip_term_pressure(j, xi, h=None):
    """The pressure Pi of the opening W*_j: (1 / 4 pi) PV int (1 - s^2)^(-1/3) g_j(s) / (xi - s) ds, split as
    int (1 - s^2)^(-1/3) (g_j(s) - g_j(xi)) / (xi - s) ds, a polynomial integrand that Gauss-Jacobi integrates
    exactly, plus g_j(xi) h(xi). h: weight_hilbert(xi), if already computed."""
    _, g = _gegenbauer(2 * j - 2)
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    h = weight_hilbert(xi) if h is None else h
    s, wts = roots_jacobi(g.order + 2, -1.0 / 3.0, -1.0 / 3.0)
    out = np.empty(len(xi))
    for k, x in enumerate(xi):
        quotient, _ = np.polydiv((g - g(x)).coeffs, [1.0, -x])     # g(s) - g(x) = (s - x) quotient(s)
        out[k] = -np.dot(wts, np.polyval(quotient, s)) + g(x) * h[k]
    return out / (4.0 * math.pi)


def source_term(xi):
    """W**(xi) = 4 s + 2 xi^2 ln((1 - s) / (1 + s)), s = sqrt(1 - xi^2) (the opening under 2 - pi |xi|)."""
    xi = np.abs(np.asarray(xi, dtype=float))
    s = np.sqrt(np.clip(1.0 - xi * xi, 0.0, None))
    # (1 - s) / (1 + s) = xi^2 / (1 + s)^2, without the cancellation of 1 - s near the inlet
    with np.errstate(divide="ignore", invalid="ignore"):
        log = np.where(xi == 0.0, 0.0, 4.0 * xi * xi * np.log(xi / (1.0 + s)))
    return 4.0 * s + log


def source_term_slope(xi):
    """dW**/dxi = 4 xi ln((1 - s) / (1 + s)) (bounded, zero at the inlet and at the tip)."""
    xi = np.asarray(xi, dtype=float)
    s = np.sqrt(np.clip(1.0 - xi * xi, 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(xi == 0.0, 0.0, 8.0 * xi * np.log(np.abs(xi) / (1.0 + s)))


def source_term_pressure(xi):
    """The pressure of W**: 2 - pi |xi| (Adachi & Detournay 2002; tests/unit/test_m_vertex.py checks it against the
    Cauchy integral of dW**/dxi)."""
    return 2.0 - math.pi * np.abs(np.asarray(xi, dtype=float))


def source_term_integral(xi):
    """int_xi^1 W** = F(1) - F(xi), F(x) = (8/3) x s + (4/3) asin x + (4/3) x^3 ln(x / (1 + s)), F(1) = 2 pi / 3
    (integration by parts, d/dx ln(x / (1 + s)) = 1 / (x s))."""
    x = np.atleast_1d(np.abs(np.asarray(xi, dtype=float)))
    s = np.sqrt(np.clip(1.0 - x * x, 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        log = np.where(x == 0.0, 0.0, x ** 3 * np.log(x / (1.0 + s)))
    F = 8.0 / 3.0 * x * s + 4.0 / 3.0 * np.arcsin(np.clip(x, 0.0, 1.0)) + 4.0 / 3.0 * log
    return 2.0 * math.pi / 3.0 - F


@functools.lru_cache(maxsize=None)
def solve(n_terms=8, n_collocation=48):
    """Solve the similarity equations with n_terms Gegenbauer terms beside W**. Returns a dict: "B", "A" (tuple),
    "gamma", "omega0" (Omega(0)), "pi0" (Pi(0)), "residual" (the largest |residual| of the integrated lubrication
    equation at the collocation points, in units of Pi), "n_terms"."""
    xc = np.linspace(0.0, 0.97, n_collocation + 1)[1:]          # the tip's pressure singularity is left out
    gl_s, gl_w = roots_legendre(48)
    n_basis = n_terms + 1
    P = np.zeros((len(xc), n_basis))          # Pi(xi_k) - Pi(0) of each basis function
    P[:, 0] = source_term_pressure(xc) - source_term_pressure(0.0)
    h = weight_hilbert(xc)
    for j in range(1, n_terms + 1):
        P[:, j] = tip_term_pressure(j, xc, h) - tip_term_pressure(j, 0.0, np.zeros(1))[0]
    # Gauss-Legendre nodes on [0, xi_k] for int_0^xi G
    nodes = 0.5 * xc[:, None] * (gl_s[None, :] + 1.0)
    wts = 0.5 * xc[:, None] * gl_w[None, :]
    flat = nodes.ravel()
    W = np.zeros((flat.size, n_basis))
    I = np.zeros((flat.size, n_basis))
    W[:, 0], I[:, 0] = source_term(flat), source_term_integral(flat)
    for j in range(1, n_terms + 1):
        W[:, j], I[:, j] = tip_term(j, flat), tip_term_integral(j, flat)

    def residual(c):
        om = W @ c
        G = ((I @ c) + SPEED_TERM * flat * om) / np.maximum(om, 1e-12) ** 3
        return P @ c + np.sum(wts * G.reshape(nodes.shape), axis=1)

    # a start that knows only the order of magnitude: the tip term alone, Omega(0) about 1
    c0 = np.zeros(n_basis)
    c0[1] = 1.0
    sol = optimize.least_squares(residual, c0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    c = sol.x
    vol = _quad(lambda x: float(omega(x, c)[0]), 0.0, 1.0)
    return {"B": float(c[0]), "A": tuple(float(a) for a in c[1:]), "gamma": (2.0 * vol) ** -0.5,
            "omega0": float(omega(0.0, c)[0]), "pi0": float(pressure(0.0, c)[0]),
            "residual": float(np.max(np.abs(residual(c)))), "n_terms": n_terms}


def omega(xi, coeffs):
    """Omega(xi) of the coefficients (B, A_1, ..., A_n)."""
    out = coeffs[0] * source_term(xi)
    for j, a in enumerate(coeffs[1:], start=1):
        out = out + a * tip_term(j, xi)
    return np.atleast_1d(out)


def pressure(xi, coeffs):
    """Pi(xi) of the coefficients (B, A_1, ..., A_n)."""
    out = coeffs[0] * source_term_pressure(xi)
    h = weight_hilbert(xi)          # the same for every tip term
    for j, a in enumerate(coeffs[1:], start=1):
        out = out + a * tip_term_pressure(j, xi, h)
    return np.atleast_1d(out)


def coefficients(sol):
    return (sol["B"],) + tuple(sol["A"])


def opening_ratio(xi, **kw):
    """w(x) / w(0) of the M-vertex at xi = x / l (array), from the solved similarity equations."""
    sol = solve(**kw)
    c = coefficients(sol)
    return omega(xi, c) / sol["omega0"]


def half_length(t, Ep, mu, Q0, **kw):
    """l(t) = gamma L, L = (E' Q0^3 t^4 / mu')^(1/6), m, gamma from the solution (the scales are propagation.py's)."""
    from .propagation import _m_scales
    return solve(**kw)["gamma"] * _m_scales(t, Ep, mu, Q0)[0]


def opening(xi, t, Ep, mu, Q0, **kw):
    """w(x, t) = eps L gamma Omega(xi), m, at xi = x / l (array in [0, 1])."""
    from .propagation import _m_scales
    sol = solve(**kw)
    L, eps = _m_scales(t, Ep, mu, Q0)
    return eps * L * sol["gamma"] * omega(xi, coefficients(sol))
