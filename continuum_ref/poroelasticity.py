"""Quasi-static linear poroelasticity (Biot 1941) in plane strain, by mixed finite elements: displacement P2 and pore
pressure P1 (Taylor-Hood, inf-sup stable, so no pressure oscillation at the undrained start), backward Euler in
time, one LU solve per step.

    div(sigma'(u) - alpha p I) = 0,            sigma' = lambda tr(eps) I + 2 mu eps (drained, tension positive)
    (1/M) dp/dt + alpha d(div u)/dt - div(kappa grad p) = 0,      kappa = k / mu_f

References: Biot (1941); Wang (2000), Theory of Linear Poroelasticity; the closed forms are in
verification/analytical/poroelastic.py.
"""
from __future__ import annotations

import time

import numpy as np
import ufl

from . import ContinuumError, SolverError
from . import _dolfinx as dx


def _check(name, **values):
    for k, v in values.items():
        if not (isinstance(v, (int, float)) and v > 0):
            raise ContinuumError(f"{name}: {k} = {v!r}: expected a positive number")


def _lame(E, nu):
    if not 0.0 <= nu < 0.5:
        raise ContinuumError(f"poroelasticity: poisson_ratio = {nu!r}: expected a number in [0, 0.5)")
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def _forms(W, E, nu, alpha, M, kappa, dt, traction, ds_load, w_old):
    """Bilinear and linear forms of one backward-Euler step of length dt (dt = 0: the undrained response)."""
    lam, mu = _lame(E, nu)
    (u, p), (v, q) = ufl.TrialFunctions(W), ufl.TestFunctions(W)
    u_old, p_old = ufl.split(w_old)

    def eps(w):
        return ufl.sym(ufl.grad(w))

    def sigma(w):
        return lam * ufl.tr(eps(w)) * ufl.Identity(2) + 2 * mu * eps(w)

    a = (ufl.inner(sigma(u), eps(v)) - alpha * p * ufl.div(v)) * ufl.dx \
        - (alpha * ufl.div(u) * q + p * q / M + dt * kappa * ufl.inner(ufl.grad(p), ufl.grad(q))) * ufl.dx
    L = ufl.inner(traction, v) * ds_load - (alpha * ufl.div(u_old) * q + p_old * q / M) * ufl.dx
    return a, L


def terzaghi(height=1.0, width=0.1, E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=1e-10, load=1e6, ny=32, nx=2,
             times_T=(0.01, 0.05, 0.1, 0.2, 0.5, 1.0), steps_per_decade=20, T_first=1e-4):
    """Terzaghi's consolidation: a laterally confined column (rollers on the sides, fixed base, both impermeable),
    a compressive load on its drained top (p = 0) from t = 0. The undrained response to the load is solved first
    (dt = 0, no drainage condition: the pressure is then uniform, as the closed form's initial state), then backward
    Euler at steps growing geometrically from T_first (steps_per_decade per decade of dimensionless time
    T = c_v t / H^2) and landing on every time of times_T.

    Returns {"T", "t" (s), "depth" (m, below the top, on the centre line), "p" [(n,) Pa per T], "settlement" [m per
    T, downward positive], "p_initial" (Pa), "settlement_initial" (m), "c_v" (m^2/s), "dofs", "steps", "wall_s",
    "fields" (u, p at the last time)}.
    """
    _check("terzaghi", height=height, width=width, E=E, M=M, kappa=kappa, load=load)
    if not 0 < alpha <= 1:
        raise ContinuumError(f"terzaghi: alpha = {alpha!r}: expected a Biot coefficient in (0, 1]")
    if int(ny) < 2 or int(nx) < 1:
        raise ContinuumError(f"terzaghi: ny = {ny!r}, nx = {nx!r}: expected ny >= 2 and nx >= 1 cells")
    t0 = time.perf_counter()
    lam, mu = _lame(E, nu)
    m_d = lam + 2 * mu
    c_v = kappa * M * m_d / (m_d + alpha ** 2 * M)
    msh = dx.rectangle(0.0, 0.0, width, height, int(nx), int(ny), diagonal="crossed")
    W = dx.taylor_hood_space(msh)
    tol = 1e-9 * height
    sides = (lambda x: np.isclose(x[0], 0.0, atol=tol) | np.isclose(x[0], width, atol=tol))
    base = (lambda x: np.isclose(x[1], 0.0, atol=tol))
    top = (lambda x: np.isclose(x[1], height, atol=tol))
    mech = [dx.dirichlet_sub(W, (0, 0), sides, 0.0), dx.dirichlet_sub(W, (0, 1), base, 0.0)]
    drained = mech + [dx.dirichlet_sub(W, (1,), top, 0.0)]
    facets = dx.mesh.locate_entities_boundary(msh, 1, top)
    tags = dx.mesh.meshtags(msh, 1, facets, np.full(len(facets), 1, dtype=np.int32))
    ds_top = ufl.Measure("ds", domain=msh, subdomain_data=tags)(1)
    traction = dx.fem.Constant(msh, np.array([0.0, -load]))
    w_old = dx.fem.Function(W)
    # the sampling line (x = width / 2) and the top's centre
    depth = np.linspace(0.0, height, 4 * int(ny) + 1)
    line = np.column_stack([np.full_like(depth, 0.5 * width), height - depth])

    def sample(w):
        u = w.sub(0).collapse()
        p = w.sub(1).collapse()
        pv = dx.gather_points(dx.evaluate(p, line))
        uy = dx.gather_points(dx.evaluate(u, np.array([[0.5 * width, height]]))[:, 1])
        return pv, -float(uy[0])

    a, L = _forms(W, E, nu, alpha, M, kappa, 0.0, traction, ds_top, w_old)
    w, reason = dx.solve_linear(a, L, mech)
    if reason < 0:
        raise SolverError(f"terzaghi: the undrained solve did not converge (PETSc reason {reason})")
    p_init, s_init = sample(w)
    w_old.x.array[:] = w.x.array
    # steps: geometric from T_first, each output time hit exactly
    targets = sorted(float(T) for T in times_T)
    if not targets or targets[0] <= 0:
        raise ContinuumError(f"terzaghi: times_T = {times_T!r}: expected positive dimensionless times")
    ratio = 10.0 ** (1.0 / steps_per_decade)
    geometric = T_first * ratio ** np.arange(int(np.ceil(np.log(targets[-1] / T_first) / np.log(ratio))) + 1)
    # the geometric steps, less those within a tenth of a step of an output time, which takes their place
    near = np.min(np.abs(np.log(geometric[:, None] / np.array(targets)[None, :])), axis=1) < 0.1 * np.log(ratio)
    marks = np.concatenate([[0.0], np.sort(np.concatenate([geometric[(geometric < targets[-1]) & ~near], targets]))])
    out = {"T": [], "t": [], "p": [], "settlement": []}
    t_scale = height ** 2 / c_v
    dt_c = dx.fem.Constant(msh, 0.0)
    a, L = _forms(W, E, nu, alpha, M, kappa, dt_c, traction, ds_top, w_old)
    steps = 0
    for T_prev, T_next in zip(marks[:-1], marks[1:]):
        dt_c.value = (T_next - T_prev) * t_scale
        w, reason = dx.solve_linear(a, L, drained)
        if reason < 0:
            raise SolverError(f"terzaghi: the step to T = {T_next:.4g} did not converge (PETSc reason {reason})")
        w_old.x.array[:] = w.x.array
        steps += 1
        if T_next in targets:
            pv, sv = sample(w)
            out["T"].append(float(T_next))
            out["t"].append(float(T_next * t_scale))
            out["p"].append(pv)
            out["settlement"].append(sv)
    u_h, p_h = w.sub(0).collapse(), w.sub(1).collapse()
    out.update(depth=depth, p_initial=p_init, settlement_initial=s_init, c_v=c_v, fields={"u": u_h, "p": p_h},
               dofs=int(W.dofmap.index_map.size_global * W.dofmap.index_map_bs), steps=steps,
               wall_s=time.perf_counter() - t0)
    return out
