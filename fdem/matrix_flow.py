"""The permeable, poroelastic rock matrix (the `matrix_flow` effect): Biot's pore pressure on the mesh vertices.

Equations (Biot 1941; Wang 2000, Ch. 4; docs/physics.md, "Permeable matrix"): on each permeable triangle
    d/dt (p / M + alpha eps_v) = div(kappa grad p),   kappa = k / mu_f,   sigma = sigma_CST - alpha (p - p0) I,
with p linear in a triangle (P1 on the mesh vertices, which every triangle's corners share), the storage 1/M lumped
to the vertices, the content alpha eps_v of a triangle as alpha (A - A0) / 3 at each vertex, and the flux by the
standard P1 stiffness kappa A0 grad N_i . grad N_j on the reference mesh (small strain). In time: the solid is explicit
(central difference, with the pore forces of p^n), then backward Euler for p^(n+1) with the content of x^(n+1). The
matrix S + dt K is factorised once (scipy's SuperLU) and reused for as long as dt is unchanged.

Hydraulic boundaries of type 'pressure' hold p at their vertices (drained, or a schedule); every other boundary is
impermeable. The volume that flows in at held vertices is each one's residual, so that stored content = initial +
boundary inflow to rounding: the mass balance (history column matrix_mass_error) is checked at every output.
"""
from __future__ import annotations

import numpy as np

from . import schedule
from .errors import SceneError
from .kernels import poro


class MatrixFlow:
    """Pore pressure of the permeable triangles (docstring of the module); `pore_p` (nv,) Pa on the mesh vertices.
    The state is `pore_q` = p - p0 (nv,) Pa: the change is what the content, the fluxes and the coupling use, and
    held apart from p0 it keeps its own rounding (a change of 1e-12 Pa on 10 MPa is lost in p itself)."""
    name = "matrix_flow"

    def __init__(self, sim):
        m, mesh = sim.model, sim.mesh
        mats = [sim.scene["materials"][n] for n in mesh.material_names]
        col = lambda key: np.array([mt[key] or 0.0 for mt in mats], dtype=np.float64)[m.tri_material]
        k = col("permeability")
        permeable = k > 0
        self.mobility = k / sim.scene["fluid"]["viscosity"]                           # (nt,) m^2 / (Pa s)
        self.tri_alpha = np.where(permeable, col("biot_coefficient"), 0.0)             # (nt,)
        M = np.where(permeable, col("biot_modulus"), np.inf)                          # (nt,) Pa
        self.tri_vertices = mesh.triangles.astype(np.int64)                            # (nt, 3)
        nv = len(mesh.points)
        self.p0 = float(sim.scene["in_situ_stress"]["pore_pressure"])
        area0 = m.tri_area0
        # lumped storage 1/M and the P1 flux matrix on the reference mesh, from the permeable triangles only
        tv = self.tri_vertices[permeable]
        self.storage = np.zeros(nv)                                                   # (nv,) m^2 / Pa
        np.add.at(self.storage, tv.ravel(), np.repeat(area0[permeable] / (3.0 * M[permeable]), 3))
        X = mesh.points[tv]                                                           # (np, 3, 2)
        # grad N_k = perp(x_{k+2} - x_{k+1}) / (2 A): the same cyclic pattern as the force kernel's dA/dx
        grad = np.empty_like(X)
        for c in range(3):
            e = X[:, (c + 2) % 3] - X[:, (c + 1) % 3]
            grad[:, c, 0], grad[:, c, 1] = -e[:, 1], e[:, 0]
        grad /= (2.0 * area0[permeable])[:, None, None]
        Ke = (self.mobility[permeable] * area0[permeable])[:, None, None] * np.einsum("tid,tjd->tij", grad, grad)
        import scipy.sparse as sp
        rows = np.repeat(tv, 3, axis=1).ravel()
        cols = np.tile(tv, (1, 3)).ravel()
        self.K = sp.csr_matrix((Ke.ravel(), (rows, cols)), shape=(nv, nv))             # (nv, nv) m^2 / (Pa s)
        self.active = self.storage > 0                                                # vertices of permeable triangles
        # held vertices: 'pressure' hydraulic boundaries, by value or schedule (the value at the end of each step)
        self.bc = []
        held = np.zeros(nv, dtype=np.bool_)
        for bc in sim.scene["hydraulic_bc"]:
            if bc["type"] != "pressure":
                continue            # an injection or a well feeds the fracture network, which exchanges with the matrix
            verts = np.unique(sim.edges_named(bc["boundary"]))
            verts = verts[self.active[verts]]
            self.bc.append((verts, schedule.of_bc(bc, 1) if bc.get("schedule") else None, bc["value"]))
            held[verts] = True
        self.held = np.flatnonzero(held)
        self.free = np.flatnonzero(self.active & ~held)
        self.pore_q = np.zeros(nv)
        self.apply_boundaries(sim.time)
        # the pore pressure inside the breakable joints: their gap's area at each end joins its vertex's content,
        # and p pushes the faces apart (poro.joint_pore_forces); a joint that breaks keeps its last gap in the
        # content (frozen) and leaves the push to the fracture network's fluid
        self.joint_in_matrix = pore_joints(sim) if sim.has("cohesion") else np.zeros(m.n_joints, dtype=np.bool_)
        self.joint_pored = np.flatnonzero(self.joint_in_matrix)                       # (k,) joints pushed now
        self._joints_in_matrix = self.joint_pored.copy()     # (k,) whose gap is in the content, broken or not
        self.joint_vertex = m.node_vertex[m.joint_nodes[:, :2]] if m.n_joints else np.zeros((0, 2), np.int64)
        self.joint_gap0 = np.zeros((m.n_joints, 2))                                   # m^2 at the start
        if len(self.joint_pored):
            poro.joint_gap_volumes(sim.node_x, m.joint_nodes, self.joint_pored, self.joint_gap0)
        self.joint_gap = self.joint_gap0.copy()                                       # now (frozen once broken)
        self.vertex_dA = np.zeros(nv)                     # alpha (A - A0) / 3 per vertex now, m^2
        self._volume_change(sim)
        self.vertex_dA_prev = self.vertex_dA.copy()
        self.content0 = self.content()
        self.boundary_in = 0.0          # m^2 per m through the held vertices
        self.dissipated = 0.0           # J/m: Darcy flow plus backward Euler's own damping (1/2) S dp^2
        self.boundary_work = 0.0        # J/m: (p - p0) x inflow at the held vertices
        self._lu = None
        self._lu_dt = 0.0
        self.exchange_in = 0.0          # m^2 per m the matrix has taken from the fracture network
        self.handed_over = 0.0          # m^2 per m the joints joining the network took with them (in exchange_in, < 0)
        self.exchange_due = np.zeros(0)     # (nf,) m^2 each network node owes the matrix (negative: is owed)
        self.vertex_T = np.zeros(nv)        # (nv,) m^2/(Pa s): the exchange conductance now (none without a network)
        self.vertex_p_net = np.zeros(nv)    # (nv,) Pa: the network pressure it sees
        self.vertex_node = -np.ones(nv, dtype=np.int64)     # (nv,) the network node it sees
        self.exchange = sim.has("fluid_flow")
        if self.exchange:
            self._exchange_setup(sim)
        # the undrained constrained modulus lam + 2 mu + alpha^2 M is what a wave feels (the pressure answers the
        # next step's volume change): the solid's stable step and speed bound use it
        el = sim.effect("elasticity")
        el.p_wave = np.sqrt((el.lam + 2.0 * el.mu + self.tri_alpha ** 2 * np.where(permeable, M, 0.0)) / el.rho)

    # -- the exchange with a fracture network (decision, docs/physics.md) ------------------------------------
    def _exchange_setup(self, sim):
        """The conductance of each crack face and well wall to the matrix at its two end vertices: a skin of
        thickness l = (altitude of the face's triangle) / SKIN between the fracture's fluid and the face's vertex,
        so T = kappa L / l per face, half at each end; a crack element has two faces, a wall one."""
        m, fl = sim.model, sim.effect("fluid_flow")
        ev = m.edge_vertices
        area = m.tri_area0

        def face_conductance(edges, tris):
            L = np.linalg.norm(sim.mesh.points[ev[edges, 1]] - sim.mesh.points[ev[edges, 0]], axis=1)
            ok = tris >= 0
            t = np.maximum(tris, 0)
            altitude = 2.0 * area[t] / L
            return np.where(ok, self.mobility[t] * L * SKIN / altitude, 0.0)

        e = fl.crack_edge
        self.crack_T = 0.5 * (face_conductance(e, m.edge_tris[e, 0]) + face_conductance(e, m.edge_tris[e, 1]))
        self.crack_v0, self.crack_v1 = ev[e, 0], ev[e, 1]          # (nc,) the end vertices, T each
        # well walls: their faces' conductance, at their vertices, to the well's node
        index = {tuple(sorted(x)): i for i, x in enumerate(ev)}
        wv, wT, wn = [], [], []
        for name, node in zip(fl.well_names, fl.well_node):
            walls = np.array([index[tuple(sorted(x))] for x in sim.edges_named(name)], dtype=np.int64)
            T = 0.5 * face_conductance(walls, m.edge_tris[walls, 0])
            wv += [ev[walls, 0], ev[walls, 1]]
            wT += [T, T]
            wn += [np.full(2 * len(walls), node)]
        self.wall_vertex = np.concatenate(wv) if wv else np.zeros(0, np.int64)
        self.wall_T = np.concatenate(wT) if wT else np.zeros(0)
        self.wall_node = np.concatenate(wn) if wn else np.zeros(0, np.int64)
        self.exchange_due = np.zeros(len(fl.p))
        self._T_key = None
        self._T_raw = np.zeros(len(self.storage))            # (nv,) the raw conductances the factorisation holds
        self._compliance = np.zeros(len(fl.p))               # (nf,) each node's V / Kw it was factorised with
        self._T_work = None                                  # work arrays of poro.exchange_state

    def _exchange_state(self, sim):
        """vertex_T and vertex_p_net from the cracks in the network now and the wells; True when the conductances
        changed (the factorisation is then redone). The network's side is taken implicitly: a saturated node of
        volume V gives up dq with a pressure drop of Kw dq / V, so in series with the skin the conductance is
        T / (1 + dt T_node Kw / V) (T_node: all its vertices'); the factorisation holds it while the network is
        unchanged and no node's V / Kw has fallen below half the value it was factorised with
        (fdem.kernels.poro.exchange_state)."""
        fl = sim.effect("fluid_flow")
        if self._T_work is None:
            self._T_work, self._T_node, self._compliance_work = np.zeros(len(self.storage)), np.zeros(len(fl.p)), \
                np.zeros(len(fl.p))
        stale = poro.exchange_state(fl.crack_in_network, self.crack_v0, self.crack_v1, self.crack_T, self.wall_vertex,
                                    self.wall_T, self.wall_node, self.held, self.active, fl.crack_f0, fl.crack_f1, fl.p,
                                    fl.s, fl.V, fl.Kw_node, sim.dt, self._T_key is None, self._T_raw, self._compliance,
                                    self.vertex_T, self.vertex_p_net, self.vertex_node, self._T_work, self._T_node,
                                    self._compliance_work)
        self._T_key = True
        return stale

    def fluid_losses(self, sim, fl, t, dt):
        """The network's side of the exchange (FluidFlow.apply_losses): each node pays what it owes the matrix from the
        steps before, at most the fluid it holds; a negative debt (the matrix drained into the fracture) is paid in
        full. Returns (nf,) m^2."""
        due = self.exchange_due
        pay = np.where(due > 0, np.minimum(due, np.maximum(fl.V + fl.e, 0.0)), due)
        pay[~fl.in_network] = 0.0
        due -= pay
        return pay

    def apply_boundaries(self, t):
        for verts, sch, value in self.bc:
            self.pore_q[verts] = (float(sch.at(t)[0]) if sch is not None else value) - self.p0

    def _volume_change(self, sim):
        """vertex_dA: the triangles' alpha (A - A0) / 3 and the joints' gap change at each end's vertex."""
        m = sim.model
        poro.vertex_volume_change(sim.node_x, m.tri_nodes, self.tri_vertices, m.tri_area0, self.tri_alpha, self.vertex_dA)
        if len(self._joints_in_matrix):
            poro.joint_gap_volumes(sim.node_x, m.joint_nodes, self.joint_pored, self.joint_gap)
            poro.joint_gap_change(self._joints_in_matrix, self.joint_vertex, self.joint_gap, self.joint_gap0,
                                  self.vertex_dA)

    def joints_broken(self, sim, js):
        """Joints js (k,) broke: the pore pressure stops pushing them. Without a fracture network to take them over
        their gap stays in the content as it was (frozen); with one, joints_to_network hands their fluid over."""
        if len(self.joint_pored) and self.joint_in_matrix[js].any():
            self.joint_pored = np.setdiff1d(self.joint_pored, js)

    def joints_to_network(self, sim, js):
        """Joints js (k,) joined the fracture network (broken, or softened with fluid.enter_joints = "softening"): the
        network's fluid fills their gap and pushes their faces from now on, so the matrix lets them go. The pore fluid
        in each end's gap, V_k - V_k(0) (m^2 per m, as the content counted it), leaves its vertex's content and is
        owed to the network node there (exchange_due, paid by fluid_losses); the matrix's books count it as
        exchanged, so both mass balances hold. Without the hand-over the gap's fluid would stay in the matrix while
        the network filled the same opening again (docs/physics.md, "Pore pressure in the joints")."""
        js = np.intersect1d(js, self._joints_in_matrix)
        if not len(js):
            return
        self.joint_pored = np.setdiff1d(self.joint_pored, js)
        self._joints_in_matrix = np.setdiff1d(self._joints_in_matrix, js)
        g = (self.joint_gap[js] - self.joint_gap0[js]).ravel()                  # (2k,) m^2 per m, end by end
        v = self.joint_vertex[js].ravel()
        np.add.at(self.vertex_dA, v, -g)
        self.exchange_in -= float(g.sum())
        self.handed_over += float(g.sum())
        np.add.at(self.exchange_due, sim.effect("fluid_flow").vertex_to_fluid[v], -g)

    def joint_prestress_work(self):
        """J/m: the work of the initial pore pressure p0 on the joints' gaps, p0 (V - V0): the pore pressure pushes
        with p, of which only p - p0 is the coupling's transposed pair; p0's part is a constant load, as the in-situ
        stress is."""
        return self.p0 * float((self.joint_gap - self.joint_gap0)[self.joint_in_matrix].sum()) if self.p0 else 0.0

    @property
    def pore_p(self):
        """(nv,) Pa: the pore pressure, p0 + pore_q (a new array)."""
        return self.p0 + self.pore_q

    def content(self):
        """Fluid content of the matrix relative to p0 and A0 (m^2 per m): sum S (p - p0) + alpha (A - A0) / 3."""
        a = self.active
        return float((self.storage[a] * self.pore_q[a]).sum() + self.vertex_dA[a].sum())

    # -- hooks ----------------------------------------------------------------------------------------------
    def solid_forces(self, sim):
        poro.pore_pressure_forces(sim.node_x, sim.model.tri_nodes, self.tri_vertices, self.tri_alpha, self.pore_q,
                                  0.0, sim.node_f)
        if len(self.joint_pored):
            poro.joint_pore_forces(sim.node_x, sim.model.joint_nodes, self.joint_pored, self.joint_vertex, self.pore_q,
                                   self.p0,
                                   sim.node_f)

    def _factorise(self, sim, dt):
        """The LDL^T factors (fdem.sparse.Factor, fdem.kernels.sparse_ldl) of backward Euler's matrix on the free
        vertices, S + dt (K + T): symmetric positive definite (the storage is positive on every free vertex), so no
        pivoting; one factorisation serves every step until dt or the exchange set changes."""
        from scipy.sparse import diags

        from .sparse import Factor
        f = self.free
        diag = self.storage + dt * self.vertex_T if self.exchange else self.storage
        A = (diags(diag) + dt * self.K)[f][:, f].tocsc()
        A.sum_duplicates()
        A.sort_indices()
        lu = Factor(A.indptr.astype(np.int64), A.indices.astype(np.int64))
        bad = lu.numeric(A.data)
        if bad < lu.n:
            from .errors import NumericalError
            v = int(f[lu.perm[bad]])
            raise NumericalError(
                f"step {sim.step_count}: the permeable matrix's backward-Euler matrix is not positive definite at "
                f"vertex {v} (storage {self.storage[v]:.3e} m^2/Pa); likely cause: a free vertex with no storage "
                f"(biot_modulus or a triangle's area)", step=sim.step_count, entity=f"vertex {v}",
                cause="matrix flow system not positive definite")
        return lu

    def after_node_update(self, sim, dt):
        """Backward Euler for p at the end of the step just integrated (positions x^(n+1), time t + dt)."""
        self.vertex_dA_prev[:] = self.vertex_dA
        self._volume_change(sim)
        q_old = self.pore_q.copy()
        self.apply_boundaries(sim.time + dt)
        f, h = self.free, self.held
        dC = self.vertex_dA - self.vertex_dA_prev
        refactor = self.exchange and self._exchange_state(sim)
        if len(f):
            if self._lu is None or self._lu_dt != dt or refactor:
                self._lu, self._lu_dt = self._factorise(sim, dt), dt
                self._K_fh = self.K[f][:, h].tocsr()
            # for q = p - p0 (K has the constants in its kernel, so K p = K q)
            rhs = np.empty(len(f))
            Kfh = self._K_fh
            poro.backward_euler_rhs(f, h, self.storage, q_old, dC, Kfh.indptr, Kfh.indices, Kfh.data, self.pore_q, dt,
                                    self.exchange, self.vertex_T, self.vertex_p_net, self.p0, rhs)
            x = np.empty(len(f))
            self._lu.solve(rhs, x)
            self.pore_q[f] = x
        # backward Euler's exchange over the step, owed by the network's nodes until they pay (fluid_losses); the
        # inflow at the held vertices is each one's residual; the dissipation is Darcy's flow's and the step's own
        K = self.K
        ex_in, ex_work, b_in, b_work, dissipated, bad = poro.backward_euler_books(
            h, self.storage, self.pore_q, q_old, dC, K.indptr, K.indices, K.data, dt, self.exchange, self.vertex_T,
            self.vertex_p_net, self.vertex_node, self.p0, self.exchange_due)
        self.exchange_in += ex_in
        self.boundary_work += ex_work
        self.boundary_in += b_in
        self.boundary_work += b_work
        self.dissipated += dissipated
        if bad >= 0:
            from .errors import NumericalError
            raise NumericalError(f"step {sim.step_count}: pore pressure at vertex {bad} is not finite; likely cause: "
                                 f"{sim._load_cause()}", step=sim.step_count, entity=f"vertex {bad}", cause="non-finite pore pressure")

    def stable_dt(self, sim):
        el = sim.effect("elasticity")
        dt = sim.model.tri_h / el.p_wave
        t = int(np.argmin(dt))
        return float(dt[t]), (f"undrained P-wave crossing of triangle {t} (h = {sim.model.tri_h[t]:.3g} m, c_p = "
                              f"{el.p_wave[t]:.4g} m/s with alpha^2 M)")

    def mass_balance(self):
        stored = self.content() - self.content0
        scale = max(abs(stored), abs(self.boundary_in),
                    float((self.storage * np.abs(self.pore_q)).sum()), float(np.abs(self.vertex_dA).sum()), 1e-300)
        return stored, (stored - self.boundary_in - self.exchange_in) / scale

    def energies(self, sim):
        stored, err = self.mass_balance()
        q = self.pore_q
        return {"pore_energy": 0.5 * float((self.storage * q * q).sum()), "pore_dissipated": self.dissipated,
                "pore_boundary_work": self.boundary_work, "matrix_fluid_stored": stored,
                "matrix_inflow": self.boundary_in, "matrix_mass_error": err, "matrix_from_network": self.exchange_in,
                "matrix_exchange_owed": float(self.exchange_due.sum()), "matrix_handed_over": self.handed_over, "pore_prestress_work": self.joint_prestress_work(),
                "max_pore_pressure": self.p0 + float(self.pore_q[self.active].max(initial=0.0))}

    def fields(self, sim):
        return {"pore_pressure": self.pore_p}


# the exchange skin: a tenth of the face's triangle (decision, docs/physics.md)
SKIN = 10.0


def pore_joints(sim):
    """The joints inside the permeable matrix whose strength the pore pressure reaches (decision, docs/physics.md,
    "Pore pressure in the joints"): breakable joints, not broken at the start, between two permeable triangles;
    (nj,) bool. The unbreakable joints are numerical glue whose strength never matters: they are left as they are."""
    m = sim.model
    if m.n_joints == 0:
        return np.zeros(0, dtype=np.bool_)
    mats = [sim.scene["materials"][n] for n in sim.mesh.material_names]
    permeable = np.array([(mt["permeability"] or 0.0) > 0 for mt in mats])[m.tri_material]
    a, b = m.edge_tris[m.joint_edge, 0], m.edge_tris[m.joint_edge, 1]
    return m.joint_breakable & ~m.joint_preset & permeable[a] & permeable[b]


def check_scene(file, data, has_fluid):
    """The scene rules of a permeable matrix (fdem.scene._effects calls it when a material has permeability > 0)."""
    if not has_fluid:
        raise SceneError(file, "fluid", None, "a [fluid] section: a permeable material (permeability > 0) needs the pore "
                         "fluid's viscosity (fluid.viscosity)")
    if data["model"]["rigid"]:
        raise SceneError(file, "model.rigid", True, "false with a permeable material (the matrix is poroelastic)")
    if data["time"]["mode"] == "quasi_static":
        raise SceneError(file, "time.mode", "quasi_static", "'dynamic' with a permeable material (pore pressure "
                         "diffuses in real time; dynamic relaxation has none)")
    for key in ("leak_off", "spurt"):
        if data["fluid"][key] > 0:
            raise SceneError(file, f"fluid.{key}", data["fluid"][key], "0 in a scene with a permeable matrix (Carter "
                             "leak-off is a fracture network's loss; the matrix takes up fluid by its own flow)")
    for name, mt in data["materials"].items():
        if mt["permeability"] > 0 and mt["biot_modulus"] is None:
            raise SceneError(file, f"materials.{name}.biot_modulus", None, "a positive Biot modulus M in Pa for a "
                             "permeable material (1/M = phi / K_f + (alpha - phi) / K_s)")
    network = not data["model"]["continuous"]
    allowed = ("pressure", "injection", "wellbore") if network else ("pressure",)
    for i, bc in enumerate(data["hydraulic_bc"]):
        if bc["type"] not in allowed:
            raise SceneError(file, f"hydraulic_bc[{i}].type", bc["type"],
                             " or ".join(f"'{a}'" for a in allowed) + " in a scene with a permeable matrix"
                             + (" (the fracture network's injection and wells exchange with the matrix through the "
                                "crack faces and the well's wall; a 'pressure' holds both)" if network else
                                " and no fracture network (a held pore pressure; other boundaries are impermeable)"))
