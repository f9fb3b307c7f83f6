"""The coupled family of `fdem bench`: scenes with fluid, each beside its dry twin (the same mesh and the same broken
joints without the fluid), so that the fluid's share of the step is the difference of two timings in one run.

- `network_*`: the bench block (1.0 m x 0.5 m, joints on every internal edge) confined on all four sides, with a
  fracture network of broken joints along three horizontal and seven vertical lines (each the shortest chain of mesh
  edges between its ends, so the lines meet at shared vertices and the network is connected), filled with water at
  1 MPa and fed at 2 MPa through the left edge; the fluid explicit (sub-cycled, Eq. 10) or implicit (backward Euler).
- `example3_*`: Example 3's scene (docs/examples.md) with every mesh size scaled, timed from its start: the borehole
  at 3.5 MPa and its six pre-set cracks filling, the rock about to fracture.
"""
from __future__ import annotations

import tomllib

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from ..examples import examples_source
from ..scene import parse_scene

NETWORK_P0 = 1e6     # Pa, the network's initial pressure
NETWORK_P_IN = 2e6   # Pa, the left edge's
# (name, mesh size m) of the network block and (name, factor on every mesh size) of Example 3, about 3k, 12k and 50k
# triangles each
NETWORK = [("network_3k", 0.0198), ("network_12k", 0.0099), ("network_50k", 0.00484)]
EXAMPLE3 = [("example3_3k", 1.0), ("example3_12k", 0.5), ("example3_50k", 0.232)]
VARIANTS = {"network": ("dry", "explicit", "implicit"), "example3": ("dry", "explicit")}


def network_scene(h, variant):
    """The confined network block at mesh size h m; variant 'dry', 'explicit' or 'implicit'."""
    raw = {
        "scene": {"name": f"bench_network_h{h}_{variant}"},
        "geometry": {"mesh_size": h, "rectangles": [{"name": "block", "corner": [0.0, 0.0], "size": [1.0, 0.5], "material": "rock"}]},
        "materials": {"rock": {"density": 2700.0, "youngs_modulus": 30e9, "poisson_ratio": 0.25, "tensile_strength": 5e6,
                               "cohesion": 20e6, "GI": 50.0, "GII": 200.0}},
        "mechanical_bc": [{"boundary": b, "type": "fixed", "components": [c]}
                          for b, c in (("left", "x"), ("right", "x"), ("bottom", "y"), ("top", "y"))],
        "time": {"dt": "auto", "steps": 10},
        "output": {"pictures": False},
    }
    if variant != "dry":
        raw["fluid"] = {"bulk_modulus": 2.2e9, "viscosity": 1e-3, "a0": 5e-5, "ares": 2.5e-5, "amax": 2.5e-4,
                        "scheme": variant}
        raw["hydraulic_bc"] = [{"boundary": "left", "type": "pressure", "value": NETWORK_P_IN}]
    return parse_scene(raw, "<bench>")


def network_lines(sim):
    """Joint indices (k,) of the network: three horizontal lines (y = 1/8, 1/4, 3/8 m) and seven vertical ones
    (x = 1/8 ... 7/8 m), each the shortest chain of mesh edges between its end points on the boundary."""
    m, pts = sim.model, sim.mesh.points
    ev = m.edge_vertices
    w = np.linalg.norm(pts[ev[:, 1]] - pts[ev[:, 0]], axis=1)
    n = len(pts)
    g = sp.coo_matrix((w, (ev[:, 0], ev[:, 1])), shape=(n, n)).tocsr()
    edge_id = {(int(a), int(b)): e for e, (a, b) in enumerate(ev)}
    ends = [((0.0, y), (1.0, y)) for y in (0.125, 0.25, 0.375)] + [((x, 0.0), (x, 0.5)) for x in np.arange(1, 8) / 8]
    edges = set()
    for a, b in ends:
        ia = int(np.argmin(np.linalg.norm(pts - a, axis=1)))
        ib = int(np.argmin(np.linalg.norm(pts - b, axis=1)))
        _, pred = dijkstra(g, directed=False, indices=ia, return_predecessors=True)
        v = ib
        while v != ia:
            u = int(pred[v])
            edges.add(edge_id[(min(u, v), max(u, v))])
            v = u
    je = m.edge_joint[np.array(sorted(edges))]
    return je[je >= 0]


def fill_network(sim, p0=NETWORK_P0):
    """Break the network's joints and fill its fluid nodes (those not held by a boundary) with water at p0 Pa, as
    if it had been there from the start (the fluid's mass balance counts from here)."""
    sim.effect("cohesion").break_joints(sim, network_lines(sim))
    if not sim.has("fluid_flow"):
        return
    fl = sim.effect("fluid_flow")
    fl.refresh(sim)
    free = fl.in_network & (fl.bc_kind != 1)
    fl.Vprev[:] = fl.V
    fl.s[free] = 1.0
    fl.e[free] = fl.V[free] * p0 / fl.Kw_node[free]
    fl.p[free] = p0
    fl.mass0 = fl.stored()


def example3_scene(factor, variant):
    """Example 3 with every mesh size times factor; variant 'dry' (no fluid: the borehole's 3.5 MPa on its wall
    only) or 'explicit' (the example as shipped)."""
    path = examples_source() / "example3_network.toml"
    with open(path, "rb") as f:
        raw = tomllib.load(f)
    g = raw["geometry"]
    g["mesh_size"] *= factor
    for shape in g["holes"] + g["cracks"]:
        if "mesh_size" in shape:
            shape["mesh_size"] *= factor
    raw["output"] = {"pictures": False}
    if variant == "dry":
        raw.pop("fluid")
        raw.pop("hydraulic_bc")
    return parse_scene(raw, str(path))
