"""The pieces `fdem bench` times: the reference loop computes fdem's own step, the coupled family's network is a
connected, filled network of broken joints whose dry twin allocates no fluid, and the step's clock splits the fluid,
the coupling and the network update. (Timings are never asserted: they are measured by the bench, not tested.)"""
import numpy as np
import pytest

from fdem.bench import block_scene, coupled, fragment
from fdem.bench.reference import ReferenceUnavailable, library, reference_arrays, reference_run
from fdem.simulation import Simulation


def test_the_reference_loop_computes_the_step_fdem_computes():
    """Same step, other code: the reference (C) may contract a*b+c into one rounding where Numba does not, and adds a
    node's joint forces in another order, so it agrees with fdem to rounding, not bit for bit: positions within 8
    units in the last place of |x| (1 m here: 1.8e-15 m), while a wrong factor, sign or missing term moves them by the
    step's displacements (1e-9-1e-7 m here); velocities and the joints' openings, which are differences of those
    positions amplified by the stiffness, within 1e-6 of their scale."""
    try:
        library()
    except ReferenceUnavailable as e:
        pytest.skip(str(e))
    sim = Simulation(block_scene(0.06))
    a = reference_arrays(sim)
    steps = 30
    work, speed2, nbroke = reference_run(steps, sim.dt, a)
    for _ in range(steps):
        sim.step()
    moved = np.abs(sim.node_x - sim.mesh.points[sim.model.node_vertex]).max()
    assert moved > 1e-9
    assert np.abs(a["x"] - sim.node_x).max() <= 8 * np.spacing(1.0)
    assert np.abs(a["v"] - sim.node_v).max() <= 1e-6 * np.abs(sim.node_v).max()
    coh = sim.effect("cohesion")
    assert np.abs(a["state"] - coh.state).max() <= 1e-6 * np.abs(coh.state).max()
    assert nbroke == 0 and a["work"].sum() == pytest.approx(coh.work.sum(), rel=1e-6)
    assert np.abs(a["stress"] - sim.effect("elasticity").stress).max() <= 1e-6 * np.abs(a["stress"]).max()
    assert work == pytest.approx(sim.work_external, rel=1e-6)
    assert speed2 == pytest.approx(float((sim.node_v ** 2).sum()), rel=1e-6)


def test_the_reference_loop_refuses_other_scenes():
    sim = Simulation(block_scene(0.06))
    fragment(sim)
    with pytest.raises(ValueError, match="intact block"):
        reference_arrays(sim)


def test_the_network_is_connected_and_filled_and_its_dry_twin_has_no_fluid():
    sim = Simulation(coupled.network_scene(0.05, "explicit"))
    coupled.fill_network(sim)
    fl, coh = sim.effect("fluid_flow"), sim.effect("cohesion")
    js = coupled.network_lines(sim)
    assert len(js) > 50 and coh.broken[js].all() and coh.broken.sum() == len(js)
    # every broken joint's crack is in the network (fed from the left edge, so the lines are connected to it)
    crack_of_joint = {int(j): c for c, j in enumerate(fl.crack_joint) if j >= 0}
    assert all(fl.crack_in_network[crack_of_joint[int(j)]] for j in js)
    free = fl.in_network & (fl.bc_kind != 1)
    assert np.allclose(fl.p[free], coupled.NETWORK_P0) and (fl.s[free] == 1.0).all()
    sim.kernel_seconds = {}
    for _ in range(20):
        sim.step()
    assert abs(fl.mass_balance()[1]) < 1e-9
    assert {"fluid", "coupling"} <= set(sim.kernel_seconds) and "fluid_and_loads" not in sim.kernel_seconds
    dry = Simulation(coupled.network_scene(0.05, "dry"))
    coupled.fill_network(dry)
    assert not dry.has("fluid_flow") and not dry.has("coupling") and dry.effect("cohesion").broken.sum() == len(js)


def test_the_network_update_has_its_own_clock():
    sim = Simulation(coupled.network_scene(0.05, "explicit"))
    sim.kernel_seconds = {}
    sim.step()
    before = dict(sim.kernel_seconds)
    coupled.fill_network(sim)          # breaks joints: the network grows
    assert sim.kernel_seconds["network"] > 0.0
    assert sim.kernel_seconds["network"] + sim.kernel_seconds["cohesion"] == pytest.approx(before["cohesion"])


def test_example3_variants():
    wet, dry = coupled.example3_scene(2.0, "explicit"), coupled.example3_scene(2.0, "dry")
    assert "fluid_flow" in Simulation(wet).enabled and "fluid_flow" not in Simulation(dry).enabled
    assert wet["geometry"]["mesh_size"] == pytest.approx(0.24) and wet["geometry"]["holes"][0]["mesh_size"] == pytest.approx(0.04)
