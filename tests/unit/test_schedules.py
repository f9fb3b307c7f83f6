"""Loading in physical units (docs/scene-format.md, Schedules): rates per second, (time, value) tables, shut-in, and
output at times. Expectations are computed by hand or by an independent quadrature, never by fdem.schedule."""
import math

import numpy as np
import pytest

import fdem
from fdem.errors import SceneError
from fdem.schedule import Schedule
from tests.conftest import scene_from_text
from tests.verification.test_fluid_exact import CRACK

ROWS = [[0.0, 0.0], [2.0, 4.0], [3.0, 4.0], [3.0, -1.0], [5.0, 1.0]]


def hand_value(t):
    """The table ROWS by hand: 0 -> 4 linearly on [0, 2], 4 on [2, 3), a jump to -1 at 3, -1 -> 1 on [3, 5], 1 after."""
    if t < 0:
        return 0.0
    if t <= 2:
        return 2.0 * t
    if t < 3:
        return 4.0
    if t <= 5:
        return -1.0 + (t - 3.0)
    return 1.0


def test_table_values_and_jumps():
    s = Schedule(table=ROWS)
    for t in (-1.0, 0.0, 0.5, 2.0, 2.5, 2.999, 3.0, 4.2, 5.0, 9.0):
        assert s.at(t)[0] == pytest.approx(hand_value(t), abs=1e-12), t


def hand_mean(t0, t1, n=2000):
    """The average of hand_value over [t0, t1] by the midpoint rule on each piece between the table's times (exact
    to rounding on linear pieces, so the reference has no quadrature error of its own)."""
    cuts = [t0] + [c for c in (0.0, 2.0, 3.0, 5.0) if t0 < c < t1] + [t1]
    total = 0.0
    for a, b in zip(cuts[:-1], cuts[1:]):
        ts = a + (np.arange(n) + 0.5) * (b - a) / n
        total += np.mean([hand_value(t) for t in ts]) * (b - a)
    return total / (t1 - t0)


def test_table_mean_is_the_exact_average():
    """mean(t0, t1) against the piecewise midpoint average of the hand-written function."""
    s = Schedule(table=ROWS)
    for t0, t1 in ((0.0, 1.0), (1.5, 2.5), (2.9, 3.1), (0.0, 7.0), (4.0, 4.0 + 1e-3), (6.0, 8.0)):
        expect = hand_mean(t0, t1)
        assert s.mean(t0, t1)[0] == pytest.approx(expect, abs=1e-6 * max(1.0, abs(expect))), (t0, t1)
    # the whole table by hand: 4 + 4 + (integral of -1 -> 1 over 2 s = 0) + 2 x 1
    assert s.integral(7.0)[0] == pytest.approx(10.0, rel=1e-15)


def test_a_ramp_is_per_second():
    s = Schedule(value=[2.0], rate=3.0)
    assert s.at(0.5)[0] == 3.5 and s.mean(1.0, 3.0)[0] == pytest.approx(2.0 + 3.0 * 2.0, rel=1e-15)


def crack(extra, dt, steps):
    """A filled rigid 0.5 m crack (tests/verification/test_fluid_exact.py's template) with `extra` and the time."""
    return CRACK.format(h=0.05, L=0.5, s0=1.0, extra=extra, dt=dt, steps=steps)


def test_scheduled_injection_with_shut_in_injects_exactly_its_integral(tmp_path):
    """Q rises from 0 to Q0 by t1, holds, is shut in at t2 and switched on again at half rate at t3: the injected
    volume after T is 0.5 Q0 t1 + Q0 (t2 - t1) + 0.5 Q0 (T - t3) (by hand), to rounding, with the steps falling
    anywhere in the table's rows; and the network holds all of it (the mass balance)."""
    Q0, t1, t2, t3 = 2e-9, 1.3e-4, 3.1e-4, 4.05e-4
    text = crack(f"""
[[hydraulic_bc]]
boundary = "crack"
type = "injection"
schedule = [[0.0, 0.0], [{t1}, {Q0}], [{t2}, {Q0}], [{t2}, 0.0], [{t3}, 0.0], [{t3}, {Q0 / 2}]]
""", 7.3e-6, 80)
    sim = fdem.Simulation(scene_from_text(tmp_path, text))
    sim.run()
    T = sim.time
    assert T > t3
    expect = 0.5 * Q0 * t1 + Q0 * (t2 - t1) + 0.5 * Q0 * (T - t3)
    fl = sim.effect("fluid_flow")
    assert fl.injected == pytest.approx(expect, rel=1e-12)
    stored, err = fl.mass_balance()
    assert abs(err) < 1e-9


def test_a_hydraulic_ramp_is_per_second_whatever_the_step(tmp_path):
    """The boundary pressure after the same simulated time is the same at two time steps (per-step rates were not)."""
    ps = []
    for dt, steps in ((2e-6, 50), (1e-6, 100)):
        text = crack("""
[[hydraulic_bc]]
boundary = "left"
type = "ramp"
value = 1e5
pressure_rate = 2e9
""", dt, steps)
        sim = fdem.Simulation(scene_from_text(tmp_path, text, name=f"r{steps}.toml"))
        sim.run()
        fl = sim.effect("fluid_flow")
        fl.apply_boundaries(sim, sim.time)
        ps.append(fl.bc_p[fl.bc_kind == 1].max())
    assert ps[0] == pytest.approx(1e5 + 2e9 * 1e-4, rel=1e-9) and ps[1] == pytest.approx(ps[0], rel=1e-9)


BLOCK = """
[geometry]
mesh_size = 0.25
rectangles = [{{ name = "block", corner = [0.0, 0.0], size = [1.0, 0.5], material = "rock" }}]
[materials.rock]
density = 2500.0
youngs_modulus = 20e9
poisson_ratio = 0.2
[model]
joints = "nowhere"
[[mechanical_bc]]
boundary = "left"
type = "fixed"
{bc}
[time]
dt = 1e-6
steps = {steps}
{output}
"""


def test_a_velocity_schedule_moves_the_boundary_by_its_integral(tmp_path):
    """v_x on the right edge: 0 -> 0.2 m/s on [0, 40 us], held, stopped at 70 us; after 100 steps of 1 us the edge
    has moved 0.5 x 0.2 x 40e-6 + 0.2 x 30e-6 = 1e-5 m (by hand), exactly to rounding."""
    bc = """[[mechanical_bc]]
boundary = "right"
type = "velocity"
components = ["x"]
schedule = [[0.0, 0.0, 0.0], [4e-5, 0.2, 0.0], [7e-5, 0.2, 0.0], [7e-5, 0.0, 0.0]]"""
    sim = fdem.Simulation(scene_from_text(tmp_path, BLOCK.format(bc=bc, steps=100, output="")))
    m = sim.model
    right = np.isclose(m.node_x0[:, 0], 1.0)
    sim.run()
    ux = sim.node_x[right, 0] - m.node_x0[right, 0]
    assert ux == pytest.approx(np.full(right.sum(), 1e-5), rel=1e-9)


def test_a_traction_schedule_follows_its_table(tmp_path):
    bc = """[[mechanical_bc]]
boundary = "right"
type = "traction"
schedule = [[0.0, 0.0, 0.0], [1e-4, 3e6, 0.0]]"""
    sim = fdem.Simulation(scene_from_text(tmp_path, BLOCK.format(bc=bc, steps=30, output="")))
    sim.run()
    sim.node_fext[:] = 0.0
    sim.effect("loads").solid_forces(sim)
    # the total force on the 0.5 m edge at t = 30 us: 0.5 m x 3e6 Pa x 0.3
    assert sim.node_fext[:, 0].sum() == pytest.approx(0.5 * 3e6 * 0.3, rel=1e-9)


def test_output_at_times_and_time_intervals(tmp_path):
    out = "[output]\ntimes = [1.05e-5, 3e-5, 3.2e-5]\ntime_interval = 2.5e-5\npictures = false"
    sim = fdem.Simulation(scene_from_text(tmp_path, BLOCK.format(bc="", steps=60, output=out)))
    assert sim.scene["output"]["interval"] == 0
    steps = []
    real = sim._output_time_reached

    def spy():
        hit = real()
        if hit:
            steps.append(sim.step_count)
        return hit
    sim._output_time_reached = spy
    sim.run()
    # first steps at or past 1.05e-5 (11), 2.5e-5 (25), 3e-5 (30), 3.2e-5 (32), 5e-5 (50), with dt = 1 us
    assert steps == [11, 25, 30, 32, 50]


@pytest.mark.parametrize("bad, expect", [
    ('[[mechanical_bc]]\nboundary = "right"\ntype = "pressure"\nvalue = [1e6]\nrate = 5.0', "pressure_rate = 5e+06 Pa/s"),
    ('[[mechanical_bc]]\nboundary = "right"\ntype = "velocity"\nschedule = [[0.0, 1.0]]', "3 numbers [t, values]"),
    ('[[mechanical_bc]]\nboundary = "right"\ntype = "velocity"\nvalue = [1.0, 0.0]\nschedule = [[0.0, 1.0, 0.0]]', "no value"),
    ('[[mechanical_bc]]\nboundary = "right"\ntype = "traction"\nschedule = [[1.0, 1.0, 0.0], [0.5, 1.0, 0.0]]', "non-decreasing"),
    ('[[mechanical_bc]]\nboundary = "right"\ntype = "fixed"\nschedule = [[0.0, 1.0]]', "no schedule for type 'fixed'"),
])
def test_bad_rates_and_schedules_are_refused(tmp_path, bad, expect):
    with pytest.raises(SceneError) as e:
        scene_from_text(tmp_path, BLOCK.format(bc=bad, steps=10, output=""))
    assert expect in str(e.value)


def test_a_scheduled_scene_resolves_to_itself(tmp_path):
    bc = """[[mechanical_bc]]
boundary = "right"
type = "velocity"
components = ["x"]
schedule = [[0.0, 0.0, 0.0], [4e-5, 0.2, 0.0]]"""
    scene = scene_from_text(tmp_path, BLOCK.format(bc=bc, steps=10, output=""))
    again = scene_from_text(tmp_path, scene.to_toml(), name="again.toml")
    assert again.to_toml() == scene.to_toml()
    assert math.isclose(again["mechanical_bc"][1]["schedule"][1][1], 0.2)
