"""Run outputs: PVD+VTU time series (solid, cracks, fluid), history.csv, summary.json, checkpoints and PNG pictures.

Every file is flushed as it is written, so a run that fails midway keeps all it had written. Frames, the PVD
indexes, summary.json and checkpoints are written to a temporary name and renamed, so no file a reader can reach
is ever half-written; summary.json says "running" from the start and is rewritten at every output.
"""
from __future__ import annotations

import csv
import io
import os
import platform
import threading
import time
import zlib

import numpy as np

from . import checkpoint as ckpt
from .runfolder import RunFolder, atomic_write_bytes, atomic_write_json, atomic_write_text


class RunWriter:
    """Writes one run folder: scene.resolved.toml, solid/cracks/fluid .pvd + frames/, history.csv, summary.json,
    checkpoints/, *.png. `mode` is the folder policy ('new', 'overwrite', 'resume'; fdem.runfolder); `resume` is the
    writer state stored in the checkpoint a run resumes from: the files are cut back to it and appended to."""

    def __init__(self, out_dir, scene, mode="new", resume=None):
        self.folder = out_dir if isinstance(out_dir, RunFolder) else RunFolder(out_dir, mode, scene.path)
        self.out = self.folder.out
        out = scene["output"]
        self.fields = set(out["fields"])
        self.compression_level = out["compression_level"] if out["compression"] == "zlib" else None
        self.checkpoint_interval = out["checkpoint_interval"]
        self.checkpoint_time = out["checkpoint_time_interval"]
        self.checkpoint_keep = out["checkpoint_keep"]
        self.target_steps = None
        self.pvd = {"solid": [], "cracks": [], "fluid": []}
        self._hist_file = None
        self._hist_keys = None
        self._hist_rows = 0
        self.frame_index = 0
        self._events_written = 0
        self._events_file = None
        self._next_checkpoint_time = self.checkpoint_time if self.checkpoint_time > 0 else float("inf")
        self._fields_written = False
        self.resumed_from = None
        self.summary_extra = {}
        if resume is None:
            atomic_write_text(os.path.join(self.out, "scene.resolved.toml"),
                              f"# resolved from {os.path.abspath(scene.path)}: every default filled in\n" + scene.to_toml())
        else:
            self._cut_back(resume)
        self.status(None, "running", "starting")

    # -- checkpoint and resume -----------------------------------------------------------------------------
    def state(self):
        """Where the writer is in its files (stored in each checkpoint)."""
        return {"pvd": self.pvd, "frame_index": self.frame_index, "hist_keys": self._hist_keys, "hist_rows": self._hist_rows,
                "events_written": self._events_written, "next_checkpoint_time": self._next_checkpoint_time}

    def _cut_back(self, st):
        """Cut every file back to the checkpoint's position: later history rows, events and frames are removed."""
        self.pvd = {k: [tuple(x) for x in v] for k, v in st["pvd"].items()}
        self.frame_index = st["frame_index"]
        self._next_checkpoint_time = st["next_checkpoint_time"]
        self._hist_keys, self._hist_rows = st["hist_keys"], st["hist_rows"]
        keep = {name for v in self.pvd.values() for _, name in v}
        for f in os.listdir(os.path.join(self.out, "frames")):
            if f"frames/{f}" not in keep:
                os.unlink(os.path.join(self.out, "frames", f))
        for kind, entries in self.pvd.items():
            if entries:
                self._write_pvd(kind)
            elif os.path.exists(os.path.join(self.out, f"{kind}.pvd")):
                os.unlink(os.path.join(self.out, f"{kind}.pvd"))
        if self._hist_keys is not None:
            self._hist_file = _truncate_lines(os.path.join(self.out, "history.csv"), 1 + self._hist_rows)
        self._events_written = st["events_written"]
        if os.path.exists(os.path.join(self.out, "events.csv")):
            self._events_file = _truncate_lines(os.path.join(self.out, "events.csv"), 1 + self._events_written)

    def after_step(self, sim):
        """Write a checkpoint when one is due (output.checkpoint_interval steps or checkpoint_time_interval seconds)."""
        due = self.checkpoint_interval > 0 and sim.step_count % self.checkpoint_interval == 0
        if sim.time >= self._next_checkpoint_time * (1.0 - 1e-12):
            due = True
            while self._next_checkpoint_time <= sim.time * (1.0 + 1e-12):
                self._next_checkpoint_time += self.checkpoint_time
        if due:
            self.checkpoint(sim)

    def checkpoint(self, sim):
        """Write checkpoints/step_NNNNNNNNN.npz atomically and keep the newest output.checkpoint_keep."""
        d = os.path.join(self.out, "checkpoints")
        os.makedirs(d, exist_ok=True)
        self.events(sim)
        path = os.path.join(d, f"step_{sim.step_count:09d}.npz")
        atomic_write_bytes(path, ckpt.checkpoint_bytes(sim, self.state(), self.target_steps))
        for old in ckpt.list_checkpoints(self.out)[:-self.checkpoint_keep]:
            os.unlink(old)
        return path

    # -- history ------------------------------------------------------------------------------------------------
    def history(self, row):
        """Append one row to history.csv (the header with the first row)."""
        text = ""
        if self._hist_keys is None:
            self._hist_keys = list(row)
            text = ",".join(f"{k} [{history_unit(k)}]" for k in self._hist_keys) + "\r\n"
        buf = io.StringIO()
        csv.DictWriter(buf, fieldnames=self._hist_keys, extrasaction="ignore").writerow(
            {k: row.get(k, "") for k in self._hist_keys})
        self._hist_file = _append(self._hist_file, os.path.join(self.out, "history.csv"), text + buf.getvalue())
        self._hist_rows += 1

    def events(self, sim):
        """Append the breakage events since the last call to events.csv (step, joint, mode, x, y)."""
        if not sim.has("cohesion"):
            return
        ev = sim.effect("cohesion").events
        text = "step,joint,mode,x,y\n" if self._events_file is None and self._events_written == 0 else ""
        text += "".join(f"{e[0]},{e[1]},{e[2]},{e[3]:.9g},{e[4]:.9g}\n" for e in ev[self._events_written:])
        if text or self._events_file is None:
            self._events_file = _append(self._events_file, os.path.join(self.out, "events.csv"), text)
        self._events_written = len(ev)

    # -- frames ----------------------------------------------------------------------------------------------
    def frame(self, sim):
        """Write one VTU frame of each kind. Points are at the reference coordinates and every frame of a deforming
        scene carries `displacement`, so ParaView's Warp By Vector (scale 1) shows the deformed state."""
        import meshio

        self.events(sim)
        if not self._fields_written:
            self._write_fields_json(sim)
        k = self.frame_index
        self.frame_index += 1
        fields = sim.fields()
        mesh, model = sim.mesh, sim.model
        want = self.fields
        vertex_u = None
        if sim.solid:
            pdata = {"displacement": _pad3(fields["displacement"])}
            cdata = {"material": [model.tri_material.astype(np.int32)]}
            if "velocity" in want:
                pdata["velocity"] = _pad3(sim.node_v)
            if "pore_pressure" in fields:
                pdata["pore_pressure"] = fields["pore_pressure"][model.node_vertex]
            if "stress" in want and "stress" in fields:
                tensor, s_max, s_min = stress_tensor(sim, fields["stress"])
                cdata.update(stress=[tensor], stress_principal_max=[s_max], stress_principal_min=[s_min])
            self._write("solid", k, sim.time, meshio.Mesh(_pad3(model.node_x0), [("triangle", model.tri_nodes)],
                                                          point_data=pdata, cell_data=cdata))
            vertex_u = np.zeros((len(mesh.points), 2))
            np.add.at(vertex_u, model.node_vertex, fields["displacement"])
            vertex_u /= np.bincount(model.node_vertex, minlength=len(mesh.points))[:, None]
        else:
            self._write("solid", k, sim.time, meshio.Mesh(_pad3(mesh.points), [("triangle", mesh.triangles)],
                                                          cell_data={"material": [mesh.tri_material.astype(np.int32)]}))
        pts = _pad3(mesh.points)
        vpd = {} if vertex_u is None else {"displacement": _pad3(vertex_u)}
        # crack lines: joints (solid) or crack elements (fluid)
        if model.joint_nodes is not None:
            lines = model.edge_vertices[model.joint_edge]
            cd = {"joint_broken": [fields.get("joint_broken", model.joint_preset).astype(np.int32)]}
            if "joint_damage" in want and "joint_damage" in fields:
                cd["joint_damage"] = [fields["joint_damage"]]
            if sim.has("fluid_flow"):
                fl = sim.effect("fluid_flow")
                ap, pr = np.zeros(len(lines)), np.zeros(len(lines))
                ok = fl.crack_joint >= 0
                ap[fl.crack_joint[ok]] = fl.output_apertures(sim)[ok]
                pr[fl.crack_joint[ok]] = 0.5 * (fl.p[fl.crack_f0[ok]] + fl.p[fl.crack_f1[ok]]) * fl.crack_in_network[ok]
                cd["fluid_pressure"] = [pr]
                if "crack_aperture" in want:
                    cd["crack_aperture"] = [ap]
            self._write("cracks", k, sim.time, meshio.Mesh(pts, [("line", lines)], point_data=vpd, cell_data=cd))
        elif sim.has("fluid_flow"):
            fl = sim.effect("fluid_flow")
            lines = model.edge_vertices[fl.crack_edge]
            cd = {"crack_in_network": [fl.crack_in_network.astype(np.int32)],
                  "fluid_pressure": [0.5 * (fl.p[fl.crack_f0] + fl.p[fl.crack_f1])], "crack_flow": [fl.crack_q]}
            if "crack_aperture" in want:
                cd["crack_aperture"] = [fl.output_apertures(sim)]
            self._write("cracks", k, sim.time, meshio.Mesh(pts, [("line", lines)], point_data=vpd, cell_data=cd))
        if sim.has("fluid_flow"):
            fl = sim.effect("fluid_flow")
            verts = np.arange(len(fl.vertex)).reshape(-1, 1)
            pd = {"fluid_pressure": fl.p.copy(), "fluid_in_network": fl.in_network.astype(np.int32)}
            if "fluid_saturation" in want:
                pd["fluid_saturation"] = fl.s.copy()
            if vertex_u is not None:
                pd["displacement"] = _pad3(vertex_u[fl.vertex])
            self._write("fluid", k, sim.time, meshio.Mesh(pts[fl.vertex], [("vertex", verts)], point_data=pd))
        self.status(sim, "running", f"at step {sim.step_count}")

    def _write_fields_json(self, sim):
        """fields.json: every array of the frames with its unit, where it lives and what it means, and the material
        names of the `material` ids: the legend ParaView's files cannot carry."""
        names = list(sim.mesh.material_names)
        atomic_write_json(os.path.join(self.out, "fields.json"), {
            "convention": "points at the reference coordinates; Warp By Vector with `displacement` (scale 1) gives "
                          "the deformed shape",
            "fields": FIELDS, "materials": {str(i): n for i, n in enumerate(names)}})
        self._fields_written = True

    def _write(self, kind, k, t, m):
        name = f"frames/{kind}_{k:05d}.vtu"
        path = os.path.join(self.out, name)
        tmp = f"{path}.tmp{os.getpid()}"
        try:
            write_vtu(tmp, m, self.compression_level)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        self.pvd[kind].append((t, name))
        self._write_pvd(kind)

    def _write_pvd(self, kind):
        lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1">', "<Collection>"]
        lines += [f'<DataSet timestep="{tt:.9g}" part="0" file="{nn}"/>' for tt, nn in self.pvd[kind]]
        atomic_write_text(os.path.join(self.out, f"{kind}.pvd"), "\n".join(lines + ["</Collection>", "</VTKFile>", ""]))

    def status(self, sim, status, reason):
        """Rewrite summary.json atomically (a killed run's summary says where it got to)."""
        summary = run_summary(sim, status, reason)
        summary.update(self.summary_extra)
        if self.resumed_from is not None:
            summary["resumed_from"] = self.resumed_from
        atomic_write_json(os.path.join(self.out, "summary.json"), summary, default=_json_default)
        return summary

    # -- the end --------------------------------------------------------------------------------------------------
    def finish(self, sim, status, reason, extra=None, pictures=True):
        """Close the files, draw the pictures, write the final summary.json and release the folder's lock."""
        try:
            if self._hist_file:
                self._hist_file.close()
            if sim is not None:
                self.events(sim)
            if self._events_file:
                self._events_file.close()
            if extra:
                self.summary_extra.update(extra)
            if pictures and sim is not None and sim.scene["output"]["pictures"]:
                try:
                    from .pictures import draw_run
                    self.summary_extra["pictures"] = draw_run(sim, self.out)
                except OSError:
                    raise
                except Exception as e:  # a picture must never lose the run's results
                    self.summary_extra["pictures_error"] = f"{type(e).__name__}: {e}"
            return self.status(sim, status, reason)
        finally:
            self.folder.release()


def run_summary(sim, status, reason):
    s = {"status": status, "reason": reason, "written_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
         "host": {"python": platform.python_version(), "machine": platform.machine()}}
    if sim is None:
        return s
    from numba import get_num_threads
    steps = sim.step_count
    timed = max(steps - 1, 0)
    elements = sim.elements()
    s.update(scene=os.path.abspath(sim.scene.path), effects=sim.effect_names, counts=sim.counts(), steps=steps,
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
                    "auto": "fluid sub-cycled inside each solid step, or one backward-Euler solve where more sub-steps "
                            "than fdem.effects.AUTO_SUBSTEPS were needed",
                    "steady": "steady network solve"}[sim.fluid_scheme]
        s["fluid"] = {"scheme": sim.fluid_scheme, "subcycles_max": fl.subcycles_used, "time_stepping": stepping,
                      "active_set_passes_max": fl.active_set_iterations, "implicit_steps": fl.implicit_steps,
                      "coupling_limited_nodes_max": fl.limited_nodes, "coupling_Kw_min_ratio": fl.Kw_min_ratio,
                      "mass_balance_error": err, "stored": stored, "injected": fl.injected,
                      "boundary_inflow": fl.boundary_in, "boundary_outflow": fl.boundary_out}
        if hasattr(sim, "steady_result"):
            s["steady"] = sim.steady_result
    if sim.has("cohesion"):
        s["breakage_events"] = len(sim.effect("cohesion").events)
    if sim.solid:
        s["energy_balance"] = {"largest_error": sim.energy_balance_largest, "at_step": sim.energy_balance_largest_step}
    return s


def _append(f, path, text):
    """Append whole lines to the binary file f (opened on first use) and flush; on a write error (a full disk) cut
    the file back to where it was, so no half-written row is left, and re-raise."""
    if f is None:
        f = open(path, "ab")
    pos = f.tell()
    try:
        f.write(text.encode("utf-8"))
        f.flush()
    except OSError:
        try:
            f.truncate(pos)
        except OSError:
            pass
        raise
    return f


# every array of the VTU frames: {name: (frame kinds, point or cell, unit, meaning)}; the names are the API's
# (Simulation.fields()) and the scene's output.fields
FIELDS = {
    "displacement": {"in": ["solid", "cracks", "fluid"], "at": "point", "unit": "m", "meaning": "displacement from the reference position (vertex mean on cracks and fluid)"},
    "velocity": {"in": ["solid"], "at": "point", "unit": "m/s", "meaning": "node velocity"},
    "material": {"in": ["solid"], "at": "cell", "unit": "-", "meaning": "material id; the names are under 'materials'"},
    "stress": {"in": ["solid"], "at": "cell", "unit": "Pa", "meaning": "Cauchy stress, symmetric tensor [xx, yy, zz, xy, yz, xz], tension positive; zz = nu (xx + yy) in plane strain, 0 in plane stress"},
    "stress_principal_max": {"in": ["solid"], "at": "cell", "unit": "Pa", "meaning": "the larger in-plane principal stress (tension positive)"},
    "stress_principal_min": {"in": ["solid"], "at": "cell", "unit": "Pa", "meaning": "the smaller in-plane principal stress (the most compressive)"},
    "joint_broken": {"in": ["cracks"], "at": "cell", "unit": "-", "meaning": "1 for a broken joint or pre-set crack"},
    "joint_damage": {"in": ["cracks"], "at": "cell", "unit": "-", "meaning": "joint damage D in [0, 1] (mean of its two ends)"},
    "crack_aperture": {"in": ["cracks"], "at": "cell", "unit": "m", "meaning": "hydraulic aperture of a crack element"},
    "crack_in_network": {"in": ["cracks"], "at": "cell", "unit": "-", "meaning": "1 for a crack element in the hydraulic network"},
    "crack_flow": {"in": ["cracks"], "at": "cell", "unit": "m^2/s", "meaning": "cubic-law flow rate along a crack element (per m of thickness)"},
    "fluid_pressure": {"in": ["cracks", "fluid"], "at": "cell (cracks), point (fluid)", "unit": "Pa", "meaning": "fluid pressure (the mean of the two ends on a crack; 0 outside the network)"},
    "fluid_saturation": {"in": ["fluid"], "at": "point", "unit": "-", "meaning": "saturation s of a fluid node"},
    "fluid_in_network": {"in": ["fluid"], "at": "point", "unit": "-", "meaning": "1 for a fluid node in the hydraulic network"},
    "pore_pressure": {"in": ["solid"], "at": "point", "unit": "Pa", "meaning": "pore pressure of a permeable matrix (its vertex's, on every node there; p0 on impermeable triangles)"},
}
# what output.fields may list (the rest is always written)
OPTIONAL_FIELDS = ("displacement", "velocity", "stress", "joint_damage", "crack_aperture", "fluid_pressure", "fluid_saturation")

HISTORY_UNITS = {"step": "-", "time": "s", "broken_joints": "-", "network_cracks": "-", "contact_pairs": "-",
                 "active_contact_triangles": "-", "fluid_mass_error": "-", "energy_balance_error": "-",
                 "max_pressure": "Pa", "inlet_pressure": "Pa", "fracture_half_length": "m", "inlet_opening": "m",
                 "fracture_length": "m", "wetted_length": "m", "mean_aperture": "m", "max_aperture": "m",
                 "fluid_stored": "m^2", "fluid_injected": "m^2", "fluid_inflow": "m^2", "fluid_outflow": "m^2",
                 "fluid_leaked": "m^2", "fluid_leak_owed": "m^2", "leaking_length": "m", "matrix_fluid_stored": "m^2", "matrix_inflow": "m^2",
                 "matrix_mass_error": "-", "max_pore_pressure": "Pa", "matrix_from_network": "m^2",
                 "matrix_exchange_owed": "m^2", "matrix_handed_over": "m^2"}


def history_unit(name):
    """The unit of a history.csv column: energies and works in J/m (per m of thickness), probes and wells in Pa."""
    if name in HISTORY_UNITS:
        return HISTORY_UNITS[name]
    if name.startswith(("p_", "well_pressure_")):
        return "Pa"
    if name.endswith(("_energy", "_work", "_dissipated")):
        return "J/m"
    raise KeyError(f"history column {name!r} has no unit in fdem.output.HISTORY_UNITS")


def stress_tensor(sim, stress):
    """(nt, 6) [xx, yy, zz, xy, yz, xz] Pa, and the in-plane principal stresses (nt,), (nt,) of the (nt, 3) stress."""
    from .effects import _material_array
    sxx, syy, sxy = stress[:, 0], stress[:, 1], stress[:, 2]
    out = np.zeros((len(stress), 6))
    out[:, 0], out[:, 1], out[:, 3] = sxx, syy, sxy
    if sim.scene["model"]["plane"] == "strain":
        out[:, 2] = _material_array(sim, "poisson_ratio") * (sxx + syy)
    mean, radius = 0.5 * (sxx + syy), np.hypot(0.5 * (sxx - syy), sxy)
    return out, mean + radius, mean - radius


def _truncate_lines(path, n_lines):
    """Keep the first n_lines lines of a file and return it opened for binary appending."""
    with open(path, "rb") as f:
        data = f.read()
    pos = 0
    for _ in range(n_lines):
        nxt = data.find(b"\n", pos)
        if nxt < 0:
            pos = len(data)
            break
        pos = nxt + 1
    with open(path, "r+b") as f:
        f.truncate(pos)
    return open(path, "ab")


class _ZlibAtLevel:
    """zlib for meshio's VTU writer at a chosen level (meshio calls zlib.compress(block) at zlib's default, 6)."""

    def __init__(self, level):
        self.level = level

    def compress(self, data):
        return zlib.compress(data, self.level)

    def __getattr__(self, name):
        return getattr(zlib, name)    # decompress and the rest, for a reader in another thread


_VTU_WRITE = threading.Lock()


def write_vtu(path, mesh, level):
    """Write a meshio Mesh as a binary VTU file: its arrays zlib-compressed at `level` (1-9), or uncompressed for
    None. meshio takes no level, so its writer's module-level zlib is swapped for the time of the write (under a
    lock: one write at a time in a process); tests/unit/test_outputs.py checks that the blocks are zlib's at the
    level asked for, which would fail if meshio stopped calling its module's zlib."""
    import meshio.vtu._vtu as vtu_writer

    if level is None:
        vtu_writer.write(path, mesh, binary=True, compression=None)
        return
    with _VTU_WRITE:
        saved = vtu_writer.zlib
        vtu_writer.zlib = _ZlibAtLevel(level)
        try:
            vtu_writer.write(path, mesh, binary=True, compression="zlib")
        finally:
            vtu_writer.zlib = saved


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
