"""Breakdown (initiation) pressure of a borehole in a porous rock, apart from the solver.

Plane strain, a borehole of radius a under far-field total stresses sigma_h <= sigma_H (compression positive here,
as the formulas are quoted), an initial pore pressure p0, a tensile strength T, failure where the Terzaghi effective
hoop stress at the wall, sigma_tt + p (tension positive), reaches T.
- Hubbert & Willis (1957), a non-penetrating wall (the pore pressure at the wall stays p0):
      P_b = 3 sigma_h - sigma_H + T - p0.
- Haimson & Fairhurst (1967), a penetrating wall (the pore pressure at the wall is P): the pore pressure's own total
  hoop stress at the wall is -2 eta (P - p0) (Detournay & Cheng 1988: at the wall at every time for a step, so at
  every rate), eta = alpha (1 - 2 nu) / (2 (1 - nu)):
      P_b = (3 sigma_h - sigma_H + T - 2 eta p0) / (2 - 2 eta).
Detournay & Cheng (1992) show that a point criterion at the wall gives Haimson & Fairhurst at every rate; a rate
effect needs a length (a flaw, a process zone) over which the pore pressure must penetrate. `rate_breakdown_pressure`
gives it for a penetrating wall pressurised at a constant rate, with the criterion averaged over a flaw of given
length (below): fast ramps break near the averaged Hubbert & Willis level, slow ones near the averaged Haimson &
Fairhurst level (`averaged_limits`).
"""


def poroelastic_stress_coefficient(alpha, nu):
    """eta = alpha (1 - 2 nu) / (2 (1 - nu))."""
    return alpha * (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))


def hubbert_willis(sigma_h, sigma_H, T, p0=0.0):
    """Pa: the breakdown pressure of a non-penetrating wall (compressive stresses positive)."""
    return 3.0 * sigma_h - sigma_H + T - p0


def haimson_fairhurst(sigma_h, sigma_H, T, alpha, nu, p0=0.0):
    """Pa: the breakdown pressure of a penetrating wall (compressive stresses positive)."""
    eta = poroelastic_stress_coefficient(alpha, nu)
    return (3.0 * sigma_h - sigma_H + T - 2.0 * eta * p0) / (2.0 - 2.0 * eta)


# --- the pressurisation rate (Detournay & Cheng 1992) ----------------------------------------------------------------
# A penetrating wall whose pressure rises as P = rate t from t = 0 (wall load and pore pressure alike), isotropic
# far-field total stress sigma (compressive magnitude), initial pore pressure 0, an infinite medium of diffusivity c.
# The displacement is irrotational, so the pore pressure diffuses alone (Detournay & Cheng 1988), and its own stresses
# are, tension positive, sigma_rr = -2 eta m, sigma_tt = 2 eta (m - p) with the moment m = (1 / r^2) int_a^r p rho
# drho (zero traction of their own at the wall). The effective hoop stress (Terzaghi, tension positive) is then
#     s(r, t) = -sigma (1 + a^2 / r^2) + P a^2 / r^2 + 2 eta (m - p) + p.
# At the wall (a point criterion) s = -2 sigma + (2 - 2 eta) P at every time: Haimson & Fairhurst at every rate. Over
# a length l from the wall (D&C's flaw; in FDEM the wall's first element) the mean of s depends on how far the pore
# pressure has penetrated, sqrt(c t) against l: a fast ramp leaves the flaw nearly dry and breaks near the averaged
# Hubbert & Willis level, a slow one near the averaged Haimson & Fairhurst level.

def ramp_pore_fields(r, t, a, c, rate, n=14, step=0.0):
    """(p, m) (Pa, arrays like r): the pore pressure p(r, t) and its moment m = (1 / r^2) int_a^r p rho drho at radii
    r >= a (m), t > 0 (s), for a wall pore pressure step + rate t (Pa, Pa/s) from t = 0: the Laplace transforms
    F(s) K0(r q) / K0(a q) and F(s) (a K1(a q) - r K1(r q)) / (q r^2 K0(a q)), q = sqrt(s / c), with the wall's
    F(s) = step / s + rate / s^2, inverted by Gaver-Stehfest with n terms (scaled Bessel functions: no overflow far
    out)."""
    import math

    import numpy as np
    from scipy.special import k0e, k1e

    from .poroelastic import stehfest_weights
    r = np.asarray(r, dtype=float)
    v = stehfest_weights(n)
    ln2t = math.log(2.0) / t
    p, m = np.zeros_like(r), np.zeros_like(r)
    for k in range(1, n + 1):
        s = k * ln2t
        q = math.sqrt(s / c)
        k0a = k0e(a * q)
        decay = np.exp(-(r - a) * q)
        wall = step / s + rate / s ** 2
        p += v[k - 1] * wall * k0e(r * q) / k0a * decay
        m += v[k - 1] * wall * (a * k1e(a * q) - r * k1e(r * q) * decay) / (q * r * r * k0a)
    return ln2t * p, ln2t * m


def ramp_effective_hoop_stress(r, t, a, c, rate, sigma, alpha, nu, n=14, step=0.0):
    """s(r, t) (Pa, tension positive) above, for a penetrating wall at P = step + rate t (Pa, Pa/s; the wall's load
    and its pore pressure alike, the rock's initial pore pressure 0) under the isotropic far-field compression sigma
    (Pa), Biot coefficient alpha, drained Poisson ratio nu."""
    eta = poroelastic_stress_coefficient(alpha, nu)
    p, m = ramp_pore_fields(r, t, a, c, rate, n, step)
    ratio = (a / r) ** 2
    return -sigma * (1.0 + ratio) + (step + rate * t) * ratio + 2.0 * eta * (m - p) + p


def averaged_limits(a, length, sigma, T, alpha, nu):
    """(fast, slow) (Pa): the breakdown pressure of the mean of s over [a, a + length] when the pore pressure has not
    entered the flaw (fast: s = -sigma (1 + a^2/r^2) + P a^2/r^2) and when it equals P all along it (slow: then
    m = P (1 - a^2/r^2) / 2, and s = -sigma (1 + a^2/r^2) + (1 - eta) P (1 + a^2/r^2)). The mean of a^2 / r^2 over
    the flaw is w = a / (a + length): fast = (T + sigma (1 + w)) / w, slow = (T + sigma (1 + w)) / ((1 - eta)
    (1 + w)); length -> 0 gives Hubbert & Willis and Haimson & Fairhurst."""
    eta = poroelastic_stress_coefficient(alpha, nu)
    w = a / (a + length)
    fast = (T + sigma * (1.0 + w)) / w
    slow = (T + sigma * (1.0 + w)) / ((1.0 - eta) * (1.0 + w))
    return fast, slow


def rate_breakdown_pressure(rate, a, c, length, sigma, T, alpha, nu, n=14, points=16, step=0.0):
    """Pa: the wall pressure P = step + rate t at which the mean of the effective hoop stress over [a, a + length]
    (Gauss-Legendre, `points` points) reaches the tensile strength T, for a penetrating wall pressurised at rate
    (Pa/s) from `step` (Pa, held from t = 0; the rock's pore pressure 0 before) in a rock of diffusivity c (m^2/s)
    under the isotropic far-field compression sigma (Detournay & Cheng 1992's flaw criterion, with the flaw length
    `length` m)."""
    import numpy as np
    from scipy.optimize import brentq
    x, w = np.polynomial.legendre.leggauss(points)
    r = a + 0.5 * length * (x + 1.0)
    w = 0.5 * w

    def excess(t):
        return float(np.dot(w, ramp_effective_hoop_stress(r, t, a, c, rate, sigma, alpha, nu, n, step))) - T

    fast, _ = averaged_limits(a, length, sigma, T, alpha, nu)
    hf = haimson_fairhurst(sigma, sigma, T, alpha, nu)
    # the mean rises with t; it lies between the point (Haimson & Fairhurst) and the dry flaw's (fast) levels
    lo = max(0.5 * min(hf, fast) - step, 1e-6 * max(hf, fast)) / rate
    t_b = brentq(excess, lo, (1.5 * max(hf, fast) - step) / rate, xtol=1e-15, rtol=1e-12)
    return step + rate * t_b
