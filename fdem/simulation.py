"""The time loop: effects in the order of the paper's Fig. 8, stable-step control, fluid sub-cycling,
monitors (energies, fluid mass balance) and guards (NaN/Inf, runaway velocity or pressure).
"""
from __future__ import annotations

import math
import time

import numpy as np

from . import effects as fx
from . import fracture, schedule
from .errors import NumericalError, SceneError
from .kernels import integrate
from .mesh import build_mesh
from .model import boundary_nodes, build_model
from .scene import Scene

# the smallest step a scene may run at: far below any rock-mechanics scene (a 1 um mesh of steel steps about 1e-10 s);
# below it the parameters are out of scale, and a run would step forever
MIN_DT = 1e-15
SOLID_EFFECTS = ("elasticity", "cohesion", "contact", "gravity", "damping", "loads", "coupling")


class Simulation:
    """Builds mesh, model and the enabled effects of a Scene; `run()` steps it; `fields()` gives arrays.

    `mesh` (an fdem.mesh.Mesh, optional) replaces the scene's own meshing, for a mesh made or changed in Python; its
    edge sets must carry the boundary and crack names the scene refers to."""

    def __init__(self, scene: Scene, check_dt=None, mesh=None):
        if isinstance(scene, dict):          # a scene built in Python: validated as a file would be
            from .scene import parse_scene
            scene = parse_scene(scene, "<python>")
        self.scene = scene
        t0 = time.perf_counter()
        self.mesh = build_mesh(scene) if mesh is None else mesh
        self.model = build_model(self.mesh, scene)
        self.setup_s = 0.0
        self.enabled = list(scene.effects)
        self.solid = "elasticity" in self.enabled
        self.step_count = 0
        self.time = 0.0
        self.damping_c = 0.0
        self.local_damping = 0.0
        self.work_external = 0.0
        self._stored0 = None          # the energies before the first step (the energy balance's reference)
        self.energy_balance_largest = 0.0        # the largest energy_balance_error of the monitored rows, and its step
        self.energy_balance_largest_step = 0
        self.fluid_subcycles_fixed = scene["fluid"]["subcycles"] if "fluid_flow" in self.enabled else 0
        self.pressure_limit = scene["fluid"]["bulk_modulus"]
        self._effects = {}
        m = self.model
        if self.solid:
            self.node_x = m.node_x0.copy()
            self.node_v = np.zeros_like(self.node_x)
            self.node_f = np.zeros_like(self.node_x)
            self._no_joint_force = np.zeros((0, 1, 2))
            self.node_fext = np.zeros_like(self.node_x)
            self.node_fixed = np.zeros(self.node_x.shape, dtype=np.bool_)
            self.node_vfix = np.zeros_like(self.node_x)
            for iv in scene["initial_velocity"]:
                tris = np.flatnonzero(m.tri_material == self.mesh.material_names.index(iv["material"]))
                self.node_v[m.tri_nodes[tris].ravel()] = iv["value"]
            self.velocity_schedules = []    # (nodes, components, Schedule of [vx, vy] m/s) of scheduled velocities
            for bc in scene["mechanical_bc"]:
                if bc["type"] in ("fixed", "velocity"):
                    nodes = boundary_nodes(m, self.edges_named(bc["boundary"]))
                    comps = [0 if c == "x" else 1 for c in bc["components"]]
                    for d in comps:
                        self.node_fixed[nodes, d] = True
                        self.node_vfix[nodes, d] = 0.0 if bc["type"] == "fixed" or bc.get("schedule") else bc["value"][d]
                    if bc["type"] == "velocity" and bc.get("schedule"):
                        self.velocity_schedules.append((nodes, comps, schedule.of_bc(bc, 2)))
            # rigid plates: (nodes, component) whose nodes share one velocity (after the held components are known)
            self.plates = []
            for i, bc in enumerate(scene["mechanical_bc"]):
                if bc["type"] != "plate":
                    continue
                nodes = boundary_nodes(m, self.edges_named(bc["boundary"]))
                for c in bc["components"]:
                    d = 0 if c == "x" else 1
                    if self.node_fixed[nodes, d].any():
                        raise SceneError(scene.path, f"mechanical_bc[{i}].components", bc["components"],
                                         f"components that no 'fixed' or 'velocity' condition holds on boundary "
                                         f"'{bc['boundary']}' (a plate moves as a whole; hold it with a velocity on "
                                         f"another boundary instead)")
                    self.plates.append((nodes, d))
        # matrix_flow after the network's effects, with which it exchanges fluid
        order = ["elasticity", "damping", "cohesion", "gravity", "loads", "fluid_flow", "leak_off", "coupling",
                 "matrix_flow", "contact"]
        for name in order:
            if name in self.enabled:
                cls = fx.EFFECT_CLASSES.get(name)
                if cls is None and name == "contact":
                    from .contact import Contact  # contact and the permeable matrix live in their own modules
                    cls = Contact
                elif cls is None:
                    from .matrix_flow import MatrixFlow
                    cls = MatrixFlow
                self._effects[name] = cls(self)
        # the effects that take fluid out of the network after each fluid step (FluidFlow.apply_losses)
        self.loss_effects = [e for e in self._effects.values() if hasattr(e, "fluid_losses")]
        self.vmax = float(self._effects["elasticity"].p_wave.max()) if self.solid else math.inf
        # the FDEM triangle kernel sets node_f (each node is one triangle's), so only shared-node meshes clear it;
        # node_fext is cleared only where an effect writes it
        self._clear_node_f = m.continuous or "elasticity" not in self._effects
        self._no_fext = np.zeros((0, 2))
        self._fext_written = "gravity" in self._effects or "coupling" in self._effects or \
            ("loads" in self._effects and self._effects["loads"].writes_fext) or bool(self.solid and self.plates)
        self.quasi_static = scene["time"]["mode"] == "quasi_static"
        self.kernel_seconds = None   # a dict to have step() add up the seconds of its parts (fdem bench)
        if self.quasi_static:
            self._scale_masses()
        self.dt_stable, self.dt_reason, self.dt_candidates = self._stable_dt()
        tcfg = scene["time"]
        check = tcfg.get("check_dt", True) if check_dt is None else check_dt
        if tcfg["dt"] == "auto":
            if not math.isfinite(self.dt_stable):
                raise SceneError(scene.path, "time.dt", "auto", "a number: this scene has no stable-step estimate (no flow path and no solid)")
            self.dt = tcfg["safety"] * self.dt_stable
        else:
            self.dt = float(tcfg["dt"])
            if check and self.dt > self.dt_stable:
                raise SceneError(scene.path, "time.dt", self.dt,
                                 f"a step <= the stable step {self.dt_stable:.4g} s ({self.dt_reason}); use dt = \"auto\" "
                                 f"or a value below it")
        if not self.dt >= MIN_DT:
            raise SceneError(scene.path, "time.dt", self.dt, f"a step of at least {MIN_DT:g} s; the stable step is "
                             f"{self.dt_stable:.4g} s ({self.dt_reason}): check the magnitudes of the density, the moduli "
                             f"and the penalties (SI units)")
        self.n_steps = tcfg["steps"] if tcfg["steps"] is not None else int(math.ceil(tcfg["end_time"] / self.dt))
        self.fluid_scheme = scene["fluid"]["scheme"] if self.has("fluid_flow") else None
        self.setup_s = time.perf_counter() - t0
        self.stepping_s = 0.0
        self.first_step_s = None
        self.stop_reason = None
        self.probes = self._probes()
        self.fracture_monitor = self.has("cohesion") and self.has("fluid_flow") and \
            any(bc["type"] == "injection" for bc in scene["hydraulic_bc"])

    # -- helpers ------------------------------------------------------------------------------------------
    def has(self, name):
        return name in self._effects

    def effect(self, name):
        return self._effects[name]

    @property
    def effects(self):
        return list(self._effects.values())

    @property
    def effect_names(self):
        """The effects this simulation runs, in the order of a step."""
        return list(self._effects)

    def edges_named(self, name):
        mesh = self.mesh
        if name in mesh.boundary_edges:
            return mesh.boundary_edges[name]
        if name in mesh.crack_edges:
            return mesh.crack_edges[name]
        raise SceneError(self.scene.path, "boundary", name, f"a known boundary (have {sorted(mesh.boundary_edges) + sorted(mesh.crack_edges)})")

    def _stable_dt(self):
        cands = {}
        for e in self.effects:
            f = getattr(e, "stable_dt", None)
            if f is None:
                continue
            r = f(self)
            if r is not None:
                cands[e.name] = r
        if self.quasi_static:
            return 2.0, "dynamic relaxation: masses scaled to a unit frequency per node", {"quasi_static": (2.0, "scaled masses")}
        solid = {k: v for k, v in cands.items() if k != "fluid_flow"}
        use = solid if self.solid else cands   # a deforming scene sub-cycles the fluid instead
        if not use:
            return math.inf, "none", cands
        k = min(use, key=lambda k: use[k][0])
        return use[k][0], use[k][1], cands

    def _scale_masses(self):
        """Dynamic relaxation: give each node the mass that makes its own stable step 2 (pseudo-time), so that
        dt = safety x 2 is stable everywhere; inertia is then fictitious and only the equilibrium is meaningful."""
        m = self.model
        el = self._effects["elasticity"]
        # Gershgorin bound of each triangle's small-strain stiffness K_e = A B^T C B, per node (max of its 2 rows)
        g = np.empty((m.n_triangles, 3, 2))
        g[:, 1, :] = m.tri_Dinv0[:, 0, :]
        g[:, 2, :] = m.tri_Dinv0[:, 1, :]
        g[:, 0, :] = -g[:, 1, :] - g[:, 2, :]
        B = np.zeros((m.n_triangles, 3, 6))
        B[:, 0, 0::2] = g[:, :, 0]
        B[:, 1, 1::2] = g[:, :, 1]
        B[:, 2, 0::2] = g[:, :, 1]
        B[:, 2, 1::2] = g[:, :, 0]
        C = np.zeros((m.n_triangles, 3, 3))
        C[:, 0, 0] = C[:, 1, 1] = el.lam + 2 * el.mu
        C[:, 0, 1] = C[:, 1, 0] = el.lam
        C[:, 2, 2] = el.mu
        Ke = m.tri_area0[:, None, None] * np.einsum("tki,tkl,tlj->tij", B, C, B)
        rows = np.abs(Ke).sum(axis=2).reshape(m.n_triangles, 3, 2).max(axis=2)
        k = rows.ravel().copy()
        if "cohesion" in self._effects:
            np.add.at(k, m.joint_nodes.ravel(), np.repeat(self._effects["cohesion"].pf, 4))
        if "contact" in self._effects:
            c = self._effects["contact"]
            kc = c.pn_tri * np.max(np.ptp(m.node_x0[m.tri_nodes], axis=1), axis=1) / m.tri_h
            k += np.repeat(2.0 * kc, 3)
        m.node_mass = k.copy()          # omega_max^2 <= max k_i / m_i = 1: stable for dt < 2
        self.vmax = math.inf

    def _adapt_damping(self):
        """Adaptive dynamic relaxation (Underwood 1983): critical mass damping for the lowest active mode, its
        frequency from the Rayleigh quotient of the current displacement, omega^2 = u.K u / u.M u."""
        u = self.node_x - self.model.node_x0
        f_int = self.node_f - self.node_fext          # internal force of the last step, about -K u
        num = -float((u * f_int).sum())
        den = float((self.model.node_mass[:, None] * u * u).sum())
        if num > 0 and den > 0:
            w = math.sqrt(num / den)
            self.damping_c = min(2.0 * w, 1.0 / self.dt)

    def _probes(self):
        out = []
        for pr in self.scene["output"]["probes"]:
            if self.has("matrix_flow"):
                mf = self.effect("matrix_flow")
                verts = np.flatnonzero(mf.active)
                d = np.linalg.norm(self.mesh.points[verts] - np.asarray(pr["point"]), axis=1)
                out.append((pr["name"], int(verts[np.argmin(d)])))
            elif self.has("fluid_flow"):
                fl = self.effect("fluid_flow")
                pts = self.mesh.points[fl.vertex]
                n = int(np.argmin(np.linalg.norm(pts - np.asarray(pr["point"]), axis=1)))
                out.append((pr["name"], n))
        return out

    def joints_broken(self, js):
        t0 = time.perf_counter() if self.kernel_seconds is not None else 0.0
        self._joints_broken(js)
        if self.kernel_seconds is not None:
            # the network update runs inside the joint effect's call (it breaks the joints): its seconds are moved
            # from "cohesion" to their own part
            t = time.perf_counter() - t0
            self.kernel_seconds["network"] = self.kernel_seconds.get("network", 0.0) + t
            self.kernel_seconds["cohesion"] = self.kernel_seconds.get("cohesion", 0.0) - t

    def _joints_broken(self, js):
        if self.has("contact"):
            self.effect("contact").activate_joints(self, js)
        if self.has("matrix_flow"):
            self.effect("matrix_flow").joints_broken(self, js)
        self.joints_to_fluid(js)

    def joints_softening(self, js):
        """Joints js just passed their peak (fluid.enter_joints = "softening"): they join the fluid's crack elements."""
        self.joints_to_fluid(js)

    def joints_to_fluid(self, js):
        if self.has("fluid_flow"):
            fl = self.effect("fluid_flow")
            edges = self.model.joint_edge[js]
            pos = np.searchsorted(fl.crack_edge, edges)
            ok = (pos < len(fl.crack_edge)) & (fl.crack_edge[np.minimum(pos, len(fl.crack_edge) - 1)] == edges)
            if ok.any():
                joined = fl.on_cracks(self, pos[ok])
                if self.has("matrix_flow") and len(joined):
                    # the fracture network's fluid now fills these joints and pushes on their faces: the matrix
                    # hands over the pore fluid in their gaps and stops pushing (docs/physics.md)
                    js = fl.crack_joint[joined]
                    self.effect("matrix_flow").joints_to_network(self, js[js >= 0])

    # -- one step (Fig. 8) ---------------------------------------------------------------------------------
    def _joint_force(self):
        return self._effects["cohesion"].node_force if "cohesion" in self._effects else self._no_joint_force

    def _node_update_args(self, joint_force, dt):
        """The arguments of the node update (integrate.central_difference) in this step."""
        fext = self.node_fext if self._fext_written else self._no_fext
        return (self.node_x, self.node_v, self.node_f, joint_force, fext, self.model.node_mass, self.node_fixed,
                self.node_vfix, dt, self.damping_c, self.local_damping)

    def compile_node_update(self):
        """Compile the node update for this model's argument types (or load it from the cache) without stepping: a
        call on empty views of its arrays. The contact effect calls it while `fdem run`'s helper process still
        compiles the pair kernels (fdem.warmup), so that the run compiles it then instead of after the wait."""
        args = self._node_update_args(self._joint_force(), self.dt)
        integrate.central_difference(*(a[:0] if isinstance(a, np.ndarray) else a for a in args))

    def step(self):
        if self._stored0 is None and self.solid:
            # the energy balance's reference is the state before the first step, also when the first monitored
            # row comes later (a case sampling a run, the API): otherwise the work done before it would read as
            # an imbalance of 1
            self.monitors()
        dt = self.dt
        clock = self.kernel_seconds is not None     # fdem bench: seconds per part of the step
        if self.solid:
            t0 = time.perf_counter() if clock else 0.0
            if self._clear_node_f:
                self.node_f[:] = 0.0
            if self._fext_written:
                self.node_fext[:] = 0.0
            for name in ("elasticity", "matrix_flow", "cohesion", "gravity", "loads"):
                if name in self._effects:
                    self._effects[name].solid_forces(self)
                    if clock:
                        t0 = self._clock(name, t0)
            if "fluid_flow" in self._effects:
                self._effects["fluid_flow"].fluid_advance(self, dt)
                if clock:
                    t0 = self._clock("fluid", t0)
            if "coupling" in self._effects:
                self._effects["coupling"].coupling_forces(self)
                if clock:
                    t0 = self._clock("coupling", t0)
            if "contact" in self._effects:
                self._effects["contact"].solid_forces(self)
                if clock:
                    t0 = self._clock("contact", t0)
            for nodes, comps, sch in self.velocity_schedules:
                v = sch.mean(self.time, self.time + dt)     # the step's displacement is the schedule's integral
                for d in comps:
                    self.node_vfix[nodes, d] = v[d]
            joint_force = self._joint_force()
            for nodes, d in self.plates:
                self._plate_forces(nodes, d, joint_force)
            work, damped, speed2 = integrate.central_difference(*self._node_update_args(joint_force, dt))
            self.work_external += work
            if "damping" in self._effects:
                self._effects["damping"].after_step(self, damped)
            if clock:
                t0 = self._clock("node_update", t0)
            if "matrix_flow" in self._effects:
                self._effects["matrix_flow"].after_node_update(self, dt)
                if clock:
                    t0 = self._clock("matrix_flow", t0)
            if "contact" in self._effects:
                self._effects["contact"].after_step(self)
                if clock:
                    t0 = self._clock("contact", t0)
            if self.quasi_static and self.step_count % 10 == 0:
                self._adapt_damping()
            if not (speed2 <= self.vmax * self.vmax and math.isfinite(work)):
                bad = integrate.find_bad_node(self.node_x, self.node_v, self.vmax)
                if bad < 0 and not math.isfinite(work):    # a held node's reaction: its force is not finite
                    bad = int(np.argmin(np.isfinite(self.node_f).all(axis=1)))
                if bad >= 0:
                    self._solid_diagnostic(bad)
            if clock:
                self._clock("node_update", t0)       # the guard and the quasi-static damping
        else:
            self._effects["fluid_flow"].fluid_advance(self, dt)
        self.step_count += 1
        self.time += dt

    def _plate_forces(self, nodes, d, joint_force):
        """A rigid plate: give each of its nodes the share m_i / sum m of the plate's total force in component d, so
        that all accelerate alike; the difference goes into node_fext and sums to zero (the plate's internal forces,
        which do no work while its nodes move together)."""
        f = self.node_f[nodes, d] + self.node_fext[nodes, d]
        if joint_force.shape[0]:
            f = f + joint_force[nodes, :, d].sum(axis=1)
        m = self.model.node_mass[nodes]
        self.node_fext[nodes, d] += m * (f.sum() / m.sum()) - f

    def _clock(self, part, t0):
        t1 = time.perf_counter()
        self.kernel_seconds[part] = self.kernel_seconds.get(part, 0.0) + t1 - t0
        return t1

    def _solid_diagnostic(self, n):
        x, v = self.node_x[n], self.node_v[n]
        tri = n // 3
        what = "non-finite position or velocity" if not (np.isfinite(x).all() and np.isfinite(v).all()) else \
            "a non-finite force at a held component" if not np.isfinite(self.node_f[n]).all() else \
            f"speed {np.hypot(*v):.4g} m/s above the P-wave speed {self.vmax:.4g} m/s"
        causes = [self._load_cause()]
        raise NumericalError(f"step {self.step_count}: node {n} (triangle {tri}, vertex {int(self.model.node_vertex[n])}) has {what}; "
                             f"likely cause: {causes[0]}", step=self.step_count, entity=f"node {n}", cause=causes[0])

    # -- monitors ---------------------------------------------------------------------------------------------
    def monitors(self):
        row = {"step": self.step_count, "time": self.time}
        if self.solid:
            row["kinetic_energy"] = integrate.kinetic_energy(self.node_v, self.model.node_mass)
        for e in self.effects:
            f = getattr(e, "energies", None)
            if f is not None:
                row.update(f(self))
        if self.solid:
            row["external_work"] = self.work_external
            stored = row["kinetic_energy"] + row.get("elastic_energy", 0.0) + row.get("prestress_work", 0.0) + \
                row.get("joint_work", 0.0) + row.get("contact_energy", 0.0) + row.get("friction_dissipated", 0.0) + \
                row.get("damping_dissipated", 0.0) + row.get("pore_energy", 0.0) + row.get("pore_dissipated", 0.0)
            # each effect's energies brought to t + dt/2, the time of the velocity and of the work (first order
            # in dt without it: 3e-4 of the work in a fracturing run, tests/unit/test_energy_balance.py)
            stored += sum(e.half_step_energy(self) for e in self.effects if hasattr(e, "half_step_energy"))
            # the pore fluid's boundary work is work done on the system, as the external forces' is
            supplied = self.work_external + row.get("pore_boundary_work", 0.0) + row.get("pore_prestress_work", 0.0)
            # the balance of changes since the start: the initial state (initial velocities, rounding-level strain
            # energy) is the reference, so the first row reads 0 and not -1
            if self._stored0 is None:
                self._stored0 = stored
            change = stored - self._stored0
            row["energy_balance_error"] = (supplied - change) / max(abs(supplied), abs(change), 1e-300)
            # the largest over the rows so far, for summary.json (scalars on the simulation: a checkpoint keeps them)
            if abs(row["energy_balance_error"]) >= abs(self.energy_balance_largest):
                self.energy_balance_largest = row["energy_balance_error"]
                self.energy_balance_largest_step = self.step_count
        if self.fracture_monitor:
            row.update(fracture.measures(self))
        if self.probes:
            p = self.effect("matrix_flow").pore_p if self.has("matrix_flow") else self.effect("fluid_flow").p
            for name, n in self.probes:
                row[f"p_{name}"] = float(p[n])
        return row

    def fields(self):
        """Arrays of the current state: node_x, node_v, displacement, and every effect's fields."""
        out = {}
        if self.solid:
            out.update(node_x=self.node_x, node_v=self.node_v, velocity=self.node_v,
                       displacement=self.node_x - self.model.node_x0)
        for e in self.effects:
            f = getattr(e, "fields", None)
            if f is not None:
                out.update(f(self))
        return out

    # -- the loop ------------------------------------------------------------------------------------------------
    def run(self, steps=None, writer=None, progress=False):
        """Advance `steps` steps (default: the scene's), writing frames and history every output interval."""
        n = self.n_steps if steps is None else int(steps)
        interval = self.scene["output"]["interval"]
        timed = self.scene["output"]["time_interval"] > 0 or bool(self.scene["output"]["times"])
        steady_tol = self.scene["time"]["stop_at_steady"]
        if self.fluid_scheme == "steady":
            from .steady import solve_steady
            t0 = time.perf_counter()
            self.steady_result = solve_steady(self)
            self.stepping_s = time.perf_counter() - t0
            if writer:
                writer.history(self.monitors())
                writer.frame(self)
            self.stop_reason = "steady solve converged"
            return self
        bar = None
        lines = _ProgressLines(self, n) if progress == "lines" else None
        if progress and progress != "lines":
            from tqdm import tqdm
            bar = tqdm(total=n, unit="step", mininterval=0.5)
        if writer and self.step_count == 0:
            writer.history(self.monitors())
            writer.frame(self)
        try:
            for i in range(n):
                t0 = time.perf_counter()
                self.step()
                dt_wall = time.perf_counter() - t0
                if self.first_step_s is None:
                    self.first_step_s = dt_wall   # holds the JIT compile (or cache load)
                else:
                    self.stepping_s += dt_wall
                if bar is not None:
                    bar.update(1)
                elif lines is not None:
                    lines.update(i + 1)
                last = i == n - 1
                if (interval and self.step_count % interval == 0) or last or (timed and self._output_time_reached()):
                    row = self.monitors()
                    if writer:
                        writer.history(row)
                        writer.frame(self)
                    self._check_finite(row)
                    if self.has("fluid_flow"):
                        err = row.get("fluid_mass_error", 0.0)
                        if abs(err) > 1e-9:
                            raise NumericalError(f"step {self.step_count}: fluid mass balance error {err:.3e} > 1e-9; "
                                                 f"likely cause: a saturation clamp or a flux into a node outside the network",
                                                 step=self.step_count, entity="fluid network", cause="mass imbalance")
                    if abs(row.get("matrix_mass_error", 0.0)) > 1e-9:
                        raise NumericalError(f"step {self.step_count}: matrix fluid mass balance error "
                                             f"{row['matrix_mass_error']:.3e} > 1e-9; likely cause: an ill-conditioned "
                                             f"matrix solve (permeabilities or moduli far apart)",
                                             step=self.step_count, entity="matrix", cause="matrix mass imbalance")
                    if self.quasi_static and self.at_equilibrium():
                        self.stop_reason = f"equilibrium: largest free nodal force below {self.scene['time']['equilibrium_tol']} x the largest load"
                        break
                    if steady_tol > 0 and self.has("fluid_flow"):
                        q_in, q_out = self.flux_rates()
                        if q_in > 0 and abs(q_in - q_out) / q_in < steady_tol:
                            self.stop_reason = f"steady state: |inflow - outflow| / inflow < {steady_tol}"
                            break
                if writer:
                    writer.after_step(self)       # a checkpoint when one is due, after this step's output
            else:
                self.stop_reason = self.stop_reason or "completed"
        finally:
            if bar is not None:
                bar.close()
        return self

    def _output_time_reached(self):
        """Whether this step is the first at or past a multiple of output.time_interval or one of output.times."""
        out = self.scene["output"]
        t1, t0 = self.time, self.time - self.dt
        eps = 1e-9 * self.dt
        T = out["time_interval"]
        if T > 0 and math.floor((t1 + eps) / T) > math.floor((t0 + eps) / T):
            return True
        return any(t0 + eps < x <= t1 + eps for x in out["times"])

    def _check_finite(self, row):
        """Stop on any non-finite monitor value: no run ends 'completed' with inf or nan in its history."""
        bad = [k for k, v in row.items() if isinstance(v, float) and not math.isfinite(v)]
        if bad:
            raise NumericalError(f"step {self.step_count}: monitor {bad[0]} = {row[bad[0]]} is not finite"
                                 f"{' (also ' + ', '.join(bad[1:]) + ')' if len(bad) > 1 else ''}; likely cause: "
                                 f"{self._load_cause()}", step=self.step_count, entity=f"monitor {bad[0]}", cause="non-finite value")

    def _load_cause(self):
        """The likely cause of a blow-up that the numbers support: dt above a stable step only when it is; else the load."""
        for name, (dt_k, why) in sorted(self.dt_candidates.items(), key=lambda kv: kv[1][0]):
            if self.dt > dt_k and not (name == "fluid_flow" and self.solid):   # a solid scene sub-cycles the fluid
                return f"dt = {self.dt:.3e} s above the stable step {dt_k:.3e} s of {name} ({why})"
        parts = []
        if self.solid:
            fext = np.abs(self.node_fext).max(initial=0.0)
            if fext > 0:
                parts.append(f"external nodal forces up to {fext:.4g} N/m")
            v0 = [iv["value"] for iv in self.scene["initial_velocity"]]
            if v0:
                parts.append(f"initial velocity {max(math.hypot(*v) for v in v0):.4g} m/s against a P-wave speed "
                             f"{self.vmax:.4g} m/s")
        if self.has("fluid_flow"):
            fl = self.effect("fluid_flow")
            pmax = np.abs(fl.p).max(initial=0.0)
            if np.isfinite(pmax) and pmax > 0:
                parts.append(f"fluid pressure up to {pmax:.4g} Pa")
        if any(math.isfinite(v) and abs(v) > 1e30 for v in self.scene["in_situ_stress"].values()):
            parts.append("an in-situ stress beyond 1e30 Pa")
        return ("loads too large for the mesh and materials: " + ", ".join(parts)) if parts else \
            "material parameters or loads beyond the floating-point range (check the scene's magnitudes)"

    def residual(self):
        """Largest free nodal force over the largest external nodal force (quasi-static convergence measure)."""
        free = ~self.node_fixed
        r = np.abs(np.where(free, self.node_f, 0.0)).max(initial=0.0)
        load = np.abs(self.node_fext).max(initial=0.0)
        return r / load if load > 0 else r

    def at_equilibrium(self):
        return self.step_count > 10 and self.residual() < self.scene["time"]["equilibrium_tol"]

    def flux_rates(self):
        """Current boundary inflow and outflow rates (m^2/s) of the fluid network."""
        fl = self.effect("fluid_flow")
        held = fl.in_network & (fl.bc_kind > 0)
        q = -fl.Q[held]   # what the boundary nodes pass on (positive: into the network)
        return float(q[q > 0].sum() + fl.inject.sum()), float(-q[q < 0].sum())

    def counts(self):
        m = self.model
        c = {"vertices": len(self.mesh.points), "triangles": m.n_triangles, "nodes": m.n_nodes if self.solid else 0,
             "edges": len(m.edge_vertices), "internal_edges": int(m.edge_internal.sum()), "joints": m.n_joints,
             "breakable_joints": int(m.joint_breakable.sum()) if m.joint_breakable is not None else 0,
             "preset_crack_edges": int(m.edge_preset.sum()), "min_angle_deg": self.mesh.min_angle_deg}
        if self.has("fluid_flow"):
            fl = self.effect("fluid_flow")
            c.update(fluid_nodes=len(fl.p), crack_elements=len(fl.crack_edge))
        return c

    def elements(self):
        """Elements per step for cost figures: triangles + joints (solid) + crack elements (fluid)."""
        n = (self.model.n_triangles + self.model.n_joints) if self.solid else 0
        if self.has("fluid_flow"):
            n += len(self.effect("fluid_flow").crack_edge)
        return n


class _ProgressLines:
    """Progress for batch logs (no terminal): a line every 5% of the steps with the simulated time and an ETA."""

    def __init__(self, sim, n, every=0.05):
        import logging
        self.sim, self.n, self.log = sim, n, logging.getLogger("fdem")
        self.next = max(1, int(math.ceil(every * n)))
        self.step = self.next
        self.t0 = time.perf_counter()

    def update(self, done):
        if done < self.next or self.n <= 0:
            return
        self.next += self.step
        wall = time.perf_counter() - self.t0
        eta = wall / done * (self.n - done)
        self.log.info(f"{100.0 * done / self.n:3.0f}%  step {self.sim.step_count} ({done}/{self.n} of this run), "
                      f"t = {self.sim.time:.4g} s, {wall:.0f} s so far, ETA {eta:.0f} s")
