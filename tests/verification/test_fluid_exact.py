"""Flow kernels against results that are exact for the discrete scheme (tolerances are rounding-level)."""
import math

import numpy as np
import pytest

import fdem
from fdem.errors import NumericalError
from fdem.steady import kirchhoff_solve
from tests.conftest import scene_from_text

CRACK = """
[geometry]
mesh_size = {h}
structured = true
rectangles = [{{ name = "band", corner = [0.0, 0.0], size = [{L}, 0.1], material = "rock" }}]
cracks = [{{ name = "crack", start = [0.0, 0.05], end = [{L}, 0.05] }}]
[materials.rock]
density = 2700.0
youngs_modulus = 30e9
poisson_ratio = 0.25
[model]
rigid = true
[fluid]
a0 = 3e-5
ares = 3e-5
amax = 3e-5
aperture = "fixed"
initial_saturation = {s0}
{extra}
[time]
dt = {dt}
steps = {steps}
check_dt = false
"""


def injection_scene(tmp_path, s0, Q, steps, dt="\"auto\"", p0=0.0):
    extra = f"""
initial_pressure = {p0}

[[hydraulic_bc]]
boundary = "crack"
type = "injection"
rate = {Q}
"""
    return scene_from_text(tmp_path, CRACK.format(h=0.05, L=0.05, s0=s0, extra=extra, dt=dt, steps=steps))


@pytest.mark.parametrize("p0", [0.0, 3e6])
def test_rigid_node_constant_inflow_pressure_is_linear(tmp_path, p0):
    """p(t) = p0 + Kw Q t / V for a filled rigid crack (fluid.initial_pressure = p0): the mass form makes this
    exact (1e-12 relative)."""
    Q = 1e-9
    sim = fdem.Simulation(injection_scene(tmp_path, 1.0, Q, 50, p0=p0))
    fl = sim.effect("fluid_flow")
    V = fl.V.sum()
    assert fl.p == pytest.approx(np.full_like(fl.p, p0), rel=1e-15)
    for _ in range(5):
        sim.run(steps=10)
        expect = p0 + fl.Kw * Q * sim.time / V
        assert fl.p == pytest.approx(np.full_like(fl.p, expect), rel=1e-12)
    assert abs(fl.mass_balance()[1]) < 1e-12


def test_empty_crack_fills_in_V_over_Q_at_zero_pressure(tmp_path):
    """s = Q t / V and p = 0 until t = V / Q; then the pressure rises (1e-9: n summed steps of rounding)."""
    Q = 7.5e-4
    sim = fdem.Simulation(injection_scene(tmp_path, 0.0, Q, 1, dt=1e-5))
    fl = sim.effect("fluid_flow")
    V = fl.V.sum()
    t_fill = V / Q
    n_fill = int(round(t_fill / sim.dt))
    sim.run(steps=n_fill // 2)
    assert (fl.p == 0).all()
    assert fl.s == pytest.approx(np.full_like(fl.s, Q * sim.time / V), rel=1e-9)
    sim.run(steps=n_fill - n_fill // 2 - 1)
    assert (fl.p == 0).all() and (fl.s < 1).all()
    sim.run(steps=2)
    assert (fl.s == 1).all() and (fl.p > 0).all()


INLET = """
[[boundaries]]
name = "inlet"
box = [-1e-6, 0.049, 1e-6, 0.051]
[[hydraulic_bc]]
boundary = "inlet"
type = "pressure"
value = {p}
"""


def test_fluid_step_above_the_stable_one_is_caught(tmp_path):
    """1.1 x Eq. 10 on a uniform chain is unstable (it is the FTCS limit); the guard names the step and node."""
    extra = INLET.format(p=9.5e6)
    scene = scene_from_text(tmp_path, CRACK.format(h=0.05, L=1.0, s0=1.0, extra=extra, dt='"auto"', steps=2000))
    probe = fdem.Simulation(scene)
    dt_f = probe.dt_stable
    stable = scene_from_text(tmp_path, CRACK.format(h=0.05, L=1.0, s0=1.0, extra=extra, dt=0.9 * dt_f, steps=2000), "s.toml")
    sim = fdem.Simulation(stable)
    sim.run()
    assert np.isfinite(sim.effect("fluid_flow").p).all() and sim.effect("fluid_flow").p.max() <= 9.5e6 * (1 + 1e-12)
    unstable = scene_from_text(tmp_path, CRACK.format(h=0.05, L=1.0, s0=1.0, extra=extra, dt=1.1 * dt_f, steps=2000), "u.toml")
    sim = fdem.Simulation(unstable)
    with pytest.raises(NumericalError) as e:
        sim.run()
    msg = str(e.value)
    assert "step" in msg and "fluid node" in msg and "stable step" in msg


def test_kirchhoff_series_parallel_and_loop_against_hand_solution():
    """Series pair, parallel pair and a loop: exact node pressures from Kirchhoff's law (1e-12)."""
    # series: 0 -(k=1)- 1 -(k=3)- 2, p0 = 4, p2 = 0 -> p1 = (1*4 + 3*0) / (1 + 3) = 1
    p = kirchhoff_solve(3, np.array([0, 1]), np.array([1, 2]), np.array([1.0, 3.0]), np.zeros(2),
                        np.array([True, False, True]), np.array([4.0, 0, 0]))
    assert p[1] == pytest.approx(1.0, rel=1e-12)
    # parallel: two paths 0-1 (k=1, k=2) then 1-2 (k=3): p1 = 3*4/(3+3) = 2
    p = kirchhoff_solve(3, np.array([0, 0, 1]), np.array([1, 1, 2]), np.array([1.0, 2.0, 3.0]), np.zeros(3),
                        np.array([True, False, True]), np.array([4.0, 0, 0]))
    assert p[1] == pytest.approx(2.0, rel=1e-12)
    # loop 1-2-3-1 hanging off 0 and drained at 3: symmetric, p1 from the loop's two branches
    f0 = np.array([0, 1, 2, 1, 3])
    f1 = np.array([1, 2, 3, 3, 4])
    k = np.ones(5)
    p = kirchhoff_solve(5, f0, f1, k, np.zeros(5), np.array([True, False, False, False, True]), np.array([1.0, 0, 0, 0, 0]))
    # hand solution: nodes 1,2,3 unknown; equations give p1 = 5/8, p2 = 3/8... solve directly
    A = np.array([[3, -1, -1], [-1, 2, -1], [-1, -1, 3]], float)
    b = np.array([1.0, 0, 0])
    assert p[1:4] == pytest.approx(np.linalg.solve(A, b), rel=1e-12)


def test_explicit_scheme_reaches_the_direct_steady_state(tmp_path):
    """Explicit stepping of a small jointed block (no gravity) converges to the sparse direct solve (1e-6)."""
    text = """
[geometry]
mesh_size = 0.25
structured = true
rectangles = [{ name = "b", corner = [0.0, 0.0], size = [1.0, 0.5], material = "rock" }]
[materials.rock]
density = 2700.0
youngs_modulus = 30e9
poisson_ratio = 0.25
[model]
rigid = true
[fluid]
a0 = 1e-4
ares = 1e-4
amax = 1e-4
aperture = "fixed"
flow_paths = "all_edges"
initial_saturation = 1.0
scheme = "SCHEME"
[[hydraulic_bc]]
boundary = "left"
type = "pressure"
value = 1e5
[[hydraulic_bc]]
boundary = "right"
type = "pressure"
value = 0.0
[time]
dt = "auto"
steps = 20000
"""
    direct = fdem.Simulation(scene_from_text(tmp_path, text.replace("SCHEME", "steady"), "d.toml"))
    direct.run()
    explicit = fdem.Simulation(scene_from_text(tmp_path, text.replace("SCHEME", "explicit"), "e.toml"))
    explicit.run()
    pd, pe = direct.effect("fluid_flow").p, explicit.effect("fluid_flow").p
    assert np.abs(pe - pd).max() < 1e-6 * 1e5
    qin, qout = explicit.flux_rates()
    assert qin == pytest.approx(direct.steady_result["inflow"], rel=1e-6)
    assert abs(explicit.effect("fluid_flow").mass_balance()[1]) < 1e-9
