"""Cundall's local damping (model.local_damping, fdem/kernels/integrate.py): a force -alpha |f| sign(v) on each free
component of every node, f the node's unbalanced force, v its velocity at the half step before. Checked against the
update written out by hand, and on a block whose static settlement is known in closed form (plane strain, nu = 0.31,
so that lambda != mu): the damping brings it to rest there, and what it dissipates closes the energy balance. The
mass-proportional damping -c m v beside it, against its update written out by hand and its exponential decay."""
import numpy as np
import pytest

from fdem import Simulation
from fdem.kernels import integrate
from fdem.scene import SceneError


def x_step(v0, f, m, dt, damping_c, alpha):
    """One node update of free nodes moving along x with velocities v0 under forces f (N/m) and masses m (kg/m), (n,):
    the new velocities (n,2) and the kernel's (work, dissipated, speed2)."""
    n = len(v0)
    node_v, node_f = np.column_stack([v0, np.zeros(n)]), np.column_stack([f, np.zeros(n)])
    out = integrate.central_difference(np.zeros((n, 2)), node_v, node_f, np.zeros((0, 2, 2)), np.zeros((0, 2)), m,
                                       np.zeros((n, 2), dtype=np.bool_), np.zeros((n, 2)), dt, damping_c, alpha)
    return node_v, out


def test_the_node_update_opposes_the_motion_by_a_fraction_of_the_force():
    """Three free nodes moving +, - and not at all under the same force, alpha = 0.3, no mass damping: v' = v + dt
    (f - alpha |f| sign(v)) / m, and the dissipated work is sum alpha |f| sign(v) (v + v') / 2 dt."""
    alpha, dt, f, m = 0.3, 1e-3, np.array([3.0, -2.0, 5.0]), np.array([2.0, 4.0, 1.0])
    v0 = np.array([2.0, -1.0, 0.0])
    node_v, (work, dissipated, _) = x_step(v0, f, m, dt, 0.0, alpha)
    f_local = alpha * np.abs(f) * np.sign(v0)
    v1 = v0 + dt * (f - f_local) / m
    assert np.allclose(node_v[:, 0], v1, rtol=1e-14)
    assert node_v[2, 0] == pytest.approx(dt * f[2] / m[2], rel=1e-14)      # at rest: no damping force
    assert dissipated == pytest.approx(float((f_local * 0.5 * (v0 + v1)).sum() * dt), rel=1e-12)
    assert work == 0.0


def test_the_mass_damping_is_the_drag_minus_c_m_v_at_the_mid_step():
    """Mass-proportional damping alone, c = 40 /s: m (v' - v) / dt = f - c m (v + v') / 2 solved for v' by hand,
    the dissipated work c m ((v + v') / 2)^2 dt; and unforced, 200 steps of c dt = 0.04 take v to
    exp(-c t) within 2e-3, twice the trapezoidal rule's error (c dt)^2 c t / 12 = 1.07e-3: a reversed sign grows v."""
    c, dt, f, m = 40.0, 1e-3, np.array([3.0, -2.0, 0.0]), np.array([2.0, 4.0, 1.0])
    v0 = np.array([2.0, -1.0, 1.5])
    node_v, (_, dissipated, _) = x_step(v0, f, m, dt, c, 0.0)
    v1 = (v0 + dt * f / m - 0.5 * c * dt * v0) / (1.0 + 0.5 * c * dt)
    assert np.allclose(node_v[:, 0], v1, rtol=1e-14)
    assert dissipated == pytest.approx(float((c * m * (0.5 * (v0 + v1)) ** 2).sum() * dt), rel=1e-12)
    v = np.array([1.0, -2.0, 0.5])
    for _ in range(200):
        v = x_step(v, np.zeros(3), m, dt, c, 0.0)[0][:, 0]
    assert np.allclose(v, np.array([1.0, -2.0, 0.5]) * np.exp(-c * 200 * dt), rtol=2e-3)

def block(local_damping, global_damping=0.0, steps=6000):
    """A 0.5 m x 1 m block, rollers on its sides and base, a 1 MPa traction on its top: at rest it settles by
    t H / m_d, m_d = E (1 - nu) / ((1 + nu)(1 - 2 nu))."""
    return {
        "geometry": {"mesh_size": 0.125, "structured": True, "grid": [4, 8],
                     "rectangles": [{"name": "block", "corner": [0.0, 0.0], "size": [0.5, 1.0], "material": "rock"}]},
        "model": {"continuous": True, "local_damping": local_damping, "global_damping": global_damping},
        "materials": {"rock": {"density": 2000.0, "youngs_modulus": 2e9, "poisson_ratio": 0.31}},
        "mechanical_bc": [{"boundary": "left", "type": "fixed", "components": ["x"]},
                          {"boundary": "right", "type": "fixed", "components": ["x"]},
                          {"boundary": "bottom", "type": "fixed", "components": ["y"]},
                          {"boundary": "top", "type": "traction", "value": [0.0, -1e6]}],
        "time": {"steps": steps}, "output": {"interval": 1000}}


def settle(scene):
    sim = Simulation(scene)
    sim.monitors()
    sim.run()
    top = np.flatnonzero(np.isclose(sim.model.node_x0[:, 1], 1.0))
    return sim, -float((sim.node_x[top, 1] - sim.model.node_x0[top, 1]).mean()), sim.monitors()


def test_local_damping_brings_the_block_to_rest_at_its_static_settlement_and_balances_the_energy():
    """alpha = 0.7 (PFC's default): within 1e-3 of t H / m_d after 6000 steps (the closed form's settlement is exact
    for the CST mesh, a uniform strain), the kinetic energy below 1e-6 of the work done, and the energy balance (the
    dissipated work in it) within the project's bound 1e-4 (issue #23; the sudden load's first step leaves a few
    1e-6 with either damping). The sudden load dissipates about half its work, so a balance that left out the local
    damping's work would read about 0.5. Undamped, the same run still swings by more than 10% of the settlement."""
    E, nu = 2e9, 0.31
    s_exact = 1e6 * 1.0 / (E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)))
    sim, s, row = settle(block(0.7))
    assert s == pytest.approx(s_exact, rel=1e-3)
    assert row["kinetic_energy"] < 1e-6 * row["external_work"]
    assert row["damping_dissipated"] > 0.4 * row["external_work"]      # a sudden load dissipates about half its work
    assert abs(row["energy_balance_error"]) < 1e-4, row["energy_balance_error"]
    _, s_free, _ = settle(block(0.0))
    assert abs(s_free - s_exact) > 0.1 * s_exact


def test_a_local_damping_outside_zero_to_one_is_refused_by_key():
    for bad in (1.0, -0.1):
        with pytest.raises(SceneError) as e:
            Simulation(block(bad))
        assert e.value.key == "model.local_damping" and "[0, 1)" in str(e.value)
