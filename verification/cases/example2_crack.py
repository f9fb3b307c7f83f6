"""Example 2 (Yan et al. 2016, Sect. 5.2): pressure diffusion along one rigid crack, P0 suddenly at the inlet.

FDEM (explicit cubic-law network, Eqs. 6-10) and continuum_ref (1D lubrication equation, P1 FEM, backward
Euler and Crank-Nicolson) against the Carslaw-Jaeger series (Eq. 13) at T = 0.1, 0.3 and 0.5.
"""
import os

import numpy as np

from . import fdem_record

NAME = "example2_crack"
TITLE = "Example 2: pressure diffusion along a single crack (Carslaw-Jaeger)"
ABOUT = ("A 1 m crack of fixed aperture 3e-5 m, P0 = 9.5 MPa suddenly at the left end, right end sealed "
         "(Kw = 2.2 GPa, mu = 1e-3 Pa s). The error is max |P/P0 - exact| over the crack at T = 0.1, 0.3 and 0.5. "
         "FDEM runs at 0.5 x its stable step; `fdem-paper-dt` uses the paper's dt = 2e-9 s at 20 segments, "
         "so the step counts of the two schemes can be compared. The continuum runs refine h and the time step "
         "together (dT = 1/(10 n) for n cells).")
TOLERANCE = {"max_p_error": 0.01}
REASON = {"max_p_error": "the issue's bound at the paper's 20 segments (and the 0.5% of continuum_ref is inside it)"}
T_VALUES = (0.1, 0.3, 0.5)
L, A, KW, MU, P0 = 1.0, 3e-5, 2.2e9, 1e-3, 9.5e6
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "example2_crack.toml")


def tasks(quick):
    segs = (10, 20, 40) if quick else (10, 20, 40, 80)
    out = [{"method": "fdem", "resolution": f"{n} segments", "h": 1.0 / n, "segments": n, "target": n == 20, "cost": n ** 3 / 8000}
           for n in segs]
    for scheme in ("cn", "be"):
        out += [{"method": f"continuum:{scheme}", "resolution": f"{n} cells", "h": 1.0 / n, "segments": n, "scheme": scheme,
                 "target": n == 20} for n in segs]
    if not quick:
        out.append({"method": "fdem-paper-dt", "resolution": "20 segments, dt = 2e-9 s", "h": None, "segments": 20,
                    "dt": 2e-9, "target": True, "cost": 30.0})
    return out


def run(task):
    n = task["segments"]
    from verification.analytical import carslaw_jaeger, crack_diffusion_time
    if task["method"].startswith("continuum"):
        from continuum_ref.seepage import crack_diffusion
        # h and dT refined together (dT = 1/(10 n)), so that both orders show
        r = crack_diffusion(n=n, T=T_VALUES, scheme=task["scheme"], steps_per_unit_T=10 * n)
        errs = [np.abs(p / P0 - carslaw_jaeger(L - r["x"], T)).max() for T, p in zip(r["T"], r["p"])]
        steps = int(10 * n * max(T_VALUES))
        return {"error": {"max_p_error": float(max(errs))}, "wall_s": r["wall_s"], "steps": steps,
                "elements": n, "ns_per_element_step": r["wall_s"] / steps / n * 1e9,
                "error_by_T": [float(e) for e in errs]}
    import fdem
    from fdem.scene import load_scene
    scene = load_scene(SCENE)
    scene.data["geometry"]["mesh_size"] = L / n
    scene.data["geometry"]["grid"] = [float(n), 2.0]
    if task.get("dt"):
        scene.data["time"]["dt"] = task["dt"]
    sim = fdem.Simulation(scene)
    fl = sim.effect("fluid_flow")
    on = np.abs(sim.mesh.points[fl.vertex, 1] - 0.05) < 1e-9
    x = sim.mesh.points[fl.vertex[on], 0]
    errs, profiles = [], []
    for T in T_VALUES:
        t = crack_diffusion_time(T, L, A, KW, MU)
        sim.run(steps=int(round((t - sim.time) / sim.dt)))
        T_done = KW * A ** 2 / (12 * MU * L ** 2) * sim.time
        errs.append(float(np.abs(fl.p[on] / P0 - carslaw_jaeger(L - x, T_done)).max()))
        profiles.append((fl.p[on] / P0).tolist())
    order = np.argsort(x)
    return fdem_record(sim, {"max_p_error": max(errs)}, error_by_T=errs, dt=sim.dt, dt_stable=sim.dt_stable,
                       x=x[order].tolist(), profiles=[list(np.asarray(p)[order]) for p in profiles],
                       note=None)


def figure(runs, path):
    import matplotlib.pyplot as plt
    from verification.analytical import carslaw_jaeger
    r = next((r for r in runs if r["method"] == "fdem" and r["target"]), None)
    if r is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    xs = np.linspace(0, L, 200)
    for T, prof in zip(T_VALUES, r["profiles"]):
        ax.plot(xs, carslaw_jaeger(L - xs, T), "k-", lw=0.8)
        ax.plot(r["x"], prof, "o", ms=4, label=f"FDEM, T = {T}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("P / P0")
    ax.set_title("Example 2, 20 segments: FDEM (dots) and Carslaw-Jaeger (lines)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
