"""Plane-strain linear elasticity references: a pressurised borehole in a plate under far-field
stresses (Lame and Kirsch), on a quarter model meshed by gmsh."""
from __future__ import annotations

import math
import time

import numpy as np
import ufl

from . import ContinuumError
from . import _dolfinx as dx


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
    gmsh.initialize()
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
    d = gmsh.model.mesh.field.add("Distance")
    gmsh.model.mesh.field.setNumbers(d, "CurvesList", tags["wall"])
    f = gmsh.model.mesh.field.add("Threshold")
    gmsh.model.mesh.field.setNumber(f, "InField", d)
    gmsh.model.mesh.field.setNumber(f, "SizeMin", hw)
    gmsh.model.mesh.field.setNumber(f, "SizeMax", L / 10)
    gmsh.model.mesh.field.setNumber(f, "DistMin", 0.0)
    gmsh.model.mesh.field.setNumber(f, "DistMax", 4 * (L / 10 - hw))
    gmsh.model.mesh.field.setAsBackgroundMesh(f)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.model.mesh.generate(2)
    msh, _, facets = dx.mesh_from_gmsh(gmsh.model)
    gmsh.finalize()

    V = dx.vector_space(msh, degree)
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))

    def sigma(w):
        eps = ufl.sym(ufl.grad(w))
        return lam * ufl.tr(eps) * ufl.Identity(2) + 2 * mu * eps

    ds = dx.facet_measure(msh, facets)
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
        vals = dx.evaluate(s, pts).reshape(len(r), 2, 2)
        if axis == 0:
            srr, stt = vals[:, 0, 0], vals[:, 1, 1]
        else:
            srr, stt = vals[:, 1, 1], vals[:, 0, 0]
        out[name] = {"r": r, "srr": srr, "stt": stt}
    out["hoop_at_wall"] = {"x_axis": float(out["x_axis"]["stt"][0]), "y_axis": float(out["y_axis"]["stt"][0])}
    out["wall_s"] = time.perf_counter() - t0
    out["dofs"] = V.dofmap.index_map.size_global * V.dofmap.index_map_bs
    return out
