"""Gravity sign (hydrostatic balance) and independence of the coupled result from the fluid sub-cycle count."""
import numpy as np
import pytest

import fdem
from fdem.scene import parse_scene


def test_vertical_crack_open_at_the_top_settles_to_hydrostatic():
    """p = rho g (H - y) with zero flux, from the explicit scheme (1e-6 of rho g H): checks the sign of Eq. 2's gravity."""
    scene = parse_scene({
        "geometry": {"mesh_size": 0.1, "structured": True,
                     "rectangles": [{"name": "b", "corner": [0.0, 0.0], "size": [1.0, 1.0], "material": "rock"}],
                     "cracks": [{"name": "c", "start": [0.5, 0.0], "end": [0.5, 1.0]}]},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": 1e10, "poisson_ratio": 0.25}},
        "model": {"rigid": True},
        "fluid": {"a0": 1e-4, "ares": 1e-4, "amax": 1e-4, "aperture": "fixed", "gravity": 10.0, "initial_saturation": 1.0},
        "boundaries": [{"name": "mouth", "box": [0.49, 0.99, 0.51, 1.01]}],
        "hydraulic_bc": [{"boundary": "mouth", "type": "pressure", "value": 0.0}],
        "time": {"dt": "auto", "steps": 20000},
    }, "<hydrostatic>")
    sim = fdem.Simulation(scene)
    sim.run()
    fl = sim.effect("fluid_flow")
    on = np.abs(sim.mesh.points[fl.vertex, 0] - 0.5) < 1e-9
    y = fl.y[on]
    rho_g = 1000.0 * 10.0
    assert np.abs(fl.p[on] - rho_g * (1.0 - y)).max() < 1e-6 * rho_g
    assert np.abs(fl.crack_q[fl.crack_in_network]).max() < 1e-9 * (1e-4 ** 3 / 12e-3 * rho_g)
    assert abs(fl.mass_balance()[1]) < 1e-9


def injected_crack(subcycles):
    return parse_scene({
        "geometry": {"mesh_size": 0.05,
                     "rectangles": [{"name": "b", "corner": [0.0, 0.0], "size": [1.0, 1.0], "material": "rock"}],
                     "cracks": [{"name": "c", "start": [0.35, 0.5], "end": [0.65, 0.5], "mesh_size": 0.02}]},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": 1e10, "poisson_ratio": 0.25, "breakable": False,
                               "damping_ratio": 0.3}},
        "model": {"joints": "nowhere"},
        "fluid": {"a0": 1e-4, "ares": 1e-5, "amax": 1e-3, "viscosity": 1e-3, "initial_saturation": 1.0, "subcycles": subcycles},
        "boundaries": [{"name": "well", "box": [0.49, 0.49, 0.51, 0.51]}],
        "hydraulic_bc": [{"boundary": "well", "type": "injection", "rate": 2e-4}],
        "mechanical_bc": [{"boundary": "all", "type": "fixed"}],
        "time": {"dt": "auto", "steps": 600},
    }, "<injection>")


def test_result_does_not_depend_on_the_subcycle_count():
    """Injection into a pre-set crack in an elastic block, fluid sub-cycled n, 2n and 4n times per solid step:
    the well pressure and the stored volume agree within 1% (the fluid is stable at each count; what
    changes is only its time resolution within the solid step)."""
    auto = fdem.Simulation(injected_crack(0))
    auto.run(steps=5)
    n = max(auto.effect("fluid_flow").subcycles_used, 1)
    out = []
    for k in (n, 2 * n, 4 * n):
        sim = fdem.Simulation(injected_crack(k))
        sim.run()
        fl = sim.effect("fluid_flow")
        well = fl.vertex_to_fluid[np.unique(sim.edges_named("well"))]
        out.append((float(fl.p[well].mean()), fl.stored(), fl.mass_balance()[1]))
    p = np.array([o[0] for o in out])
    v = np.array([o[1] for o in out])
    assert p.min() > 0
    assert np.abs(p / p[-1] - 1).max() < 0.01, p
    assert np.abs(v / v[-1] - 1).max() < 0.01, v
    assert max(abs(o[2]) for o in out) < 1e-9
