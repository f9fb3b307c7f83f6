"""Plane-strain linear elasticity references: a pressurised borehole in a plate under far-field
stresses (Lame and Kirsch), on a quarter model meshed by gmsh."""
from __future__ import annotations

import math
import time

import numpy as np
import ufl

from . import ContinuumError
from . import _dolfinx as dx


def _mesh_graded(gmsh, curves, size_min, size_max, dist_min, dist_max, sampling=None):
    """Generate the 2D mesh with size_min within dist_min of `curves`, growing linearly to size_max at dist_max."""
    field = gmsh.model.mesh.field
    d = field.add("Distance")
    field.setNumbers(d, "CurvesList", curves)
    if sampling:
        field.setNumber(d, "Sampling", sampling)
    f = field.add("Threshold")
    field.setNumber(f, "InField", d)
    field.setNumber(f, "SizeMin", size_min)
    field.setNumber(f, "SizeMax", size_max)
    field.setNumber(f, "DistMin", dist_min)
    field.setNumber(f, "DistMax", dist_max)
    field.setAsBackgroundMesh(f)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.model.mesh.generate(2)


def kirsch(radius=0.1, pressure=1e6, sxx=0.0, syy=0.0, E=10e9, nu=0.25, size_factor=20.0, h_wall=None, degree=2):
    """Quarter of a square plate (side size_factor x radius) with a borehole of `radius` at the origin.

    Pressure on the wall (compression positive), far-field stresses sxx, syy (tension positive) as
    tractions on the outer edges, symmetry on x = 0 and y = 0. Returns the stresses (Pa) along the
    x-axis ray and the y-axis ray, {"r", "srr", "stt"} each, and the hoop stress at the wall on both axes.
    """
    for name, v in (("radius", radius), ("E", E)):
        if not v > 0:
            raise ContinuumError(f"kirsch: {name} = {v!r}: expected a positive number")
    if not -1 < nu < 0.5:
        raise ContinuumError(f"kirsch: nu = {nu!r}: expected a number in (-1, 0.5)")
    t0 = time.perf_counter()
    import gmsh
    L = size_factor * radius
    hw = h_wall or radius / 16
    gmsh.initialize(interruptible=False)   # also off the main thread (Dask workers)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("kirsch")
    occ = gmsh.model.occ
    plate = occ.addRectangle(0, 0, 0, L, L)
    hole = occ.addDisk(0, 0, 0, radius, radius)
    occ.cut([(2, plate)], [(2, hole)])
    occ.synchronize()
    surf = gmsh.model.getEntities(2)[0][1]
    gmsh.model.addPhysicalGroup(2, [surf], 1)
    tags = {"wall": [], "right": [], "top": [], "sym": []}
    for _, c in gmsh.model.getEntities(1):
        x, y, _ = occ.getCenterOfMass(1, c)
        if abs(math.hypot(x, y) - radius) < 0.5 * radius and x > 0 and y > 0:
            tags["wall"].append(c)
        elif abs(x - L) < 1e-9 * L:
            tags["right"].append(c)
        elif abs(y - L) < 1e-9 * L:
            tags["top"].append(c)
        else:
            tags["sym"].append(c)
    for i, k in enumerate(("wall", "right", "top", "sym")):
        gmsh.model.addPhysicalGroup(1, tags[k], i + 1)
    _mesh_graded(gmsh, tags["wall"], hw, L / 10, 0.0, 4 * (L / 10 - hw))
    msh, V, u, v, sigma, ds = _elasticity_on(gmsh, degree, E, nu)
    n = ufl.FacetNormal(msh)
    Lform = (-pressure * ufl.inner(n, v) * ds(1)
             + dx.fem.Constant(msh, sxx) * v[0] * ds(2) + dx.fem.Constant(msh, syy) * v[1] * ds(3))
    a = ufl.inner(sigma(u), ufl.grad(v)) * ufl.dx
    bcs = [dx.dirichlet_component(V, 0, lambda x: np.isclose(x[0], 0.0), 0.0),
           dx.dirichlet_component(V, 1, lambda x: np.isclose(x[1], 0.0), 0.0)]
    uh, reason = dx.solve_linear(a, Lform, bcs)
    T = dx.fem.TensorFunctionSpace(msh, ("DG", degree - 1))
    s = dx.project(sigma(uh), T)
    out = {}
    for axis, name in ((0, "x_axis"), (1, "y_axis")):
        r = np.linspace(radius * (1 + 1e-3), 0.5 * L, 200)
        pts = np.zeros((len(r), 2))
        pts[:, axis] = r
        pts[:, 1 - axis] += 1e-6 * radius     # just inside the quarter, off the symmetry line
        vals = dx.gather_points(dx.evaluate(s, pts)).reshape(len(r), 2, 2)
        if axis == 0:
            srr, stt = vals[:, 0, 0], vals[:, 1, 1]
        else:
            srr, stt = vals[:, 1, 1], vals[:, 0, 0]
        out[name] = {"r": r, "srr": srr, "stt": stt}
    out["hoop_at_wall"] = {"x_axis": float(out["x_axis"]["stt"][0]), "y_axis": float(out["y_axis"]["stt"][0])}
    out["wall_s"] = time.perf_counter() - t0
    out["fields"] = {"displacement": uh}
    out["dofs"] = V.dofmap.index_map.size_global * V.dofmap.index_map_bs
    return out


def _hooke(E, nu):
    """Plane-strain stress (Pa) of a UFL strain tensor."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    return lambda eps: lam * ufl.tr(eps) * ufl.Identity(2) + 2 * mu * eps


def _plane_strain(E, nu):
    """Plane-strain stress (Pa) of a displacement field."""
    hooke = _hooke(E, nu)
    return lambda w: hooke(ufl.sym(ufl.grad(w)))


def _elasticity_on(gmsh, degree, E, nu):
    """The mesh the gmsh model holds (gmsh is finalised after reading it) and plane-strain elasticity on it:
    (mesh, the P`degree` vector space V, trial u, test v, sigma(w) the stress of a displacement, ds the facet measure
    of the model's physical lines)."""
    msh, _, facets = dx.mesh_from_gmsh(gmsh.model)
    gmsh.finalize()
    V = dx.vector_space(msh, degree)
    return msh, V, ufl.TrialFunction(V), ufl.TestFunction(V), _plane_strain(E, nu), dx.facet_measure(msh, facets)


def sneddon(c=0.1, pressure=1e6, E=10e9, nu=0.25, size_factor=40.0, h_tip=None, degree=2, j_radii=(0.1, 0.4)):
    """Sneddon's pressurised line crack (half-length c, uniform pressure p on its faces), plane strain, on the
    quarter x >= 0, y >= 0 of a square of side size_factor x c: symmetry on x = 0 and on y = 0 ahead of the tip.

    K_I comes from the domain form of the J-integral around the tip (q = 1 inside j_radii[0] c, 0 outside
    j_radii[1] c), with the crack-face traction term; J of the quarter is half of the tip's J, and
    K_I = sqrt(J E'). Returns the opening profile {"x", "w"} (m), "K_I" (Pa m^0.5), "volume" (m^2, the whole
    crack), "w_centre", "wall_s" and "dofs".
    """
    for name, v in (("c", c), ("E", E), ("pressure", pressure)):
        if not v > 0:
            raise ContinuumError(f"sneddon: {name} = {v!r}: expected a positive number")
    if not -1 < nu < 0.5:
        raise ContinuumError(f"sneddon: nu = {nu!r}: expected a number in (-1, 0.5)")
    if not size_factor > 2:
        raise ContinuumError(f"sneddon: size_factor = {size_factor!r}: expected a domain wider than the crack (> 2)")
    t0 = time.perf_counter()
    import gmsh
    L = 0.5 * size_factor * c
    ht = h_tip or c / 40
    gmsh.initialize(interruptible=False)   # also off the main thread (Dask workers)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("sneddon")
    geo = gmsh.model.geo
    pts = [geo.addPoint(0, 0, 0), geo.addPoint(c, 0, 0), geo.addPoint(L, 0, 0), geo.addPoint(L, L, 0), geo.addPoint(0, L, 0)]
    lines = [geo.addLine(pts[i], pts[(i + 1) % 5]) for i in range(5)]
    geo.addPlaneSurface([geo.addCurveLoop(lines)])
    geo.synchronize()
    gmsh.model.addPhysicalGroup(2, [1], 1)
    for tag, ln in ((1, lines[0]), (2, lines[1]), (3, lines[4])):     # crack face, ligament, x = 0
        gmsh.model.addPhysicalGroup(1, [ln], tag)
    gmsh.model.addPhysicalGroup(1, [lines[2], lines[3]], 4)
    _mesh_graded(gmsh, [lines[0]], ht, L / 8, 0.5 * c, 4 * L / 8, sampling=200)
    msh, V, u, v, sigma, ds = _elasticity_on(gmsh, degree, E, nu)
    traction = ufl.as_vector((0.0, pressure))          # p pushes the face y = 0+ upwards, into the body
    a = ufl.inner(sigma(u), ufl.grad(v)) * ufl.dx
    Lform = ufl.inner(traction, v) * ds(1)
    bcs = [dx.dirichlet_component(V, 0, lambda x: np.isclose(x[0], 0.0), 0.0),
           dx.dirichlet_component(V, 1, lambda x: np.isclose(x[1], 0.0) & (x[0] > c - 1e-9 * c), 0.0)]
    uh, _ = dx.solve_linear(a, Lform, bcs)

    # J-integral, domain form: J = int (sigma_ij u_i,1 - W delta_1j) q_,j dA - int_face t_i u_i,1 q ds
    q = _domain_weight(msh, (c, 0.0), (j_radii[0] * c, j_radii[1] * c))
    grad_u = ufl.grad(uh)
    s = sigma(uh)
    W = 0.5 * ufl.inner(s, ufl.sym(grad_u))
    du_dx1 = grad_u[:, 0]
    integrand = sum(s[i, j] * du_dx1[i] * ufl.grad(q)[j] for i in range(2) for j in range(2))
    J_form = (integrand - W * ufl.grad(q)[0]) * ufl.dx - ufl.dot(traction, du_dx1) * q * ds(1)
    J_half = msh.comm.allreduce(dx.fem.assemble_scalar(dx.fem.form(J_form)), op=dx.MPI_SUM)
    Ep = E / (1 - nu ** 2)
    J = 2.0 * J_half
    K = float(np.sqrt(max(J, 0.0) * Ep))

    xs = np.linspace(0.0, 0.999 * c, 101)
    uy = dx.evaluate(uh, np.column_stack([xs, np.full_like(xs, 1e-6 * c)]))[:, 1]
    uy = dx.gather_points(uy)
    w = 2.0 * uy
    vol_half = msh.comm.allreduce(dx.fem.assemble_scalar(dx.fem.form(uh[1] * ds(1))), op=dx.MPI_SUM)
    return {"x": xs, "w": w, "w_centre": float(w[0]), "K_I": K, "J": float(J), "volume": float(4.0 * vol_half), "fields": {"displacement": uh},
            "wall_s": time.perf_counter() - t0, "dofs": V.dofmap.index_map.size_global * V.dofmap.index_map_bs}


def _domain_weight(msh, tip, radii):
    """The domain integrals' weight q about `tip`: 1 inside radii[0], 0 beyond radii[1], linear in r between."""
    X = ufl.SpatialCoordinate(msh)
    r = ufl.sqrt((X[0] - tip[0]) ** 2 + (X[1] - tip[1]) ** 2)
    r1, r2 = radii
    return ufl.conditional(ufl.lt(r, r1), 1.0, ufl.conditional(ufl.gt(r, r2), 0.0, (r2 - r) / (r2 - r1)))


def _j_integral(msh, uh, sigma, tip, direction, radii, face_measure, traction):
    """Domain J-integral at `tip` for a crack running along unit `direction` (the tip's outward direction):
    J = int (sigma_ij u_i,k e_k - W e_j) q_,j dA - int_faces t_i u_i,k e_k q ds, q = 1 inside radii[0], 0 beyond radii[1]."""
    q = _domain_weight(msh, tip, radii)
    e = ufl.as_vector((float(direction[0]), float(direction[1])))
    grad_u = ufl.grad(uh)
    s = sigma(uh)
    W = 0.5 * ufl.inner(s, ufl.sym(grad_u))
    du_de = grad_u * e
    gq = ufl.grad(q)
    integrand = sum(s[i, j] * du_de[i] * gq[j] for i in range(2) for j in range(2)) - W * ufl.dot(e, gq)
    form = integrand * ufl.dx
    if face_measure is not None:
        form = form - ufl.dot(traction, du_de) * q * face_measure
    return msh.comm.allreduce(dx.fem.assemble_scalar(dx.fem.form(form)), op=dx.MPI_SUM)


def mode_mixity(uh, tip, direction, lengths, offset, Ep):
    """(K_II / K_I, K_I) at a crack tip from the face displacement jumps behind it (plane strain near-tip fields:
    the sliding and opening jumps are (8 / E') K_II,I sqrt(r / 2 pi)), each jump over sqrt(r) extrapolated
    linearly in r to r = 0 from the distances `lengths` (m). `direction` points from the crack into the tip (unit),
    the faces are sampled `offset` m either side; K_II > 0 when the face on the left of `direction` slides
    forward. The K_I returned checks the estimate against the J-integral's.
    """
    e = np.asarray(direction, dtype=float)
    nrm = np.array([-e[1], e[0]])
    r = np.asarray(lengths, dtype=float)
    behind = np.asarray(tip)[None, :] - r[:, None] * e[None, :]
    up = dx.gather_points(dx.evaluate(uh, behind + offset * nrm)).reshape(len(r), 2)
    down = dx.gather_points(dx.evaluate(uh, behind - offset * nrm)).reshape(len(r), 2)
    jump = up - down
    k_open = np.polyfit(r, (jump @ nrm) / np.sqrt(r), 1)[1]
    k_slide = np.polyfit(r, (jump @ e) / np.sqrt(r), 1)[1]
    return float(k_slide / k_open), float(Ep / 8.0 * math.sqrt(2.0 * math.pi) * k_open)


def kfouri_gradient(x, y, E, nu, f=1.0):
    """Displacement gradient [[u1,x, u1,y], [u2,x, u2,y]] (1/m times f / Pa) of Kfouri's (1986) auxiliary field at
    (x, y) in the tip's frame: a point force f (N/m) along the crack at the tip of a semi-infinite crack on x < 0,
    plane strain, u1 = -A ln r - B y^2 / r^2, u2 = -C theta + B x y / r^2, A = f (1 + kappa) / (8 pi mu),
    B = f / (4 pi mu), C = f (kappa - 1) / (8 pi mu), kappa = 3 - 4 nu. Its stresses are
    sigma_11 = -f cos^3 / (pi r), sigma_22 = -f cos sin^2 / (pi r), sigma_12 = -f cos^2 sin / (pi r).
    Plain arithmetic, so x and y may be floats, arrays or UFL expressions."""
    mu = E / (2 * (1 + nu))
    kap = 3 - 4 * nu
    A, B, C = f * (1 + kap) / (8 * math.pi * mu), f / (4 * math.pi * mu), f * (kap - 1) / (8 * math.pi * mu)
    r2 = x * x + y * y
    return [[-A * x / r2 + 2 * B * x * y ** 2 / r2 ** 2, -A * y / r2 - 2 * B * y * x ** 2 / r2 ** 2],
            [C * y / r2 + B * y * (y ** 2 - x ** 2) / r2 ** 2, -C * x / r2 + B * x * (x ** 2 - y ** 2) / r2 ** 2]]


def t_stress(msh, uh, tip, direction, radii, E, nu, face_pressure=0.0):
    """T-stress at a crack tip (Pa) by the interaction integral with Kfouri's (1986) auxiliary field, a point force
    f along the crack at the tip of a semi-infinite crack: T = E' M / f (plane strain, E' = E / (1 - nu^2);
    Kim & Paulino 2003), M in the domain form with q = 1 inside radii[0], 0 beyond radii[1], as `_j_integral`.
    `direction`: unit, from the crack into the tip. The auxiliary field's faces are free and its u_2,1 vanishes
    on straight faces, so a normal face pressure adds no face term.

    E' M / f is the difference sigma_11 - sigma_22 of the constant terms of the near-tip field (an isotropic
    state gives M = 0; checked by the contour integral of the two fields). With free faces sigma_22 = 0 there and
    this is T; a face pressure p sets sigma_22 = -p, so it is T_eff = T + p, the T of the equivalent crack with
    free faces (the pressure adds the isotropic state -p I, which loads a kinked crack no differently from a
    straight one), the one that decides the directional stability of a straight path (Cotterell & Rice 1980:
    stable for T_eff < 0). Returns (T, T_eff) with T = T_eff - face_pressure.
    """
    hooke = _hooke(E, nu)
    f = 1.0
    e = np.asarray(direction, dtype=float)
    R = ufl.as_matrix([[float(e[0]), float(-e[1])], [float(e[1]), float(e[0])]])   # local (along, normal) -> global
    X = ufl.SpatialCoordinate(msh)
    d = ufl.as_vector((X[0] - tip[0], X[1] - tip[1]))
    xl = ufl.dot(d, ufl.as_vector((float(e[0]), float(e[1]))))
    yl = ufl.dot(d, ufl.as_vector((float(-e[1]), float(e[0]))))
    G = ufl.as_matrix(kfouri_gradient(xl, yl, E, nu, f))
    grad_aux = R * G * R.T
    eps_aux = ufl.sym(grad_aux)
    s_aux = hooke(eps_aux)
    grad_u = ufl.grad(uh)
    s_u = hooke(ufl.sym(grad_u))
    q = _domain_weight(msh, tip, radii)
    ev = ufl.as_vector((float(e[0]), float(e[1])))
    gq = ufl.grad(q)
    integrand = (ufl.dot(s_u * gq, grad_aux * ev) + ufl.dot(s_aux * gq, grad_u * ev)
                 - ufl.inner(s_u, eps_aux) * ufl.dot(ev, gq))
    M = msh.comm.allreduce(dx.fem.assemble_scalar(dx.fem.form(integrand * ufl.dx)), op=dx.MPI_SUM)
    T_eff = E / (1 - nu ** 2) * M / f
    return float(T_eff - face_pressure), float(T_eff)


def kink_angle_deg(mixity):
    """Kink angle (deg, positive to the left of the crack's direction) of the maximum hoop stress criterion
    (Erdogan & Sih 1963) for K_II / K_I = mixity: tan(theta / 2) = (1 - sqrt(1 + 8 m^2)) / (4 m)."""
    m = float(mixity)
    if m == 0.0:
        return 0.0
    return math.degrees(2.0 * math.atan((1.0 - math.sqrt(1.0 + 8.0 * m * m)) / (4.0 * m)))


def notched_borehole(radius=0.01, crack_length=0.02, angle_deg=0.0, pressure=1e6, E=4e9, nu=0.3, width=0.2,
                     h_tip=None, degree=2, crack_pressure=True, wall_pressure=True):
    """A square specimen (side `width`, outer edges free) with a borehole of `radius` at its centre and two
    symmetric radial pre-set cracks of `crack_length` from the wall at `angle_deg`; pressure on the wall
    (wall_pressure) and on both faces of each crack (crack_pressure). Plane strain, P2 elements; the cracks are slits made by
    gmsh's Crack plugin (duplicated nodes). Rigid motions are removed by pinning three far points with
    zero-reaction symmetry (the load is self-equilibrated).

    Returns K_I (Pa m^0.5) at each tip by the domain J-integral, their mean, K_I / p (m^0.5) and the
    initiation pressure for a toughness K_Ic via `initiation_pressure(K_Ic)` (linear in p); and, at each tip,
    K_II / K_I from the face displacement jumps (`mode_mixity`) and the kink angle it implies (deg, positive
    counter-clockwise from the crack direction; `kink_angle_deg`), the T-stress and the effective T-stress of the
    equivalent free-faced crack (`t_stress`, Pa), and the biaxiality T_eff sqrt(pi (radius + crack_length)) / K_I.
    """
    for name, v in (("radius", radius), ("crack_length", crack_length), ("E", E), ("pressure", pressure), ("width", width)):
        if not v > 0:
            raise ContinuumError(f"notched_borehole: {name} = {v!r}: expected a positive number")
    if not -1 < nu < 0.5:
        raise ContinuumError(f"notched_borehole: nu = {nu!r}: expected a number in (-1, 0.5)")
    reach = radius + crack_length
    t = math.radians(angle_deg)
    # the tips must stay inside the square with room for the J domain
    if reach * max(abs(math.cos(t)), abs(math.sin(t))) > 0.45 * width:
        raise ContinuumError(f"notched_borehole: crack_length = {crack_length!r}: the cracks reach beyond the specimen "
                             f"(radius + crack_length must stay below 0.45 width along the crack direction)")
    t0 = time.perf_counter()
    import gmsh
    ht = h_tip or crack_length / 40
    c = 0.5 * width
    gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("notched")
    occ = gmsh.model.occ
    plate = occ.addRectangle(0, 0, 0, width, width)
    hole = occ.addDisk(c, c, 0, radius, radius)
    body, _ = occ.cut([(2, plate)], [(2, hole)])
    d = (math.cos(t), math.sin(t))
    seg = []
    for sgn in (1, -1):
        p0 = occ.addPoint(c + sgn * radius * d[0], c + sgn * radius * d[1], 0)
        p1 = occ.addPoint(c + sgn * reach * d[0], c + sgn * reach * d[1], 0)
        seg.append(occ.addLine(p0, p1))
    out, _ = occ.fragment(body, [(1, s) for s in seg])
    occ.synchronize()
    surf = [tag for dim, tag in gmsh.model.getEntities(2)]
    gmsh.model.addPhysicalGroup(2, surf, 1)
    cracks, wall, outer = [], [], []
    for _, cu in gmsh.model.getEntities(1):
        # a point on the curve (an arc's centre of mass lies inside its circle)
        lo, hi = gmsh.model.getParametrizationBounds(1, cu)
        x, y, _ = gmsh.model.getValue(1, cu, [0.5 * (lo[0] + hi[0])])
        rr = math.hypot(x - c, y - c)
        if abs(rr - radius) < 1e-6 * width:
            wall.append(cu)
        elif rr < reach + 1e-9 and abs((x - c) * d[1] - (y - c) * d[0]) < 1e-6 * width:
            cracks.append(cu)
        else:
            outer.append(cu)
    gmsh.model.addPhysicalGroup(1, cracks, 10)
    gmsh.model.addPhysicalGroup(1, wall, 2)
    gmsh.model.addPhysicalGroup(1, outer, 3)
    mouths = []
    for cu in cracks:
        for dim, pt in gmsh.model.getBoundary([(1, cu)], oriented=False):
            x, y, _ = gmsh.model.getValue(0, pt, [])
            if abs(math.hypot(x - c, y - c) - radius) < 1e-6 * width:
                mouths.append(pt)
    gmsh.model.addPhysicalGroup(0, mouths, 20)
    _mesh_graded(gmsh, cracks + wall, ht, width / 15, 0.25 * crack_length, 0.5 * width, sampling=200)
    # open the slits: duplicate the nodes on the crack curves (and at their mouths on the wall)
    gmsh.plugin.setNumber("Crack", "Dimension", 1)
    gmsh.plugin.setNumber("Crack", "PhysicalGroup", 10)
    gmsh.plugin.setNumber("Crack", "OpenBoundaryPhysicalGroup", 20)
    gmsh.plugin.setNumber("Crack", "NewPhysicalGroup", 11)
    gmsh.plugin.run("Crack")
    gmsh.model.removePhysicalGroups([(0, 20)])
    gmsh.model.mesh.renumberNodes()          # gmshio wants contiguous node tags
    gmsh.model.mesh.renumberElements()
    msh, V, u, v, sigma, ds = _elasticity_on(gmsh, degree, E, nu)
    n = ufl.FacetNormal(msh)
    faces = ds((10, 11))
    a = ufl.inner(sigma(u), ufl.grad(v)) * ufl.dx
    loaded = ((2,) if wall_pressure else ()) + ((10, 11) if crack_pressure else ())
    if not loaded:
        raise ContinuumError("notched_borehole: wall_pressure = crack_pressure = False: expected a load on the wall, the faces or both")
    Lform = -pressure * ufl.inner(n, v) * ds(loaded)
    # three far pins, each the node nearest the centre of an outer edge, held in the component along that edge: they
    # take out the rigid motions and carry nothing (the load is self-equilibrated). Once they were the nodes within
    # h_tip of the centre, which a coarse outer edge has none of when the cracks do not point at it (at 30 degrees):
    # the system was singular and K_I took up some of the LU's arbitrary rotation (3e-4 of it at L/20)
    eps = 1e-9 * width
    bcs = [dx.pin_component(V, 1, lambda x: np.isclose(x[0], 0.0, atol=eps), (0.0, c)),
           dx.pin_component(V, 1, lambda x: np.isclose(x[0], width, atol=eps), (width, c)),
           dx.pin_component(V, 0, lambda x: np.isclose(x[1], width, atol=eps), (c, width))]
    if any(b is None for b in bcs):
        raise ContinuumError("notched_borehole: an outer edge has no node to pin (the mesh lost an edge of the square)")
    uh, _ = dx.solve_linear(a, Lform, bcs)
    Ep = E / (1 - nu ** 2)
    K = []
    traction = -pressure * n
    for sgn in (1, -1):
        tip = (c + sgn * reach * d[0], c + sgn * reach * d[1])
        J = _j_integral(msh, uh, sigma, tip, (sgn * d[0], sgn * d[1]), (0.1 * crack_length, 0.4 * crack_length),
                        faces if crack_pressure else None, traction)
        K.append(float(np.sqrt(max(J, 0.0) * Ep)))
    Km = float(np.mean(K))
    mix, kink, K_jump, T = [], [], [], []
    for sgn in (1, -1):
        tip = (c + sgn * reach * d[0], c + sgn * reach * d[1])
        m, kj = mode_mixity(uh, tip, (sgn * d[0], sgn * d[1]), np.linspace(2, 8, 7) * ht, 0.02 * ht, Ep)
        mix.append(m)
        kink.append(kink_angle_deg(m))
        K_jump.append(kj)
        T.append(t_stress(msh, uh, tip, (sgn * d[0], sgn * d[1]), (0.1 * crack_length, 0.4 * crack_length), E, nu,
                          pressure if crack_pressure else 0.0))
    biax = [Ti[1] * math.sqrt(math.pi * reach) / Ki for Ti, Ki in zip(T, K)]
    return {"K_I_tips": K, "K_I": Km, "K_I_over_p": Km / pressure, "K_II_over_K_I_tips": mix, "kink_angle_deg_tips": kink,
            "T_stress_tips": [t[0] for t in T], "T_eff_tips": [t[1] for t in T], "biaxiality_tips": biax,
            "K_I_from_jumps_tips": K_jump, "wall_s": time.perf_counter() - t0, "fields": {"displacement": uh},
            "dofs": V.dofmap.index_map.size_global * V.dofmap.index_map_bs,
            "initiation_pressure": lambda K_Ic: K_Ic / (Km / pressure)}
