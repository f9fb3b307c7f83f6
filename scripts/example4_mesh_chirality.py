"""Does Example 4's mesh spiral around the borehole? (a benchmark-style check: it prints figures)

    .venv/bin/python scripts/example4_mesh_chirality.py

For the 2 and 3 mm meshes of the verification case (verification/cases/_example4.py, Model I), the mean signed angle
between the mesh edges that lie within 45 deg of the radial direction and that direction, in rings around the
borehole, with its standard error. A frontal mesher that spirals would give a mean away from zero, and fractures
that follow mesh edges would then turn one way at both tips (the S-shaped paths of docs/examples.md).
"""
import sys
import os

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import fdem                                         # noqa: E402
from verification.cases import _example4 as E       # noqa: E402


def main():
    for h in (0.002, 0.003):
        sim = fdem.Simulation(E.scene_for(0, h, 5e7))
        pts, e = sim.mesh.points[:, :2], sim.model.edge_vertices
        r = 0.5 * (pts[e[:, 0]] + pts[e[:, 1]]) - np.array([E.CENTRE, E.CENTRE])
        d = pts[e[:, 1]] - pts[e[:, 0]]
        rel = (np.arctan2(d[:, 1], d[:, 0]) - np.arctan2(r[:, 1], r[:, 0]) + np.pi / 2) % np.pi - np.pi / 2
        rr = np.linalg.norm(r, axis=1)
        for lo, hi in ((0.012, 0.03), (0.03, 0.05), (0.05, 0.08)):
            near = (rr > lo) & (rr < hi) & (np.abs(rel) < np.radians(45))
            a = np.degrees(rel[near])
            print(f"h = {h * 1e3:g} mm, ring {lo * 1e3:g}-{hi * 1e3:g} mm: {near.sum()} near-radial edges, "
                  f"mean angle to the radius {a.mean():+.2f} deg (standard error {a.std() / np.sqrt(len(a)):.2f})")


if __name__ == "__main__":
    main()
