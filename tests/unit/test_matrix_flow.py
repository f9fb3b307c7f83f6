"""The permeable, poroelastic matrix (fdem/matrix_flow.py, fdem/kernels/poro.py): its kernels against expectations
written here from geometry alone, its undrained response against Biot's closed form at generic parameters (nu = 0.31,
alpha = 0.8), its mass balance, its energy balance's first-order convergence in dt, its checkpoint, and its scene
rules. Terzaghi's consolidation against the series is tests/verification/test_terzaghi.py."""
import os

import numpy as np
import pytest

from fdem.errors import SceneError
from fdem.kernels import poro
from fdem.scene import load_scene, parse_scene
from fdem.simulation import Simulation

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
TERZAGHI = os.path.join(ROOT, "examples", "terzaghi.toml")


def shoelace(x):
    """Signed area of a triangle (3, 2), written apart from the kernel."""
    (x0, y0), (x1, y1), (x2, y2) = x
    return 0.5 * (x0 * y1 - x1 * y0 + x1 * y2 - x2 * y1 + x2 * y0 - x0 * y2)


def test_pore_forces_are_alpha_times_mean_pressure_times_the_area_gradient():
    rng = np.random.default_rng(3)
    x = np.array([[0.0, 0.0], [1.3, 0.2], [0.4, 0.9]]) + 0.05 * rng.standard_normal((3, 2))
    p = np.array([2.0e6, 0.5e6, 1.1e6])
    alpha, p0 = 0.7, 0.3e6
    f = np.zeros((3, 2))
    poro.pore_pressure_forces(x, np.array([[0, 1, 2]]), np.array([[0, 1, 2]]), np.array([alpha]), p, p0, f)
    grad = np.zeros((3, 2))
    eps = 1e-7
    for i in range(3):
        for d in range(2):
            xp, xm = x.copy(), x.copy()
            xp[i, d] += eps
            xm[i, d] -= eps
            grad[i, d] = (shoelace(xp) - shoelace(xm)) / (2 * eps)
    assert np.allclose(f, alpha * (p.mean() - p0) * grad, rtol=1e-7, atol=0.0)
    c = x.mean(axis=0)
    assert all(np.dot(f[i], x[i] - c) > 0 for i in range(3))      # a pressure above p0 pushes the corners out
    assert np.allclose(f.sum(axis=0), 0.0, atol=1e-9 * np.abs(f).max())


def test_vertex_volume_change_puts_a_third_of_alpha_dA_at_each_vertex():
    x0 = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    area0 = np.array([shoelace(x0[t]) for t in tris])
    x = x0 + np.array([[0.0, 0.0], [0.1, 0.0], [0.05, 0.2], [0.0, 0.0]])
    alpha = np.array([0.6, 0.9])
    out = np.zeros(4)
    poro.vertex_volume_change(x, tris, tris, area0, alpha, out)
    dA = np.array([shoelace(x[t]) for t in tris]) - area0
    expect = np.zeros(4)
    for t, tri in enumerate(tris):
        expect[tri] += alpha[t] * dA[t] / 3
    assert np.allclose(out, expect, rtol=1e-12)


def column(ny=4, **changes):
    """examples/terzaghi.toml at ny cells, with changes (dotted keys)."""
    base = {"geometry.grid": [2, ny], "geometry.mesh_size": 1.0 / ny,
            "geometry.rectangles": [{"name": "column", "corner": [0.0, 0.0], "size": [2.0 / ny, 1.0], "material": "rock"}],
            "output.times": [], "output.probes": [], "output.interval": 1000}
    base.update(changes)
    return load_scene(TERZAGHI).with_changes(base)


def test_a_closed_sample_answers_undrained_with_biots_pressure_and_stiffness():
    """No drained boundary and a permeability too small to even out the waves' pressures: the load is shared as p = alpha M sigma / (m_d + alpha^2 M), the settlement is
    sigma H / (m_d + alpha^2 M), with m_d = E (1 - nu) / ((1 + nu)(1 - 2 nu)), all from the scene's numbers."""
    E, nu, alpha, M, sigma = 2e9, 0.31, 0.8, 3e9, 1e6
    sc = column(4, **{"materials.rock.youngs_modulus": E, "materials.rock.poisson_ratio": nu,
                      "materials.rock.biot_coefficient": alpha, "materials.rock.biot_modulus": M,
                      "materials.rock.permeability": 1e-17, "hydraulic_bc": [], "time.end_time": 0.05})
    sim = Simulation(sc)
    sim.run()
    m_d = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
    m_u = m_d + alpha ** 2 * M
    mf = sim.effect("matrix_flow")
    assert np.allclose(mf.pore_p, alpha * M * sigma / m_u, rtol=2e-4)
    top = np.isclose(sim.model.node_x0[:, 1], 1.0)
    settlement = -(sim.node_x[top, 1] - sim.model.node_x0[top, 1]).mean()
    assert settlement == pytest.approx(sigma * 1.0 / m_u, rel=2e-4)
    # the stress the triangles carry is the effective one: the total is the load
    s_eff = sim.effect("elasticity").stress[:, 1]
    assert np.allclose(s_eff - alpha * mf.pore_p.mean(), -sigma, rtol=2e-4)
    row = sim.monitors()
    assert abs(row["matrix_mass_error"]) < 1e-12 and row["matrix_inflow"] == 0.0


def test_the_energy_balance_error_is_first_order_in_dt_and_the_mass_balance_exact():
    """The staggered step (pore forces of p^n, content of x^(n+1)) makes (1/2) S dp^2 per step in the sudden load's
    waves: the balance error halves when dt does (a stable, consistent coupling), and the fluid is counted exactly."""
    errs = []
    for safety in (0.5, 0.25):
        sim = Simulation(column(8, **{"time.safety": safety, "time.end_time": 0.02}))
        sim.monitors()
        sim.run()
        row = sim.monitors()
        assert abs(row["matrix_mass_error"]) < 1e-12
        assert row["matrix_inflow"] < 0          # the column drains
        errs.append(abs(row["energy_balance_error"]))
    assert errs[0] < 0.05
    assert 1.6 < errs[0] / errs[1] < 2.4, errs


def test_a_checkpointed_and_restored_run_continues_bit_identically(tmp_path):
    from fdem import checkpoint as ckpt
    sc = column(8, **{"time.end_time": 0.01})
    full = Simulation(sc)
    full.run(steps=600)
    half = Simulation(sc)
    half.run(steps=300)
    path = tmp_path / "c.npz"
    path.write_bytes(ckpt.checkpoint_bytes(half))
    again, _ = ckpt.simulation_from(str(path))
    again.run(steps=300)
    assert np.array_equal(full.effect("matrix_flow").pore_p, again.effect("matrix_flow").pore_p)
    assert np.array_equal(full.node_x, again.node_x)


def test_a_scene_without_permeability_builds_no_matrix():
    sim = Simulation(column(4, **{"materials.rock.permeability": None, "hydraulic_bc": [], "fluid": None,
                                  "materials.rock.biot_modulus": None, "time.end_time": 1e-4}))
    assert "matrix_flow" not in sim.effect_names and not hasattr(sim, "pore_p")
    assert "pore_pressure" not in sim.fields()


def test_pore_pressure_history_and_probe():
    sim = Simulation(column(4, **{"output.probes": [{"name": "base", "point": [0.0, 0.0]}], "time.end_time": 1e-3}))
    sim.run()
    row = sim.monitors()
    v = int(np.argmin(np.linalg.norm(sim.mesh.points, axis=1)))        # the vertex at the base's corner
    assert row["p_base"] == float(sim.effect("matrix_flow").pore_p[v])
    assert row["max_pore_pressure"] >= row["p_base"] > 0


@pytest.mark.parametrize("changes, key", [
    ({"fluid": None, "hydraulic_bc": []}, "fluid"),
    ({"materials.rock.biot_modulus": None}, "materials.rock.biot_modulus"),
    ({"hydraulic_bc[0].type": "injection", "hydraulic_bc[0].rate": 1e-6}, "hydraulic_bc[0].type"),
    ({"time.mode": "quasi_static"}, "time.mode"),
    ({"fluid.leak_off": 1e-5}, "fluid.leak_off"),
    ({"effects": ["elasticity", "damping", "loads", "matrix_flow", "fluid_flow"]}, "effects"),
    ({"effects": ["elasticity", "damping", "loads"]}, "effects"),
    ({"materials.rock.biot_coefficient": 1.2}, "materials.rock.biot_coefficient"),
])
def test_scenes_a_permeable_matrix_cannot_run_are_refused_by_key(changes, key):
    with pytest.raises(SceneError) as e:
        column(4, **changes)
    assert e.value.key == key, str(e.value)


def test_an_initial_pore_pressure_is_the_datum_the_triangles_feel_changes_from():
    """p0 = 2 MPa everywhere and on the drained top: the same consolidation as p0 = 0, shifted by p0 (the in-situ
    stresses are total, so p0 alone moves nothing)."""
    runs = []
    for p0 in (0.0, 2e6):
        sim = Simulation(column(8, **{"in_situ_stress.pore_pressure": p0, "hydraulic_bc[0].value": p0,
                                      "time.end_time": 0.01}))
        sim.run()
        runs.append(sim)
    a, b = runs
    assert np.allclose(b.effect("matrix_flow").pore_p - 2e6, a.effect("matrix_flow").pore_p, rtol=0, atol=1e-6 * 1e6)
    assert np.allclose(b.node_x, a.node_x, rtol=0, atol=1e-12)


def test_a_plate_moves_as_one_and_spreads_a_load_given_on_part_of_it():
    """A confined block (rollers on the sides, fixed base) under a plate loaded by a traction on its left half only:
    every plate node moves alike, and the plate settles as under the same total force spread evenly,
    F H / (W m_d) with m_d = E (1 - nu) / ((1 + nu)(1 - 2 nu)). Dry (no permeability), nu = 0.31."""
    E, nu, W, H, t = 2e9, 0.31, 0.5, 1.0, 1e6
    scene = {
        "geometry": {"mesh_size": 0.125, "structured": True, "grid": [4, 8],
                     "rectangles": [{"name": "block", "corner": [0.0, 0.0], "size": [W, H], "material": "rock"}]},
        "model": {"continuous": True, "global_damping": 2000.0},
        "materials": {"rock": {"density": 2000.0, "youngs_modulus": E, "poisson_ratio": nu}},
        "boundaries": [{"name": "top_left", "box": [-0.01, H - 0.01, 0.5 * W + 0.01, H + 0.01]}],
        "mechanical_bc": [{"boundary": "left", "type": "fixed", "components": ["x"]},
                          {"boundary": "right", "type": "fixed", "components": ["x"]},
                          {"boundary": "bottom", "type": "fixed", "components": ["y"]},
                          {"boundary": "top", "type": "plate", "components": ["y"]},
                          {"boundary": "top_left", "type": "traction", "value": [0.0, -t]}],
        "time": {"end_time": 0.03}, "output": {"interval": 1000}}
    sim = Simulation(scene)
    sim.run()
    top = np.flatnonzero(np.isclose(sim.model.node_x0[:, 1], H))
    u = sim.node_x[top, 1] - sim.model.node_x0[top, 1]
    assert np.ptp(u) <= 1e-12 * np.abs(u).max()
    m_d = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
    assert -u.mean() == pytest.approx(0.5 * W * t * H / (W * m_d), rel=1e-3)
    bad = dict(scene, mechanical_bc=scene["mechanical_bc"] + [{"boundary": "top", "type": "fixed", "components": ["y"]}])
    with pytest.raises(SceneError) as e:
        Simulation(bad)
    assert e.value.key == "mechanical_bc[3].components"


def test_the_radial_diffusion_reference_meets_its_small_time_limit_and_converges_in_its_terms():
    """The Stehfest inversion of verification/analytical/poroelastic.py against the early-time expansion
    p / p_w = sqrt(a / r) erfc((r - a) / (2 sqrt(c t))) (Carslaw & Jaeger 13.3), which holds while sqrt(c t) << a."""
    from scipy.special import erfc
    from verification.analytical.poroelastic import radial_diffusion_pressure
    a, c = 0.1, 0.5
    t = 1e-3 * a * a / c
    r = a * np.array([1.0, 1.02, 1.05, 1.1])
    assert np.allclose(radial_diffusion_pressure(r, t, a, c, 1.0), np.sqrt(a / r) * erfc((r - a) / (2 * np.sqrt(c * t))),
                       atol=2e-3)
    later = a * a / c
    p14, p18 = (radial_diffusion_pressure(np.array([0.2]), later, a, c, 1.0, n) for n in (14, 18))
    assert abs(p14 - p18) < 1e-4
