"""A mirrored mesh gives the mirrored run: the model has no handedness.

Example 4's Model I scene is symmetric about its crack line y = 0.1 m. Its mesh is not, so a run and the run on
the same mesh mirrored about that line (vertices y -> 0.2 - y, each triangle's vertex order reversed to stay
counter-clockwise) are two discretisations of one problem whose exact answer is the mirror image of the other's.
Every FDEM operation is then the same arithmetic on mirrored numbers, so the two runs must agree to rounding:
node positions, joint damage and fluid pressures, through breakage of joints beyond the pre-set cracks, contact
and the coupled fluid. Tolerance 1e-6 of the largest displacement: measured 1.6e-11 (16 joints broken beyond the
pre-set cracks, 351 contact pairs, 0.6 MPa in the network); a handed term makes it far larger (a joint law 10%
stiffer for negative slip than for positive, tried once: 2.7e-3).
"""
import numpy as np
import pytest

import fdem
from fdem.mesh import Mesh
from verification.cases import _example4 as ex

STEPS = 10000
PER_STEP = 60.0         # Pa per step: the borehole pressure reaches 0.6 MPa, past initiation, in STEPS steps


def _scene():
    return ex.scene_for(0, 0.008, 5e7)


def _mirrored(mesh):
    pts = mesh.points.copy()
    pts[:, 1] = 2 * ex.CENTRE - pts[:, 1]
    return Mesh(pts, mesh.triangles[:, [0, 2, 1]].copy(), mesh.tri_material.copy(), list(mesh.material_names),
                {k: v.copy() for k, v in mesh.boundary_edges.items()}, {k: v.copy() for k, v in mesh.crack_edges.items()},
                mesh.min_angle_deg)


def _run(sim):
    for bc, _ in sim.effect("fluid_flow").bc:
        bc["pressure_rate"] = PER_STEP / sim.dt
    sim.effect("loads").face_rate[:] = PER_STEP / sim.dt
    sim.effect("loads").ramped = True
    sim.run(steps=STEPS)
    return sim


@pytest.fixture(scope="module")
def runs():
    a = _run(fdem.Simulation(_scene()))
    b = _run(fdem.Simulation(_scene(), mesh=_mirrored(a.mesh)))
    return a, b


def test_mirrored_mesh_gives_the_mirrored_run(runs):
    a, b = runs
    ma, mb = a.model, b.model
    assert np.array_equal(ma.tri_nodes, mb.tri_nodes)              # the same triangles, in the same order
    # triangle t's local vertices (0, 1, 2) in a are (0, 2, 1) in b; FDEM nodes belong to one triangle corner each
    na, nb = ma.tri_nodes, mb.tri_nodes[:, [0, 2, 1]]
    xa = a.node_x[na]
    xb = b.node_x[nb].copy()
    xb[..., 1] = 2 * ex.CENTRE - xb[..., 1]
    u = np.abs(a.node_x - ma.node_x0).max()
    assert u > 1e-7                                                  # the specimen did deform
    assert np.abs(xa - xb).max() <= 1e-6 * u
    # joints: matched by their mesh edge
    ka = {tuple(ma.edge_vertices[e]): j for j, e in enumerate(ma.joint_edge)}
    kb = {tuple(mb.edge_vertices[e]): j for j, e in enumerate(mb.joint_edge)}
    assert ka.keys() == kb.keys()
    ja = np.array([ka[k] for k in ka])
    jb = np.array([kb[k] for k in ka])
    ca, cb = a.effect("cohesion"), b.effect("cohesion")
    new = ca.broken & ~ma.joint_preset
    assert new.sum() > 0                                             # fractures grew beyond the pre-set cracks
    assert np.array_equal(ca.broken[ja], cb.broken[jb])
    assert np.abs(np.sort(ca.damage[ja], axis=1) - np.sort(cb.damage[jb], axis=1)).max() <= 1e-6
    pa, pb = a.effect("fluid_flow").p, b.effect("fluid_flow").p
    assert np.abs(pa - pb).max() <= 1e-6 * max(np.abs(pa).max(), 1.0)
