"""Sneddon's pressurised line crack, by the solid alone (face pressure) and through the fluid coupling path.

A crack of half-length c = 0.1 m in a 20c x 20c plate, uniform p = 1 MPa on its faces, plane strain,
h = c/20 along the crack, pf = 1000 E (so the joints' artificial compliance, about E/pf, is 0.1%),
solved to equilibrium by dynamic relaxation (time.mode = "quasi_static").
Sneddon: w(x) = 4 p (1 - nu^2) / E sqrt(c^2 - x^2). Tolerance 5% at the centre (the issues' bound);
measured -3.2% at c/20 (-5.6% at c/10, -2.1% at c/40: docs/solid-verification.md), the CST
under-estimate of a singular field converging at about O(h^0.8).
"""
import numpy as np
import pytest

import fdem
from fdem.kernels.joints import joint_openings
from fdem.scene import parse_scene
from verification.analytical import sneddon_opening

E, NU, P, C = 10e9, 0.25, 1e6, 0.1


def sneddon_scene(h, fluid):
    W = 20 * C
    d = {"geometry": {"mesh_size": W / 20, "grading": 0.25,
                      "rectangles": [{"name": "plate", "corner": [-W / 2, -W / 2], "size": [W, W], "material": "rock"}],
                      "cracks": [{"name": "crack", "start": [-C, 0.0], "end": [C, 0.0], "mesh_size": h}]},
         "materials": {"rock": {"density": 2500.0, "youngs_modulus": E, "poisson_ratio": NU, "pf": 1000 * E, "breakable": False}},
         "model": {"joints": "nowhere"},
         "effects": ["elasticity", "cohesion", "loads"] + (["fluid_flow", "coupling"] if fluid else []),
         "mechanical_bc": [{"boundary": "bottom", "type": "fixed", "components": ["y"]},
                           {"boundary": "left", "type": "fixed", "components": ["x"]}],
         "time": {"mode": "quasi_static", "steps": 200000, "equilibrium_tol": 3e-5},   # ~ the rounding floor
         "output": {"interval": 200}}
    if fluid:
        # the whole crack is held at p: uniform fluid pressure, no flow resistance
        d["fluid"] = {"a0": 1e-5, "ares": 1e-6, "amax": 1e-2}
        d["hydraulic_bc"] = [{"boundary": "crack", "type": "pressure", "value": P}]
    else:
        d["mechanical_bc"].append({"boundary": "crack", "type": "pressure", "value": [P]})
    return parse_scene(d, "<sneddon>")


def centre_opening_error(sim):
    m = sim.model
    un, _ = joint_openings(sim.node_x, m.joint_nodes)
    pre = m.joint_preset
    ev = m.edge_vertices[m.joint_edge[pre]]
    xm = 0.5 * (sim.mesh.points[ev[:, 0], 0] + sim.mesh.points[ev[:, 1], 0])
    w = sneddon_opening(xm, C, P, E, NU)
    i = np.argmin(np.abs(xm))
    return un[pre][i] / w[i] - 1.0, un[pre], w


@pytest.mark.parametrize("fluid", [False, True], ids=["face-pressure", "fluid-coupling"])
def test_sneddon_opening_at_h_c_over_20(fluid):
    sim = fdem.Simulation(sneddon_scene(C / 20, fluid))
    sim.run()
    assert sim.stop_reason.startswith("equilibrium")
    err, un, w = centre_opening_error(sim)
    assert abs(err) < 0.05, err
    # the whole profile follows the ellipse (looser near the tips, where the field is singular)
    inner = w > 0.5 * w.max()
    assert np.abs(un[inner] / w[inner] - 1).max() < 0.10   # measured 8.4% where w = w_max / 2
