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
        # the leak-off of every interval but the last's end point, which holds the unknown
        known = beta * float((w0 * f).sum() + (w1[:-1] * f[1:]).sum())
        wl = beta * w1[-1]
        # at its length l = L[n-1], the balance Q0 t = 2 pi P l^2 / E' + known + wl P l is linear in P
        l = L[n - 1]
        p = (Q0 * t - known) / (2.0 * math.pi * l * l / Ep + wl * l)
        p_grow = K_Ic / math.sqrt(math.pi * l)
        if p <= p_grow:
            L[n], P[n] = l, max(p, 0.0)
            continue
        if math.isnan(t_b):
            t_b = t

        def balance(x):
            px = K_Ic / math.sqrt(math.pi * x)
            return 2.0 * math.pi * px * x * x / Ep + known + wl * px * x - Q0 * t

        upper = 2.0 * l
        while balance(upper) < 0.0:
            upper *= 2.0
        L[n] = brentq(balance, l, upper, xtol=1e-14 * l, rtol=1e-13)
        P[n] = K_Ic / math.sqrt(math.pi * L[n])
    l_out = np.interp(t_out, T, L)
    p_out = np.interp(t_out, T, P)
    V = 2.0 * math.pi * p_out * l_out ** 2 / Ep
    return {"t": t_out, "half_length": l_out, "net_pressure": p_out, "volume": V, "leaked": Q0 * t_out - V,
            "t_breakdown": t_b, "grid": T, "grid_half_length": L, "grid_pressure": P}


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
        dxf = p[:, 1:] - p[:, :-1]
        dyf = p[1:, :] - p[:-1, :]
        # a link's face is dx long, halved on the symmetry lines
        fx = dxf.copy()
        fx[0, :] *= 0.5
        fy = dyf.copy()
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

        # at its length the balance Q0 t = 2 pi P l^2 / E' + content(l, P) is linear in P
        held = x <= l + 1e-12 * dx
        a_p = 2.0 * math.pi * l * l / Ep + float(face_w[held].sum())
        p_free = (Q0 * t - base + float((face_w[held] * p[0, held]).sum())) / a_p
        if p_free <= K_Ic / math.sqrt(math.pi * l):
            P = max(p_free, 0.0)
        else:
            if math.isnan(t_b):
                t_b = t

            def balance(y):
                py = K_Ic / math.sqrt(math.pi * y)
                return 2.0 * math.pi * py * y * y / Ep + content(y, py) - Q0 * t

            upper = 2.0 * l
            while balance(upper) < 0.0:
                upper *= 2.0
            l = brentq(balance, l, upper, xtol=1e-3 * dx)
            P = K_Ic / math.sqrt(math.pi * l)
        p[0, x <= l + 1e-12 * dx] = P
        T.append(t)
        L.append(l)
        PP.append(P)
    T, L, PP = np.asarray(T), np.asarray(L), np.asarray(PP)
    l_out = np.interp(t_out, T, L)
    p_out = np.interp(t_out, T, PP)
    V = 2.0 * math.pi * p_out * l_out ** 2 / Ep
    return {"t": t_out, "half_length": l_out, "net_pressure": p_out, "volume": V, "leaked": Q0 * t_out - V,
            "t_breakdown": t_b, "dx": dx}
