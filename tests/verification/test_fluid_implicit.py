"""The implicit (backward-Euler) fluid step: exact against a hand-built backward-Euler solve, exact filling of an
empty crack, long steps that stay bounded and reach the direct steady state, and the coupled result against
the explicit scheme converged in dt."""
import numpy as np
import pytest

import fdem
from tests.conftest import scene_from_text
from tests.verification.test_coupled_fluid import injected_crack
from tests.verification.test_fluid_exact import CRACK, INLET, injection_scene


def chain_scene(tmp_path, dt, steps, name="chain.toml"):
    scene = scene_from_text(tmp_path, CRACK.format(h=0.05, L=1.0, s0=1.0, extra=INLET.format(p=1e6), dt=dt, steps=steps), name)
    scene.data["fluid"]["scheme"] = "implicit"
    return scene


def test_one_step_is_the_backward_euler_solve(tmp_path):
    """A filled chain of 20 rigid cracks, inlet held at 1 MPa: one step at 50 x the explicit stable step equals
    (V/Kw + dt L) p = V/Kw p_old + dt b solved densely by hand (1e-10 relative: two direct solves)."""
    sim = fdem.Simulation(chain_scene(tmp_path, 1.0, 1))
    fl = sim.effect("fluid_flow")
    dt_explicit = float(fl.V[1] / (fl.Kw * fl.ksum[1]))
    sim.dt = 50 * dt_explicit
    order = np.argsort(sim.mesh.points[fl.vertex, 0])          # fluid nodes from the inlet along the chain
    k = fl.a0 ** 3 / (12 * fl.mu * fl.crack_length[0])
    V = fl.V[order]
    n = len(order)
    A = np.diag(V[1:] / fl.Kw)
    for i in range(1, n):
        for j in (i - 1, i + 1):
            if 0 <= j < n:
                A[i - 1, i - 1] += sim.dt * k
                if j >= 1:
                    A[i - 1, j - 1] -= sim.dt * k
    b = np.zeros(n - 1)
    b[0] = sim.dt * k * 1e6
    sim.run(steps=1)
    assert fl.p[order][1:] == pytest.approx(np.linalg.solve(A, b), rel=1e-10)
    assert abs(fl.mass_balance()[1]) < 1e-12


def test_long_steps_stay_bounded_and_reach_the_steady_state(tmp_path):
    """At 1000 x the explicit stable step the pressures obey the maximum principle at every step (the
    explicit scheme diverges above 1 x) and reach the linear steady profile p = 1 MPa (1 - x / L) within 1e-6."""
    probe = fdem.Simulation(chain_scene(tmp_path, 1.0, 1, "p.toml"))
    fl = probe.effect("fluid_flow")
    dt_explicit = float(fl.V[1] / (fl.Kw * fl.ksum[1]))
    scene = chain_scene(tmp_path, 1000 * dt_explicit, 1, "c.toml")
    scene.data["hydraulic_bc"].append({"boundary": "right", "type": "pressure", "value": 0.0, "rate": 0.0, "level": 0.0})
    sim = fdem.Simulation(scene)
    fl = sim.effect("fluid_flow")
    for _ in range(200):
        sim.run(steps=1)
        assert np.isfinite(fl.p).all() and fl.p.max() <= 1e6 * (1 + 1e-12) and fl.p.min() >= 0.0
    x = sim.mesh.points[fl.vertex, 0]
    assert np.abs(fl.p - 1e6 * (1 - x)).max() < 1e-6 * 1e6
    assert abs(fl.mass_balance()[1]) < 1e-9


def test_empty_crack_fills_at_zero_pressure_then_pressurises(tmp_path):
    """Injection into an empty rigid crack: p = 0 and s = Q t / V until t = V / Q (the unsaturated branch, Eq. 9),
    then p = Kw (Q t - V) / V (1e-9: summed rounding), the same as the explicit scheme gives exactly."""
    Q = 7.5e-4
    scene = injection_scene(tmp_path, 0.0, Q, 1, dt=1e-5)
    scene.data["fluid"]["scheme"] = "implicit"
    sim = fdem.Simulation(scene)
    fl = sim.effect("fluid_flow")
    V = fl.V.sum()
    n_fill = int(round(V / Q / sim.dt))
    sim.run(steps=n_fill // 2)
    assert (fl.p == 0).all()
    assert fl.s == pytest.approx(np.full_like(fl.s, Q * sim.time / V), rel=1e-9)
    sim.run(steps=n_fill - n_fill // 2 + 3)
    assert (fl.s == 1).all()
    assert fl.p == pytest.approx(np.full_like(fl.p, fl.Kw * (Q * sim.time - V) / V), rel=1e-9)
    assert abs(fl.mass_balance()[1]) < 1e-12


def test_coupled_implicit_at_the_solid_step_matches_explicit_converged_in_dt():
    """Injection into a pre-set crack in an elastic block (the sub-cycle test's scene). The explicit scheme's
    well pressure moves with the solid dt (30.5, 27.3, 26.6 kPa at dt, dt/4, dt/16: a first-order time error of
    the staggered coupling that the sub-cycle count does not remove); one implicit solve per solid step at dt gives the dt/16 value within 0.2%
    (what the two schemes share is the spatial discretisation; what is left is the explicit scheme's time error)."""
    def well_pressure(scheme, f):
        sc = injected_crack(0)
        sc.data["fluid"]["scheme"] = scheme
        probe = fdem.Simulation(injected_crack(0))
        sc.data["time"]["dt"] = probe.dt * f
        sc.data["time"]["steps"] = int(round(600 / f))
        sim = fdem.Simulation(sc)
        sim.run()
        fl = sim.effect("fluid_flow")
        assert abs(fl.mass_balance()[1]) < 1e-9
        return float(fl.p[fl.vertex_to_fluid[np.unique(sim.edges_named("well"))]].mean()), sim
    p_implicit, sim = well_pressure("implicit", 1.0)
    p_fine, _ = well_pressure("explicit", 1.0 / 16)
    assert sim.effect("fluid_flow").subcycles_used == 1
    assert p_implicit == pytest.approx(p_fine, rel=2e-3)
