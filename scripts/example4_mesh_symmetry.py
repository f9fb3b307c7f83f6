"""Is Example 4's mesh point-symmetric about the borehole? (docs/examples.md: both tips of a run turn in the same
rotational sense in most runs.) For the 0 and 30 deg scenes at h = 3 and 2 mm, prints how far each vertex within
6 cm of the centre lies from the nearest vertex after a 180 deg rotation about the centre (and, at 0 deg, after
the mirror about the crack line), in units of h. Unrelated meshes give about 0.3 h; a symmetric one 0.
    .venv/bin/python scripts/example4_mesh_symmetry.py
"""
import numpy as np
from scipy.spatial import cKDTree

from fdem.mesh import build_mesh
from verification.cases import _example4 as ex


def main():
    centre = np.array([ex.CENTRE, ex.CENTRE])
    for angle in (0, 30):
        for h in (0.003, 0.002):
            P = build_mesh(ex.scene_for(angle, h, 5e7)).points[:, :2]
            tree = cKDTree(P)
            near = np.linalg.norm(P - centre, axis=1) < 0.06
            d = tree.query(2 * centre - P)[0][near] / h
            line = f"angle {angle} h {h * 1e3:g} mm, {near.sum()} vertices: rotation: median {np.median(d):.3f} h, " \
                   f"coincident {np.mean(d < 1e-3):.2f}"
            if angle == 0:
                m = tree.query(np.column_stack([P[:, 0], 2 * centre[1] - P[:, 1]]))[0][near] / h
                line += f"; mirror: median {np.median(m):.3f} h, coincident {np.mean(m < 1e-3):.2f}"
            print(line)


if __name__ == "__main__":
    main()
