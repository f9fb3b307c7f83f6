"""Example 4 (Yan et al. 2016, Sect. 6.4): a plaster specimen with two pre-set cracks at 0 deg (Model I) and
30 deg (Model II), fractured by a rising borehole pressure.

There is no closed form: the checks are the paper's observations. Fractures grow from the pre-set tips along the
pre-set direction (the path within +-10 deg over the first 3 cm) and split the specimen in two. The initiation
pressure (first joint broken beyond the pre-set cracks) and the breakdown pressure (the specimen in two pieces)
are reported, at the paper's ramp (5 Pa per step at dt = 1e-7 s, 50 MPa/s) and at a ramp ten times slower.
"""
import math
import os

import numpy as np

from . import fdem_record

ABOUT = ("Table 2 parameters; a 0.2 m x 0.2 m section, borehole radius 10 mm, two 20 mm pre-set cracks from the wall "
         "(sizes the paper does not give, docs/examples.md), outer boundary free, pressure on the borehole wall and in "
         "the network rising at a constant rate. `path_deviation_deg` is the largest angle between the pre-set "
         "direction and the line from a pre-set tip to a broken joint 5-30 mm ahead of it (both tips); `not_split` "
         "is 0 once the intact joints leave the specimen in two pieces. Initiation and breakdown pressures are "
         "values, not errors: the paper reports initiation at step 35000 (0.175 MPa) and the split at 46000 "
         "(0.23 MPa) for Model I on its own (unstated) geometry.")
TOLERANCE = {"path_deviation_deg": 10.0, "not_split": 0.0}
REASON = {"path_deviation_deg": "the issue's +-10 deg over the first 3 cm (the paper: 'strictly along the pre-set direction')",
          "not_split": "the paper: the specimen is cut into two blocks"}
HERE = os.path.join(os.path.dirname(__file__), "..", "..", "examples")
CENTRE, RADIUS, CRACK = 0.1, 0.01, 0.02


def tasks_for(ang, quick):
    # the mesh h with the pre-set cracks and the borehole wall at h / 2, and the implicit fluid step (no
    # sub-cycles: the explicit fluid needed over 1000 per step below 2 mm, which made fine meshes unaffordable)
    sizes = (0.006,) if quick else (0.006, 0.004, 0.003)
    out = [{"method": "fdem", "resolution": f"h = {h * 1e3:g} mm, cracks {h * 500:g} mm, 50 MPa/s", "h": h,
            "angle": ang, "rate_Pa_per_s": 5e7, "target": h == 0.003, "cost": 120.0 * (0.003 / h) ** 3}
           for h in sizes]
    if not quick:
        # the slow ramp, 1 MPa/s (50 times slower than the paper's), on the coarse mesh
        out.append({"method": "fdem slow ramp", "resolution": "h = 8 mm, cracks 4 mm, 1 MPa/s", "h": 0.008,
                    "angle": ang, "rate_Pa_per_s": 1e6, "target": False, "cost": 400.0})
    return out


def scene_for(angle, h, rate_Pa_per_s):
    """The example scene at mesh size h (m), the borehole wall and the pre-set cracks at h / 2, the implicit fluid
    step, and the borehole pressure rising at rate_Pa_per_s."""
    from fdem.scene import load_scene
    scene = load_scene(os.path.join(HERE, f"example4_plaster_{angle}deg.toml"))
    g = scene.data["geometry"]
    g["mesh_size"] = h
    g["holes"][0]["mesh_size"] = h / 2
    for c in g["cracks"]:
        c["mesh_size"] = h / 2
    scene.data["fluid"]["scheme"] = "implicit"
    if rate_Pa_per_s < 4.9e7:
        # the slow ramp: the largest stable step rather than the paper's 1e-7 s
        scene.data["time"]["dt"] = "auto"
        scene.data["time"]["safety"] = 0.5      # 0.8 is caught unstable by the guard on this jointed mesh (docs/examples.md)
    return scene


def pieces(sim):
    """Number of pieces holding together through intact joints (pre-set cracks and broken joints separate)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    m = sim.model
    coh = sim.effect("cohesion")
    intact = ~coh.broken
    a, b = m.joint_nodes[intact, 0] // 3, m.joint_nodes[intact, 2] // 3
    n = m.n_triangles
    g = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    k, labels = connected_components(g, directed=False)
    sizes = np.bincount(labels)
    return int((sizes >= 0.05 * n).sum())      # ignore loose fragments


def path_deviation(sim, angle):
    """Largest deviation (deg) from the pre-set direction of broken joints 5-30 mm ahead of either tip, and how many."""
    m = sim.model
    coh = sim.effect("cohesion")
    new = coh.broken & ~m.joint_preset
    ev = m.edge_vertices[m.joint_edge[new]]
    mid = 0.5 * (sim.mesh.points[ev[:, 0]] + sim.mesh.points[ev[:, 1]])
    t = math.radians(angle)
    worst, count = 0.0, 0
    for sgn in (1, -1):
        d = np.array([sgn * math.cos(t), sgn * math.sin(t)])
        tip = np.array([CENTRE, CENTRE]) + (RADIUS + CRACK) * d
        rel = mid - tip
        dist = np.linalg.norm(rel, axis=1)
        ahead = (dist >= 0.005) & (dist <= 0.03) & (rel @ d > 0)
        if ahead.any():
            cosang = np.clip((rel[ahead] @ d) / dist[ahead], -1, 1)
            worst = max(worst, float(np.degrees(np.arccos(cosang)).max()))
            count += int(ahead.sum())
    return worst, count


def run(task):
    import fdem
    rate = task["rate_Pa_per_s"]
    scene = scene_for(task["angle"], task["h"], rate)
    sim = fdem.Simulation(scene)
    per_step = rate * sim.dt
    for bc, _ in sim.effect("fluid_flow").bc:
        bc["rate"] = per_step
    loads = sim.effect("loads")
    loads.face_rate[:] = per_step
    coh = sim.effect("cohesion")
    p_init = p_break = None
    max_steps = int(math.ceil(0.8e6 / per_step))          # give up at 0.8 MPa
    chunk = max(200, int(5e3 / per_step))                   # every 5 kPa
    while sim.step_count < max_steps:
        sim.run(steps=chunk)
        p = per_step * sim.step_count
        if p_init is None and (coh.broken & ~sim.model.joint_preset).any():
            p_init = p
        if p_init is not None and pieces(sim) >= 2:
            p_break = p
            break
    dev, count = path_deviation(sim, task["angle"])
    if count == 0:
        dev = 90.0      # nothing grew ahead of the tips: the path check fails
    rec = fdem_record(sim, {"path_deviation_deg": dev, "not_split": 0.0 if p_break else 1.0},
                      values={"initiation_MPa": p_init / 1e6 if p_init else None,
                              "breakdown_MPa": p_break / 1e6 if p_break else None,
                              "ramp_MPa_per_s": rate / 1e6, "dt": sim.dt, "joints_ahead": count,
                              "fluid_subcycles_max": sim.effect("fluid_flow").subcycles_used})
    rec["broken_midpoints"] = _broken_midpoints(sim)
    return rec


def _broken_midpoints(sim):
    m = sim.model
    b = sim.effect("cohesion").broken
    ev = m.edge_vertices[m.joint_edge[b]]
    mid = 0.5 * (sim.mesh.points[ev[:, 0]] + sim.mesh.points[ev[:, 1]])
    return mid.round(5).tolist()


def figure(runs, path):
    import matplotlib.pyplot as plt
    sel = [r for r in runs if r["target"]]
    if not sel:
        return
    fig, axes = plt.subplots(1, len(sel), figsize=(4.2 * len(sel), 4.2))
    axes = np.atleast_1d(axes)
    for ax, r in zip(axes, sel):
        pts = np.asarray(r["broken_midpoints"])
        ax.add_patch(plt.Rectangle((0, 0), 0.2, 0.2, fill=False))
        ax.add_patch(plt.Circle((CENTRE, CENTRE), RADIUS, fill=False))
        if len(pts):
            ax.plot(pts[:, 0], pts[:, 1], "r.", ms=2)
        v = r.get("values", {})
        ax.set_title(f"{r['method']}: init {v.get('initiation_MPa') or float('nan'):.3f} MPa, "
                     f"split {v.get('breakdown_MPa') or float('nan'):.3f} MPa", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(0, 0.2)
        ax.set_ylim(0, 0.2)
    fig.suptitle("Example 4: broken joints (red) at the end of the run")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
