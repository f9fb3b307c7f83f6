"""The stable step that a scene runs at, jointed or continuous, is a bound on the true one: 2 / omega_max, omega_max^2 the largest
eigenvalue of M^-1 K, with K the stiffness of the step's forces found by central differences about the rest shape
(each node component moved by +-eps from rest, one step from rest giving f = m v / dt) and M the lumped masses. The
code's bound (Gershgorin per node: the triangles' 2 c_p / h squared plus 2 sum of the joint springs pf / 2 per end
over the node's mass) must not exceed it, or the explicit scheme diverges at safety 1."""
import numpy as np

from fdem import Simulation


def free_block(pf, continuous=False):
    """A free 1 m square of 8 triangles, E = 30 GPa, nu = 0.3, jointed with pf = 100 E (the joints limit the step)
    or continuous (the triangles' P-wave crossing limits it)."""
    return {"model": {"continuous": continuous}, "geometry": {"mesh_size": 0.5, "structured": True, "grid": [2, 2],
                         "rectangles": [{"name": "b", "corner": [0.0, 0.0], "size": [1.0, 1.0], "material": "rock"}]},
            "materials": {"rock": {"density": 2500.0, "youngs_modulus": 3e10, "poisson_ratio": 0.3, "pf": pf,
                                   "tensile_strength": 5e6, "cohesion": 1e7}},
            "time": {"steps": 1}, "output": {"interval": 1000}}


def force_at(sim, x0, k, eps):
    """The step's total nodal force (N/m, flat (2 nn,)) with component k of the rest shape x0 moved by eps."""
    sim.node_x[:] = x0
    sim.node_v[:] = 0.0
    sim.node_x.reshape(-1)[k] += eps
    sim.step()
    return sim.node_f.reshape(-1).copy()


def true_critical_step(sim, eps):
    """2 / omega_max (s) of the linearised free scene about its rest shape, K by central differences of the forces."""
    x0 = sim.node_x.copy()
    n = 2 * sim.model.n_nodes
    K = np.column_stack([-(force_at(sim, x0, k, eps) - force_at(sim, x0, k, -eps)) / (2.0 * eps) for k in range(n)])
    assert np.abs(K - K.T).max() < 1e-4 * np.abs(K).max()
    s = 1.0 / np.sqrt(np.repeat(sim.model.node_mass, 2))
    return 2.0 / np.sqrt(np.linalg.eigvalsh(s[:, None] * 0.5 * (K + K.T) * s[None, :]).max())


def test_the_joint_penalty_step_is_below_the_true_critical_step():
    sim = Simulation(free_block(3e12))
    assert sim.model.n_joints > 0 and "joint penalty" in sim.dt_reason
    # the joints' pre-peak law is quadratic in tension: central differences cancel its curvature, and eps is 1e-3
    # of the peak opening 2 ft h / pf, so K is the tangent at rest to about 1e-6
    assert sim.dt_stable <= true_critical_step(sim, 1e-3 * 2.0 * 5e6 * 0.5 / 3e12)


def test_the_triangles_p_wave_step_is_below_the_true_critical_step():
    sim = Simulation(free_block(3e12, continuous=True))
    assert sim.model.n_joints == 0 and "P-wave" in sim.dt_reason
    assert sim.dt_stable <= true_critical_step(sim, 1e-9)
