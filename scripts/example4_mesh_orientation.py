"""Which way do Example 4's mesh edges point ahead of the pre-set tips? (a benchmark-style check: it prints figures)

    .venv/bin/python scripts/example4_mesh_orientation.py [h_mm ...]      (default: 6 4 3 2.5 2)

For both models and both gmsh algorithms, the edges whose midpoints lie within 3 cm ahead of each pre-set tip and
10 mm of the pre-set line (fdem.mesh.edge_orientations_deg): how many, the share of the most crowded 20-degree band
of orientations (uniform: 0.11), the share within 10 deg of the pre-set direction (uniform: 0.11) and the centre of
the most crowded 10-degree band, measured from the pre-set direction. Fractures run along mesh edges: where the
frontal mesher lays a lattice (a band holding 0.3 of the edges, and the next at 60 deg) with no row near the pre-set
direction, Example 4's fractures followed the row nearest to it (docs/examples.md). Around a ring the lattice's
rotation averages out, which is why the tenth session's ring averages of the edge lean found nothing.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from fdem.mesh import build_mesh, edge_orientations_deg      # noqa: E402
from verification.cases import _example4 as E                 # noqa: E402


def corridor_figures(mesh, angle):
    """One line of figures per tip of the mesh of Example 4 with pre-set cracks at `angle` deg."""
    out = []
    for tip, d in E.preset_tips(angle):
        a = edge_orientations_deg(mesh.points, mesh.triangles, tip, d, 0.03, 0.01)
        band20 = np.histogram(a, bins=np.arange(-90, 91, 20))[0].max() / len(a)
        h10, edges = np.histogram(a, bins=np.arange(-90, 91, 10))
        out.append(f"{len(a):4d} edges, top 20-deg band {band20:.2f}, within 10 deg {np.mean(np.abs(a) < 10):.2f}, "
                   f"most edges at {edges[h10.argmax()] + 5:+.0f} deg")
    return out


def main(sizes_mm):
    for angle in (0, 30):
        for algorithm in ("frontal-delaunay", "delaunay"):
            for h in sizes_mm:
                scene = E.scene_for(angle, h * 1e-3, 5e7)
                scene.data["geometry"]["mesh_algorithm"] = algorithm
                mesh = build_mesh(scene)
                a, b = corridor_figures(mesh, angle)
                print(f"{angle:2d} deg {algorithm:16s} h = {h:g} mm ({len(mesh.triangles)} triangles, min angle "
                      f"{mesh.min_angle_deg:.1f} deg): tip +: {a}; tip -: {b}")


if __name__ == "__main__":
    main([float(v) for v in sys.argv[1:]] or [6, 4, 3, 2.5, 2])
