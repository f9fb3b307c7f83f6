"""Physical effects: each owns its arrays and kernels and plugs into the time loop.

The Simulation builds only the effects a scene enables, so a dry scene allocates no fluid arrays and
a rigid seepage-only scene allocates no joints and calls no solid kernel. Hooks (all optional):
  solid_forces(sim)   add internal forces into sim.node_f, external ones (loads, gravity) into sim.node_fext
  on_broken(sim, js)  joints js just broke
  fluid_advance(sim, dt)
  fluid_losses(sim, fluid, t, dt) -> (nf,) volumes (m^2) the network's nodes lose over the step just advanced
  coupling_forces(sim)
  stable_dt(sim)      -> (dt, reason) or None
  energies(sim)       -> dict of scalars for history.csv
  half_step_energy(sim) -> J/m to add to the effect's stored energies in the energy balance, to bring them to the
                       half step t + dt/2 where the central difference's velocity, kinetic energy and work live
  fields(sim)         -> dict of arrays
"""
from __future__ import annotations

import math

import numpy as np

from . import schedule
from .errors import NumericalError, SceneError
from .kernels import elastic, fluid, integrate, joints, leakoff, network
from .model import boundary_faces, boundary_nodes, csr_from_pairs


def _material_values(sim, key):
    """(nm,) the value of `key` of each material, in the mesh's material order."""
    return np.array([sim.scene["materials"][n][key] for n in sim.mesh.material_names], dtype=np.float64)


def _material_array(sim, key, per="tri"):
    vals = _material_values(sim, key)
    idx = sim.model.tri_material if per == "tri" else sim.model.joint_material
    return vals[idx]


class Effect:
    name = "effect"


class Elasticity(Effect):
    """Constant-strain triangles: finite-rotation St Venant-Kirchhoff, plane strain or stress, in-situ pre-stress."""
    name = "elasticity"

    def __init__(self, sim):
        m = sim.model
        plane_stress = sim.scene["model"]["plane"] == "stress"
        # per material, then per triangle: a call per triangle was a second of a 1M-triangle set-up
        lam_mu = np.array([elastic.lame_parameters(E, nu, plane_stress) for E, nu in
                           zip(_material_values(sim, "youngs_modulus"), _material_values(sim, "poisson_ratio"))],
                          dtype=np.float64).reshape(-1, 2)
        self.lam = lam_mu[m.tri_material, 0].copy()
        self.mu = lam_mu[m.tri_material, 1].copy()
        self.rho = _material_array(sim, "density")
        self.visc = np.zeros(m.n_triangles)
        s0 = sim.scene["in_situ_stress"]
        self.sigma0 = np.tile(np.array([s0["sxx"], s0["syy"], s0["sxy"]]), (m.n_triangles, 1))
        self.prestressed = any(s0[k] != 0 for k in ("sxx", "syy", "sxy"))
        self.stress = np.zeros((m.n_triangles, 3))
        self.visc_power = np.zeros(m.n_triangles)
        self.visc_rate = np.zeros((m.n_triangles, 3))     # the rate of deformation of the last step (viscous work)
        self.p_wave = np.sqrt((self.lam + 2 * self.mu) / self.rho)
        self.corner_f = np.zeros((3 * m.n_triangles, 2)) if m.continuous else None

    def _triangle_pass(self, sim, forces, stress, power, rate):
        """The triangles' kernel: forces into `forces` (the per-corner slots of a continuous mesh, else the nodes')."""
        m = sim.model
        if m.continuous:
            elastic.triangle_corner_forces(sim.node_x, sim.node_v, m.tri_nodes, m.tri_Dinv0, self.lam, self.mu,
                                           self.visc, self.sigma0, forces, stress, power, rate)
        else:
            elastic.triangle_forces(sim.node_x, sim.node_v, m.tri_nodes, m.tri_Dinv0, m.tri_area0, self.lam, self.mu,
                                    self.visc, self.sigma0, forces, stress, power, rate)

    def solid_forces(self, sim):
        m = sim.model
        self._triangle_pass(sim, self.corner_f if m.continuous else sim.node_f, self.stress, self.visc_power,
                            self.visc_rate)
        if m.continuous:
            joints.gather_slots(m.node_corner_ptr, m.node_corner_slot, self.corner_f, sim.node_f)

    def pending_viscous_work(self, sim):
        """The viscous work (J/m) of the last step, which the next step's triangle pass would report: the kernel run
        on scratch copies, so the state and the step's forces are left as they are."""
        m = sim.model
        power = np.zeros(m.n_triangles)
        self._triangle_pass(sim, np.zeros_like(self.corner_f if m.continuous else sim.node_f),
                            np.zeros((m.n_triangles, 3)), power, self.visc_rate.copy())
        return sim.dt * float(power.sum())

    def stable_dt(self, sim):
        dt = sim.model.tri_h / self.p_wave
        t = int(np.argmin(dt))
        return float(dt[t]), f"P-wave crossing of triangle {t} (h = {sim.model.tri_h[t]:.3g} m, c_p = {self.p_wave[t]:.4g} m/s)"

    def _strain_and_prestress(self, sim, node_x):
        m = sim.model
        e = elastic.triangle_strain_energy(node_x, m.tri_nodes, m.tri_Dinv0, m.tri_area0, self.lam, self.mu)
        if self.prestressed:
            e += elastic.triangle_prestress_work(node_x, m.tri_nodes, m.tri_Dinv0, m.tri_area0, self.sigma0)
        return e

    def half_step_energy(self, sim):
        # the energies are those of x_(n+1), a half step ahead of the velocity's t_(n+1/2): the mean of x_n's and
        # x_(n+1)'s is that time's to second order (x_n = x_(n+1) - dt v_(n+1/2))
        return 0.5 * (self._strain_and_prestress(sim, sim.node_x - sim.dt * sim.node_v)
                      - self._strain_and_prestress(sim, sim.node_x))

    def energies(self, sim):
        m = sim.model
        out = {"elastic_energy": elastic.triangle_strain_energy(sim.node_x, m.tri_nodes, m.tri_Dinv0, m.tri_area0, self.lam, self.mu)}
        if self.prestressed:
            out["prestress_work"] = elastic.triangle_prestress_work(sim.node_x, m.tri_nodes, m.tri_Dinv0, m.tri_area0,
                                                                    self.sigma0)
        return out

    def fields(self, sim):
        return {"stress": self.stress}


class Damping(Effect):
    """Munjiza's viscous material damping (per-material ratio of 2 h sqrt(E rho)), global mass damping and Cundall's
    local damping."""
    name = "damping"

    def __init__(self, sim):
        el = sim.effect("elasticity")
        ratio = _material_array(sim, "damping_ratio")
        E = _material_array(sim, "youngs_modulus")
        el.visc[:] = ratio * 2.0 * sim.model.tri_h * np.sqrt(E * el.rho)
        sim.damping_c = sim.scene["model"]["global_damping"]
        sim.local_damping = sim.scene["model"]["local_damping"]
        self.elasticity = el
        self.viscous = bool((el.visc > 0).any())
        self.dissipated = 0.0

    def after_step(self, sim, mass_damped):
        if self.viscous:
            self.dissipated += sim.dt * float(self.elasticity.visc_power.sum())
        self.dissipated += mass_damped

    def energies(self, sim):
        # each triangle pass reports the viscous work of the step before it: the last step's is taken apart
        pending = self.elasticity.pending_viscous_work(sim) if self.viscous else 0.0
        return {"damping_dissipated": self.dissipated + pending}


class Cohesion(Effect):
    """Cohesive joints: pre-peak penalty, Mohr-Coulomb strength, Munjiza softening, mixed-mode damage, breakage."""
    name = "cohesion"
    checkpoint_lists = ("events",)   # (step, joint, mode, x, y) rows: part of the state a checkpoint keeps

    def __init__(self, sim):
        m = sim.model
        nj = m.n_joints
        self.h = m.joint_length0.copy()
        self.ft = _material_array(sim, "tensile_strength", "joint")
        self.c = _material_array(sim, "cohesion", "joint")
        self.tanphi = np.tan(np.radians(_material_array(sim, "friction_angle", "joint")))
        self.pf = _material_array(sim, "pf", "joint")
        # the kernel reads the law per material (a table that stays in cache), the per-joint arrays above are for
        # the Python side; GI and GII are the energies of the softening branch only (Y-Geo's convention, DESIGN 7):
        # f (r - peak) int z = G; the pre-peak penalty energy (2/3) f peak is elastic and not counted
        mats = [sim.scene["materials"][n] for n in sim.mesh.material_names]
        col = lambda key: np.array([mt[key] for mt in mats], dtype=np.float64)
        self.law = joints.material_law(col("pf"), col("tensile_strength"), col("cohesion"),
                                       np.tan(np.radians(col("friction_angle"))), col("GI"), col("GII"))
        self.joint_law = np.asarray(m.joint_material, dtype=np.int32)
        self.nodes = m.joint_nodes.astype(np.int32)        # half the index traffic of the model's int64 copy
        self.node_force = np.zeros((m.n_nodes, 2, 2))   # each node's two joint slots, summed by the node update
        self.broken = m.joint_preset.copy()
        self.damage = np.zeros((nj, 2))
        self.damage[self.broken] = 1.0
        self.offset, _ = self.in_situ_offsets(sim)
        self.offset_in_kernel = self.offset if self.offset.any() else np.zeros((0, 2))
        self.state = np.repeat(self.offset[:, None, :], 2, axis=1)    # (nj, 2, 2): opening and slip of each end
        self.work = np.zeros(nj)
        self.soft_work = np.zeros(nj)
        self.newly = np.zeros(nj, dtype=np.bool_)
        self.events = []   # (step, joint, mode, x, y)
        # with fluid.enter_joints = "softening", joints join the fluid network once past their peak
        self.report_softening = sim.scene["fluid"]["enter_joints"] == "softening" if "fluid_flow" in sim.enabled else False
        self.softening_reported = self.broken.copy()

    def in_situ_offsets(self, sim):
        """(offsets (nj, 2) m, tractions (nj, 2) Pa): the normal and tangential penalty displacements under which
        each joint carries the in-situ traction sigma0 . n (normal, shear) at the start, as the triangles carry
        sigma0: the pre-stressed model starts in equilibrium instead of releasing the joints' share of the
        pre-stress as waves (docs/physics.md)."""
        m = sim.model
        s0 = sim.scene["in_situ_stress"]
        sig = np.array([[s0["sxx"], s0["sxy"]], [s0["sxy"], s0["syy"]]])
        # in the permeable matrix the breakable joints carry the effective traction sigma0 . n + p0 (the pore
        # pressure pushes their faces apart with p: fdem.matrix_flow.pore_joints, docs/physics.md)
        p_in = np.zeros(m.n_joints)
        if "matrix_flow" in sim.enabled and s0["pore_pressure"]:
            from .matrix_flow import pore_joints
            p_in[pore_joints(sim)] = s0["pore_pressure"]
        if not sig.any() and not p_in.any():
            return np.zeros((m.n_joints, 2)), np.zeros((m.n_joints, 2))
        x = m.node_x0
        t = 0.5 * (x[m.joint_nodes[:, 1]] + x[m.joint_nodes[:, 3]] - x[m.joint_nodes[:, 0]] - x[m.joint_nodes[:, 2]])
        t /= np.linalg.norm(t, axis=1)[:, None]
        n = np.column_stack([t[:, 1], -t[:, 0]])       # outward from triangle A, as in the kernel
        trac = n @ sig                                  # sigma0 . n (sigma0 symmetric)
        sig_n, tau = (trac * n).sum(axis=1) + p_in, (trac * t).sum(axis=1)
        h, pf = self.h, self.pf
        o_off, s_off = sig_n * h / pf, tau * h / pf     # the linear law of unbreakable joints and of compression
        brk = m.joint_breakable & ~self.broken
        fs = self.c - np.minimum(sig_n, 0.0) * self.tanphi
        bad = brk & ((sig_n >= self.ft) | (np.abs(tau) >= fs))
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise SceneError(sim.scene.path, "in_situ_stress", f"sxx={s0['sxx']:g}, syy={s0['syy']:g}, sxy={s0['sxy']:g}",
                             f"a stress within the joints' strength: on joint {j} it gives a normal traction of "
                             f"{sig_n[j]:.4g} Pa and a shear of {tau[j]:.4g} Pa against ft = {self.ft[j]:.4g} Pa and a "
                             f"shear strength of {fs[j]:.4g} Pa")
        # breakable joints: invert the pre-peak laws sig = ft (2x - x^2), tau = fs (2y - y^2)
        ten = brk & (sig_n > 0)
        op = 2.0 * self.ft * h / pf
        o_off[ten] = op[ten] * (1.0 - np.sqrt(1.0 - sig_n[ten] / self.ft[ten]))
        sp = 2.0 * fs * h / pf
        y = 1.0 - np.sqrt(1.0 - np.abs(tau[brk]) / fs[brk])
        s_off[brk] = np.sign(tau[brk]) * sp[brk] * y
        return np.column_stack([o_off, s_off]), np.column_stack([sig_n, tau])

    def solid_forces(self, sim):
        m = sim.model
        nb = joints.joint_forces(sim.node_x, self.nodes, self.h, self.joint_law, self.law, self.offset_in_kernel,
                                 m.joint_breakable, self.broken, self.damage, self.state, self.work, self.soft_work,
                                 self.newly, self.node_force)
        if nb:
            js = np.flatnonzero(self.newly)
            for j in js:
                o = np.abs(self.state[j, :, 0]).max()
                s = np.abs(self.state[j, :, 1]).max()
                mode = "I" if o >= s else "II"
                x, y = sim.node_x[m.joint_nodes[j, :2]].mean(axis=0)
                self.events.append((sim.step_count, int(j), mode, float(x), float(y)))
            sim.joints_broken(js)
        if self.report_softening:
            fresh = joints.newly_softening(self.damage, self.softening_reported)
            if len(fresh):
                sim.joints_softening(fresh)

    def break_joints(self, sim, js):
        """Break the joints js (indices) from outside the kernel, as a benchmark or a test does: damage 1, flagged
        broken (the kernel then writes zeros for them), and announced to contact and fluid like a breakage."""
        self.broken[js] = True
        self.damage[js] = 1.0
        sim.joints_broken(js)

    def stable_dt(self, sim):
        m = sim.model
        # Gershgorin bound per node: omega^2 <= 2 sum(k_spring) / m, k_spring = pf L / (2 h) = pf / 2 per end
        k = np.zeros(m.n_nodes)
        np.add.at(k, m.joint_nodes.ravel(), np.repeat(self.pf / 2.0, 4))
        el = sim.effect("elasticity")
        w_tri = np.repeat(2.0 * el.p_wave / m.tri_h, 3)
        w2 = w_tri ** 2 + 2.0 * k / m.node_mass
        n = int(np.argmax(w2))
        return float(2.0 / np.sqrt(w2[n])), f"joint penalty pf = {self.pf.max():.3g} Pa with triangle stiffness at node {n}"

    def half_step_energy(self, sim):
        # the joints' work runs to x_n, where the step's joint forces were taken: on to t_(n+1/2) they do
        # -f . v dt / 2 more
        return -0.5 * sim.dt * float(np.einsum("ikd,id->", self.node_force, sim.node_v))

    def energies(self, sim):
        grown = self.broken & ~sim.model.joint_preset
        return {"joint_work": float(self.work.sum()), "fracture_dissipated": float(self.soft_work.sum()),
                "broken_joints": int(grown.sum()), "fracture_length": float(self.h[grown].sum())}

    def fields(self, sim):
        return {"joint_damage": self.damage.mean(axis=1), "joint_broken": self.broken}


class Gravity(Effect):
    name = "gravity"

    def __init__(self, sim):
        g = np.asarray(sim.scene["model"]["gravity"])
        self.force = sim.model.node_mass[:, None] * g[None, :]

    def solid_forces(self, sim):
        sim.node_fext += self.force


class Loads(Effect):
    """Tractions and pressures on boundaries (pressure follows the deformed faces); velocities via the integrator."""
    name = "loads"

    def __init__(self, sim):
        m = sim.model
        self.traction = np.zeros((m.n_nodes, 2))
        faces, p, rate = [], [], []
        self.traction_schedules = []      # (node weight (nn,) m, Schedule of [tx, ty] Pa): scheduled tractions
        self.pressure_schedules = []      # (faces slice, Schedule of [p] Pa): scheduled pressures
        n_faces = 0
        for bc in sim.scene["mechanical_bc"]:
            edges = sim.edges_named(bc["boundary"])
            if bc["type"] == "traction":
                f = boundary_faces(m, edges)
                L = np.linalg.norm(m.node_x0[f[:, 1]] - m.node_x0[f[:, 0]], axis=1)
                if bc.get("schedule"):
                    w = np.zeros(m.n_nodes)
                    np.add.at(w, f[:, 0], 0.5 * L)
                    np.add.at(w, f[:, 1], 0.5 * L)
                    self.traction_schedules.append((w, schedule.of_bc(bc, 2)))
                    continue
                for col in range(2):
                    np.add.at(self.traction[:, col], f[:, 0], 0.5 * L * bc["value"][col])
                    np.add.at(self.traction[:, col], f[:, 1], 0.5 * L * bc["value"][col])
            elif bc["type"] == "pressure":
                f = boundary_faces(m, edges)
                faces.append(f)
                if bc.get("schedule"):
                    self.pressure_schedules.append((slice(n_faces, n_faces + len(f)), schedule.of_bc(bc, 1)))
                p.append(np.full(len(f), 0.0 if bc.get("schedule") else bc["value"][0]))
                rate.append(np.full(len(f), bc.get("pressure_rate") or 0.0))
                n_faces += len(f)
        self.face_nodes = np.vstack(faces) if faces else np.zeros((0, 2), dtype=np.int64)
        self.face_pressure0 = np.concatenate(p) if p else np.zeros(0)
        self.face_rate = np.concatenate(rate) if rate else np.zeros(0)      # Pa/s
        self.face_pressure = self.face_pressure0.copy()
        self.ramped = bool(np.any(self.face_rate != 0))
        self.has_traction = bool(self.traction.any())
        self.writes_fext = self.has_traction or len(self.face_nodes) > 0 or bool(self.traction_schedules)

    def solid_forces(self, sim):
        if self.has_traction:
            sim.node_fext += self.traction
        for w, sch in self.traction_schedules:
            sim.node_fext += w[:, None] * sch.at(sim.time)[None, :]
        if self.ramped:
            # the same convention as the hydraulic ramp: the value at the start of the step, value + rate t
            self.face_pressure[:] = self.face_pressure0 + self.face_rate * sim.time
        for sl, sch in self.pressure_schedules:
            self.face_pressure[sl] = sch.at(sim.time)[0]
        if len(self.face_nodes):
            integrate.face_pressure_forces(sim.node_x, self.face_nodes, self.face_pressure, self.face_pressure, sim.node_fext)


# fluid.scheme = 'auto' (decision, docs/physics.md): one implicit step costs about as much as 5-28 explicit sub-steps
# on the bench's network blocks (375-1,551 network nodes, one thread: scripts/implicit_substeps.py), so a solid step
# that would need more than this many sub-steps takes one backward-Euler solve instead
AUTO_SUBSTEPS = 20


class FluidFlow(Effect):
    """Cubic-law flow in crack elements of the hydraulic fracture network (Eqs. 2-10) and the network update."""
    name = "fluid_flow"

    def __init__(self, sim):
        m, fl = sim.model, sim.scene["fluid"]
        self.Kw, self.mu, self.rho_g = fl["bulk_modulus"], fl["viscosity"], fl["density"] * fl["gravity"]
        self.a0, self.ares, self.amax = fl["a0"], fl["ares"], fl["amax"]
        self.fixed_aperture = fl["aperture"] == "fixed"
        self.implicit = fl["scheme"] == "implicit"
        # 'auto': explicit sub-cycles, or one implicit solve in a solid step that would need more than AUTO_SUBSTEPS
        self.auto = fl["scheme"] == "auto"
        if self.auto and not sim.solid:
            raise SceneError(sim.scene.path, "fluid.scheme", "auto", "'explicit' or 'implicit' in a scene without the "
                             "solid (elasticity): 'auto' chooses per solid step")
        self.implicit_steps = 0     # the solid steps 'auto' took with one implicit solve
        self.crack_w = np.zeros(0)
        self.active_set_iterations = 0     # the most active-set passes one implicit step needed
        # candidate crack elements: edges that are or may become cracks
        if fl["flow_paths"] == "all_edges":
            cand = np.flatnonzero(m.edge_internal)
        else:
            cand = np.flatnonzero(m.edge_preset)
            if m.joint_edge is not None:
                cand = np.union1d(cand, m.joint_edge[m.joint_breakable | m.joint_preset])
        # seepage needs every edge to be a candidate; hydraulic boundaries add their vertices
        ev = m.edge_vertices[cand]
        bc_verts = [np.unique(sim.edges_named(bc["boundary"])) for bc in sim.scene["hydraulic_bc"]]
        verts = np.unique(np.concatenate([ev.ravel()] + bc_verts)) if len(ev) or bc_verts else np.zeros(0, np.int64)
        # a wellbore is one fluid node for its whole wall (decision, docs/physics.md): its first wall vertex stands for
        # the rest, which map to it and hold no node of their own
        wells = [(bc, w) for bc, w in zip(sim.scene["hydraulic_bc"], bc_verts) if bc["type"] == "wellbore"]
        for _, w in wells:
            verts = np.setdiff1d(verts, w[1:])
        self.vertex = verts                                   # (nf,) mesh vertex of each fluid node
        vmap = -np.ones(len(sim.mesh.points), dtype=np.int64)
        vmap[verts] = np.arange(len(verts))
        for _, w in wells:
            vmap[w] = vmap[w[0]]
        self.vertex_to_fluid = vmap
        if wells:
            # a chord joining two points of one wall would be a crack from the well to itself: no flow path
            keep = vmap[ev[:, 0]] != vmap[ev[:, 1]]
            cand, ev = cand[keep], ev[keep]
        self.well_node = np.array([vmap[w[0]] for _, w in wells], dtype=np.int64)      # (k,) fluid node of each well
        self.well_volume = np.array([bc["well_volume"] for bc, _ in wells], dtype=float)   # (k,) m^2 per m
        self.well_names = [bc["boundary"] for bc, _ in wells]
        nf, nc = len(verts), len(cand)
        self.crack_edge = cand
        self.crack_f0 = vmap[ev[:, 0]].copy()
        self.crack_f1 = vmap[ev[:, 1]].copy()
        self.crack_joint = m.edge_joint[cand].copy() if m.edge_joint is not None else -np.ones(nc, dtype=np.int64)
        pts = sim.mesh.points
        self.crack_length = np.linalg.norm(pts[ev[:, 1]] - pts[ev[:, 0]], axis=1)
        self.crack_aperture = np.full(nc, self.a0)
        self.crack_q = np.zeros(nc)
        if fl["flow_paths"] == "all_edges":
            self.crack_active = np.ones(nc, dtype=np.bool_)
        else:
            self.crack_active = m.edge_preset[cand].copy()   # pre-set cracks; broken joints join via on_cracks
        self.crack_in_network = np.zeros(nc, dtype=np.bool_)
        # fluid node -> crack CSR with signs (+1: flow enters the node when q > 0)
        owner = np.concatenate([self.crack_f0, self.crack_f1])
        ptr, order = csr_from_pairs(owner, nf)
        self.ptr = ptr
        self.fcrack = np.concatenate([np.arange(nc), np.arange(nc)])[order]
        self.fsign = np.concatenate([-np.ones(nc), np.ones(nc)])[order]
        self.y = pts[verts, 1].copy()
        holes = {h["name"]: h for h in sim.scene["geometry"]["holes"]}
        for n, name in zip(self.well_node, self.well_names):
            self.y[n] = holes[name]["center"][1]      # the well's head is taken at its centre
        self.p = np.zeros(nf)
        self.Kw_node = np.full(nf, self.Kw)   # bulk modulus per node: Kw, or less where the coupling limiter acts
        self.limited_nodes = 0                 # the most nodes the limiter has held below Kw in one step
        self.Kw_min_ratio = 1.0                # the smallest Kw_node / Kw it has used
        self._min_node_mass = None
        self._face_length = None       # scratch of the coupling limiter
        self.s = np.zeros(nf)
        self.e = np.zeros(nf)       # excess of fluid volume over pore volume: stored fluid = V + e
        self.V = np.zeros(nf)
        self.Vprev = np.zeros(nf)
        self.Q = np.zeros(nf)
        self.ksum = np.zeros(nf)
        self.inject = np.zeros(nf)
        self.in_network = np.zeros(nf, dtype=np.bool_)
        self.bc_kind = np.zeros(nf, dtype=np.int64)
        self.bc_p = np.zeros(nf)
        self.bc = []
        self.bc_schedules = []      # the Schedule of each boundary condition with a schedule, else None
        for bc in sim.scene["hydraulic_bc"]:
            nodes = np.unique(vmap[sim.edges_named(bc["boundary"])])     # a well's wall vertices are one node
            self.bc.append((bc, nodes))
            self.bc_schedules.append(schedule.of_bc(bc, 1) if bc.get("schedule") else None)
            self.in_network[nodes] = True
        self.injected = 0.0
        self.lost = 0.0             # volume removed by fluid_losses effects (leak-off), m^2 per m
        self._no_flow = self._removal = np.zeros(0)     # scratch of apply_losses, sized at its first call
        self.boundary_in = 0.0
        self.boundary_out = 0.0
        self.mass0 = 0.0
        self.subcycles_used = 1
        self.subcycles_last = 1     # the sub-steps of the latest solid step (1 for the implicit scheme)
        self.apply_boundaries(sim, 0.0)
        if self.fixed_aperture:
            self.crack_aperture[:] = self.a0
        network.grow_network(np.flatnonzero(self.crack_active), self.crack_f0, self.crack_f1, self.crack_active,
                             self.crack_in_network, self.in_network, self.ptr, self.fcrack)
        self.index_network()
        self.refresh(sim)
        s0 = sim.scene["fluid"]["initial_saturation"]
        self.Vprev[:] = self.V
        free = self.in_network & (self.bc_kind != 1)
        self.s[free] = s0
        self.e[free] = (s0 - 1.0) * self.V[free]
        p0 = sim.scene["fluid"]["initial_pressure"]
        if p0 > 0.0:
            # a saturated network at p0: the excess e = V p0 / Kw that the pressure law p = Kw e / V inverts
            self.e[free] = self.V[free] * p0 / self.Kw_node[free]
            self.p[free] = p0
        for (bc, nodes) in self.bc:
            if bc["type"] == "wellbore":        # the well starts full, at its initial pressure
                self.s[nodes], self.e[nodes] = 1.0, self.V[nodes] * bc["value"] / self.Kw_node[nodes]
                self.p[nodes] = bc["value"]
        self.fill_boundary_nodes()

    # -- boundaries ---------------------------------------------------------------------------------------
    def apply_boundaries(self, sim, t, dt=None):
        """Boundary pressures at time t (s, the start of the step) and injection rates averaged over [t, t + dt], so
        that the volume injected in a step is the schedule's integral over it."""
        self.inject[:] = 0.0
        for (bc, nodes), sch in zip(self.bc, self.bc_schedules):
            kind = bc["type"]
            if sch is not None and kind in ("pressure", "ramp"):
                self.bc_kind[nodes], self.bc_p[nodes] = 1, float(sch.at(t)[0])
            elif kind == "pressure":
                self.bc_kind[nodes], self.bc_p[nodes] = 1, bc["value"]
            elif kind == "ramp":
                self.bc_kind[nodes], self.bc_p[nodes] = 1, bc["value"] + (bc.get("pressure_rate") or 0.0) * t
            elif kind == "hydrostatic":
                p = self.rho_g * (bc["level"] - self.y[nodes])
                wet = p > 0
                self.bc_kind[nodes[wet]], self.bc_p[nodes[wet]] = 1, p[wet]
                self.bc_kind[nodes[~wet]], self.bc_p[nodes[~wet]] = 2, 0.0
            elif kind == "seepage":
                self.bc_kind[nodes], self.bc_p[nodes] = 2, 0.0
            elif kind in ("injection", "wellbore"):
                live = nodes[self.in_network[nodes]]
                if len(live):
                    q = bc["rate"] if sch is None else float((sch.at(t) if dt is None else sch.mean(t, t + dt))[0])
                    self.inject[live] += q / len(live)

    def fill_boundary_nodes(self):
        held = (self.bc_kind == 1) & self.in_network
        self.e[held] = self.V[held] * self.bc_p[held] / self.Kw_node[held]
        self.p[held] = self.bc_p[held]
        self.s[held] = np.where(self.V[held] > 0, 1.0, 0.0)
        self.mass0 = self.stored()

    def stored(self):
        """Fluid volume held by the network (m^2 per m of thickness)."""
        return float((self.V + self.e)[self.in_network].sum())

    # -- network --------------------------------------------------------------------------------------------
    def on_cracks(self, sim, cracks):
        """Cracks (k,) became flow paths (their joints broke or softened); returns the crack elements that joined the
        network now (those and any active ones they connect), (m,) sorted."""
        self.crack_active[cracks] = True
        before = self.net_cracks
        network.grow_network(np.asarray(cracks, dtype=np.int64), self.crack_f0, self.crack_f1, self.crack_active,
                             self.crack_in_network, self.in_network, self.ptr, self.fcrack)
        self.index_network()
        return np.setdiff1d(self.net_cracks, before, assume_unique=True)

    def index_network(self):
        """Index arrays of the in-network cracks and nodes, which the sub-cycle kernel loops over."""
        self.net_cracks = np.flatnonzero(self.crack_in_network)
        self.net_nodes = np.flatnonzero(self.in_network)
        if self.implicit or self.auto:
            self.index_implicit_system()
        # the compact graph of the network that the explicit sub-steps run on (kernels.fluid.network_csr)
        self.net_graph = fluid.network_csr(self.net_nodes, self.net_cracks, self.crack_f0, self.crack_f1, self.ptr,
                                           self.fcrack, self.fsign, self.crack_in_network,
                                           np.empty(len(self.p), np.int64), np.empty(len(self.crack_f0), np.int64))

    def index_implicit_system(self):
        """The backward-Euler system's fixed pattern on the network (a row per network node, in net_nodes' order, and
        the two entries of each crack between network nodes) and its symbolic LDL^T factorisation (fdem.sparse),
        made when the network grows; each pass of a step then refactorises its values in one kernel."""
        import scipy.sparse as sp

        from .sparse import Factor
        n = len(self.net_nodes)
        self.local = -np.ones(len(self.p), dtype=np.int64)   # fluid node -> row, -1 off the network
        self.local[self.net_nodes] = np.arange(n)
        li, lj = self.local[self.crack_f0[self.net_cracks]], self.local[self.crack_f1[self.net_cracks]]
        pair = (li >= 0) & (lj >= 0) & (li != lj)
        rows = np.concatenate([np.arange(n), li[pair], lj[pair]])
        cols = np.concatenate([np.arange(n), lj[pair], li[pair]])
        A = sp.csc_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
        A.sum_duplicates()
        A.sort_indices()
        ptr, idx = A.indptr.astype(np.int64), A.indices.astype(np.int64)
        # an entry's position from its (row, column): CSC is sorted by column, then row
        key = np.repeat(np.arange(n, dtype=np.int64), np.diff(ptr)) * n + idx
        diag_pos = np.searchsorted(key, np.arange(n, dtype=np.int64) * (n + 1))
        crack_pos = -np.ones((len(self.net_cracks), 2), np.int64)
        crack_pos[pair, 0] = np.searchsorted(key, lj[pair] * n + li[pair])
        crack_pos[pair, 1] = np.searchsorted(key, li[pair] * n + lj[pair])
        self.implicit_factor = Factor(ptr, idx)
        self.implicit_system = (ptr, idx, np.empty(len(idx)), diag_pos, crack_pos, np.empty(n), np.empty(n))
        self.node_sat = np.zeros(n, dtype=np.bool_)
        self.fluid_sat = np.zeros(len(self.p), dtype=np.bool_)

    def after_restore(self, sim):
        """After a checkpoint's arrays are restored: the network's index arrays and compact graph, from its flags."""
        self.index_network()

    def refresh(self, sim):
        # the network's cracks and nodes only: off it, apertures are not read and flows, volumes and conductances
        # stay zero (a crack or node never leaves the network)
        if not self.fixed_aperture and sim.has("coupling"):
            self.mechanical_apertures(sim, self.net_cracks, self.crack_aperture)
        fluid.crack_flows(self.net_cracks, self.crack_f0, self.crack_f1, self.crack_aperture, self.crack_length,
                          self.p, self.s, self.y, self.rho_g, self.mu, self.crack_q)
        fluid.node_volumes_and_inflow(self.net_nodes, self.ptr, self.fcrack, self.fsign, self.crack_q,
                                      self.crack_in_network, self.crack_aperture, self.crack_length, self.mu, self.V,
                                      self.Q, self.ksum)
        self.V[self.well_node] += self.well_volume

    def mechanical_apertures(self, sim, cracks, aperture):
        """Write aperture (nc,) m of the cracks (k,) from the joints' openings in the current configuration (Fig. 5)."""
        joint_nodes = sim.model.joint_nodes if sim.model.joint_nodes is not None else np.zeros((0, 4), np.int64)
        fluid.mechanical_apertures(sim.node_x, joint_nodes, cracks, self.crack_joint, self.a0, self.ares, self.amax,
                                   aperture)

    def stable_dt(self, sim):
        if self.implicit:
            return None     # backward Euler has no stability limit; the solid step (or the scene's dt) rules
        self.refresh(sim)
        free = self.in_network & (self.bc_kind != 1)
        dt = fluid.stable_step(self.V, self.ksum, free, self.Kw_node)
        if not np.isfinite(dt):
            return None
        ratio = np.where(free & (self.ksum > 0), self.V / np.maximum(self.Kw_node * self.ksum, 1e-300), np.inf)
        n = int(np.argmin(ratio))
        return float(dt), f"fluid node {n} (Eq. 10: V / (Kw sum k), vertex {int(self.vertex[n])})"

    def limit_coupling_stiffness(self, sim, dt):
        """Coupling limiter (decision, docs/physics.md): a saturated node of pore volume V on crack faces of total
        length l acts on a face node of mass m as a spring of stiffness up to Kw l^2 / V; an explicit solid step
        is stable only while that stays within the budget the solid's own step leaves, about m / dt^2. Where it
        does not (tiny apertures at a tip), the node's fluid is made more compressible: Kw_node = min(Kw,
        m V / (dt^2 l^2)). Mass is still conserved exactly; the fluid those nodes hold is a negligible part of
        the network's volume, which the summary reports with the count of limited nodes."""
        if self._min_node_mass is None:
            mm = np.full(len(self.p), np.inf)
            f = self.vertex_to_fluid[sim.model.node_vertex]
            ok = f >= 0
            np.minimum.at(mm, f[ok], sim.model.node_mass[ok])
            self._min_node_mass = mm
        if self._face_length is None:
            self._face_length = np.zeros(len(self.p))
        limited, least = fluid.coupling_limit(self.net_cracks, self.net_nodes, self.crack_f0, self.crack_f1,
                                              self.crack_length, self._min_node_mass, self.V, self.Kw, dt,
                                              self._face_length, self.Kw_node)
        if limited:
            self.limited_nodes = max(self.limited_nodes, limited)
            self.Kw_min_ratio = min(self.Kw_min_ratio, least)

    def fluid_advance(self, sim, dt):
        fresh = False   # refresh() depends on p, s and apertures only, which the boundaries do not change
        if sim.solid and sim.has("coupling") and not self.fixed_aperture:
            self.refresh(sim)
            fresh = True
            self.limit_coupling_stiffness(sim, dt)
        if self.implicit:
            return self.implicit_advance(sim, dt, fresh)
        if sim.fluid_subcycles_fixed:
            nsub = sim.fluid_subcycles_fixed
        else:
            nsub = 1
            if sim.solid:
                if not fresh:
                    self.refresh(sim)
                    fresh = True
                free = self.in_network & (self.bc_kind != 1)
                dtf = fluid.stable_step(self.V, self.ksum, free, self.Kw_node)
                if np.isfinite(dtf):
                    nsub = max(1, int(math.ceil(dt / (sim.scene["time"]["safety"] * dtf))))
        if self.auto and nsub > AUTO_SUBSTEPS:
            self.implicit_steps += 1
            self.subcycles_last = 1
            return self.implicit_advance(sim, dt, fresh)
        self.subcycles_used = max(self.subcycles_used, nsub)
        self.subcycles_last = nsub
        h = dt / nsub
        # boundaries change between solid steps only (ramps count steps; injection follows the network)
        self.apply_boundaries(sim, sim.time, dt)
        if not fresh:
            self.refresh(sim)
        added, removed = fluid.advance_network(
            nsub, h, self.net_cracks, self.net_nodes, *self.net_graph, self.crack_aperture, self.crack_length, self.y,
            self.rho_g, self.mu, self.V, self.Vprev, self.inject, self.bc_kind, self.bc_p, self.Kw_node, self.e, self.p,
            self.s, self.crack_q, self.Q)
        self.boundary_in += added
        self.boundary_out += removed
        self.injected += float(self.inject.sum()) * h * nsub
        self.apply_losses(sim, dt)
        self.check(sim)

    def implicit_advance(self, sim, dt, fresh=False):
        """One backward-Euler step of the network (kernels.fluid, implicit section): an active-set loop finds the
        nodes that end the step saturated, a sparse direct solve gives their pressures, and the explicit node
        update then applies the flows, so mass is conserved as in the explicit scheme."""
        self.apply_boundaries(sim, sim.time, dt)
        if not fresh:
            self.refresh(sim)
        if len(self.crack_w) != len(self.crack_q):
            self.crack_w = np.zeros(len(self.crack_q))
        it = fluid.implicit_active_set(
            dt, 100, self.net_cracks, self.net_nodes, self.local, self.crack_f0, self.crack_f1, self.crack_aperture,
            self.crack_length, self.mu, self.y, self.rho_g, self.V, self.Vprev, self.e, self.inject, self.Kw_node,
            self.bc_kind, self.bc_p, self.s, self.p, self.crack_w, self.crack_q, self.Q, self.node_sat, self.fluid_sat,
            self.implicit_system, self.implicit_factor.arrays)
        if it == 0:
            raise NumericalError(
                f"step {sim.step_count}: the implicit fluid step's active set (saturated nodes) did not settle in 100 "
                f"passes; likely cause: a time step {dt:.3e} s so long that the wet region jumps back and forth",
                step=sim.step_count, entity="fluid network", cause="implicit active set not converged")
        if it < 0:
            node = int(self.net_nodes[-it - 1])
            raise NumericalError(
                f"step {sim.step_count}: the implicit fluid system is not positive definite at fluid node {node} "
                f"(vertex {int(self.vertex[node])}); likely cause: a saturated node of zero pore volume or a negative "
                f"crack conductance (aperture {self.crack_aperture[self.net_cracks].min():.3e} m at the least)",
                step=sim.step_count, entity=f"fluid node {node}", cause="implicit system not positive definite")
        self.active_set_iterations = max(self.active_set_iterations, it)
        added, removed = fluid.update_nodes(self.net_nodes, dt, self.V, self.Vprev, self.Q, self.inject, self.bc_kind,
                                            self.bc_p, self.Kw_node, self.e, self.p, self.s)
        self.boundary_in += added
        self.boundary_out += removed
        self.injected += float(self.inject.sum()) * dt
        self.apply_losses(sim, dt)
        self.check(sim)

    def apply_losses(self, sim, dt):
        """After the flow of a step [t, t + dt]: take out what the loss effects (leak-off) say the nodes lose, through
        the same node update, so that p and s follow and the mass balance counts it."""
        if sim.loss_effects and len(self._no_flow) != len(self.p):
            self._no_flow, self._removal = np.zeros(len(self.p)), np.zeros(len(self.p))
        for e in sim.loss_effects:
            vol = e.fluid_losses(sim, self, sim.time, dt)
            added, removed = leakoff.remove_volumes(self.net_nodes, vol, self._no_flow, self._removal, self.e, self.V,
                                                    self.Vprev, self.bc_kind, self.bc_p, self.Kw_node, self.p, self.s)
            self.lost += float(vol.sum())
            self.boundary_in += added
            self.boundary_out += removed

    def wetted_cracks(self):
        """(nc,) bool: the network's crack elements with fluid at both ends (saturation above 0)."""
        return self.crack_in_network & (self.s[self.crack_f0] > 0) & (self.s[self.crack_f1] > 0)

    def check(self, sim):
        # off the network p, V and e stay zero: the network's nodes are the ones to watch
        n, pmax = fluid.network_trouble(self.net_nodes, self.p, self.V, self.e)
        if n >= 0:
            stored = self.V + self.e
            raise NumericalError(
                f"step {sim.step_count}: fluid node {n} (vertex {int(self.vertex[n])}, y = {self.y[n]:.4g} m) has "
                f"{'non-finite pressure' if not np.isfinite(self.p[n]) else 'negative stored volume %.3e m^2' % stored[n]}; "
                f"likely cause: {self._cause(sim)}", step=sim.step_count, entity=f"fluid node {n}", cause=self._cause(sim))
        if not sim.solid and not any(bc["type"] in ("injection", "wellbore") for bc, _ in self.bc):
            # rigid network, no sources: the true solution obeys a maximum principle; a scheme above its
            # stable step overshoots it first
            bound = self.bc_p.max(initial=0.0) + self.rho_g * float(np.ptp(self.y)) if len(self.y) else 0.0
            over = np.flatnonzero(self.p > bound * (1.0 + 1e-9) + 1e-9)
            if len(over):
                n = int(over[np.argmax(self.p[over])])
                dtf = fluid.stable_step(self.V, self.ksum, self.in_network & (self.bc_kind != 1), self.Kw_node)
                raise NumericalError(
                    f"step {sim.step_count}: fluid node {n} (vertex {int(self.vertex[n])}) pressure {self.p[n]:.6g} Pa exceeds "
                    f"the largest boundary pressure plus head {bound:.6g} Pa (maximum principle); likely cause: "
                    f"dt = {sim.dt:.4e} s above the fluid stable step {dtf:.4e} s (Eq. 10)",
                    step=sim.step_count, entity=f"fluid node {n}", cause="dt above the fluid stable step")
        if pmax > sim.pressure_limit:
            n = int(np.argmax(np.abs(self.p)))
            raise NumericalError(
                f"step {sim.step_count}: fluid node {n} pressure {self.p[n]:.4g} Pa beyond the bound {sim.pressure_limit:.3g} Pa "
                f"(fluid.bulk_modulus); likely cause: {self._cause(sim)}",
                step=sim.step_count, entity=f"fluid node {n}", cause=self._cause(sim))

    def _cause(self, sim):
        """The likely cause of a fluid blow-up that the numbers support: a boundary pressure beyond the bound, a
        sub-step above the fluid's stable step, or else a crack closing faster than its fluid can leave."""
        held = self.bc_kind == 1
        pb = float(np.abs(self.bc_p[held]).max(initial=0.0))
        if pb > sim.pressure_limit:
            return f"a hydraulic boundary pressure of {pb:.4g} Pa, above the bound fluid.bulk_modulus = {sim.pressure_limit:.3g} Pa"
        if self.implicit:
            return "a crack closing to zero volume faster than its fluid can leave (negative volume change)"
        h = sim.dt / max(self.subcycles_used, 1)
        dtf = fluid.stable_step(self.V, self.ksum, self.in_network & (self.bc_kind != 1), self.Kw_node)
        if h > dtf:
            return f"the fluid step {h:.3e} s above its stable step {dtf:.3e} s (Eq. 10)"
        return "a crack closing to zero volume faster than its fluid can leave (negative volume change)"

    def mass_balance(self):
        stored = self.stored()
        net = self.mass0 + self.injected + self.boundary_in - self.boundary_out - self.lost
        scale = max(abs(stored), abs(net), self.injected + self.boundary_in, 1e-300)
        return stored, (stored - net) / scale

    def energies(self, sim):
        stored, err = self.mass_balance()
        return {"fluid_stored": stored, "fluid_injected": self.injected, "fluid_inflow": self.boundary_in,
                "fluid_outflow": self.boundary_out, "fluid_mass_error": err,
                "max_pressure": float(self.p.max(initial=0.0)), "network_cracks": int(self.crack_in_network.sum()),
                **self.geometry(), **{f"well_pressure_{name}": float(self.p[n])
                                      for name, n in zip(self.well_names, self.well_node)}}

    def geometry(self):
        """The fracture network's geometry: the length of its wetted crack elements (both ends' saturation above 0),
        the mean and largest hydraulic aperture over its crack elements (m)."""
        net = self.crack_in_network
        wet = self.wetted_cracks()
        ap = self.crack_aperture[net]
        return {"wetted_length": float(self.crack_length[wet].sum()),
                "mean_aperture": float(ap.mean()) if len(ap) else 0.0, "max_aperture": float(ap.max(initial=0.0))}

    def output_apertures(self, sim):
        """Every candidate crack's aperture for the output: the network's as the flow used them, the others' from
        the joints' openings of the frame written (the step keeps only the network's up to date)."""
        if self.fixed_aperture or not sim.has("coupling"):
            return self.crack_aperture
        ap = self.crack_aperture.copy()
        self.mechanical_apertures(sim, np.flatnonzero(~self.crack_in_network), ap)
        return ap

    def fields(self, sim):
        return {"fluid_pressure": self.p, "fluid_saturation": self.s, "fluid_in_network": self.in_network,
                "crack_aperture": self.output_apertures(sim), "crack_in_network": self.crack_in_network}


class LeakOff(Effect):
    """Carter leak-off from the faces of wetted crack elements into the rock (kernels/leakoff.py, docs/physics.md)."""
    name = "leak_off"

    def __init__(self, sim):
        fl = sim.effect("fluid_flow")
        self.C_L, self.spurt = sim.scene["fluid"]["leak_off"], sim.scene["fluid"]["spurt"]
        # when each crack element was first seen wetted (s), NaN before; those wet at the start were wetted at t = 0
        self.crack_wet_since = np.full(len(fl.crack_q), np.nan)
        self.crack_wet_since[fl.wetted_cracks()] = 0.0
        self.crack_spurted = np.zeros(len(fl.crack_q), dtype=np.bool_)     # their spurt goes in the first step
        self.volume = np.zeros(len(fl.p))
        self.owed = np.zeros(len(fl.p))      # Carter volume a node could not yet pay (it held too little), m^2

    def fluid_losses(self, sim, fl, t, dt):
        leakoff.leak_off_volumes(fl.net_cracks, fl.crack_f0, fl.crack_f1, fl.crack_length, fl.wetted_cracks(),
                                 self.crack_wet_since, self.crack_spurted, self.C_L, self.spurt, t, dt, fl.V + fl.e,
                                 self.owed, self.volume)
        return self.volume

    def energies(self, sim):
        # the faces that leak: every crack element wetted once, whether or not its nodes hold fluid now
        wetted = ~np.isnan(self.crack_wet_since)
        return {"fluid_leaked": sim.effect("fluid_flow").lost, "fluid_leak_owed": float(self.owed.sum()),
                "leaking_length": float(sim.effect("fluid_flow").crack_length[wetted].sum())}


class Coupling(Effect):
    """Fluid pressure on both faces of in-network cracks (Eq. 11) and apertures from the joint openings (Fig. 5)."""
    name = "coupling"

    def __init__(self, sim):
        self.fl = f = sim.effect("fluid_flow")
        m = sim.model
        # the fluid nodes at the vertices of each crack's joint nodes n0 and n1 (the face's own ends)
        self.fluid_n0, self.fluid_n1 = f.crack_f0.copy(), f.crack_f1.copy()
        # the wall faces of each wellbore and the fluid node whose pressure loads them
        walls = [(boundary_faces(m, sim.edges_named(name)), n) for name, n in zip(f.well_names, f.well_node)]
        self.wall_faces = np.vstack([w for w, _ in walls]) if walls else np.zeros((0, 2), dtype=np.int64)
        self.wall_fluid_node = np.concatenate([np.full(len(w), n) for w, n in walls]) if walls else np.zeros(0, np.int64)
        self.wall_pressure = np.zeros(len(self.wall_faces))
        if m.joint_nodes is None:
            return
        j = np.maximum(f.crack_joint, 0)
        self.fluid_n0 = f.vertex_to_fluid[m.node_vertex[m.joint_nodes[j, 0]]]
        self.fluid_n1 = f.vertex_to_fluid[m.node_vertex[m.joint_nodes[j, 1]]]
        on_joint = f.crack_joint >= 0
        self.fluid_n0[~on_joint] = f.crack_f0[~on_joint]
        self.fluid_n1[~on_joint] = f.crack_f1[~on_joint]

    def coupling_forces(self, sim):
        f = self.fl
        fluid.crack_pressure_forces(sim.node_x, sim.model.joint_nodes, f.net_cracks, f.crack_joint, self.fluid_n0,
                                    self.fluid_n1, f.p, sim.node_fext)
        if len(self.wall_faces):
            self.wall_pressure[:] = f.p[self.wall_fluid_node]
            integrate.face_pressure_forces(sim.node_x, self.wall_faces, self.wall_pressure, self.wall_pressure,
                                           sim.node_fext)



EFFECT_CLASSES = {"elasticity": Elasticity, "damping": Damping, "cohesion": Cohesion, "gravity": Gravity,
                  "loads": Loads, "fluid_flow": FluidFlow, "leak_off": LeakOff, "coupling": Coupling}
