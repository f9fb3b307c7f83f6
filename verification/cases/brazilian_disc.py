"""The Brazilian disc: indirect tensile strength 2P/(pi D t) from the peak load against the joints' ft.

A disc of diameter D = 0.1 m (a polygon of sides about the mesh size, a vertex at the top and the bottom), loaded slowly between two rough platens: the nodes of a 10 deg
arc at the top move down at a constant speed and those of the bottom arc are held. The load P is the
reaction of the top arc (per unit thickness, t = 1 m); the split runs through the centre.
"""
import math

import numpy as np

from . import fdem_record

NAME = "brazilian_disc"
TITLE = "Brazilian disc: indirect tensile strength against ft"
ABOUT = ("D = 0.1 m, E = 30 GPa, nu = 0.25, ft = 5 MPa, c = 20 MPa, GI = 10 J/m^2, GII = 50 J/m^2, pf = pn = 10 E; "
         "the top 10 deg arc moves down at 0.02 m/s, which takes some 200 P-wave transits of the disc to reach the peak "
         "(slow loading). The rim is a polygon of sides about the mesh size with a vertex under each platen, so it "
         "refines with the mesh (the 10 deg arc holds 1, 3, 3 and 7 vertices at 5, 3.5, 2.5 and 1.3 mm), and the rim "
         "matters (a 72-gon with three vertices in the arc gave a strength 70% higher). `sigma_t` is "
         "2 P_max / (pi D) over ft minus one.")
TOLERANCE = {"sigma_t": 0.15}
REASON = {"sigma_t": "the issue's 15% with at least 20 elements across the radius (the target has 39; at 20 it is "
                     "+23%): the 2P/(pi D t) formula assumes a "
                     "point load on an elastic disc, and the arc load and the cohesive zone (l_cz ~ 5 mm) shift it"}
D, E, NU, FT = 0.1, 30e9, 0.25, 5e6
SPEED = 0.02      # m/s: the platen moves some 1.5e-4 m to the peak, about 200 P-wave transits of the disc


QUICK = False     # some 10 minutes at 20 elements across the radius: full report only


def tasks(quick):
    # the rim is a polygon of sides at most h, so the rim refines with the mesh (a fixed 120-gon, 2.6 mm sides,
    # used to set the mesh for any mesh_size above 2.6 mm, and its sides were split in two at 2.5 mm: 7, 5 and
    # 3.5 mm gave one mesh, "2.5 mm" was 1.3 mm at the rim); the target, 1.3 mm, has about 38 elements across the
    # radius; finer ones cost 15+ minutes here (docs/verification.md)
    return [{"method": "fdem", "resolution": f"mesh_size = {h * 1e3:g} mm", "h": h, "target": h == 0.0013,
             "cost": 400.0 * (0.0013 / h) ** 3} for h in (0.005, 0.0035, 0.0025, 0.0013)]


def rim_sides(h):
    """Sides of the rim polygon for mesh size h: the even number whose sides are just below h (gmsh would split
    a longer side, so the rim, not h, would set the mesh), so that a vertex sits under each platen."""
    return max(2 * int(math.ceil(math.pi * D / h / 2.0)), 24)


def elements_across_radius(sim):
    """R over the mean edge length of the mesh."""
    e = sim.model.edge_vertices
    p = sim.mesh.points
    return float(D / 2 / np.linalg.norm(p[e[:, 1]] - p[e[:, 0]], axis=1).mean())


def disc_scene(h, speed):
    from fdem.scene import parse_scene
    R = D / 2
    n = rim_sides(h)
    rim = [[R * math.cos(math.pi / 2 + 2 * math.pi * i / n), R * math.sin(math.pi / 2 + 2 * math.pi * i / n)]
           for i in range(n)]
    a = R * math.sin(math.radians(5.0)) + 1e-9
    return parse_scene({
        "geometry": {"mesh_size": h, "polygons": [{"name": "disc", "points": rim, "material": "rock"}]},
        "materials": {"rock": {"density": 2700.0, "youngs_modulus": E, "poisson_ratio": NU, "damping_ratio": 0.3,
                               "tensile_strength": FT, "cohesion": 20e6, "friction_angle": 30.0, "GI": 10.0, "GII": 50.0,
                               "pf": 10 * E, "pn": 10 * E, "pt": E}},
        "boundaries": [{"name": "top_arc", "box": [-a, R * 0.99, a, R * 1.01]},
                       {"name": "bottom_arc", "box": [-a, -R * 1.01, a, -R * 0.99]}],
        "mechanical_bc": [{"boundary": "top_arc", "type": "velocity", "value": [0.0, -speed]},
                          {"boundary": "bottom_arc", "type": "fixed"}],
        "time": {"dt": "auto", "safety": 0.5, "steps": 1},
        "output": {"pictures": False}}, "<brazilian disc>")


def run(task):
    import fdem
    from verification.analytical import p_wave_speed
    c = p_wave_speed(E, NU, 2700.0)
    speed = SPEED
    sim = fdem.Simulation(disc_scene(task["h"], speed))
    top = np.flatnonzero(sim.node_fixed[:, 1] & (sim.model.node_x0[:, 1] > 0))
    settle = int(5 * D / c / sim.dt)              # the start-up transient of the platen: 5 transits
    limit = int(5e-4 / speed / sim.dt)             # the platen moves at most 0.5 mm
    coh = sim.effect("cohesion")
    peak = 0.0
    while sim.step_count < limit:
        sim.run(steps=100)
        load = float(sim.node_f[top, 1].sum())      # the disc pushes the platen up: the reaction is -node_f
        if sim.step_count > settle:
            peak = max(peak, load)
            if coh.broken.any() and load < 0.5 * peak:
                break       # split: the load has dropped after joints broke
    else:
        raise RuntimeError(f"the disc did not split before the platen moved 0.5 mm ({sim.step_count} steps)")
    sigma_t = 2 * peak / (math.pi * D)
    return fdem_record(sim, {"sigma_t": sigma_t / FT - 1.0},
                       values={"P_max_N_per_m": peak, "sigma_t_MPa": sigma_t / 1e6, "speed_m_per_s": speed,
                               "elements_across_radius": elements_across_radius(sim),
                               "broken_joints": int(sim.monitors().get("broken_joints", 0))})
