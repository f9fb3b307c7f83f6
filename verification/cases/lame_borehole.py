"""A pressurised borehole (Lame): FDEM, continuum_ref (P2, Kirsch solver with no far field) and the closed form.

FDEM solves the thick-walled cylinder: a disc of radius b = 10 a (a 96-gon) with a borehole of radius a = 0.1 m,
p = 1 MPa on the wall, outer edge free. Rigid motions are held by three rollers on the outer rim, whose
reactions vanish by symmetry. Exact (plane strain): sigma_tt(r) = p a^2/(b^2 - a^2) (1 + b^2/r^2),
u_r(a) = p a^2 (1 + nu)/(E (b^2 - a^2)) ((1 - 2 nu) a + b^2/a).
"""
import math

import numpy as np

from . import fdem_record

NAME = "lame_borehole"
TITLE = "Pressurised borehole (Lame): wall displacement and hoop stress"
ABOUT = ("Borehole a = 0.1 m, p = 1 MPa, E = 10 GPa, nu = 0.25, plane strain. FDEM: a disc of radius 10a with the "
         "outer rim free (the thick-cylinder solution is exact for it), solved by dynamic relaxation; `fdem` has "
         "unbreakable joints of pf = 1000 E on every internal edge, `fdem pf/E = 10` shows the joints' artificial "
         "compliance at the target mesh. Quantities: the mean radial "
         "displacement of the wall `u_wall` and the mean hoop stress of the triangles whose centroids lie in "
         "1.8a < r < 2.2a, `s_tt_2a` (against the mean of the exact field over the same centroids). continuum_ref: "
         "the quarter plate of 20a with traction-free far edges (Kirsch solver at zero far field); its `s_tt_wall` is "
         "against the infinite-plate value p, which the 20a plate matches to (a/10a)^2 = 1%.")
TOLERANCE = {"u_wall": 0.03, "s_tt_2a": 0.05, "s_tt_wall": 0.02}
REASON = {"u_wall": "CST with the wall polygonised at h: O(h) in the wall geometry; 3% at h = a/8",
          "s_tt_2a": "constant-stress triangles sampled at centroids over a ring of width 0.4a: 5% at h = a/8",
          "s_tt_wall": "continuum_ref issue: hoop stress at the wall within 2%"}
A, P, E, NU, B_OVER_A = 0.1, 1e6, 10e9, 0.25, 10.0


def tasks(quick):
    ns = (4, 8) if quick else (4, 8, 16, 32)
    out = [{"method": "fdem", "resolution": f"h = a/{n}", "h": A / n, "n": n, "pf_over_E": 1000.0, "target": n == 8,
            "cost": (n / 8) ** 3} for n in ns]
    out.append({"method": "fdem pf/E = 10", "resolution": "h = a/8", "h": A / 8, "n": 8, "pf_over_E": 10.0, "target": False})
    out += [{"method": "continuum", "resolution": f"h = a/{n}", "h": A / n, "n": n, "target": n == 16}
            for n in ((4, 8, 16) if quick else (4, 8, 16, 32))]
    return out


def exact_hoop(r):
    b = B_OVER_A * A
    return P * A * A / (b * b - A * A) * (1 + b * b / r ** 2)


def exact_wall_displacement():
    b = B_OVER_A * A
    return P * A * A * (1 + NU) / (E * (b * b - A * A)) * ((1 - 2 * NU) * A + b * b / A)


def borehole_scene(h, pf_over_E=1000.0):
    from fdem.scene import parse_scene
    b = B_OVER_A * A
    k = np.arange(96)
    rim = [[float(b * math.cos(2 * math.pi * i / 96)), float(b * math.sin(2 * math.pi * i / 96))] for i in k]
    eps = 1e-6
    return parse_scene({
        "geometry": {"mesh_size": b / 6, "grading": 0.3,
                     "polygons": [{"name": "disc", "points": rim, "material": "rock"}],
                     "holes": [{"name": "bore", "center": [0.0, 0.0], "radius": A, "mesh_size": h}]},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": E, "poisson_ratio": NU, "pf": pf_over_E * E, "breakable": False}},
        "model": {"joints": "nowhere"},
        "boundaries": [{"name": "east", "box": [b - eps, -eps, b + eps, eps]},
                       {"name": "west", "box": [-b - eps, -eps, -b + eps, eps]},
                       {"name": "north", "box": [-eps, b - eps, eps, b + eps]}],
        "mechanical_bc": [{"boundary": "east", "type": "fixed", "components": ["y"]},
                          {"boundary": "west", "type": "fixed", "components": ["y"]},
                          {"boundary": "north", "type": "fixed", "components": ["x"]},
                          {"boundary": "bore", "type": "pressure", "value": [P]}],
        "time": {"mode": "quasi_static", "steps": 400000, "equilibrium_tol": 3e-5},
        "output": {"interval": 200}}, "<lame borehole>")


def run(task):
    if task["method"] == "continuum":
        from continuum_ref.elasticity import kirsch
        r = kirsch(radius=A, pressure=P, E=E, nu=NU, h_wall=task["h"])
        # against the infinite plate (stt = p at the wall); the ring value is not compared: the square 20a plate
        # differs from both the infinite plate and the 10a disc there by a few percent
        return {"error": {"s_tt_wall": 0.5 * (r["hoop_at_wall"]["x_axis"] + r["hoop_at_wall"]["y_axis"]) / P - 1},
                "wall_s": r["wall_s"], "steps": 1, "elements": r["dofs"]}
    import fdem
    sim = fdem.Simulation(borehole_scene(task["h"], task["pf_over_E"]))
    sim.run()
    if not sim.stop_reason.startswith("equilibrium"):
        raise RuntimeError(f"no equilibrium within {sim.step_count} steps ({sim.stop_reason})")
    m = sim.model
    r0 = np.linalg.norm(m.node_x0, axis=1)
    wall = np.abs(r0 - A) < 1e-6 * A
    d = sim.node_x - m.node_x0
    ur = (d[wall] * m.node_x0[wall]).sum(axis=1) / r0[wall]
    cen = m.node_x0[m.tri_nodes].mean(axis=1)
    rc = np.linalg.norm(cen, axis=1)
    ring = (rc > 1.8 * A) & (rc < 2.2 * A)
    s = sim.effect("elasticity").stress[ring]
    c, sn = cen[ring, 0] / rc[ring], cen[ring, 1] / rc[ring]
    stt = s[:, 0] * sn * sn + s[:, 1] * c * c - 2 * s[:, 2] * c * sn
    return fdem_record(sim, {"u_wall": float(ur.mean()) / exact_wall_displacement() - 1,
                             "s_tt_2a": float(stt.mean()) / float(exact_hoop(rc[ring]).mean()) - 1},
                       wall_nodes=int(wall.sum()), ring_triangles=int(ring.sum()))
