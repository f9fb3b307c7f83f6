"""The fracture network's exchange with a permeable matrix (fdem/matrix_flow.py, docs/physics.md "Permeable matrix"):
a crack held at p_w from its mouth on an impermeable symmetry edge loses fluid into a matrix at p = 0 as Carter's
leak-off of 1D diffusion does, V(t) = 2 faces x L x 2 kappa p_w sqrt(t / (pi c)), c = kappa M (alpha = 0: the
pressure diffuses alone, so the reference is exact for a long crack). Tolerance 5% while sqrt(c t) is 3-6 cells: the
exchange skin (a tenth of the face's triangle) lowers the flux by about l / sqrt(pi c t) = 1-2%, the crack's tip adds
its 2D spreading, about sqrt(c t) / L = 2-4% at 6 cells, and the crack's own pressure drop from its mouth is about 1%.
The mass balances hold on both sides, and what the network lost plus what it still owes is what the matrix took."""
import math

import numpy as np
import pytest

import fdem

H = 0.02          # mesh size along the crack, m
KAPPA, M, P_W, L = 4e-10, 5e9, 1e6, 0.6


def scene():
    return {
        "geometry": {"mesh_size": 2 * H, "rectangles": [{"name": "rock", "corner": [0.0, -0.5], "size": [1.0, 1.0],
                                                         "material": "rock"}],
                     "cracks": [{"name": "crack", "start": [0.0, 0.0], "end": [L, 0.0], "mesh_size": H}]},
        "boundaries": [{"name": "mouth", "box": [-0.001, -0.001, 0.001, 0.001]}],
        "model": {"joints": "nowhere", "global_damping": 1000.0},
        "materials": {"rock": {"density": 2000.0, "youngs_modulus": 1e9, "poisson_ratio": 0.3, "breakable": False,
                               "permeability": KAPPA * 1e-3, "biot_coefficient": 0.0, "biot_modulus": M}},
        "fluid": {"viscosity": 1e-3, "aperture": "fixed", "a0": 2e-3, "initial_saturation": 1.0, "scheme": "implicit"},
        "effects": ["elasticity", "cohesion", "damping", "loads", "fluid_flow", "coupling", "matrix_flow"],
        "mechanical_bc": [{"boundary": "right", "type": "fixed"}],
        "hydraulic_bc": [{"boundary": "mouth", "type": "pressure", "value": P_W}],
        "time": {"end_time": (6 * H) ** 2 / (KAPPA * M)}, "output": {"interval": 100000}}


def test_a_held_crack_leaks_into_the_matrix_as_1d_diffusion():
    sim = fdem.Simulation(scene())
    c = KAPPA * M
    checked = 0
    for cells in (3, 4, 5, 6):
        t = (cells * H) ** 2 / c
        sim.run(steps=max(int(math.ceil((t - sim.time) / sim.dt)), 0))
        row = sim.monitors()
        V_1d = 2 * L * 2 * KAPPA * P_W * math.sqrt(sim.time / (math.pi * c))
        assert row["matrix_from_network"] / V_1d == pytest.approx(1.0, abs=0.05), (cells, row["matrix_from_network"] / V_1d)
        assert abs(row["matrix_mass_error"]) < 1e-9 and abs(row["fluid_mass_error"]) < 1e-9
        fl, mf = sim.effect("fluid_flow"), sim.effect("matrix_flow")
        assert fl.lost + mf.exchange_due.sum() == pytest.approx(mf.exchange_in, rel=1e-9)
        assert abs(mf.exchange_due.sum()) < 0.01 * mf.exchange_in       # only the last step's volume is in flight
        print(cells, row["matrix_from_network"] / V_1d)
        checked += 1
    assert checked == 4


def test_a_permeable_jointed_scene_gets_the_network_and_the_matrix():
    s = scene()
    del s["effects"]
    sc = fdem.Simulation(s).scene
    assert {"fluid_flow", "coupling", "matrix_flow"} <= set(sc.effects) and "leak_off" not in sc.effects
