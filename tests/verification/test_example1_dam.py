"""Example 1: steady seepage through the jointed dam against the exact Dupuit-Charny discharge."""
import math

import numpy as np
import pytest

import fdem
from fdem.scene import load_scene
from verification.analytical import (conductivity_crisscross_network, conductivity_equilateral_network,
                                     dupuit_charny_discharge, dupuit_height)


def steady(path, h=None):
    scene = load_scene(path)
    if h:
        scene.data["geometry"]["mesh_size"] = h
    sim = fdem.Simulation(scene)
    sim.run()
    return sim


def test_structured_dam_discharge_is_dupuit_charny_within_2_percent(examples_dir):
    """Structured criss-cross network, h = 0.04 m: K is exact for this lattice (docs/examples.md), so the
    2% bound (the issue's) measures the free-surface discretisation; it is about 1% here and falls as O(h)."""
    sim = steady(f"{examples_dir}/example1_dam_structured.toml", 0.04)
    r = sim.steady_result
    assert r["balance_error"] < 0.005
    K = conductivity_crisscross_network(1e-4, 0.04, 1e-3, 1000 * 10)
    q = dupuit_charny_discharge(K, 4.0, 1.0, 8.0)
    assert r["inflow"] == pytest.approx(q, rel=0.02)


def test_paper_mesh_dam_discharge_within_5_percent_and_free_surface_above_dupuit(examples_dir):
    """The paper's unstructured mesh (mean edge 0.16 m) with K of the equilateral network of that edge:
    within 5% (the issue's bound; the mesh is only nearly equilateral). The wet region reaches above
    Dupuit's parabola near the outflow, leaving a seepage face above h2."""
    sim = steady(f"{examples_dir}/example1_dam.toml")
    r = sim.steady_result
    assert r["balance_error"] < 0.005      # outflow = inflow within 0.5%
    fl = sim.effect("fluid_flow")
    pts = sim.mesh.points[fl.vertex]
    # mean edge of the mesh, for K
    e = sim.model.edge_vertices
    L = float(np.linalg.norm(sim.mesh.points[e[:, 1]] - sim.mesh.points[e[:, 0]], axis=1).mean())
    K = conductivity_equilateral_network(1e-4, L, 1e-3, 1000 * 10)
    assert r["inflow"] == pytest.approx(dupuit_charny_discharge(K, 4.0, 1.0, 8.0), rel=0.05)
    wet = fl.s > 0.5
    right = pts[:, 0] > 8.0 - 1e-9
    exit_height = pts[right & wet, 1].max()
    assert exit_height > 1.0 + 0.1          # a seepage face above h2
    near = (pts[:, 0] > 6.5) & (pts[:, 0] < 7.5)
    top_wet = pts[near & wet, 1].max()
    assert top_wet > dupuit_height(7.0, 4.0, 1.0, 8.0)
