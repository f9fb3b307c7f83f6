"""Contact: momentum and energy in a collision, Coulomb friction on an incline."""
import math

import numpy as np
import pytest

import fdem
from fdem.scene import parse_scene


def material(E=1e9, phi_f=0.0, **kw):
    m = {"density": 2000.0, "youngs_modulus": E, "poisson_ratio": 0.25, "fracture_friction_angle": phi_f,
         "tensile_strength": 1e7, "cohesion": 1e7, "breakable": False}
    m.update(kw)
    return m


def test_two_blocks_collide_conserving_momentum_and_energy():
    """No friction, no damping: total momentum to 1e-10 (relative to one block's), energy within 1%."""
    scene = parse_scene({
        "geometry": {"mesh_size": 0.05,
                     "rectangles": [{"name": "a", "corner": [0.0, 0.0], "size": [0.2, 0.1], "material": "left"},
                                    {"name": "b", "corner": [0.21, 0.0], "size": [0.2, 0.1], "material": "right"}]},
        "materials": {"left": material(), "right": material()},
        "model": {"joints": "nowhere"},
        "initial_velocity": [{"material": "left", "value": [2.0, 0.0]}, {"material": "right", "value": [-2.0, 0.0]}],
        "time": {"dt": "auto", "safety": 0.3, "end_time": 0.012},
    }, "<collision>")
    sim = fdem.Simulation(scene)
    assert "contact" in sim._effects and sim.effect("contact").n_bodies == 2
    m = sim.model.node_mass
    p_block = 0.5 * (m * np.abs(sim.node_v[:, 0])).sum()
    E0 = sim.monitors()
    E0 = E0["kinetic_energy"] + E0["elastic_energy"] + E0["joint_work"]
    touched = False
    for _ in range(60):
        sim.run(steps=max(1, sim.n_steps // 60))
        P = (m[:, None] * sim.node_v).sum(axis=0)
        assert np.abs(P).max() / p_block < 1e-10
        touched |= sim.effect("contact").max_pairs > 0
    row = sim.monitors()
    E1 = row["kinetic_energy"] + row["elastic_energy"] + row["joint_work"] + row["contact_energy"]
    assert touched
    assert abs(E1 - E0) / E0 < 0.01, (E0, E1)
    # they bounced: the left block now moves left
    left = np.flatnonzero(sim.model.tri_material == sim.mesh.material_names.index("left"))
    assert sim.node_v[sim.model.tri_nodes[left].ravel(), 0].mean() < 0


def incline(theta_deg, phi_deg, end_time):
    """A block on a fixed base with gravity tilted by theta. Material damping (0.5 of critical) quiets the
    normal ringing of the undamped penalty contact, which would otherwise let the block creep."""
    g = 9.81
    th = math.radians(theta_deg)
    return parse_scene({
        "geometry": {"mesh_size": 0.05,
                     "rectangles": [{"name": "base", "corner": [0.0, 0.0], "size": [1.0, 0.1], "material": "base"},
                                    {"name": "block", "corner": [0.3, 0.1], "size": [0.2, 0.1], "material": "block"}],
                     "cracks": [{"name": "interface", "start": [0.3, 0.1], "end": [0.5, 0.1]}]},
        "materials": {"base": material(phi_f=phi_deg, damping_ratio=0.5), "block": material(phi_f=phi_deg, damping_ratio=0.5)},
        "model": {"joints": "nowhere", "gravity": [g * math.sin(th), -g * math.cos(th)]},
        "mechanical_bc": [{"boundary": "base.bottom", "type": "fixed"}, {"boundary": "base.left", "type": "fixed"},
                          {"boundary": "base.right", "type": "fixed"}],
        "time": {"dt": "auto", "safety": 0.5, "end_time": end_time},
    }, "<incline>")


def block_velocity(sim):
    blk = np.flatnonzero(sim.model.tri_material == sim.mesh.material_names.index("block"))
    nodes = sim.model.tri_nodes[blk].ravel()
    m = sim.model.node_mass[nodes]
    return (m[:, None] * sim.node_v[nodes]).sum(axis=0) / m.sum()


def test_block_below_the_friction_angle_does_not_slide():
    """theta = 20 deg < phi = 30 deg: after settling the block's sliding speed stays below 1% of g t."""
    sim = fdem.Simulation(incline(20.0, 30.0, 0.04))
    sim.run()
    v = block_velocity(sim)
    assert abs(v[0]) < 0.01 * 9.81 * sim.time, v


def test_block_above_the_friction_angle_accelerates_as_coulomb_says():
    """theta = 40 deg > phi = 30 deg: a = g (sin theta - cos theta tan phi) within 2%."""
    sim = fdem.Simulation(incline(40.0, 30.0, 0.06))
    sim.run(steps=sim.n_steps // 3)      # let the contact settle
    t1, v1 = sim.time, block_velocity(sim)[0]
    sim.run(steps=sim.n_steps - sim.n_steps // 3)
    t2, v2 = sim.time, block_velocity(sim)[0]
    a = (v2 - v1) / (t2 - t1)
    th, ph = math.radians(40.0), math.radians(30.0)
    expect = 9.81 * (math.sin(th) - math.cos(th) * math.tan(ph))
    assert a == pytest.approx(expect, rel=0.02)


def test_verlet_list_gives_the_same_run_as_a_broad_phase_every_step():
    """The Verlet pair list (rebuilt when a node has moved half the margin, or joints break) changes nothing:
    pairs that do not touch add exact zeros, and the list is sorted by key, so positions after the collision of
    two blocks with friction match, bit for bit, a run that rebuilds a margin-free list every step; and it is
    rebuilt far less often than every step."""
    def collision():
        return parse_scene({
            "geometry": {"mesh_size": 0.05,
                         "rectangles": [{"name": "a", "corner": [0.0, 0.0], "size": [0.2, 0.1], "material": "left"},
                                        {"name": "b", "corner": [0.21, 0.02], "size": [0.2, 0.1], "material": "right"}]},
            "materials": {"left": material(phi_f=20.0), "right": material(phi_f=20.0)},
            "model": {"joints": "nowhere"},
            "initial_velocity": [{"material": "left", "value": [2.0, 0.3]}, {"material": "right", "value": [-2.0, 0.0]}],
            "time": {"dt": "auto", "safety": 0.3, "end_time": 0.008},
        }, "<collision>")
    verlet = fdem.Simulation(collision())
    verlet.run()
    every = fdem.Simulation(collision())
    c = every.effect("contact")
    c.margin = 0.0
    for _ in range(every.n_steps):
        c.stale = True
        every.step()
    assert c.builds == every.n_steps
    assert verlet.effect("contact").max_pairs > 0 and verlet.effect("contact").friction_dissipated > 0
    assert verlet.effect("contact").builds < every.n_steps / 5
    assert np.array_equal(verlet.node_x, every.node_x)
    assert np.array_equal(verlet.node_v, every.node_v)
