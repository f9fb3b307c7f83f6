"""The fluid pressure on crack faces (Eq. 11) laid out by vertex, whatever the joint's orientation."""
import numpy as np

import fdem
from verification.cases.sneddon import C, sneddon_scene


def test_linearly_varying_pressure_lands_on_the_right_face_ends():
    """A pressure that varies along the crack gives each face node (2 p_own + p_other) L / 6 along the face
    normal, p_own at the node's own vertex. The crack's end order (sorted vertex ids) and the joint's (triangle
    A's counter-clockwise edge) agree for only some cracks, so mixing them up swaps p at the others; a uniform
    pressure would not see it."""
    sim = fdem.Simulation(sneddon_scene(C / 10, True))
    fl, cp, m = sim.effect("fluid_flow"), sim.effect("coupling"), sim.model
    x = sim.mesh.points[fl.vertex, 0]
    fl.p[:] = 1e6 * (1.0 + 3.0 * (x + C) / C)          # 1 to 7 MPa from one tip to the other
    sim.node_fext[:] = 0.0
    cp.coupling_forces(sim)
    expected = np.zeros_like(sim.node_fext)
    cracks = np.flatnonzero(fl.crack_in_network & (fl.crack_joint >= 0))
    assert len(cracks) >= 10
    pressure_at = lambda n: fl.p[fl.vertex_to_fluid[m.node_vertex[n]]]
    for c in cracks:
        n0, n1, m0, m1 = m.joint_nodes[fl.crack_joint[c]]
        for a, b in ((n0, n1), (m1, m0)):              # each face counter-clockwise in its own triangle
            d = sim.node_x[b] - sim.node_x[a]
            normal_L = np.array([d[1], -d[0]])         # outward normal times length
            pa, pb = pressure_at(a), pressure_at(b)
            expected[a] -= (2 * pa + pb) / 6 * normal_L
            expected[b] -= (pa + 2 * pb) / 6 * normal_L
    scale = np.abs(expected).max()
    assert np.abs(sim.node_fext - expected).max() < 1e-12 * scale
    # and some cracks do have their joint the other way round from their sorted end order
    flipped = m.node_vertex[m.joint_nodes[fl.crack_joint[cracks], 0]] != fl.vertex[fl.crack_f0[cracks]]
    assert flipped.any()
