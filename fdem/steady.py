"""Steady flow in a rigid crack network with a free surface: a direct sparse solve of the nodal mass
balance (Kirchhoff's law with the cubic-law conductances and gravity), iterated on the wet set.

The steady state of the paper's explicit scheme (Eqs. 2-9) has Q = 0 at every free node: in wet nodes
(s = 1, p >= 0) the flows balance; dry nodes (s = 0) pass no flow, because fs(0) = 0 closes every
path whose upstream node is dry. The iteration removes wet nodes whose pressure comes out negative
and restores dry nodes that a wet neighbour would flow into, until the wet set stops changing.
Seepage-face nodes hold p = 0 while they drain and are released when they would draw fluid in.
It is how Example 1 reaches steady state in a fraction of a second instead of ~1e9 explicit steps.
"""
from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import spsolve

from .errors import NumericalError
from .kernels.fluid import cubic_law_conductance


def kirchhoff_solve(n, f0, f1, k, grav, fixed, p_fixed):
    """Solve sum_j k_ij (p_i - p_j + grav_ij) = 0 at free nodes; grav (nc,) = rho g (y0 - y1). Returns p (n,).

    Components without a fixed node are singular and come back as NaN.
    """
    free = ~fixed
    A = coo_matrix((np.ones(len(f0)), (f0, f1)), shape=(n, n))
    ncomp, label = connected_components(A, directed=False)
    anchored = np.zeros(ncomp, dtype=bool)
    anchored[np.unique(label[fixed])] = True
    solvable = free & anchored[label]
    idx = -np.ones(n, dtype=np.int64)
    idx[solvable] = np.arange(solvable.sum())
    rows, cols, vals = [], [], []
    rhs = np.zeros(solvable.sum())
    for a, b, sgn in ((f0, f1, 1.0), (f1, f0, -1.0)):
        ia = idx[a]
        use = ia >= 0
        rows.append(ia[use]); cols.append(ia[use]); vals.append(k[use])
        ib = idx[b]
        both = use & (ib >= 0)
        rows.append(ia[both]); cols.append(ib[both]); vals.append(-k[both])
        fixed_b = use & fixed[b]
        np.add.at(rhs, ia[fixed_b], k[fixed_b] * p_fixed[b[fixed_b]])
        np.add.at(rhs, ia[use], -sgn * k[use] * grav[use])
    p = np.full(n, np.nan)
    p[fixed] = p_fixed[fixed]
    if solvable.any():
        M = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(solvable.sum(), solvable.sum())).tocsc()
        p[solvable] = spsolve(M, rhs)
    return p


def solve_steady(sim, max_iter=1000):
    """Steady state of the rigid network of sim's fluid effect; fills p, s, m and returns a result dict."""
    fl = sim.effect("fluid_flow")
    fl.apply_boundaries(sim, 0.0)
    fl.refresh(sim)
    n = len(fl.p)
    on = fl.crack_in_network
    f0, f1 = fl.crack_f0[on], fl.crack_f1[on]
    k = cubic_law_conductance(fl.crack_aperture[on], fl.crack_length[on], fl.mu)
    grav = fl.rho_g * (fl.y[f0] - fl.y[f1])
    held = fl.bc_kind == 1
    seep = fl.bc_kind == 2
    wet = fl.in_network.copy()
    seep_on = seep.copy()
    pref = max(fl.bc_p.max(initial=0.0), 1.0)
    seen = set()
    cycle = False

    def solve(wet, seep_on):
        fixed = (held | (seep & seep_on)) & wet
        use = wet[f0] & wet[f1]
        p = kirchhoff_solve(n, f0[use], f1[use], k[use], grav[use], fixed, np.where(held, fl.bc_p, 0.0))
        q = k[use] * (p[f0[use]] - p[f1[use]] + grav[use])   # flow 0 -> 1
        net_in = np.zeros(n)
        np.add.at(net_in, f1[use], q)
        np.add.at(net_in, f0[use], -q)
        return p, fixed, net_in

    for it in range(max_iter):
        # drying to a fixed point: the wet set only shrinks, so this ends
        while True:
            p, fixed, net_in = solve(wet, seep_on)
            newly_dry = wet & ~fixed & ((p < -1e-9 * pref) | np.isnan(p))
            release = seep & seep_on & wet & (net_in < 0)   # a seepage node drains only
            if not newly_dry.any() and not release.any():
                break
            seep_on[release] = False
            wet[release | newly_dry] = False
        # a dry node that a wet neighbour would flow into becomes wet again
        pw = np.where(wet, np.nan_to_num(p), 0.0)
        into1 = wet[f0] & ~wet[f1] & (pw[f0] + grav > 0) & fl.in_network[f1]
        into0 = wet[f1] & ~wet[f0] & (pw[f1] - grav > 0) & fl.in_network[f0]
        rewet = np.zeros(n, dtype=bool)
        rewet[f1[into1]] = True
        rewet[f0[into0]] = True
        rewet &= ~wet
        key = wet.tobytes() + seep_on.tobytes()
        if not rewet.any():
            break
        if key in seen:
            cycle = True   # the free surface alternates between neighbouring nodes: keep this (drained) state
            break
        seen.add(key)
        wet[rewet] = True
        seep_on[rewet & seep] = True
    else:
        raise NumericalError(f"steady network solve: the wet set did not settle in {max_iter} iterations; "
                             f"the free surface oscillates between nodes", entity="fluid network",
                             cause="free-surface iteration not converged")
    p = np.where(wet & ~np.isnan(p), np.maximum(p, 0.0), 0.0)
    fl.p[:] = p
    fl.s[:] = np.where(wet, 1.0, 0.0)
    fl.refresh(sim)
    fl.e[:] = fl.V * (fl.s - 1.0 + fl.p / fl.Kw)
    fl.Vprev[:] = fl.V
    fl.mass0 = fl.stored()
    # boundary fluxes of the converged solve (edges between wet nodes only: dry nodes pass nothing)
    use = wet[f0] & wet[f1]
    pp = np.nan_to_num(p)
    q = k[use] * (pp[f0[use]] - pp[f1[use]] + grav[use])
    q_all = np.zeros(n)
    np.add.at(q_all, f1[use], q)
    np.add.at(q_all, f0[use], -q)
    bnodes = fl.in_network & (fl.bc_kind > 0) & wet
    supplied = -q_all[bnodes]   # positive: the boundary node feeds the network
    inflow = float(supplied[supplied > 0].sum())
    outflow = float(-supplied[supplied < 0].sum())
    interior = fl.in_network & (fl.bc_kind == 0) & wet
    residual = float(np.abs(q_all[interior]).max(initial=0.0))
    return {"iterations": it + 1, "inflow": inflow, "outflow": outflow,
            "balance_error": abs(inflow - outflow) / max(inflow, 1e-300), "max_interior_residual": residual,
            "wet_nodes": int(wet.sum()), "free_surface_cycle": cycle, "seepage_nodes_draining": int((seep & seep_on & wet).sum())}
