"""Seepage references: the 1D lubrication (pressure-diffusion) equation along a crack, and steady
unconfined flow through a rectangular dam by the Baiocchi transformation (a variational inequality
solved with PETSc's SNES VI solver).
"""
from __future__ import annotations

import time

import numpy as np
import ufl

from . import ContinuumError, SolverError
from . import _dolfinx as dx


def crack_diffusion(length=1.0, aperture=3e-5, bulk_modulus=2.2e9, viscosity=1e-3, p0=9.5e6, T=(0.1, 0.3, 0.5),
                    n=40, steps_per_unit_T=200, scheme="cn"):
    """(a/Kw) dp/dt = d/dx (a^3/(12 mu) dp/dx) on [0, l], p = p0 at x = 0, sealed at x = l, p(x, 0) = 0.

    scheme: "be" (backward Euler) or "cn" (Crank-Nicolson). Returns {"x": (n+1,), "T": [...],
    "p": [(n+1,) per T], "t": [...], "wall_s"}; x is the distance from the inlet (m), p in Pa.
    """
    for name, v in (("length", length), ("aperture", aperture), ("bulk_modulus", bulk_modulus), ("viscosity", viscosity)):
        if not v > 0:
            raise ContinuumError(f"crack_diffusion: {name} = {v!r}: expected a positive number")
    if scheme not in ("be", "cn"):
        raise ContinuumError(f"crack_diffusion: scheme = {scheme!r}: expected 'be' or 'cn'")
    t0 = time.perf_counter()
    D = bulk_modulus * aperture ** 2 / (12.0 * viscosity)
    msh = dx.interval(n, length)
    V = dx.scalar_space(msh)
    p, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    p_old = dx.fem.Function(V)
    theta = 1.0 if scheme == "be" else 0.5
    dT = 1.0 / steps_per_unit_T
    dt = dT * length ** 2 / D
    k = dx.fem.Constant(msh, dt * D)
    a = p * v * ufl.dx + theta * k * ufl.inner(ufl.grad(p), ufl.grad(v)) * ufl.dx
    L = p_old * v * ufl.dx
    if theta < 1.0:
        L = L - (1 - theta) * k * ufl.inner(ufl.grad(p_old), ufl.grad(v)) * ufl.dx
    bc = dx.dirichlet(V, lambda x: np.isclose(x[0], 0.0), p0)
    import dolfinx.fem.petsc as fp
    A = fp.assemble_matrix(dx.fem.form(a), bcs=[bc])
    A.assemble()
    from petsc4py import PETSc
    ksp = PETSc.KSP().create(msh.comm)
    ksp.setOperators(A)
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    Lf = dx.fem.form(L)
    b = fp.create_vector(Lf)
    ph = dx.fem.Function(V)
    out_T, out_p, out_t = [], [], []
    step = 0
    n_own = dx.owned(V)
    coords = dx.gather(dx.dof_coordinates(V)[:n_own, 0])     # every rank sees the whole line (MPI)
    order = np.argsort(coords)
    for Tt in sorted(T):
        target = int(round(Tt / dT))
        while step < target:
            with b.localForm() as bl:
                bl.set(0.0)
            fp.assemble_vector(b, Lf)
            fp.apply_lifting(b, [dx.fem.form(a)], [[bc]])
            b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
            fp.set_bc(b, [bc])
            ksp.solve(b, ph.vector)
            if ksp.getConvergedReason() < 0:
                raise SolverError(f"crack_diffusion: KSP did not converge (reason {ksp.getConvergedReason()})")
            ph.x.scatter_forward()
            p_old.x.array[:] = ph.x.array
            step += 1
        out_T.append(step * dT)
        out_t.append(step * dt)
        out_p.append(dx.gather(ph.x.array[:n_own])[order])
    return {"x": coords[order], "T": out_T, "t": out_t, "p": out_p, "wall_s": time.perf_counter() - t0, "fields": {"pressure": ph},
            "n": n, "steps_per_unit_T": steps_per_unit_T, "scheme": scheme, "diffusivity": D}


def dam(B=8.0, H=4.0, h1=4.0, h2=1.0, conductivity=1.0, n=64):
    """Steady unconfined seepage through a rectangular dam (Baiocchi): w >= 0, -lap w + 1 = 0 where w > 0.

    Dirichlet data: w = (h1 - y)^2 / 2 at x = 0; (h2 - y)^2 / 2 for y <= h2, 0 above, at x = B;
    h1^2/2 - (h1^2 - h2^2) x / (2B) at y = 0; 0 at y = H. n cells along the height (n B / H along x).
    Returns the free surface {"x", "h"}, the exit height on the seepage face, the discharge per unit
    width (conductivity x m^2/s per (m/s)), the nodal w and pressure head, and solver figures.
    """
    if not (0 <= h2 < h1 <= H):
        raise ContinuumError(f"dam: h1 = {h1!r}, h2 = {h2!r}, H = {H!r}: expected 0 <= h2 < h1 <= H")
    if not B > 0 or not conductivity > 0:
        raise ContinuumError(f"dam: B = {B!r}, conductivity = {conductivity!r}: expected positive numbers")
    t0 = time.perf_counter()
    nx = int(round(n * B / H))
    msh = dx.rectangle(0.0, 0.0, B, H, nx, n, diagonal="right")
    V = dx.scalar_space(msh)
    w = dx.fem.Function(V)
    g = dx.fem.Function(V)

    def data(x):
        X, Y = x[0], x[1]
        out = np.zeros_like(X)
        left = np.isclose(X, 0.0)
        right = np.isclose(X, B)
        bottom = np.isclose(Y, 0.0)
        out[left] = 0.5 * np.maximum(h1 - Y[left], 0.0) ** 2
        out[right] = 0.5 * np.maximum(h2 - Y[right], 0.0) ** 2
        out[bottom] = 0.5 * h1 ** 2 - (h1 ** 2 - h2 ** 2) * X[bottom] / (2 * B)
        return out

    g.interpolate(data)
    bc = dx.dirichlet(V, lambda x: np.isclose(x[0], 0) | np.isclose(x[0], B) | np.isclose(x[1], 0) | np.isclose(x[1], H), g)
    v = ufl.TestFunction(V)
    F = ufl.inner(ufl.grad(w), ufl.grad(v)) * ufl.dx + dx.fem.Constant(msh, 1.0) * v * ufl.dx
    its, reason = dx.solve_vi(F, w, [bc], lower=0.0)
    if reason < 0:
        raise SolverError(f"dam: SNES vinewtonrsls did not converge (reason {reason}, {its} iterations)")
    n_own = dx.owned(V)
    xy = dx.gather(dx.dof_coordinates(V)[:n_own])     # every rank post-processes the whole field (MPI)
    wv = dx.gather(w.x.array[:n_own])
    # the free surface: in each column of nodes, the top of {w > 0}
    cols = np.unique(np.round(xy[:, 0], 12))
    hx = []
    tol = 1e-12 * h1 ** 2
    for xc in cols:
        sel = np.isclose(xy[:, 0], xc)
        ys, ws = xy[sel, 1], wv[sel]
        o = np.argsort(ys)
        ys, ws = ys[o], ws[o]
        wet = np.flatnonzero(ws > tol)
        if len(wet) == 0:
            hx.append(0.0)
            continue
        top = wet.max()
        # w ~ (h - y)^2 / 2 near the free surface: extrapolate the last wet node to w = 0
        if top + 1 < len(ys) and top >= 1 and ws[top - 1] > ws[top]:
            r = np.sqrt(ws[top] / ws[top - 1])
            dy = ys[top] - ys[top - 1]
            hx.append(ys[top] + dy * r / (1 - r) if r < 1 else ys[top])
        else:
            hx.append(ys[top])
    cols, hx = np.array(cols), np.array(hx)
    # discharge: q = -k dw/dx(x, 0) for every x (Baiocchi). Measured from the interior field: the slopes
    # of w along the first two rows above the base, extrapolated to y = 0 (Richardson, O(dy^2))
    dy = H / n
    slopes = []
    for row in (1, 2):
        sel = np.isclose(xy[:, 1], row * dy)
        xb, wb = xy[sel, 0], wv[sel]
        mid = (xb > 0.25 * B) & (xb < 0.75 * B)
        slopes.append(np.polyfit(xb[mid], wb[mid], 1)[0])
    discharge = -conductivity * (2.0 * slopes[0] - slopes[1])
    exact = conductivity * (h1 ** 2 - h2 ** 2) / (2 * B)
    # linear extrapolation of the free surface from the last interior columns to x = B
    c = np.polyfit(cols[-4:-1], hx[-4:-1], 1)
    exit_height = float(np.polyval(c, B))
    return {"free_surface": {"x": cols.tolist(), "h": hx.tolist()}, "exit_height": exit_height, "fields": {"baiocchi_w": w},
            "discharge": float(discharge), "discharge_exact": float(exact), "w": wv, "coordinates": xy,
            "snes_iterations": int(its), "snes_reason": int(reason), "cells": (nx, n),
            "wall_s": time.perf_counter() - t0}
