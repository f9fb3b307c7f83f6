"""Sneddon's pressurised line crack: FDEM (face pressure, and fluid pressure through the coupling path),
continuum_ref (P2 elements, K_I by the J-integral) and the closed form w(x) = 4 p (1 - nu^2)/E sqrt(c^2 - x^2).
"""
import math

import numpy as np

from . import fdem_record

NAME = "sneddon"
TITLE = "Sneddon's pressurised crack: opening and K_I"
ABOUT = ("A crack of half-length c = 0.1 m, uniform p = 1 MPa on its faces, plane strain, E = 10 GPa, nu = 0.25. "
         "FDEM: a 20c x 20c plate, unbreakable joints of pf = 1000 E on every internal edge, solved to "
         "equilibrium by adaptive dynamic relaxation; `fdem` loads the faces directly, `fdem-fluid` holds the fluid in "
         "the crack at p and lets the coupling (Eq. 11) load the faces. continuum_ref: quarter model of a 40c plate, P2, "
         "K_I from the domain J-integral. Errors are relative: the opening at the centre (`w_centre`), the crack volume "
         "(`volume`, FDEM from the joint openings) and K_I (continuum).")
TOLERANCE = {"w_centre": 0.05, "K_I": 0.01}
REASON = {"w_centre": "the issues' 5% at h = c/20 for FDEM (CST under-estimates a singular field; it converges at about "
                      "O(h^0.8)); the continuum target is inside it",
          "K_I": "continuum_ref issue: 1% of p sqrt(pi c) by the J-integral"}
E, NU, P, C = 10e9, 0.25, 1e6, 0.1


def tasks(quick):
    fr = (10, 20) if quick else (10, 20, 40, 80)
    # the rounding floor of the relative residual rises with refinement (about 1e-4 at c/80, where the centre
    # opening has settled to 1e-5 by 120k steps): the finest mesh stops at 2e-4
    out = [{"method": "fdem", "resolution": f"h = c/{n}", "h": C / n, "n": n, "target": n == 20, "cost": (n / 20) ** 3,
            "equilibrium_tol": 2e-4 if n >= 80 else 3e-5} for n in fr]
    out.append({"method": "fdem-fluid", "resolution": "h = c/20", "h": C / 20, "n": 20, "target": True, "cost": 1.2})
    out += [{"method": "continuum", "resolution": f"h = c/{n}", "h": C / n, "n": n, "target": n == 40}
            for n in ((10, 20, 40) if quick else (10, 20, 40, 80))]
    return out


def sneddon_scene(h, fluid, equilibrium_tol=3e-5):
    from fdem.scene import parse_scene
    W = 20 * C
    d = {"geometry": {"mesh_size": W / 20, "grading": 0.25,
                      "rectangles": [{"name": "plate", "corner": [-W / 2, -W / 2], "size": [W, W], "material": "rock"}],
                      "cracks": [{"name": "crack", "start": [-C, 0.0], "end": [C, 0.0], "mesh_size": h}]},
         "materials": {"rock": {"density": 2500.0, "youngs_modulus": E, "poisson_ratio": NU, "pf": 1000 * E, "breakable": False}},
         "model": {"joints": "nowhere"},
         "effects": ["elasticity", "cohesion", "loads"] + (["fluid_flow", "coupling"] if fluid else []),
         "mechanical_bc": [{"boundary": "bottom", "type": "fixed", "components": ["y"]},
                           {"boundary": "left", "type": "fixed", "components": ["x"]}],
         "time": {"mode": "quasi_static", "steps": 400000, "equilibrium_tol": equilibrium_tol},   # ~ the rounding floor
         "output": {"interval": 200}}
    if fluid:
        # the whole crack is held at p: uniform fluid pressure, no flow resistance
        d["fluid"] = {"a0": 1e-5, "ares": 1e-6, "amax": 1e-2}
        d["hydraulic_bc"] = [{"boundary": "crack", "type": "pressure", "value": P}]
    else:
        d["mechanical_bc"].append({"boundary": "crack", "type": "pressure", "value": [P]})
    return parse_scene(d, "<sneddon>")


def crack_openings(sim):
    """(x of each pre-set joint's midpoint, its mean normal opening, its length), sorted by x."""
    from fdem.kernels.joints import joint_openings
    m = sim.model
    un, _ = joint_openings(sim.node_x, m.joint_nodes)
    pre = np.flatnonzero(m.joint_preset)
    ev = m.edge_vertices[m.joint_edge[pre]]
    pa, pb = sim.mesh.points[ev[:, 0]], sim.mesh.points[ev[:, 1]]
    xm = 0.5 * (pa[:, 0] + pb[:, 0])
    order = np.argsort(xm)
    return xm[order], un[pre][order], np.linalg.norm(pb - pa, axis=1)[order]


def run(task):
    from verification.analytical import sneddon_opening
    V_exact = 2 * math.pi * C * C * P * (1 - NU ** 2) / E
    if task["method"] == "continuum":
        from continuum_ref.elasticity import sneddon
        r = sneddon(c=C, pressure=P, E=E, nu=NU, h_tip=task["h"])
        w0 = float(sneddon_opening(0.0, C, P, E, NU))
        return {"error": {"w_centre": r["w_centre"] / w0 - 1, "K_I": r["K_I"] / (P * math.sqrt(math.pi * C)) - 1,
                          "volume": r["volume"] / V_exact - 1},
                "wall_s": r["wall_s"], "steps": 1, "elements": r["dofs"], "x": r["x"].tolist(), "w": r["w"].tolist()}
    import fdem
    sim = fdem.Simulation(sneddon_scene(task["h"], task["method"] == "fdem-fluid", task.get("equilibrium_tol", 3e-5)))
    sim.run()
    if not sim.stop_reason.startswith("equilibrium"):
        raise RuntimeError(f"no equilibrium within {sim.step_count} steps ({sim.stop_reason})")
    x, un, L = crack_openings(sim)
    w = sneddon_opening(x, C, P, E, NU)
    i = int(np.argmin(np.abs(x)))
    return fdem_record(sim, {"w_centre": un[i] / w[i] - 1.0, "volume": float((un * L).sum()) / V_exact - 1.0},
                       x=x.tolist(), w=un.tolist(), stop_reason=sim.stop_reason)


def figure(runs, path):
    import matplotlib.pyplot as plt
    from verification.analytical import sneddon_opening
    fig, ax = plt.subplots(figsize=(6, 4))
    xs = np.linspace(-C, C, 400)
    ax.plot(xs * 1e3, sneddon_opening(xs, C, P, E, NU) * 1e6, "k-", label="Sneddon")
    for r in runs:
        if r["target"] or (r["method"] == "fdem" and r["n"] == 10 if "n" in r else False):
            ax.plot(np.asarray(r["x"]) * 1e3, np.asarray(r["w"]) * 1e6, "o" if r["method"] != "continuum" else "--", ms=3,
                    label=f"{r['method']} ({r['resolution']})")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("opening w (um)")
    ax.set_title("Sneddon crack: opening profile")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
