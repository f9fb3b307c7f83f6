"""A joint of a permeable matrix that joins the fracture network leaves the matrix (docs/physics.md, "Pore pressure in
the joints", *Joining the network*).

Before it joins, the pore pressure fills its gap and pushes its faces; once it is a crack element of the network, the
network's fluid fills the same gap and its pressure pushes the same faces. Both at once count the gap's fluid twice
and push twice. Checked on a small KGD in a permeable rock (a seed crack, a weak plane of joints ahead of it, an
injection into the seed), with the joints joining at their peak ('softening') and at breakage ('broken'), against
expectations computed here apart from the pore code:
- no joint whose crack element is in the network is pushed by the pore pressure;
- the matrix's fluid content is sum S (p - p0) (alpha = 0) plus the gap change of the joints *not* in the network,
  their gaps taken by a shoelace in numpy from the node positions, to rounding (1e-9 of the content);
- the fluid injected is what the network and the matrix hold, less what the network still owes the matrix, to 1e-9,
  and each effect's own mass balance to 1e-9 (the hand-over is counted as exchanged, not lost or made);
- at least two plane joints have joined, so the check is not empty.
"""
import numpy as np
import pytest

import fdem


def _scene(enter):
    rock = {"density": 2500.0, "youngs_modulus": 10e9, "poisson_ratio": 0.3, "damping_ratio": 0.1,
            "tensile_strength": 3e6, "cohesion": 30e6, "GI": 50.0, "GII": 500.0, "pf": 1e12, "pn": 1e11,
            "breakable": False, "permeability": 3.5e-18, "biot_coefficient": 0.0, "biot_modulus": 1.6e8}
    strip = lambda name, y: {"name": name, "corner": [-0.5, y], "size": [1.0, 0.06], "material": "rock",
                             "mesh_size": 0.03}
    return {
        "geometry": {"mesh_size": 0.2, "grading": 0.3,
                     "rectangles": [{"name": "rock", "corner": [-1.0, -1.0], "size": [2.0, 2.0], "material": "rock"},
                                    strip("top", 0.0), strip("bottom", -0.06)],
                     "cracks": [{"name": "seed", "start": [-0.09, 0.0], "end": [0.09, 0.0]},
                                {"name": "left", "start": [-0.5, 0.0], "end": [-0.09, 0.0], "broken": False},
                                {"name": "right", "start": [0.09, 0.0], "end": [0.5, 0.0], "broken": False}]},
        "materials": {"rock": rock},
        "fluid": {"bulk_modulus": 2.2e9, "viscosity": 2.8e-9, "scheme": "implicit", "enter_joints": enter,
                  "a0": 1e-6, "ares": 1e-6, "amax": 1e-2, "initial_saturation": 1.0},
        "boundaries": [{"name": "well", "box": [-1e-6, -1e-6, 1e-6, 1e-6]}],
        "hydraulic_bc": [{"boundary": "well", "type": "injection", "rate": 0.02}],
        "mechanical_bc": [{"boundary": "all", "type": "fixed"}],
        "time": {"dt": "auto", "end_time": 0.01}, "output": {"interval": 10 ** 9, "pictures": False}}


def _shoelace(q):
    x, y = q[:, 0], q[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _end_gaps(node_x, nodes):
    """The gap areas at the two ends of a joint with nodes n0 n1 m0 m1, split at the faces' midpoints."""
    n0, n1, m0, m1 = node_x[nodes]
    a, b = 0.5 * (n0 + n1), 0.5 * (m0 + m1)
    return np.array([_shoelace(np.array([n0, m0, b, a])), _shoelace(np.array([a, b, m1, n1]))])


@pytest.mark.parametrize("enter", ["softening", "broken"])
def test_a_joint_joining_the_network_hands_its_gap_fluid_over_and_is_pushed_once(enter):
    sim = fdem.Simulation(_scene(enter))
    m, mf, fl = sim.model, sim.effect("matrix_flow"), sim.effect("fluid_flow")
    plane = np.flatnonzero(mf.joint_in_matrix)
    assert len(plane) > 10
    gap0 = np.array([_end_gaps(sim.node_x, m.joint_nodes[j]) for j in plane])
    crack_of = {int(j): c for c, j in enumerate(fl.crack_joint) if j >= 0}
    mass0 = fl.mass0
    joined = 0
    while sim.time < 0.01 and joined < 2:
        sim.run(steps=100)
        row = sim.monitors()
        in_net = np.array([fl.crack_in_network[crack_of[int(j)]] for j in plane])
        joined = int(in_net.sum())
        assert not np.isin(plane[in_net], mf.joint_pored).any(), "a joint in the network is pushed by the pore pressure"
        expected = float((mf.storage * mf.pore_q).sum())
        gaps = np.array([_end_gaps(sim.node_x, m.joint_nodes[j]) for j in plane]) - gap0
        expected += float(gaps[~in_net].sum())
        assert mf.content() == pytest.approx(expected, rel=1e-9, abs=1e-9 * abs(gaps).sum()), \
            (mf.content(), expected, float(gaps[in_net].sum()))
        total = row["fluid_stored"] - mass0 + row["matrix_fluid_stored"] - row["matrix_exchange_owed"]
        assert total == pytest.approx(row["fluid_injected"], rel=1e-9)
        assert abs(row["matrix_mass_error"]) < 1e-9 and abs(row["fluid_mass_error"]) < 1e-9
    assert joined >= 2, f"only {joined} plane joints joined the network by t = {sim.time:.3g} s"
    assert mf.handed_over != 0.0
