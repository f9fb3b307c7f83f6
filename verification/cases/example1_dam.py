"""Example 1 (Yan et al. 2016, Sect. 5.1): steady seepage with a free surface through a jointed dam.

FDEM: the rigid crack network of every internal edge, solved to steady state directly (fluid.scheme =
"steady", the wet/dry Kirchhoff iteration of fdem.steady) and, for the cost comparison, by the paper's
explicit scheme. continuum_ref: the Baiocchi variational inequality on P1 elements (PETSc SNES VI).
Reference: the Dupuit-Charny discharge q = K (h1^2 - h2^2) / (2B), exact for the rectangular dam.
"""
import os

import numpy as np

from . import fdem_record

NAME = "example1_dam"
TITLE = "Example 1: free surface through a dam (Dupuit-Charny discharge)"
ABOUT = ("B = 8 m, H = 4 m, h1 = 4 m, h2 = 1 m, impermeable base; crack aperture 1e-4 m on every internal edge. "
         "The error is the relative discharge error against q = K (h1^2 - h2^2)/(2B), with K the equivalent "
         "conductivity of the network (criss-cross lattice on the structured mesh, equilateral network of the mean "
         "edge on the paper's unstructured one; docs/examples.md derives both). `fdem` = structured mesh with the "
         "steady solve, `fdem-paper-mesh` = the paper's unstructured mesh (mean edge 0.16 m), `fdem-explicit` = the "
         "paper's explicit scheme on the coarsest mesh for a fixed number of steps, to show what it costs, and "
         "`continuum` = Baiocchi VI (conductivity 1, compared with its own exact discharge).")
TOLERANCE = {"discharge": 0.02, "discharge_paper_mesh": 0.05, "discharge_continuum": 1e-3}
REASON = {"discharge": "the issue's 2% on a structured mesh (K is exact for the lattice; what is left is the free-surface "
                       "discretisation, O(h))",
          "discharge_paper_mesh": "the issue's 5% on the paper's mesh, which is only nearly equilateral, so K is approximate",
          "discharge_continuum": "continuum_ref issue: 0.1%, the Baiocchi discharge is exact up to quadrature of the P1 gradient"}
H1, H2, B = 4.0, 1.0, 8.0
HERE = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def tasks(quick):
    out = [{"method": "fdem", "resolution": f"h = {h} m", "h": h, "target": h == 0.04, "cost": (0.16 / h) ** 2}
           for h in (0.32, 0.16, 0.08, 0.04)]
    out.append({"method": "fdem-paper-mesh", "resolution": "paper mesh, h = 0.16 m", "h": 0.16, "target": True})
    ns = (16, 32, 64) if quick else (16, 32, 64, 128)
    out += [{"method": "continuum", "resolution": f"{n} cells over H", "h": 4.0 / n, "n": n, "target": n == 64,
             "cost": n / 32} for n in ns]
    if not quick:
        out.append({"method": "fdem-explicit", "resolution": "h = 0.32 m, 2e5 explicit steps", "h": None, "steps": 200000,
                    "target": False, "cost": 20.0})
    return out


def run(task):
    import fdem
    from fdem.scene import load_scene
    from verification.analytical import (conductivity_crisscross_network, conductivity_equilateral_network,
                                         dupuit_charny_discharge, dupuit_height)
    m = task["method"]
    if m == "continuum":
        from continuum_ref.seepage import dam
        r = dam(B=B, H=4.0, h1=H1, h2=H2, conductivity=1.0, n=task["n"])
        nx, ny = r["cells"]
        return {"error": {"discharge_continuum": r["discharge"] / r["discharge_exact"] - 1.0}, "wall_s": r["wall_s"],
                "steps": r["snes_iterations"], "elements": 2 * nx * ny, "exit_height": r["exit_height"],
                "free_surface": r["free_surface"]}
    if m == "fdem-paper-mesh":
        scene = load_scene(os.path.join(HERE, "example1_dam.toml"))
    else:
        scene = load_scene(os.path.join(HERE, "example1_dam_structured.toml"))
        scene.data["geometry"]["mesh_size"] = task["h"] or 0.32
    if m == "fdem-explicit":
        scene.data["fluid"]["scheme"] = "explicit"
    sim = fdem.Simulation(scene)
    if m == "fdem-explicit":
        sim.run(steps=task["steps"])
        q_in, q_out = sim.flux_rates()
    else:
        sim.run()
        q_in = q_out = sim.steady_result["inflow"]
    if m == "fdem-paper-mesh":
        e = sim.model.edge_vertices
        Lm = float(np.linalg.norm(sim.mesh.points[e[:, 1]] - sim.mesh.points[e[:, 0]], axis=1).mean())
        K = conductivity_equilateral_network(1e-4, Lm, 1e-3, 1000 * 10)
    else:
        K = conductivity_crisscross_network(1e-4, task["h"] or 0.32, 1e-3, 1000 * 10)
    q = dupuit_charny_discharge(K, H1, H2, B)
    fl = sim.effect("fluid_flow")
    pts = sim.mesh.points[fl.vertex]
    wet = fl.s > 0.5
    cols = np.unique(np.round(pts[:, 0], 9))
    surface = {"x": cols.tolist(), "h": [float(pts[(np.abs(pts[:, 0] - c) < 1e-9) & wet, 1].max(initial=0.0)) for c in cols]}
    key = "discharge_paper_mesh" if m == "fdem-paper-mesh" else "discharge"
    rec = fdem_record(sim, {key: q_out / q - 1.0}, free_surface=surface, inflow=q_in, outflow=q_out, exact=q)
    if m != "fdem-explicit":
        rec["steps"] = sim.steady_result["iterations"]   # wet/dry sweeps of the steady solve, each one sparse solve
    if m == "fdem-explicit":
        rec["note"] = (f"The paper's explicit scheme (dt = {sim.dt:.3g} s) after {sim.step_count} steps "
                       f"({sim.time:.3g} s simulated, {sim.stepping_s:.1f} s of wall time) discharges {q_out / q:.1%} of the "
                       f"steady discharge; the steady solve gets there in about 0.01-4 s at every resolution above.")
    return rec


def figure(runs, path):
    import matplotlib.pyplot as plt
    from verification.analytical import dupuit_height
    fig, ax = plt.subplots(figsize=(7, 3.8))
    x = np.linspace(0, B, 200)
    ax.plot(x, dupuit_height(x, H1, H2, B), "k-", label="Dupuit parabola")
    for r in runs:
        if r["method"] == "fdem" and r["h"] == 0.04 or r["method"] == "fdem-paper-mesh" or (r["method"] == "continuum" and r["target"]):
            fs = r["free_surface"]
            ax.plot(fs["x"], fs["h"], ".-" if r["method"] != "continuum" else "--", ms=3, label=f"{r['method']} ({r['resolution']})")
    ax.axhline(H2, color="grey", lw=0.5)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("free surface (m)")
    ax.set_title("Example 1: top of the wet region")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
