"""Every dolfinx-version-specific call, in one place (written to dolfinx 0.5.2).

Moving to dolfinx >= 0.9 changes: fem.FunctionSpace -> fem.functionspace (element tuple form),
dolfinx.io.gmshio -> dolfinx.io.gmsh, LinearProblem's petsc_options_prefix, and the
create_vector/create_matrix helpers of dolfinx.fem.petsc.
"""
from __future__ import annotations

import logging
import warnings

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc

import dolfinx
import dolfinx.fem.petsc  # noqa: F401  (registers the petsc submodule)
from dolfinx import fem, mesh

# Debian's dolfinx 0.5.2 stack is noisy where it is not ours to fix: ffcx calls numpy.product (deprecated in NumPy
# 1.25) in its code generation, and cffi's build of each form sets the root logger to INFO and logs every compiler
# line. Both are filtered here, at their source, so that our own warnings and logs stay visible.
warnings.filterwarnings("ignore", message="`product` is deprecated", category=DeprecationWarning, module=r"ffcx")


def _not_a_build_line(record):
    return record.levelno >= logging.WARNING


logging.getLogger().addFilter(_not_a_build_line)   # records logged on the root logger itself (distutils' build lines)

COMM = MPI.COMM_WORLD
MPI_SUM = MPI.SUM


def interval(n, length, comm=COMM):
    return mesh.create_interval(comm, n, [0.0, length])


def rectangle(x0, y0, x1, y1, nx, ny, comm=COMM, diagonal="crossed"):
    diag = {"crossed": mesh.DiagonalType.crossed, "right": mesh.DiagonalType.right}[diagonal]
    return mesh.create_rectangle(comm, [np.array([x0, y0]), np.array([x1, y1])], [nx, ny],
                                 cell_type=mesh.CellType.triangle, diagonal=diag)


def scalar_space(msh, degree=1):
    return fem.FunctionSpace(msh, ("CG", degree))


def vector_space(msh, degree=1):
    return fem.VectorFunctionSpace(msh, ("CG", degree))


def taylor_hood_space(msh, u_degree=2, p_degree=1):
    """The mixed space of (displacement, pressure): vector P2 x scalar P1 (Taylor-Hood, inf-sup stable)."""
    cell = msh.ufl_cell()
    elem = ufl.MixedElement([ufl.VectorElement("Lagrange", cell, u_degree), ufl.FiniteElement("Lagrange", cell, p_degree)])
    return fem.FunctionSpace(msh, elem)


def dirichlet_sub(W, path, marker, value):
    """A Dirichlet condition on a subspace of a mixed space, path = (field,) or (field, component), at the dofs
    whose coordinates satisfy marker(x); value a float."""
    sub = W
    for i in path:
        sub = sub.sub(i)
    Vi, _ = sub.collapse()
    dofs = fem.locate_dofs_geometrical((sub, Vi), marker)
    g = fem.Function(Vi)
    g.x.array[:] = value
    bc = fem.dirichletbc(g, dofs, sub)
    bc.value_function = g          # set g.x.array to change the prescribed value (the matrix stays the same)
    bc.mixed_dofs = dofs[0]        # the dofs in the mixed space
    return bc


def assemble_scalar(expr):
    """The integral of a form of rank 0 (UFL, or compiled by fem.form), summed over the ranks."""
    form = expr if isinstance(expr, fem.FormMetaClass) else fem.form(expr)
    return COMM.allreduce(fem.assemble_scalar(form), op=MPI.SUM)


def dirichlet(V, marker, value):
    """A Dirichlet condition on the dofs whose coordinates satisfy marker(x) (x of shape (3, n)); value: Function or float."""
    dofs = fem.locate_dofs_geometrical(V, marker)
    if isinstance(value, fem.Function):
        return fem.dirichletbc(value, dofs)
    return fem.dirichletbc(PETSc.ScalarType(value), dofs, V)


def _component_dofs(V, comp, marker):
    """(the collapsed space of component comp, its dofs where marker(x) holds: [in V's sub-space, in the collapsed])."""
    Vi, _ = V.sub(comp).collapse()
    return Vi, fem.locate_dofs_geometrical((V.sub(comp), Vi), marker)


def _constant_bc(V, comp, Vi, dofs, value):
    """The Dirichlet condition value (a number) on component comp at dofs (the pair _component_dofs gives)."""
    held = fem.Function(Vi)
    held.x.array[:] = value
    return fem.dirichletbc(held, dofs, V.sub(comp))


def dirichlet_component(V, comp, marker, value):
    Vi, dofs = _component_dofs(V, comp, marker)
    return _constant_bc(V, comp, Vi, dofs, value)


def pin_component(V, comp, on_edge, point, value=0.0):
    """A Dirichlet condition on component comp at the one dof, among those where on_edge(x) holds, nearest to point
    (x, y), the same dof on every rank (ties go to the lowest coordinates). None where on_edge holds at no dof: the
    caller names what it pins (a marker that asks for a node exactly at the point finds none on a coarse edge)."""
    Vi, dofs = _component_dofs(V, comp, on_edge)
    xy = Vi.tabulate_dof_coordinates()[dofs[1], :2]
    best = (np.inf, np.inf, np.inf)
    if len(xy):
        d = np.hypot(xy[:, 0] - point[0], xy[:, 1] - point[1])
        k = np.lexsort((xy[:, 1], xy[:, 0], d))[0]
        best = (float(d[k]), float(xy[k, 0]), float(xy[k, 1]))
    best = min(V.mesh.comm.allgather(best))
    if not np.isfinite(best[0]):
        return None
    at = (xy[:, 0] == best[1]) & (xy[:, 1] == best[2])
    return _constant_bc(V, comp, Vi, [dofs[0][at], dofs[1][at]], value)


def solve_linear(a, L, bcs, factor="mumps"):
    """Solve a(u, v) = L(v) with Dirichlet bcs by one LU factorisation. Returns (Function, PETSc converged reason).
    Through PETSc objects set directly, not the options database: dolfinx 0.5.2's LinearProblem adds every solve's
    options under a new prefix and never removes them, and PETSc holds at most 512 (a time loop ran out)."""
    V = a.arguments()[0].ufl_function_space()
    solver = LinearSolver(a, bcs, V, factor)
    try:
        return solver.solve(L)
    finally:
        solver.destroy()


class LinearSolver:
    """One LU factorisation of the bilinear form a (with Dirichlet bcs), reused for many right-hand sides:
    solve(L) returns the Function for the linear form L (a form object compiled once may be re-assembled with
    new Constant values)."""

    def __init__(self, a, bcs, V, factor=None):
        """factor: PETSc's LU package ('mumps', 'superlu_dist', ...) where it is built in, else (and with None)
        PETSc's own. solve_linear (one solve) takes MUMPS: the same solution to rounding (K_I / p to 1e-13), and the
        notched borehole's reference at 574k P2 dofs took 37 s with it against 131 s with PETSc's own LU; a solver
        of many right-hand sides chooses (continuum_ref.cohesive keeps PETSc's own: its Griffith crack at 40 l_cz took
        5.0 and 9.7 s with MUMPS against 3.7 and 6.8 s, alternating, on a host with 20% of its time stolen; AMD EPYC,
        2026-12-25)."""
        self.bcs, self.V = bcs, V
        self.a = fem.form(a)
        self.A = dolfinx.fem.petsc.assemble_matrix(self.a, bcs=bcs)
        self.A.assemble()
        self.ksp = PETSc.KSP().create(V.mesh.comm)
        self.ksp.setOperators(self.A)
        self.ksp.setType("preonly")
        self.ksp.getPC().setType("lu")
        if factor and PETSc.Sys.hasExternalPackage(factor):
            self.ksp.getPC().setFactorSolverType(factor)

    def destroy(self):
        self.ksp.destroy()
        self.A.destroy()

    def solve(self, L):
        L = L if isinstance(L, fem.FormMetaClass) else fem.form(L)
        b = dolfinx.fem.petsc.assemble_vector(L)
        dolfinx.fem.petsc.apply_lifting(b, [self.a], bcs=[self.bcs])
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        dolfinx.fem.petsc.set_bc(b, self.bcs)
        uh = fem.Function(self.V)
        self.ksp.solve(b, uh.vector)
        uh.x.scatter_forward()
        b.destroy()
        return uh, self.ksp.getConvergedReason()


def functional_vector(L):
    """The vector of a linear form's values on the basis functions (this rank's dofs): f(u) = vector @ u.x.array."""
    return dolfinx.fem.petsc.assemble_vector(fem.form(L)).array.copy()


def solve_vi(F, u, bcs, lower, upper=None, options=None):
    """Solve the variational inequality F(u; v) = 0 subject to lower <= u (<= upper) with PETSc SNES VI.

    Returns (iterations, converged reason); a negative reason means no convergence.
    """
    V = u.function_space
    J = ufl.derivative(F, u, ufl.TrialFunction(V))
    F_form, J_form = fem.form(F), fem.form(J)
    b = dolfinx.fem.petsc.create_vector(F_form)
    A = dolfinx.fem.petsc.create_matrix(J_form)

    def residual(snes, x, b):
        x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        x.copy(u.vector)
        u.vector.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        with b.localForm() as bl:
            bl.set(0.0)
        dolfinx.fem.petsc.assemble_vector(b, F_form)
        dolfinx.fem.petsc.apply_lifting(b, [J_form], [bcs], x0=[x], scale=-1.0)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        dolfinx.fem.petsc.set_bc(b, bcs, x, -1.0)

    def jacobian(snes, x, A, P):
        A.zeroEntries()
        dolfinx.fem.petsc.assemble_matrix(A, J_form, bcs=bcs)
        A.assemble()

    snes = PETSc.SNES().create(V.mesh.comm)
    snes.setFunction(residual, b)
    snes.setJacobian(jacobian, A)
    snes.setType("vinewtonrsls")
    opts = PETSc.Options()
    prefix = f"vi_{id(snes)}_"
    snes.setOptionsPrefix(prefix)
    base = {"snes_rtol": 1e-12, "snes_atol": 1e-12, "snes_max_it": 200, "ksp_type": "preonly", "pc_type": "lu"}
    base.update(options or {})
    for k, v in base.items():
        opts[prefix + k] = v
    snes.setFromOptions()
    xl = u.vector.copy()
    xl.array[:] = lower
    xu = u.vector.copy()
    xu.array[:] = PETSc.INFINITY if upper is None else upper
    snes.setVariableBounds(xl, xu)
    x = u.vector.copy()
    dolfinx.fem.petsc.set_bc(x, bcs)
    snes.solve(None, x)
    x.copy(u.vector)
    u.x.scatter_forward()
    return snes.getIterationNumber(), snes.getConvergedReason()


def dof_coordinates(V):
    return V.tabulate_dof_coordinates()[:, :2]


def gather(array):
    """Concatenate an array from every MPI rank (owned entries only are passed in)."""
    parts = COMM.allgather(np.asarray(array))
    return np.concatenate(parts)


def gather_points(values):
    """Combine point values from evaluate() over the ranks: each point takes the value of a rank that holds it."""
    v = np.asarray(values, dtype=float)
    found = np.isfinite(v)
    total = COMM.allreduce(np.where(found, v, 0.0), op=MPI.SUM)
    count = COMM.allreduce(found.astype(float), op=MPI.SUM)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def owned(V):
    return V.dofmap.index_map.size_local * V.dofmap.index_map_bs


def write_xdmf(path, functions):
    """Write Functions (name -> Function, all on one mesh) to an XDMF file for ParaView; fields of degree > 1
    are interpolated to P1 first (XDMF holds the mesh geometry's degree). Works under MPI."""
    fns = list(functions.items())
    msh = fns[0][1].function_space.mesh
    with dolfinx.io.XDMFFile(msh.comm, path, "w") as f:
        f.write_mesh(msh)
        for name, fn in fns:
            if fn.function_space.ufl_element().degree() > 1:
                V1 = vector_space(msh, 1) if fn.function_space.num_sub_spaces else scalar_space(msh, 1)
                g = fem.Function(V1)
                g.interpolate(fn)
                fn = g
            fn.name = name
            f.write_function(fn)


def mesh_from_gmsh(model, gdim=2, comm=COMM):
    """(mesh, cell_tags, facet_tags) from a gmsh model built on rank 0 (dolfinx.io.gmshio in 0.5.2)."""
    from dolfinx.io import gmshio
    return gmshio.model_to_mesh(model, comm, 0, gdim=gdim)


def facet_measure(msh, facet_tags):
    return ufl.Measure("ds", domain=msh, subdomain_data=facet_tags)


def project(expr, V):
    """L2 projection of a UFL expression onto V."""
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    f, _ = solve_linear(ufl.inner(u, v) * ufl.dx, ufl.inner(expr, v) * ufl.dx, [])
    return f


def evaluate(f, points):
    """Values of Function f at points (k, 2) on this rank (NaN where a point is not local)."""
    from dolfinx import geometry
    msh = f.function_space.mesh
    pts = np.column_stack([points, np.zeros(len(points))])
    tree = geometry.BoundingBoxTree(msh, msh.topology.dim)
    cands = geometry.compute_collisions(tree, pts)
    cells = geometry.compute_colliding_cells(msh, cands, pts)
    out = np.full((len(points),) + (f.function_space.num_sub_spaces and (f.function_space.num_sub_spaces,) or ()), np.nan)
    for i in range(len(points)):
        c = cells.links(i)
        if len(c):
            val = f.eval(pts[i], c[:1])
            out[i] = val if out.ndim > 1 else val[0]      # a scalar field's value is a 1-array
    return out
