"""A borehole suddenly pressurised in a poroelastic disc, with inertia: the dynamic reference for `permeable_borehole`.

The case's reference (Carslaw & Jaeger's radial diffusion, `poroelastic.radial_diffusion_pressure`) is quasi-static;
FDEM is explicit dynamics, and the case fails at c t / a^2 = 0.2. This module solves the same problem with inertia,
as a further check of what FDEM computes there (not as the case's judge; docs/physics.md, "What fails at T = 0.2":
inertia alone stays within 0.4% of the quasi-static reference there):

    rho u_tt + c_d rho u_t = d sigma_rr / dr + (sigma_rr - sigma_tt) / r,   sigma = sigma' - alpha (p - p0) I,
    (1 / M) p_t + alpha d/dt (u_r + u / r) = (1 / r) d/dr (kappa r p_r),

plane strain and axisymmetric on a <= r <= R (Biot 1941 with the fluid's relative acceleration neglected, the u-p
form of Zienkiewicz et al., Computational Geomechanics, Ch. 2; the mass-proportional damping c_d is the scene's
`model.global_damping`). At r = a from t = 0: the total radial stress -p_w and the pore pressure p_w; at r = R: u = 0
and no flow (the scene's held, impermeable rim). Linear elements in r for u and p (lumped mass and storage, Gauss
quadrature of the r-weighted integrals), and in time Newmark's average acceleration for u with backward Euler for p,
solved together at each step: an independent discretisation (one dimension, a fine graded mesh, an implicit
monolithic step) of what FDEM discretises in two (triangles, explicit central differences, a staggered pore-pressure
step).
"""
from __future__ import annotations

import numpy as np


def radial_mesh(a, R, h_near, r_near, growth=1.05):
    """Node radii (n,) m: uniform h_near on [a, r_near], then elements growing by `growth` to R."""
    near = np.linspace(a, r_near, int(round((r_near - a) / h_near)) + 1)
    far = [r_near]
    h = h_near
    while far[-1] < R:
        h *= growth
        far.append(min(far[-1] + h, R))
    if far[-1] - far[-2] < 0.5 * h:       # no sliver at the rim
        far.pop(-2)
    return np.concatenate([near, far[1:]])


def _elements(r, lam, mu, alpha, M, kappa, rho):
    """The assembled (lumped mass, lumped storage, K, Q, H) on node radii r, with a 4-point Gauss rule per element."""
    import scipy.sparse as sp
    n = len(r)
    g, w = np.polynomial.legendre.leggauss(4)
    vol = np.zeros(n)             # int N_i r dr: the lumped measure of each node, m^2 per radian
    K = np.zeros((n, n))
    Q = np.zeros((n, n))          # Q[i, k] = int alpha N_k (N_i' + N_i / r) r dr: the pore force on u_i from p_k
    H = np.zeros((n, n))          # H[i, k] = int kappa N_i' N_k' r dr
    for e in range(n - 1):
        r0, r1 = r[e], r[e + 1]
        L = r1 - r0
        for xi, wq in zip(g, w):
            rq = r0 + 0.5 * (xi + 1.0) * L
            N = np.array([(r1 - rq) / L, (rq - r0) / L])
            dN = np.array([-1.0 / L, 1.0 / L])
            jw = 0.5 * L * wq * rq                 # the r-weighted measure
            idx = [e, e + 1]
            vol[idx] += N * jw
            # strain energy (lam + 2 mu)(u_r^2 + (u/r)^2) + 2 lam u_r u / r
            K[np.ix_(idx, idx)] += jw * ((lam + 2.0 * mu) * (np.outer(dN, dN) + np.outer(N, N) / rq ** 2)
                                         + lam * (np.outer(dN, N) + np.outer(N, dN)) / rq)
            Q[np.ix_(idx, idx)] += jw * alpha * np.outer(dN + N / rq, N)
            H[np.ix_(idx, idx)] += jw * kappa * np.outer(dN, dN)
    return rho * vol, vol / M, sp.csr_matrix(K), sp.csr_matrix(Q), sp.csr_matrix(H)


def borehole_dynamic(a, R, E, nu, alpha, M, kappa, rho, damping, p_w, times, h_near=1e-3, r_near=None,
                     growth=1.05, dt=None):
    """Pore pressure p (len(times), n) Pa and displacement u (len(times), n) m at the node radii r (n,) m of
    radial_mesh(a, R, h_near, r_near or 10 a, growth), at each of times (s, increasing, > 0), for the borehole above
    (plane strain; E Pa, nu, alpha, M Pa, kappa m^2/(Pa s), rho kg/m^3, damping c_d 1/s, p_w Pa); rho = 0 solves the
quasi-static problem (no inertia, no damping) with the same matrices. The step dt (s;
    default a quarter of h_near over the undrained P-wave speed) is fixed; each time of times is reached within
    it. Returns {"r", "t", "p", "u", "steps"}."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    if dt is None:
        if rho == 0.0:
            raise ValueError("borehole_dynamic: rho = 0 (quasi-static) needs a step dt")
        dt = 0.25 * h_near / np.sqrt((lam + 2.0 * mu + alpha ** 2 * M) / rho)
    r = radial_mesh(a, R, h_near, r_near if r_near is not None else 10.0 * a, growth)
    n = len(r)
    mass, storage, K, Q, H = _elements(r, lam, mu, alpha, M, kappa, rho)
    fu = np.arange(n - 1)                  # u free but at the rim
    fp = np.arange(1, n)                   # p free but at the wall
    force = np.zeros(len(fu))
    force[0] = p_w * a                     # the wall's pressure on the solid, per radian
    force += p_w * Q[fu][:, [0]].toarray().ravel()      # the wall's held pore pressure pushes its elements
    rhs_p = -p_w * H[fp][:, [0]].toarray().ravel()      # and feeds the free nodes next to it
    Mf, Sf = sp.diags(mass[fu]), sp.diags(storage[fp])
    Kf, Qf, Hf = K[fu][:, fu], Q[fu][:, fp], H[fp][:, fp]
    Cf = damping * Mf
    # Newmark's average acceleration for u (second order, no numerical damping of the waves) and backward Euler for
    # p with the content's change Q^T (u_(n+1) - u_n) exact, solved together for (a_(n+1), p_(n+1)) at each step:
    #   (M + dt/2 C + dt^2/4 K) a - Q p = f - C v~ - K u~,   dt^2/4 Q^T a + (S + dt H) p = dt g + S p_n - Q^T (u~ - u_n)
    # with u~ = u_n + dt v_n + dt^2/4 a_n and v~ = v_n + dt/2 a_n; one factorisation for the whole run
    # rho = 0: quasi-static, K u - Q p = f with the same fluid step (the check of the coupling against the radial
    # diffusion solution, which is exact for it)
    static = rho == 0.0
    system = sp.bmat([[Kf if static else Mf + 0.5 * dt * Cf + 0.25 * dt * dt * Kf, -Qf],
                      [Qf.T if static else 0.25 * dt * dt * Qf.T, Sf + dt * Hf]], format="csc")
    lu = splu(system)
    nu_ = len(fu)
    u, v, acc = np.zeros(nu_), np.zeros(nu_), np.zeros(nu_)
    pf = np.zeros(len(fp))
    if not static:
        acc[:] = (force + Qf @ pf) / mass[fu]        # the sudden load's acceleration at t = 0+
    out_u, out_p, steps, t = [], [], 0, 0.0
    for t_out in times:
        k = int(round((t_out - t) / dt))
        for _ in range(k):
            if static:
                x = lu.solve(np.concatenate([force, dt * rhs_p + Sf @ pf + Qf.T @ u]))
                u, pf = x[:nu_], x[nu_:]
                continue
            ut = u + dt * v + 0.25 * dt * dt * acc
            vt = v + 0.5 * dt * acc
            rhs = np.concatenate([force - Cf @ vt - Kf @ ut, dt * rhs_p + Sf @ pf - Qf.T @ (ut - u)])
            x = lu.solve(rhs)
            acc = x[:nu_]
            pf = x[nu_:]
            u = ut + 0.25 * dt * dt * acc
            v = vt + 0.5 * dt * acc
        t += k * dt
        steps += k
        uu, pp = np.zeros(n), np.full(n, float(p_w))
        uu[fu], pp[fp] = u, pf
        out_u.append(uu)
        out_p.append(pp)
    return {"r": r, "t": np.asarray(times, dtype=float), "p": np.array(out_p), "u": np.array(out_u), "steps": steps,
            "dt": dt}


def lame_fixed_rim(r, a, R, E, nu, p_w):
    """The static displacement (m) at r of a disc a <= r <= R, plane strain, pressure p_w on r = a, u(R) = 0:
    u = A r + B / r with u(R) = 0 and sigma_rr(a) = -p_w (a closed form, for the reference's test)."""
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    # sigma_rr = 2 (lam + mu) A - 2 mu B / r^2; u(R) = 0: B = -A R^2
    A = -p_w / (2.0 * (lam + mu) + 2.0 * mu * R ** 2 / a ** 2)
    B = -A * R ** 2
    return A * np.asarray(r) + B / np.asarray(r)
