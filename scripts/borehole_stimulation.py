"""Run examples/borehole_stimulation.toml and make its page's results: docs/data/borehole_stimulation.json (every
number docs/borehole-stimulation.md quotes, with the commit, machine and command that gave them) and the pictures
docs/img/borehole_*.png.

    .venv/bin/python scripts/borehole_stimulation.py [--out runs/borehole_stimulation]

The run folder is an ordinary one (ParaView, `fdem.load_run`); the script steps the simulation in-process, one output
interval at a time, so that it can note when each natural fracture joins the hydraulic network.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "examples", "borehole_stimulation.toml")
DATA = os.path.join(ROOT, "docs", "data", "borehole_stimulation.json")
IMG = os.path.join(ROOT, "docs", "img")


def scene_sha256(path=SCENE):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def preset_crack_elements(sim, name):
    """The fluid crack elements (indices) that lie on the pre-set crack `name`."""
    fl = sim.effect("fluid_flow")
    verts = set(np.unique(sim.edges_named(name)).tolist())
    ev = sim.model.edge_vertices[fl.crack_edge]
    return np.flatnonzero([a in verts and b in verts for a, b in ev])


def wing_direction(points, tip, min_distance=0.2):
    """Angle (deg, from +x, folded to [-90, 90]) of the line from a perforation tip to the broken joints of one wing
    farther than min_distance from it: the direction the fracture took after leaving the perforation."""
    d = points - tip
    far = d[np.hypot(d[:, 0], d[:, 1]) > min_distance]
    if len(far) == 0:
        return None
    v = far.mean(axis=0)
    ang = float(np.degrees(np.arctan2(v[1], v[0])))
    return (ang + 90.0) % 180.0 - 90.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "borehole_stimulation"))
    args = ap.parse_args(argv)
    sys.path.insert(0, ROOT)
    import fdem
    from fdem.output import RunWriter

    from fdem.provenance import record
    prov = record("python scripts/borehole_stimulation.py")
    scene = fdem.load_scene(SCENE)
    t0 = time.perf_counter()
    sim = fdem.Simulation(scene)
    writer = RunWriter(args.out, scene, mode="overwrite")
    natural = [c["name"] for c in scene["geometry"]["cracks"] if not c["name"].startswith("perf")]
    elements = {n: preset_crack_elements(sim, n) for n in natural}
    fl = sim.effect("fluid_flow")
    joined = {}
    chunk = max(1, int(round(scene["output"]["time_interval"] / sim.dt)))
    while sim.step_count < sim.n_steps:
        sim.run(steps=min(chunk, sim.n_steps - sim.step_count), writer=writer)
        for n, els in elements.items():
            if n not in joined and len(els) and fl.crack_in_network[els].any():
                joined[n] = sim.time
    writer.finish(sim, "completed", sim.stop_reason)
    wall = time.perf_counter() - t0

    run = fdem.load_run(args.out)
    h, t = run.history, run.time
    pw = h["well_pressure_well"]
    broken = h["broken_joints"]
    first = int(np.argmax(broken > 0)) if (broken > 0).any() else None
    shut = 1e-2
    i_shut = int(np.searchsorted(t, shut))
    ev = run.events
    pts = np.column_stack([ev["x"], ev["y"]]) if len(ev.get("x", [])) else np.zeros((0, 2))
    tips = {c["name"]: np.array(c["end"]) for c in scene["geometry"]["cracks"] if c["name"].startswith("perf")}
    east = pts[pts[:, 0] > 0] if len(pts) else pts
    west = pts[pts[:, 0] < 0] if len(pts) else pts
    result = {
        **prov,
        "scene": "examples/borehole_stimulation.toml", "scene_sha256": scene_sha256(),
        "triangles": int(sim.counts()["triangles"]), "steps": int(sim.step_count), "dt_s": float(sim.dt),
        "wall_s": round(wall, 1),
        "breakdown_time_ms": round(float(t[first]) * 1e3, 2) if first is not None else None,
        "breakdown_well_pressure_MPa": round(float(pw[first]) / 1e6, 2) if first is not None else None,
        "peak_well_pressure_MPa": round(float(pw.max()) / 1e6, 2),
        "peak_time_ms": round(float(t[int(np.argmax(pw))]) * 1e3, 2),
        "shut_in_well_pressure_MPa": round(float(pw[min(i_shut, len(pw) - 1)]) / 1e6, 2),
        "end_well_pressure_MPa": round(float(pw[-1]) / 1e6, 2),
        "end_time_ms": round(float(t[-1]) * 1e3, 2),
        "broken_joints": int(broken[-1]),
        "fracture_length_m": round(float(h["fracture_length"][-1]), 2),
        "wetted_length_m": round(float(h["wetted_length"][-1]), 2),
        "injected_m2": float(h["fluid_injected"][-1]),
        "fluid_mass_error": float(np.abs(h["fluid_mass_error"]).max()),
        "east_wing_direction_deg": None if wing_direction(east, tips["perf_ne"]) is None
        else round(wing_direction(east, tips["perf_ne"]), 1),
        "west_wing_direction_deg": None if wing_direction(west, tips["perf_sw"]) is None
        else round(wing_direction(west, tips["perf_sw"]), 1),
        "natural_fractures_joined": {n: round(v * 1e3, 2) for n, v in sorted(joined.items(), key=lambda kv: kv[1])},
        "natural_fractures": len(natural),
    }
    os.makedirs(os.path.dirname(DATA), exist_ok=True)
    with open(DATA, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from fdem import schedule as sched
    q = sched.of_bc(scene["hydraulic_bc"][0], 1)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 6.5), sharex=True)
    a1.plot(t * 1e3, pw / 1e6, label="well pressure")
    a1.axhline(8.0, color="0.7", ls=":", label="S_Hmax")
    a1.axhline(4.0, color="0.5", ls=":", label="S_hmin")
    a1.axvline(shut * 1e3, color="0.6", ls="--", label="shut-in")
    if first is not None:
        a1.plot(t[first] * 1e3, pw[first] / 1e6, "o", color="C3", label="first joint breaks")
    a1.set_ylabel("pressure (MPa)")
    a1b = a1.twinx()
    tt = np.linspace(0, t[-1], 400)
    a1b.plot(tt * 1e3, [q.at(x)[0] for x in tt], color="C2", lw=1, label="injection rate")
    a1b.set_ylabel("injection rate (m^2/s per m)", color="C2")
    a1.legend(loc="lower right", fontsize=8)
    a2.plot(t * 1e3, h["fracture_length"], label="fracture grown (broken joints)")
    a2.plot(t * 1e3, h["wetted_length"], label="wetted network (perforations, fracture, natural fractures)")
    for n, v in joined.items():
        a2.axvline(v * 1e3, color="C3", lw=0.8, ls=":")
    a2.axvline(shut * 1e3, color="0.6", ls="--")
    a2.set_xlabel("time (ms)")
    a2.set_ylabel("length (m)")
    a2.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(IMG, "borehole_history.png"), dpi=100)
    shutil.copyfile(os.path.join(args.out, "pressure.png"), os.path.join(IMG, "borehole_pressure.png"))
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
