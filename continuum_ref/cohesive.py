"""A cohesive crack in a linear elastic continuum: the reference that says what a cohesive law *should* give when
the cohesive zone is not small against the crack, so that FDEM's initiation pressures can be judged against the
same law in a continuum instead of against LEFM alone.

The problem: plane strain, a straight pre-set crack of half-length a0 at the centre of a square plate (side
`width`, outer edges fixed or free), uniform pressure p on its faces, and ahead of each tip a cohesive ligament
that carries a closing traction sigma(w) of the local opening w. By symmetry, the quarter x >= 0, y >= 0 is
meshed (gmsh, P2, dolfinx). The elastic body is linear, so the openings on the ligament follow from influence
coefficients (Petersson 1981; Carpinteri's "influence matrix" method): with the ligament ahead of the tip cut
into N segments over a window of length `window`,

    w_i = p a_i + sum_j C_ij t_j,      i = 0 (the tip point x = a0), 1..N (segment mid-points),

a_i the openings under unit face pressure, C_ij those under a unit closing traction on segment j (one LU
factorisation, N + 1 solves), the ligament beyond the window held shut. The nonlinear problem t_j = sigma(w_j)
is then solved by Newton's method with the tip opening w_0 as the control (the load p is an unknown), from
w_0 = 0 through w_0 = w_res, where the tip's damage reaches 1 and the crack starts to run, and beyond.

The law is FDEM's (Munjiza 2004, as docs/physics.md states it), written here again from its definition: this
package never imports fdem. Pre-peak sigma = ft (2x - x^2), x = w / w_peak; then sigma = ft z(D),
D = (w - w_peak) / (w_res - w_peak), z the Evans-Marathe curve (a = 0.63, b = 1.8, c = 6); w_res - w_peak =
GI / (0.38631 ft), so the softening branch absorbs GI. Loading is monotonic (the solver checks that no opening
decreases). `zone_pressure=True` loads the softening part of the zone with p as well (fluid inside the process
zone, FDEM's `enter_joints = "softening"`).
"""
from __future__ import annotations

import math
import time

import numpy as np
import ufl

from . import ContinuumError, SolverError
from . import _dolfinx as dx
from .elasticity import _mesh_graded, _plane_strain

SOFT_A, SOFT_B, SOFT_C = 0.63, 1.8, 6.0


def evans_marathe(D):
    """Munjiza's softening curve z(D) (Evans & Marathe 1968; Munjiza 2004, Sect. 7): z(0) = 1, z(1) = 0."""
    a, b, c = SOFT_A, SOFT_B, SOFT_C
    D = np.clip(D, 0.0, 1.0)
    return ((1.0 - (a + b - 1.0) / (a + b) * np.exp(D * (a + c * b) / ((a + b) * (1.0 - a - b))))
            * (a * (1.0 - D) + b * (1.0 - D) ** c))


def softening_area(n=200001):
    """int_0^1 z(D) dD (trapezoidal; 0.38631)."""
    D = np.linspace(0.0, 1.0, n)
    z = evans_marathe(D)
    return float(np.sum(0.5 * (z[1:] + z[:-1]) * np.diff(D)))


def cohesive_law(w, ft, w_peak, w_res, law="evans_marathe"):
    """Closing traction (Pa) and its derivative (Pa/m) at openings w (m), monotonic loading: pre-peak parabola to
    ft at w_peak, then Evans-Marathe softening to zero at w_res (law "evans_marathe"), or ft held to w_res (law
    "dugdale", Dugdale's strip: the closed forms test the solver), nothing beyond. Shapes follow w."""
    w = np.asarray(w, dtype=float)
    x = w / w_peak
    pre = ft * (2.0 * x - x * x)
    dpre = ft * (2.0 - 2.0 * x) / w_peak
    D = (w - w_peak) / (w_res - w_peak)
    eps = 1e-7
    if law == "dugdale":
        soft, dsoft = np.full_like(w, ft), np.zeros_like(w)
    else:
        soft = ft * evans_marathe(D)
        dsoft = ft * (evans_marathe(D + eps) - evans_marathe(D - eps)) / (2.0 * eps) / (w_res - w_peak)
    sig = np.where(w <= 0.0, 0.0, np.where(w < w_peak, pre, np.where(w < w_res, soft, 0.0)))
    dsig = np.where(w <= 0.0, 0.0, np.where(w < w_peak, dpre, np.where(w < w_res, dsoft, 0.0)))
    return sig, dsig


def _influence(a0, E, nu, width, outer, window, n_seg, degree, radius=0.0, wall_pressure=False):
    """Influence coefficients of the quarter model, the opening points and the dof count: a (N+2,) and C (N+2, N)
    hold the openings at the N+1 points, then the opening at the centre (x = radius) and the crack's volume (m^2),
    under unit face pressure and under a
    unit closing traction on each segment.
    With radius > 0 the crack runs from a borehole wall at r = radius to a0 (the wall pressurised if
    wall_pressure)."""
    import gmsh
    L = 0.5 * width
    seg = window / n_seg
    gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("cohesive")
    geo = gmsh.model.geo
    xs = [radius, a0, a0 + window, L]
    pts = [geo.addPoint(x, 0, 0) for x in xs] + [geo.addPoint(L, L, 0), geo.addPoint(0, L, 0)]
    if radius > 0:
        pts.append(geo.addPoint(0, radius, 0))
        centre = geo.addPoint(0, 0, 0)
        lines = [geo.addLine(pts[i], pts[i + 1]) for i in range(6)]
        lines.append(geo.addCircleArc(pts[6], centre, pts[0]))
    else:
        lines = [geo.addLine(pts[i], pts[(i + 1) % 6]) for i in range(6)]
    geo.addPlaneSurface([geo.addCurveLoop(lines)])
    geo.synchronize()
    # two elements per segment, so that segment ends and mid-points are mesh vertices
    gmsh.model.mesh.setTransfiniteCurve(lines[1], 2 * n_seg + 1)
    gmsh.model.addPhysicalGroup(2, [1], 1)
    for tag, ln in ((1, lines[0]), (2, lines[1]), (3, lines[2]), (5, lines[5])):   # face, window, ligament, x = 0
        gmsh.model.addPhysicalGroup(1, [ln], tag)
    gmsh.model.addPhysicalGroup(1, [lines[3], lines[4]], 4)
    if radius > 0:
        gmsh.model.addPhysicalGroup(1, [lines[6]], 6)                            # the borehole wall
    _mesh_graded(gmsh, [lines[1]], 0.5 * seg, L / 8, 2 * seg, 4 * L / 8, sampling=4 * n_seg)
    msh, _, facets = dx.mesh_from_gmsh(gmsh.model)
    gmsh.finalize()
    if msh.comm.size > 1:
        raise ContinuumError("cohesive_crack: runs on one MPI rank (the influence coefficients are read from local dofs)")

    V = dx.vector_space(msh, degree)
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    sigma = _plane_strain(E, nu)
    ds = dx.facet_measure(msh, facets)
    tol = 1e-9 * width
    bcs = [dx.dirichlet_component(V, 0, lambda x: np.isclose(x[0], 0.0, atol=tol), 0.0),
           dx.dirichlet_component(V, 1, lambda x: np.isclose(x[1], 0.0, atol=tol) & (x[0] > a0 + window - tol), 0.0)]
    if outer == "fixed":
        for comp in (0, 1):
            bcs.append(dx.dirichlet_component(V, comp, lambda x: np.isclose(x[0], L, atol=tol) | np.isclose(x[1], L, atol=tol), 0.0))
    solver = dx.LinearSolver(ufl.inner(sigma(u), ufl.grad(v)) * ufl.dx, bcs, V)

    # the opening points: the tip, then the segment mid-points (all mesh vertices, so P1/P2 dofs)
    xp = np.concatenate([[a0], a0 + (np.arange(n_seg) + 0.5) * seg])
    V1, v1_map = V.sub(1).collapse()
    coords = V1.tabulate_dof_coordinates()
    idx = []
    for x in xp:
        d = np.hypot(coords[:, 0] - x, coords[:, 1])
        k = int(np.argmin(d))
        if d[k] > 1e-6 * seg:
            raise SolverError(f"cohesive_crack: no dof at x = {x!r} on the ligament (nearest {d[k]:.3g} m away)")
        idx.append(v1_map[k])
    idx = np.array(idx)
    # the opening at the crack's centre (or its mouth on the borehole wall)
    d = np.hypot(coords[:, 0] - radius, coords[:, 1])
    centre = v1_map[int(np.argmin(d))]

    # the whole crack's volume (m^2), 4 x the integral of u_y over the quarter's face and window: a linear
    # functional of the dofs
    vol = dx.functional_vector(4.0 * v[1] * ds((1, 2)))

    def openings(uh):
        return np.concatenate([2.0 * uh.x.array[idx], [2.0 * uh.x.array[centre], vol @ uh.x.array]])

    load = v[1] * ds(1)
    if radius > 0 and wall_pressure:
        load = load - ufl.inner(ufl.FacetNormal(msh), v) * ds(6)
    uh, reason = solver.solve(load)
    if reason < 0:
        raise SolverError(f"cohesive_crack: the LU solve failed (PETSc converged reason {reason})")
    a_vec = openings(uh)
    lo = dx.fem.Constant(msh, 0.0)
    hi = dx.fem.Constant(msh, 0.0)
    X = ufl.SpatialCoordinate(msh)
    closing = dx.fem.form(-ufl.conditional(ufl.And(ufl.ge(X[0], lo), ufl.le(X[0], hi)), 1.0, 0.0) * v[1] * ds(2))
    C = np.zeros((n_seg + 3, n_seg))
    for j in range(n_seg):
        lo.value, hi.value = a0 + j * seg, a0 + (j + 1) * seg
        uh, reason = solver.solve(closing)
        if reason < 0:
            raise SolverError(f"cohesive_crack: the LU solve failed (PETSc converged reason {reason})")
        C[:, j] = openings(uh)
    return a_vec, C, xp, V.dofmap.index_map.size_global * V.dofmap.index_map_bs


def cohesive_crack(a0=0.44, E=10e9, nu=0.25, ft=3e6, GI=93.75, width=16.0, outer="fixed", window=None,
                   n_segments=None, zone_pressure=False, peak_opening=None, tip_opening_max=1.5, n_steps=150, degree=2,
                   radius=0.0, wall_pressure=False, law="evans_marathe", stop_volume=None):
    """The pressurised cohesive crack (module docstring). Lengths in m, E, ft, pressures in Pa, GI in J/m^2.

    window: the ligament length ahead of the tip that may open (default 8 l_cz, l_cz = (pi/8) E' GI / ft^2);
    n_segments: its segments (default: segments of l_cz / 20); peak_opening: w_peak (m, default a thousandth of the
    softening opening: the rigid pre-peak limit of FDEM's pf -> infinity); tip_opening_max: the control runs to this
    multiple of w_res, or until the crack's volume passes stop_volume (m^2, if given); n_steps: its increments.

    radius > 0: the crack runs from a borehole wall at that radius to a0 (the tip's distance from the centre),
    the wall pressurised too if wall_pressure. law: "evans_marathe" (FDEM's) or "dugdale" (ft held to w_res =
    GI / ft; its closed forms test the solver).

    Returns "path", arrays along the tip-opening control: "w_tip" (m, the opening at x = a0), "p" (Pa),
    "volume" (m^2, the whole crack's), "w_centre" (m, the opening at the centre, or the mouth), "advance" (m, from a0 to the farthest point at D = 1: the D = 1 tip) and
    "zone_length" (m, from the D = 1 tip, or a0, to the farthest point past its peak); "p_at_tip_break" (p when
    the opening at a0 reaches w_res, the pre-set tip's D = 1), "zone_length_at_tip_break", "p_peak", "p_lefm"
    (Pa, Griffith's sqrt(E' GI / (pi a0)) of the infinite plate, for scale only), "l_cz", "w_peak", "w_res",
    "unloading" (the largest decrease of any opening along the path over w_res: 0 when loading is monotonic, as
    the law assumes), "n_segments", "segment" (its length, m), "x" (m, the tip and the segment mid-points) and
    "w_last" (m, their openings at the end of the path), "dofs" and "wall_s".
    """
    for name, v in (("a0", a0), ("E", E), ("ft", ft), ("GI", GI), ("width", width)):
        if not v > 0:
            raise ContinuumError(f"cohesive_crack: {name} = {v!r}: expected a positive number")
    if not -1 < nu < 0.5:
        raise ContinuumError(f"cohesive_crack: nu = {nu!r}: expected a number in (-1, 0.5)")
    if law not in ("evans_marathe", "dugdale"):
        raise ContinuumError(f"cohesive_crack: law = {law!r}: expected 'evans_marathe' or 'dugdale'")
    if outer not in ("fixed", "free"):
        raise ContinuumError(f"cohesive_crack: outer = {outer!r}: expected 'fixed' or 'free'")
    t0 = time.perf_counter()
    Ep = E / (1 - nu ** 2)
    l_cz = math.pi / 8 * Ep * GI / ft ** 2
    window = window or 8 * l_cz
    n_seg = int(n_segments or math.ceil(window / (l_cz / 20)))
    if a0 + window > 0.45 * width:
        raise ContinuumError(f"cohesive_crack: window = {window!r}: the ligament window must end inside the plate "
                             f"(a0 + window below 0.45 width = {0.45 * width:g} m)")
    soft = GI / ((softening_area() if law == "evans_marathe" else 1.0) * ft)
    w_peak = peak_opening if peak_opening is not None else 1e-3 * soft
    w_res = w_peak + soft
    if not 0.0 <= radius < a0:
        raise ContinuumError(f"cohesive_crack: radius = {radius!r}: expected 0 (a line crack) or a borehole radius below a0")
    a_all, C_all, xp, dofs = _influence(a0, E, nu, width, outer, window, n_seg, degree, radius, wall_pressure)

    n = n_seg + 1
    a_vec, C = a_all[:n], C_all[:n]
    (a_centre, a_vol), (C_centre, C_vol) = a_all[n:], C_all[n:]

    def tractions(w, p):
        """The closing tractions t on the segments (Pa), dsigma/dw, and where p acts inside the zone (0/1)."""
        sig, dsig = cohesive_law(w[1:], ft, w_peak, w_res, law)
        chi = (w[1:] > w_peak).astype(float) if zone_pressure else np.zeros(n_seg)
        return sig - p * chi, dsig, chi

    def residual(w, p):
        t, dsig, chi = tractions(w, p)
        return w - p * a_vec - C @ t, dsig, chi

    w = np.zeros(n)
    p = 0.0
    path = {"w_tip": [0.0], "p": [0.0], "zone_length": [0.0], "advance": [0.0], "volume": [0.0], "w_centre": [0.0]}
    sols = [(w.copy(), p)]
    p_break = zone_break = None
    worst_unloading = 0.0
    # geometric increments through the pre-peak and the first softening, where the law is stiffest, then even ones
    targets = np.unique(np.concatenate([np.geomspace(0.05 * w_peak, 0.02 * w_res, 40),
                                        np.linspace(0.02 * w_res, tip_opening_max * w_res, n_steps + 1)]))
    for target in targets:
        # start from the secant extrapolation of the last two solutions
        if len(sols) >= 2:
            (w1, p1), (w2, p2) = sols[-2], sols[-1]
            f = (target - w2[0]) / (w2[0] - w1[0])
            w, p = w2 + f * (w2 - w1), p2 + f * (p2 - p1)
        else:
            w, p = sols[-1][0] * 0.0, target / a_vec[0]
            w = target / a_vec[0] * a_vec
        w[0] = target
        # Newton on y = (w_1..w_N, p) with w_0 = target, backtracking on the residual norm
        R, dsig, chi = residual(w, p)
        norm = np.max(np.abs(R))
        for it in range(100):
            J = np.eye(n) - np.hstack([np.zeros((n, 1)), C * dsig[None, :]])
            J[:, 0] = -a_vec + C @ chi            # column 0 now stands for p (w_0 is fixed)
            dy = np.linalg.solve(J, -R)
            lam = 1.0
            while True:
                w_try, p_try = w.copy(), p + lam * dy[0]
                w_try[1:] += lam * dy[1:]
                R_try, dsig_try, chi_try = residual(w_try, p_try)
                if np.max(np.abs(R_try)) < norm or lam < 1e-4:
                    break
                lam *= 0.5
            w, p, R, dsig, chi = w_try, p_try, R_try, dsig_try, chi_try
            norm = np.max(np.abs(R))
            if norm < 1e-9 * w_peak:
                break
        else:
            raise SolverError(f"cohesive_crack: Newton did not converge at tip opening {target:.4g} m "
                              f"(|R| = {norm:.3g} m): make n_steps larger")
        worst_unloading = max(worst_unloading, float(np.max(sols[-1][0] - w)) / w_res)
        sols = [sols[-1], (w.copy(), p)]
        past = np.flatnonzero(w[1:] > w_peak)
        gone = np.flatnonzero(w[1:] >= w_res)
        advance = float(xp[1 + gone.max()] - a0) if len(gone) else 0.0
        zone = float(xp[1 + past.max()] - a0) - advance if len(past) else 0.0
        if w[-1] > w_peak:
            raise SolverError(f"cohesive_crack: the cohesive zone reached the end of the window ({window:g} m) at tip "
                              f"opening {target:.4g} m: make the window longer")
        path["w_tip"].append(float(target))
        path["p"].append(float(p))
        path["zone_length"].append(zone)
        t, _, _ = tractions(w, p)
        path["volume"].append(float(p * a_vol + C_vol @ t))
        path["w_centre"].append(float(p * a_centre + C_centre @ t))
        path["advance"].append(advance)
        if p_break is None and target >= w_res:
            # linear between this increment and the last, to the tip opening w_res
            f = (w_res - path["w_tip"][-2]) / (target - path["w_tip"][-2])
            p_break = path["p"][-2] + f * (path["p"][-1] - path["p"][-2])
            zone_break = zone
        if stop_volume is not None and path["volume"][-1] >= stop_volume:
            break
    out = {k: np.array(v) for k, v in path.items()}
    return {"path": out, "p_at_tip_break": p_break, "p_peak": float(out["p"].max()), "zone_length_at_tip_break": zone_break,
            "p_lefm": math.sqrt(Ep * GI / (math.pi * a0)), "l_cz": l_cz, "w_res": w_res, "w_peak": w_peak,
            "unloading": worst_unloading, "n_segments": n_seg, "segment": window / n_seg, "x": xp, "w_last": w.copy(),
            "dofs": dofs, "wall_s": time.perf_counter() - t0}
