"""KGD in the toughness-dominated regime leaking into a permeable matrix by 1D diffusion, apart from every solver of
fdem (issue #27: a hydraulic fracture growing in a permeable matrix).

The fracture is LEFM's, inviscid, as in verification/analytical/leakoff.py: a uniform net pressure P(t) over the
wetted half-length l(t), P = K_Ic / sqrt(pi l) while it grows, the volume V = 2 pi P l^2 / E' (both wings). The matrix
is a rigid porous medium (Biot coefficient 0) of mobility kappa = k / mu (m^2/(Pa s)) and diffusivity c = kappa M
(M the Biot modulus), at p0 = 0 far away. Each face wetted at t0 holds its pore pressure at the fracture's P(t) from
then on, and the fluid leaves into the half-space beside it by 1D diffusion normal to the face (the diffusion length
sqrt(c t) small against l). By Duhamel's principle, with the half-space's response to a unit step of pressure
(the cumulative volume 2 (kappa / sqrt(pi c)) sqrt(t) per unit area, Carslaw & Jaeger 1959, Sect. 2.5) and an
integration by parts, the volume a face has taken up by t is

    G(t; t0) = (kappa / sqrt(pi c)) int_t0^t P(tau) (t - tau)^(-1/2) dtau,

which for a constant P is Carter's 2 C_L sqrt(t - t0) with C_L = kappa P / sqrt(pi c). Summed over the four faces of
the two wings and exchanging the order of the integrals (x is wetted from t0(x), the seed 0 <= x <= a0 from t = 0):

    leaked(t) = (4 kappa / sqrt(pi c)) int_0^t P(tau) l(tau) (t - tau)^(-1/2) dtau,
    Q0 t = V(l, P) + leaked(t),

a Volterra equation with a weakly singular kernel. It is marched on a time grid by product integration: P l is
linear on each step, and its integral against (t - tau)^(-1/2) is exact on each piece. At each step the crack first
stays at its length with P free (the balance is linear in P); if that P exceeds K_Ic / sqrt(pi l) it grows instead,
with P = K_Ic / sqrt(pi l) and l the root of a monotone function (brentq). Left out, and bounded where the case
judges it: the diffusion along the faces and ahead of the tip (2D), the fluid's compressibility, and the poroelastic
stress of the matrix (Biot coefficient 0). SI units; Q0 is the total rate into both wings (m^2/s), l the half-length.
"""
import math

import numpy as np
from scipy.optimize import brentq


def carter_equivalent(P, kappa, c):
    """C_L = kappa P / sqrt(pi c): the Carter coefficient of a face held at P above the matrix's far pressure, m/s^0.5."""
    return kappa * P / math.sqrt(math.pi * c)


def _kernel_weights(t, T):
    """For f linear on each interval of the grid T (n+1,) and t >= T[-1]: (w0, w1) (n,) each, such that
    int_T[j]^T[j+1] f(tau) (t - tau)^(-1/2) dtau = w0[j] f(T[j]) + w1[j] f(T[j+1])."""
    a, b = T[:-1], T[1:]
    ra, rb = np.sqrt(t - a), np.sqrt(np.maximum(t - b, 0.0))
    i0 = 2.0 * (ra - rb)                                        # int (t - tau)^(-1/2)
    i1 = (t - a) * i0 - (2.0 / 3.0) * (ra ** 3 - rb ** 3)       # int (tau - a) (t - tau)^(-1/2)
    slope = i1 / (b - a)
    return i0 - slope, slope


def cumulative_face_leakoff(t, T, P, kappa, c):
    """G(t) = (kappa / sqrt(pi c)) int_T[0]^t P(tau) (t - tau)^(-1/2) dtau for P (n+1,) linear between the times T
    (n+1,) and t = T[-1]: the volume per unit area a face held at P from T[0] has taken up, m."""
    w0, w1 = _kernel_weights(t, np.asarray(T, dtype=float))
    P = np.asarray(P, dtype=float)
    return kappa / math.sqrt(math.pi * c) * float((w0 * P[:-1] + w1 * P[1:]).sum())


def default_grid(t_end, steps):
    """steps + 1 times from 0 to t_end, graded as (k / steps)^2 so that the kernel's early transient is resolved, s."""
    return t_end * (np.arange(steps + 1) / steps) ** 2


def crack_volume(P, l, Ep):
    """V = 2 pi P l^2 / E': the volume of both wings of a crack of half-length l under a uniform net pressure P, m^2."""
    return 2.0 * math.pi * P * l * l / Ep


def _stay_or_grow(l, injected, Ep, K_Ic, uptake, xtol):
    """(l, P) that balance `injected` = crack_volume(P, l) + uptake(l, P) for the matrix's uptake (m^2, affine in P at a
    given length): first at the crack's length l with P free; if that P exceeds K_Ic / sqrt(pi l), by growth at
    P = K_Ic / sqrt(pi l) (brentq on a monotone function, to xtol m)."""
    u0 = uptake(l, 0.0)
    p = (injected - u0) / (crack_volume(1.0, l, Ep) + uptake(l, 1.0) - u0)
    if p <= K_Ic / math.sqrt(math.pi * l):
        return l, max(p, 0.0)

    def balance(x):
        px = K_Ic / math.sqrt(math.pi * x)
        return crack_volume(px, x, Ep) + uptake(x, px) - injected

    upper = 2.0 * l
    while balance(upper) < 0.0:
        upper *= 2.0
    grown = brentq(balance, l, upper, xtol=xtol, rtol=1e-13)
    return grown, K_Ic / math.sqrt(math.pi * grown)


def _outputs(t_out, T, L, P, Ep, Q0, t_b):
    """The marched (T, L, P) at the times t_out, with the crack's volume and the leaked rest."""
    l_out = np.interp(t_out, T, L)
    p_out = np.interp(t_out, T, P)
    V = crack_volume(p_out, l_out, Ep)
    return {"t": t_out, "half_length": l_out, "net_pressure": p_out, "volume": V, "leaked": Q0 * t_out - V,
            "t_breakdown": t_b}


def kgd_k_matrix_leakoff(t_out, Ep, K_Ic, Q0, a0, kappa, c, steps=3000):
    """The half-length l, net pressure P, crack volume V and leaked volume at the times t_out (s, increasing), of the
    module's volume balance marched on `steps` graded steps to the last time. Returns a dict of arrays (m, Pa, m^2,
    m^2) and the breakdown time "t_breakdown" (s; NaN if the seed never grows)."""
    t_out = np.asarray(t_out, dtype=float)
    if a0 <= 0.0 or kappa < 0.0 or c <= 0.0:
        raise ValueError("kgd_k_matrix_leakoff needs a0 > 0, kappa >= 0 and c > 0")
    T = default_grid(float(t_out[-1]), steps)
    L = np.empty_like(T)       # half-length
    P = np.empty_like(T)
    L[0], P[0] = a0, 0.0
    beta = 4.0 * kappa / math.sqrt(math.pi * c)
    t_b = math.nan
    for n in range(1, len(T)):
        t = T[n]
        w0, w1 = _kernel_weights(t, T[:n + 1])
        f = P[:n] * L[:n]
        # the leak-off of every interval but the last's end point, which holds the unknown P l
        known = beta * float((w0 * f).sum() + (w1[:-1] * f[1:]).sum())
        wl = beta * w1[-1]
        L[n], P[n] = _stay_or_grow(L[n - 1], Q0 * t, Ep, K_Ic, lambda x, px: known + wl * px * x, 1e-14 * L[n - 1])
        if math.isnan(t_b) and L[n] > L[n - 1]:
            t_b = t
    return {**_outputs(t_out, T, L, P, Ep, Q0, t_b), "grid": T, "grid_half_length": L, "grid_pressure": P}


def kgd_k_matrix_leakoff_2d(t_out, Ep, K_Ic, Q0, a0, kappa, c, dx, extent=None, steps_per_limit=0.5):
    """The same fracture with the matrix's diffusion in 2D (along the faces and ahead of the tip too), by finite
    volumes on a square grid of spacing dx (m) in the quarter plane x, y >= 0 (the fracture's two wings and two faces
    by symmetry), explicit in time at steps_per_limit of the stable step dx^2 / (4 c). The wetted face (y = 0,
    x <= l) is held at P; the grid's far sides at p = 0 lie `extent` = (X, Y) m away (default: 1.5 times the 1D
    solution's final l plus 6 diffusion lengths sqrt(c t_end), and 8 diffusion lengths). At each step the free
    vertices advance from the last step's pressures; then (l, P) solve Q0 t = V(l, P) + leaked, the leaked volume
    being the matrix's content (its storage 1/M = kappa / c times the pressure over every control volume, the held
    ones at P), first at the crack's length with P free, and if P exceeds K_Ic / sqrt(pi l) by growth. Returns what
    kgd_k_matrix_leakoff returns (without the grid) and "dx"."""
    t_out = np.asarray(t_out, dtype=float)
    t_end = float(t_out[-1])
    S = kappa / c
    if extent is None:
        d = math.sqrt(c * t_end)
        l_end = float(kgd_k_matrix_leakoff([t_end], Ep, K_Ic, Q0, a0, kappa, c, steps=800)["half_length"][0])
        extent = (1.5 * l_end + 6.0 * d, 8.0 * d)
    nx, ny = int(math.ceil(extent[0] / dx)) + 1, int(math.ceil(extent[1] / dx)) + 1
    x = np.arange(nx) * dx
    w = np.full((ny, nx), dx * dx)          # control-volume areas: halves on the symmetry lines, a quarter at 0
    w[0, :] *= 0.5
    w[:, 0] *= 0.5
    p = np.zeros((ny, nx))
    n_steps = int(math.ceil(t_end / (steps_per_limit * dx * dx / (4.0 * c))))
    dt = t_end / n_steps
    r = c * dt / (dx * dx)
    face_w = 4.0 * S * w[0]                 # storage of the face's control volumes, the four quadrants together
    l, P, t_b = a0, 0.0, math.nan
    T, L, PP = [0.0], [a0], [0.0]
    for n in range(1, n_steps + 1):
        t = n * dt
        # explicit finite volumes: fluxes between neighbours; the symmetry lines are closed, the far sides at p = 0
        q = np.zeros_like(p)
        # a link's face is dx long, halved on the symmetry lines
        fx = p[:, 1:] - p[:, :-1]
        fx[0, :] *= 0.5
        fy = p[1:, :] - p[:-1, :]
        fy[:, 0] *= 0.5
        q[:, :-1] += fx
        q[:, 1:] -= fx
        q[:-1, :] += fy
        q[1:, :] -= fy
        p = p + r * q * (dx * dx) / w
        p[-1, :] = 0.0
        p[:, -1] = 0.0
        base = 4.0 * S * float((w * p).sum())

        def content(length, pressure):
            held = x <= length + 1e-12 * dx
            return base + float((face_w[held] * (pressure - p[0, held])).sum())

        grown, P = _stay_or_grow(l, Q0 * t, Ep, K_Ic, content, 1e-3 * dx)
        if math.isnan(t_b) and grown > l:
            t_b = t
        l = grown
        p[0, x <= l + 1e-12 * dx] = P
        T.append(t)
        L.append(l)
        PP.append(P)
    return {**_outputs(t_out, np.asarray(T), np.asarray(L), np.asarray(PP), Ep, Q0, t_b), "dx": dx}
