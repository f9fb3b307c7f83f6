"""Measures of a fluid-driven fracture for the propagation benchmarks (history.csv columns).

fracture_half_length (m): half the extent, along the fracture's own axis, of the broken joints (damage D = 1,
or pre-set) that belong to the hydraulic network; the axis runs from the inlet to the farthest broken end.
inlet_opening (m): the mean normal opening at the inlet vertex of the network's broken joints that end there.
inlet_pressure (Pa): the mean fluid pressure of the inlet (injection) nodes.
Only scenes with cohesive joints, fluid and an injection boundary have them.
"""
from __future__ import annotations

import numpy as np


def inlet_fluid_nodes(sim):
    """Fluid nodes of the injection boundaries (k,), or an empty array."""
    fl = sim.effect("fluid_flow")
    nodes = [n for bc, n in fl.bc if bc["type"] == "injection"]
    return np.unique(np.concatenate(nodes)) if nodes else np.zeros(0, dtype=np.int64)


def measures(sim):
    """{fracture_half_length, inlet_opening, inlet_pressure} of the current state; {} where they do not apply."""
    if not (sim.has("cohesion") and sim.has("fluid_flow")):
        return {}
    inlet = inlet_fluid_nodes(sim)
    if len(inlet) == 0:
        return {}
    fl, m = sim.effect("fluid_flow"), sim.model
    broken = sim.effect("cohesion").broken
    j = fl.crack_joint
    ok = fl.crack_in_network & (j >= 0)
    ok[ok] &= broken[j[ok]]
    cracks = np.flatnonzero(ok)
    pts = sim.mesh.points
    origin = pts[fl.vertex[inlet]].mean(axis=0)
    out = {"fracture_half_length": 0.0, "inlet_opening": 0.0, "inlet_pressure": float(fl.p[inlet].mean())}
    if len(cracks) == 0:
        return out
    ends = pts[m.edge_vertices[fl.crack_edge[cracks]]].reshape(-1, 2) - origin
    far = ends[np.argmax(np.einsum("ij,ij->i", ends, ends))]
    axis = far / max(np.linalg.norm(far), 1e-300)
    proj = ends @ axis
    out["fracture_half_length"] = 0.5 * float(proj.max() - proj.min())
    inlet_vertices = fl.vertex[inlet]
    openings = []
    for c in cracks:
        n0, n1, m0, m1 = m.joint_nodes[j[c]]
        if m.node_vertex[n0] in inlet_vertices:
            a, b = n0, m0          # side-A node and the side-B node facing it, at the inlet end
        elif m.node_vertex[n1] in inlet_vertices:
            a, b = n1, m1
        else:
            continue
        t = 0.5 * (sim.node_x[n1] + sim.node_x[m1] - sim.node_x[n0] - sim.node_x[m0])
        nrm = np.array([t[1], -t[0]]) / np.linalg.norm(t)
        openings.append(float((sim.node_x[b] - sim.node_x[a]) @ nrm))
    if openings:
        out["inlet_opening"] = float(np.mean(openings))
    return out
