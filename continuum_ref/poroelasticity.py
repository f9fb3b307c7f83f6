"""Quasi-static linear poroelasticity (Biot 1941) in plane strain, by mixed finite elements: displacement P2 and pore
pressure P1 (Taylor-Hood, inf-sup stable, so no pressure oscillation at the undrained start), the variable-step
BDF2 in time (second order; `scheme="euler"`: backward Euler, first order), one LU solve per step.

    div(sigma'(u) - alpha p I) = 0,            sigma' = lambda tr(eps) I + 2 mu eps (drained, tension positive)
    (1/M) dp/dt + alpha d(div u)/dt - div(kappa grad p) = 0,      kappa = k / mu_f

References: Biot (1941); Wang (2000), Theory of Linear Poroelasticity; the closed forms are in
verification/analytical/poroelastic.py.
"""
from __future__ import annotations

import math
import time

import numpy as np
import ufl

from . import ContinuumError, SolverError
from . import _dolfinx as dx


def _check(name, alpha, cells, **values):
    """Refuse a non-positive size or modulus, a Biot coefficient outside (0, 1] and too few cells, by name.
    cells: {name: (given, fewest)}."""
    for k, v in values.items():
        if not (isinstance(v, (int, float)) and v > 0):
            raise ContinuumError(f"{name}: {k} = {v!r}: expected a positive number")
    if not 0 < alpha <= 1:
        raise ContinuumError(f"{name}: alpha = {alpha!r}: expected a Biot coefficient in (0, 1]")
    if any(int(n) < fewest for n, fewest in cells.values()):
        given = ", ".join(f"{k} = {n!r}" for k, (n, _) in cells.items())
        wanted = " and ".join(f"{k} >= {fewest}" for k, (_, fewest) in cells.items())
        raise ContinuumError(f"{name}: {given}: expected {wanted} cells")


def _lame(E, nu):
    if not 0.0 <= nu < 0.5:
        raise ContinuumError(f"poroelasticity: poisson_ratio = {nu!r}: expected a number in [0, 0.5)")
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def _eps(w):
    return ufl.sym(ufl.grad(w))


def _total_stress(u, p, E, nu, alpha):
    """sigma' - alpha p I (tension positive, p compression positive)."""
    lam, mu = _lame(E, nu)
    return lam * ufl.tr(_eps(u)) * ufl.Identity(2) + 2 * mu * _eps(u) - alpha * p * ufl.Identity(2)


def _forms(W, E, nu, alpha, M, kappa, dt, traction, ds_load, w_old):
    """Bilinear and linear forms of one backward-Euler step of length dt (dt = 0: the undrained response);
    traction None: no load on the boundary (a prescribed displacement loads it)."""
    (u, p), (v, q) = ufl.TrialFunctions(W), ufl.TestFunctions(W)
    u_old, p_old = ufl.split(w_old)
    a = ufl.inner(_total_stress(u, p, E, nu, alpha), _eps(v)) * ufl.dx \
        - (alpha * ufl.div(u) * q + p * q / M + dt * kappa * ufl.inner(ufl.grad(p), ufl.grad(q))) * ufl.dx
    L = -(alpha * ufl.div(u_old) * q + p_old * q / M) * ufl.dx
    if traction is not None:
        L = L + ufl.inner(traction, v) * ds_load
    return a, L


def _marks(times_T, T_first, steps_per_decade, name, scheme):
    """0, T_first, then steps growing geometrically, each output time of times_T hit exactly. Backward Euler: the
    geometric steps from T_first, a step closer to an output time than a tenth of a step giving way to it. BDF2: each
    stretch between output times cut into equal ratios, no larger than the nominal one, so that no step outgrows the
    one before by much more than the nominal ratio (BDF2's zero-stability, _bdf2)."""
    targets = sorted(float(T) for T in times_T)
    if not targets or targets[0] <= 0:
        raise ContinuumError(f"{name}: times_T = {times_T!r}: expected positive dimensionless times")
    ratio = 10.0 ** (1.0 / steps_per_decade)
    if scheme == "bdf2":
        marks, start = [0.0, T_first], T_first
        for T in (T for T in targets if T > T_first):
            n = max(1, int(math.ceil(math.log(T / start) / math.log(ratio) - 0.1)))
            marks += [start * (T / start) ** (k / n) for k in range(1, n)] + [T]
            start = T
        return targets, np.array(marks)
    geometric = T_first * ratio ** np.arange(int(np.ceil(np.log(targets[-1] / T_first) / np.log(ratio))) + 1)
    # the geometric steps, less those within a tenth of a step of an output time, which takes their place
    near = np.min(np.abs(np.log(geometric[:, None] / np.array(targets)[None, :])), axis=1) < 0.1 * np.log(ratio)
    return targets, np.concatenate([[0.0], np.sort(np.concatenate([geometric[(geometric < targets[-1]) & ~near],
                                                                   targets]))])


SCHEMES = ("bdf2", "euler")


def _bdf2(dt, dt_prev):
    """One step of the variable-step BDF2 (Hairer & Wanner, Solving ODEs II, Sect. III.5) written as a backward-Euler
    step: (dt_eff, c1, c2) with y_new - (c1 y_n - c2 y_{n-1}) = dt_eff f(y_new); dt_prev None (the first step, no
    earlier state): backward Euler, (dt, 1, 0)."""
    if dt_prev is None:
        return dt, 1.0, 0.0
    w = dt / dt_prev
    if not w < 1.0 + math.sqrt(2.0):      # zero-stability of the variable-step BDF2 (Grigorieff 1983)
        raise ContinuumError(f"poroelasticity: a step {w:.3g} times the one before: expected less than 1 + sqrt(2) "
                             "for BDF2 (fewer output times close together, or scheme = 'euler')")
    return dt * (1.0 + w) / (1.0 + 2.0 * w), (1.0 + w) ** 2 / (1.0 + 2.0 * w), w * w / (1.0 + 2.0 * w)


def _steps(marks, t_scale, scheme, name):
    """Each step through the dimensionless marks (T): (T_next, dt_eff (s), c1, c2), the history the step's storage
    term reads being c1 w_n - c2 w_{n-1} (_bdf2; backward Euler: 1, 0)."""
    if scheme not in SCHEMES:
        raise ContinuumError(f"{name}: scheme = {scheme!r}: expected one of {', '.join(SCHEMES)}")
    dt_prev = None
    for T_prev, T_next in zip(marks[:-1], marks[1:]):
        dt = (T_next - T_prev) * t_scale
        yield (T_next, *(_bdf2(dt, dt_prev) if scheme == "bdf2" else (dt, 1.0, 0.0)))
        dt_prev = dt


class _History:
    """The two last solutions' arrays, and the step's history c1 w_n - c2 w_{n-1} written into w_old."""

    def __init__(self, w_old):
        self.w_old, self.now, self.before = w_old, w_old.x.array.copy(), None

    def set(self, c1, c2):
        self.w_old.x.array[:] = self.now if c2 == 0.0 else c1 * self.now - c2 * self.before

    def push(self, w):
        self.before, self.now = self.now, w.x.array.copy()


def _march(a, L, bcs, dt_c, w_old, marks, targets, t_scale, name, record, scheme):
    """The time steps (_steps) through the dimensionless marks (T), dt_c set to each step's effective length in s,
    w_old (holding the start) to its history, record(T, t, w) at every target time; returns (the last solution, the
    number of steps)."""
    steps, w, hist = 0, None, _History(w_old)
    for T_next, dt, c1, c2 in _steps(marks, t_scale, scheme, name):
        dt_c.value = dt
        hist.set(c1, c2)
        w, reason = dx.solve_linear(a, L, bcs, factor="mumps")
        if reason < 0:
            raise SolverError(f"{name}: the step to T = {T_next:.4g} did not converge (PETSc reason {reason})")
        hist.push(w)
        steps += 1
        if T_next in targets:
            record(float(T_next), float(T_next * t_scale), w)
    return w, steps


def terzaghi(height=1.0, width=0.1, E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=1e-10, load=1e6, ny=32, nx=2,
             times_T=(0.01, 0.05, 0.1, 0.2, 0.5, 1.0), steps_per_decade=20, T_first=1e-4, scheme="bdf2"):
    """Terzaghi's consolidation: a laterally confined column (rollers on the sides, fixed base, both impermeable),
    a compressive load on its drained top (p = 0) from t = 0. The undrained response to the load is solved first
    (dt = 0, no drainage condition: the pressure is then uniform, as the closed form's initial state), then `scheme`
    (SCHEMES: BDF2 after a first backward-Euler step, or backward Euler throughout) at steps growing geometrically
    from T_first (steps_per_decade per decade of dimensionless time T = c_v t / H^2) and landing on every time of
    times_T.

    Returns {"T", "t" (s), "depth" (m, below the top, on the centre line), "p" [(n,) Pa per T], "settlement" [m per
    T, downward positive], "p_initial" (Pa), "settlement_initial" (m), "c_v" (m^2/s), "dofs", "steps", "wall_s",
    "fields" (u, p at the last time)}.
    """
    _check("terzaghi", alpha, {"ny": (ny, 2), "nx": (nx, 1)}, height=height, width=width, E=E, M=M, kappa=kappa,
           load=load)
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
    # MUMPS: PETSc's own LU meets a zero pivot in this saddle-point system on fine meshes (64 cells)
    w, reason = dx.solve_linear(a, L, mech, factor="mumps")
    if reason < 0:
        raise SolverError(f"terzaghi: the undrained solve did not converge (PETSc reason {reason})")
    p_init, s_init = sample(w)
    w_old.x.array[:] = w.x.array
    # steps: geometric from T_first, each output time hit exactly
    targets, marks = _marks(times_T, T_first, steps_per_decade, "terzaghi", scheme)
    out = {"T": [], "t": [], "p": [], "settlement": []}
    t_scale = height ** 2 / c_v
    dt_c = dx.fem.Constant(msh, 0.0)
    a, L = _forms(W, E, nu, alpha, M, kappa, dt_c, traction, ds_top, w_old)

    def record(T, t, w):
        pv, sv = sample(w)
        out["T"].append(T)
        out["t"].append(t)
        out["p"].append(pv)
        out["settlement"].append(sv)

    w, steps = _march(a, L, drained, dt_c, w_old, marks, targets, t_scale, "terzaghi", record, scheme)
    u_h, p_h = w.sub(0).collapse(), w.sub(1).collapse()
    out.update(depth=depth, p_initial=p_init, settlement_initial=s_init, c_v=c_v, fields={"u": u_h, "p": p_h},
               dofs=int(W.dofmap.index_map.size_global * W.dofmap.index_map_bs), steps=steps,
               wall_s=time.perf_counter() - t0)
    return out


def mandel(a=1.0, b=1.0, E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=1e-10, force=1e6, nx=32, ny=32,
           times_T=(0.01, 0.05, 0.1, 0.2, 0.5, 1.0), steps_per_decade=20, T_first=1e-4, scheme="bdf2"):
    """Mandel's problem on the quarter 0 <= x <= a, 0 <= y <= b of the specimen: symmetry on x = 0 and y = 0
    (impermeable), the side x = a free and drained (p = 0), the plate y = b rigid, frictionless and impermeable,
    pressing with the force `force` (N per m, on the quarter's half-width a: 2F on the whole plate).

    The rigid plate: its displacement U is uniform and unknown, the plate's total force is prescribed. Each step
    solves twice with one factorisation, U = 0 with the history and U = 1 without it, and combines them so that
    the plate's force, the consistent reaction of the plate's dofs (virtual work with a lifting of u_y = 1 on the
    plate), is -force. The undrained response is solved first (dt = 0, no drainage condition), then `scheme` (as
    terzaghi's) at steps growing geometrically in T = c t / a^2 (c Mandel's consolidation coefficient) and landing
    on times_T.

    Returns {"T", "t" (s), "x" (m, along y = 0), "p" [(n,) Pa per T], "p_centre" [Pa per T], "plate_u" [m per T,
    negative: compressed], "p_initial" ((n,) Pa), "plate_u_initial" (m), "c" (m^2/s), "dofs", "steps", "wall_s",
    "fields"}.
    """
    _check("mandel", alpha, {"nx": (nx, 2), "ny": (ny, 1)}, a=a, b=b, E=E, M=M, kappa=kappa, force=force)
    t0 = time.perf_counter()
    lam, mu = _lame(E, nu)
    K = lam + 2.0 * mu / 3.0
    K_u = K + alpha ** 2 * M
    B = alpha * M / K_u
    nu_u = (3.0 * K_u - 2.0 * mu) / (2.0 * (3.0 * K_u + mu))
    c = 2.0 * kappa * B ** 2 * mu * (1.0 - nu) * (1.0 + nu_u) ** 2 / (9.0 * (1.0 - nu_u) * (nu_u - nu))
    msh = dx.rectangle(0.0, 0.0, a, b, int(nx), int(ny), diagonal="crossed")
    W = dx.taylor_hood_space(msh)
    tol = 1e-9 * max(a, b)
    left = (lambda x: np.isclose(x[0], 0.0, atol=tol))
    bottom = (lambda x: np.isclose(x[1], 0.0, atol=tol))
    right = (lambda x: np.isclose(x[0], a, atol=tol))
    top = (lambda x: np.isclose(x[1], b, atol=tol))
    plate = dx.dirichlet_sub(W, (0, 1), top, 0.0)
    mech = [dx.dirichlet_sub(W, (0, 0), left, 0.0), dx.dirichlet_sub(W, (0, 1), bottom, 0.0), plate]
    drained = mech + [dx.dirichlet_sub(W, (1,), right, 0.0)]
    lift = dx.fem.Function(W)
    lift.x.array[plate.mixed_dofs] = 1.0
    u_lift, _ = ufl.split(lift)
    w_old, zero = dx.fem.Function(W), dx.fem.Function(W)
    xs = np.linspace(0.0, a, 4 * int(nx) + 1)
    line = np.column_stack([xs, np.zeros_like(xs)])

    # the forms, compiled once: dt is a Constant (0 for the undrained step), the reaction reads two buffers
    dt_c = dx.fem.Constant(msh, 0.0)
    a_form, L_hist = _forms(W, E, nu, alpha, M, kappa, dt_c, None, None, w_old)
    _, L_zero = _forms(W, E, nu, alpha, M, kappa, dt_c, None, None, zero)
    L_hist, L_zero = dx.fem.form(L_hist), dx.fem.form(L_zero)
    w0, w1 = dx.fem.Function(W), dx.fem.Function(W)
    reactions = []
    for wb in (w0, w1):
        u, p = ufl.split(wb)
        reactions.append(dx.fem.form(ufl.inner(_total_stress(u, p, E, nu, alpha), _eps(u_lift)) * ufl.dx))

    def plate_step(dt, bcs):
        """Solve one step (dt = 0: undrained) with the plate's force prescribed; returns the combined solution."""
        dt_c.value = dt
        solver = dx.LinearSolver(a_form, bcs, W, factor="mumps")      # 2 solves per factorisation; MUMPS is ~5x PETSc's LU here
        try:
            plate.value_function.x.array[:] = 0.0
            s0, r0 = solver.solve(L_hist)
            plate.value_function.x.array[:] = 1.0
            s1, r1 = solver.solve(L_zero)
        finally:
            plate.value_function.x.array[:] = 0.0
            solver.destroy()
        if min(r0, r1) < 0:
            raise SolverError(f"mandel: a step (dt = {dt:.4g} s) did not converge (PETSc reasons {r0}, {r1})")
        w0.x.array[:], w1.x.array[:] = s0.x.array, s1.x.array
        R0, R1 = (dx.assemble_scalar(f) for f in reactions)
        U = (-force - R0) / R1
        w = dx.fem.Function(W)
        w.x.array[:] = w0.x.array + U * w1.x.array
        return w, U

    def sample(w):
        p = w.sub(1).collapse()
        return dx.gather_points(dx.evaluate(p, line))

    w, U = plate_step(0.0, mech)
    p_init, U_init = sample(w), U
    w_old.x.array[:] = w.x.array
    targets, marks = _marks(times_T, T_first, steps_per_decade, "mandel", scheme)
    t_scale = a * a / c
    out = {"T": [], "t": [], "p": [], "p_centre": [], "plate_u": []}
    steps, hist = 0, _History(w_old)
    for T_next, dt, c1, c2 in _steps(marks, t_scale, scheme, "mandel"):
        hist.set(c1, c2)
        w, U = plate_step(dt, drained)
        hist.push(w)
        steps += 1
        if T_next in targets:
            pv = sample(w)
            out["T"].append(float(T_next))
            out["t"].append(float(T_next * t_scale))
            out["p"].append(pv)
            out["p_centre"].append(float(pv[0]))
            out["plate_u"].append(float(U))
    out.update(x=xs, p_initial=p_init, plate_u_initial=float(U_init), c=c,
               fields={"u": w.sub(0).collapse(), "p": w.sub(1).collapse()},
               dofs=int(W.dofmap.index_map.size_global * W.dofmap.index_map_bs), steps=steps,
               wall_s=time.perf_counter() - t0)
    return out


def borehole(a=0.1, R=20.0, E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=4e-10, p_w=1e6, h_wall=None, r_far=10.0,
             times_T=(0.2, 0.5, 1.0, 2.0), steps_per_decade=40, T_first=1e-3, scheme="bdf2"):
    """A borehole of radius a whose wall is held at the pore pressure p_w and loaded by it (a normal traction p_w)
    from t = 0, on the quarter a <= r <= R of a disc (symmetry on x = 0 and y = 0, impermeable; the rim R fixed and
    drained, p = 0), meshed by gmsh at h_wall (default a / 8) within 6 a, growing to R / 10 from there to R / 2. The
    undrained response is solved first (no drainage condition), then `scheme` (as terzaghi's) at steps growing
    geometrically from T_first in T = c t / a^2, c = kappa M m_d / m_u, landing on times_T. The pore pressure is
    sampled along y = 0 from the wall to r_far a.

    Returns {"T", "t" (s), "r" (m), "p" [(n,) Pa per T], "p_initial" ((n,) Pa), "u_wall_initial" (m, the undrained
    radial displacement of the wall at (a, 0), outward positive), "c" (m^2/s), "dofs", "steps", "wall_s",
    "fields"}.
    """
    hw = h_wall or a / 8
    _check("borehole", alpha, {}, a=a, R=R, E=E, M=M, kappa=kappa, p_w=p_w, h_wall=hw)
    if not R > 2 * r_far * a:
        raise ContinuumError(f"borehole: R = {R!r}: expected a rim beyond twice the sampled radius {r_far * a:g} m")
    t0 = time.perf_counter()
    lam, mu = _lame(E, nu)
    m_d = lam + 2 * mu
    c = kappa * M * m_d / (m_d + alpha ** 2 * M)
    import gmsh
    from .elasticity import _mesh_graded
    gmsh.initialize(interruptible=False)   # also off the main thread (Dask workers)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("poro_borehole")
        occ = gmsh.model.occ
        disc = occ.addDisk(0, 0, 0, R, R)
        quarter = occ.addRectangle(0, 0, 0, R, R)
        hole = occ.addDisk(0, 0, 0, a, a)
        occ.intersect([(2, disc)], [(2, quarter)], removeObject=True, removeTool=True)
        occ.cut(occ.getEntities(2), [(2, hole)])
        occ.synchronize()
        gmsh.model.addPhysicalGroup(2, [s for _, s in gmsh.model.getEntities(2)], 1)
        walls = []
        for _, cv in gmsh.model.getEntities(1):
            x, y, _ = occ.getCenterOfMass(1, cv)
            if x > 0 and y > 0 and abs(math.hypot(x, y) - a) < 0.5 * a:
                walls.append(cv)
        gmsh.model.addPhysicalGroup(1, walls, 1)
        # uniform at h_wall within 6 a (as the FDEM scene), growing to R / 10 at the rim
        _mesh_graded(gmsh, walls, hw, R / 10, 5 * a, R / 2)
        msh, _, facets = dx.mesh_from_gmsh(gmsh.model)
    finally:
        gmsh.finalize()
    W = dx.taylor_hood_space(msh)
    tol = 1e-9 * R
    on_x0 = (lambda x: np.isclose(x[0], 0.0, atol=tol))
    on_y0 = (lambda x: np.isclose(x[1], 0.0, atol=tol))
    rim = (lambda x: np.isclose(np.hypot(x[0], x[1]), R, rtol=1e-6))
    wall = (lambda x: np.isclose(np.hypot(x[0], x[1]), a, rtol=1e-6))
    mech = [dx.dirichlet_sub(W, (0, 0), on_x0, 0.0), dx.dirichlet_sub(W, (0, 1), on_y0, 0.0),
            dx.dirichlet_sub(W, (0, 0), rim, 0.0), dx.dirichlet_sub(W, (0, 1), rim, 0.0)]
    drained = mech + [dx.dirichlet_sub(W, (1,), wall, p_w), dx.dirichlet_sub(W, (1,), rim, 0.0)]
    ds = dx.facet_measure(msh, facets)
    n = ufl.FacetNormal(msh)
    # the wall's pressure pushes on the rock: traction -p_w n (n the outward normal of the rock, into the hole)
    traction = -p_w * n
    w_old = dx.fem.Function(W)
    r = np.linspace(a * (1 + 1e-6), r_far * a, 200)
    line = np.column_stack([r, np.full_like(r, 1e-9 * a)])

    def sample(w):
        return dx.gather_points(dx.evaluate(w.sub(1).collapse(), line))

    a_form, L = _forms(W, E, nu, alpha, M, kappa, 0.0, traction, ds(1), w_old)
    w, reason = dx.solve_linear(a_form, L, mech, factor="mumps")
    if reason < 0:
        raise SolverError(f"borehole: the undrained solve did not converge (PETSc reason {reason})")
    p_init = sample(w)
    u_wall = dx.gather_points(dx.evaluate(w.sub(0).collapse(), np.array([[a * (1 + 1e-9), 1e-9 * a]]))[:, 0])
    w_old.x.array[:] = w.x.array
    targets, marks = _marks(times_T, T_first, steps_per_decade, "borehole", scheme)
    t_scale = a * a / c
    dt_c = dx.fem.Constant(msh, 0.0)
    a_form, L = _forms(W, E, nu, alpha, M, kappa, dt_c, traction, ds(1), w_old)
    out = {"T": [], "t": [], "p": []}

    def record(T, t, w):
        out["T"].append(T)
        out["t"].append(t)
        out["p"].append(sample(w))

    w, steps = _march(a_form, L, drained, dt_c, w_old, marks, targets, t_scale, "borehole", record, scheme)
    out.update(r=r, p_initial=p_init, u_wall_initial=float(u_wall[0]), c=c,
               fields={"u": w.sub(0).collapse(), "p": w.sub(1).collapse()}, dofs=int(W.dofmap.index_map.size_global * W.dofmap.index_map_bs), steps=steps,
               wall_s=time.perf_counter() - t0)
    return out
