"""Run outputs: PVD+VTU time series (solid, cracks, fluid), history.csv, summary.json and PNG pictures.

Every file is flushed as it is written, so a run that fails midway keeps all it had written; the
PVD index is rewritten after each frame and stays valid.
"""
from __future__ import annotations

import csv
import json
import os
import platform
import time

import numpy as np


class RunWriter:
    """Writes one run folder: scene.resolved.toml, solid/cracks/fluid .pvd + frames/, history.csv, summary.json, *.png."""

    def __init__(self, out_dir, scene):
        self.out = os.path.abspath(out_dir)
        os.makedirs(os.path.join(self.out, "frames"), exist_ok=True)
        with open(os.path.join(self.out, "scene.resolved.toml"), "w") as f:
            f.write(f"# resolved from {os.path.abspath(scene.path)}: every default filled in\n")
            f.write(scene.to_toml())
        self.fields = set(scene["output"]["fields"])
        self.pvd = {"solid": [], "cracks": [], "fluid": []}
        self._hist_file = None
        self._hist_writer = None
        self._hist_keys = None
        self.frame_index = 0
        self._events_written = 0
        self._events_file = None

    # -- history -------------------------------------------------------------------------------------------
    def history(self, row):
        if self._hist_writer is None:
            self._hist_keys = list(row)
            self._hist_file = open(os.path.join(self.out, "history.csv"), "w", newline="")
            self._hist_writer = csv.DictWriter(self._hist_file, fieldnames=self._hist_keys, extrasaction="ignore")
            self._hist_writer.writeheader()
        self._hist_writer.writerow({k: row.get(k, "") for k in self._hist_keys})
        self._hist_file.flush()

    def events(self, sim):
        """Append the breakage events since the last call to events.csv (step, joint, mode, x, y)."""
        if not sim.has("cohesion"):
            return
        ev = sim.effect("cohesion").events
        if self._events_file is None:
            self._events_file = open(os.path.join(self.out, "events.csv"), "w")
            self._events_file.write("step,joint,mode,x,y\n")
        for e in ev[self._events_written:]:
            self._events_file.write(f"{e[0]},{e[1]},{e[2]},{e[3]:.9g},{e[4]:.9g}\n")
        self._events_written = len(ev)
        self._events_file.flush()

    # -- frames ----------------------------------------------------------------------------------------------
    def frame(self, sim):
        import meshio

        self.events(sim)

        k = self.frame_index
        self.frame_index += 1
        fields = sim.fields()
        mesh, model = sim.mesh, sim.model
        if sim.solid:
            x = sim.node_x
            pdata, cdata = {}, {"material": [model.tri_material.astype(np.int32)]}
            if "displacement" in self.fields:
                pdata["displacement"] = _pad3(fields["displacement"])
            if "velocity" in self.fields:
                pdata["velocity"] = _pad3(sim.node_v)
            if "stress" in self.fields and "stress" in fields:
                cdata["stress"] = [fields["stress"].copy()]
            self._write("solid", k, sim.time, meshio.Mesh(_pad3(x), [("triangle", model.tri_nodes)], point_data=pdata, cell_data=cdata))
            vx = np.zeros((len(mesh.points), 2))
            np.add.at(vx, model.node_vertex, x)
            vx /= np.bincount(model.node_vertex, minlength=len(mesh.points))[:, None]
        else:
            vx = mesh.points
            self._write("solid", k, sim.time, meshio.Mesh(_pad3(vx), [("triangle", mesh.triangles)],
                                                          cell_data={"material": [mesh.tri_material.astype(np.int32)]}))
        # crack lines: joints (solid) or crack elements (fluid)
        if model.joint_nodes is not None:
            lines = model.edge_vertices[model.joint_edge]
            cd = {"broken": [fields.get("joint_broken", model.joint_preset).astype(np.int32)]}
            if "damage" in self.fields and "joint_damage" in fields:
                cd["damage"] = [fields["joint_damage"]]
            if sim.has("fluid_flow"):
                fl = sim.effect("fluid_flow")
                ap = np.zeros(len(lines))
                pr = np.zeros(len(lines))
                ok = fl.crack_joint >= 0
                ap[fl.crack_joint[ok]] = fl.crack_aperture[ok]
                pr[fl.crack_joint[ok]] = 0.5 * (fl.p[fl.crack_f0[ok]] + fl.p[fl.crack_f1[ok]]) * fl.crack_in_network[ok]
                cd["aperture"], cd["pressure"] = [ap], [pr]
            self._write("cracks", k, sim.time, meshio.Mesh(_pad3(vx), [("line", lines)], cell_data=cd))
        elif sim.has("fluid_flow"):
            fl = sim.effect("fluid_flow")
            lines = model.edge_vertices[fl.crack_edge]
            cd = {"aperture": [fl.crack_aperture], "in_network": [fl.crack_in_network.astype(np.int32)],
                  "pressure": [0.5 * (fl.p[fl.crack_f0] + fl.p[fl.crack_f1])], "flow": [fl.crack_q]}
            self._write("cracks", k, sim.time, meshio.Mesh(_pad3(vx), [("line", lines)], cell_data=cd))
        if sim.has("fluid_flow"):
            fl = sim.effect("fluid_flow")
            pts = vx[fl.vertex]
            verts = np.arange(len(pts)).reshape(-1, 1)
            pd = {"pressure": fl.p.copy(), "saturation": fl.s.copy(), "in_network": fl.in_network.astype(np.int32)}
            self._write("fluid", k, sim.time, meshio.Mesh(_pad3(pts), [("vertex", verts)], point_data=pd))

    def _write(self, kind, k, t, m):
        name = f"frames/{kind}_{k:05d}.vtu"
        m.write(os.path.join(self.out, name))
        self.pvd[kind].append((t, name))
        with open(os.path.join(self.out, f"{kind}.pvd"), "w") as f:
            f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
            for tt, nn in self.pvd[kind]:
                f.write(f'<DataSet timestep="{tt:.9g}" part="0" file="{nn}"/>\n')
            f.write("</Collection>\n</VTKFile>\n")

    # -- the end --------------------------------------------------------------------------------------------------
    def finish(self, sim, status, reason, extra=None):
        if self._hist_file:
            self._hist_file.close()
        if sim is not None:
            self.events(sim)
        if self._events_file:
            self._events_file.close()
        summary = run_summary(sim, status, reason)
        if extra:
            summary.update(extra)
        if sim is not None and sim.scene["output"]["pictures"]:
            try:
                from .pictures import draw_run
                summary["pictures"] = draw_run(sim, self.out)
            except Exception as e:  # a picture must never lose the run's results
                summary["pictures_error"] = f"{type(e).__name__}: {e}"
        with open(os.path.join(self.out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=2, default=_json_default)
        return summary


def run_summary(sim, status, reason):
    s = {"status": status, "reason": reason, "written_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
         "host": {"python": platform.python_version(), "machine": platform.machine()}}
    if sim is None:
        return s
    from numba import get_num_threads
    steps = sim.step_count
    timed = max(steps - 1, 0)
    elements = sim.elements()
    s.update(scene=os.path.abspath(sim.scene.path), effects=list(sim._effects), counts=sim.counts(), steps=steps,
             time=sim.time, dt=sim.dt, dt_stable=sim.dt_stable, dt_limited_by=sim.dt_reason,
             dt_candidates={k: v[0] for k, v in sim.dt_candidates.items()}, threads=get_num_threads(),
             setup_s=sim.setup_s, first_step_s=sim.first_step_s, stepping_wall_s=sim.stepping_s,
             ns_per_element_step=(1e9 * sim.stepping_s / (timed * elements)) if timed and elements else None,
             elements_per_step=elements)
    if sim.has("fluid_flow"):
        fl = sim.effect("fluid_flow")
        stored, err = fl.mass_balance()
        stepping = {"explicit": "fluid sub-cycled inside each solid step" if sim.solid else "fluid alone, at its own stable step",
                    "implicit": "one backward-Euler network solve per solid step" if sim.solid else "backward Euler at the scene's dt",
                    "steady": "steady network solve"}[sim.fluid_scheme]
        s["fluid"] = {"scheme": sim.fluid_scheme, "subcycles_max": fl.subcycles_used, "time_stepping": stepping,
                      "active_set_passes_max": fl.active_set_iterations,
                      "coupling_limited_nodes_max": fl.limited_nodes, "coupling_Kw_min_ratio": fl.Kw_min_ratio,
                      "mass_balance_error": err, "stored": stored, "injected": fl.injected,
                      "boundary_inflow": fl.boundary_in, "boundary_outflow": fl.boundary_out}
        if hasattr(sim, "steady_result"):
            s["steady"] = sim.steady_result
    if sim.has("cohesion"):
        s["breakage_events"] = len(sim.effect("cohesion").events)
    return s


def _pad3(a):
    a = np.asarray(a, dtype=np.float64)
    return np.column_stack([a, np.zeros(len(a))])


def _json_default(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)
