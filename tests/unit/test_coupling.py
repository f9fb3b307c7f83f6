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


def test_the_step_updates_the_network_only_and_the_output_every_crack():
    """The fluid's refresh computes apertures, flows, volumes and conductances on the network's cracks and nodes only
    (the others are never read, and flows, volumes and conductances stay zero off it); the output still writes every
    candidate crack's aperture, from the joints' openings of the frame written (Fig. 5: a0 + u_n in [ares, amax])."""
    from fdem.bench import coupled
    from fdem.kernels import joints
    from fdem.simulation import Simulation
    sim = Simulation(coupled.network_scene(0.05, "explicit"))
    coupled.fill_network(sim)
    for _ in range(10):
        sim.step()
    fl = sim.effect("fluid_flow")
    off = ~fl.crack_in_network
    assert off.sum() > 100
    assert (fl.crack_q[off] == 0).all()
    off_nodes = ~fl.in_network
    assert off_nodes.sum() > 10 and (fl.V[off_nodes] == 0).all() and (fl.ksum[off_nodes] == 0).all()
    un, _ = joints.joint_openings(sim.node_x, sim.model.joint_nodes)
    expect = np.where(fl.crack_joint >= 0, fl.a0 + un[np.maximum(fl.crack_joint, 0)], fl.a0)
    expect = np.clip(expect, fl.ares, fl.amax)
    got = fl.output_apertures(sim)
    assert np.array_equal(got[off], expect[off])
    assert (got[off] != fl.crack_aperture[off]).any()     # the step left those as they were
    assert np.array_equal(got[~off], fl.crack_aperture[~off])
