"""Explicit dynamics: P-wave speed, energy conservation in free vibration, bit-for-bit repeatability."""
import math

import numba
import numpy as np
import pytest

import fdem
from fdem.scene import parse_scene
from verification.analytical import p_wave_speed
from verification.cases.wave_speed import E, NU, RHO, front_time, strip
from verification.cases.wave_speed import measured_speed as _measured_speed


@pytest.mark.parametrize("plane,joints", [("strain", True), ("stress", True), ("strain", False)])
def test_p_wave_speed_in_a_laterally_confined_strip(plane, joints):
    """Uniaxial-strain step wave: the half-amplitude point of the front moves at c_p within 2% (pf = 1000 E,
    so the joints' compliance, about 0.05% in speed, is far below the tolerance); also on the same mesh without
    joints (model.continuous), where only the CST lattice's dispersion remains."""
    sim = fdem.Simulation(strip(1000.0, plane, joints=joints))
    assert sim.has("cohesion") == joints
    c = p_wave_speed(E, NU, RHO, plane)
    t1 = front_time(sim, 0.5, 0.1, 2.0 / c)
    t2 = front_time(sim, 1.5, 0.1, 2.0 / c)
    assert 1.0 / (t2 - t1) == pytest.approx(c, rel=0.02)


def measured_speed(pf_over_E):
    return _measured_speed(pf_over_E)[0]


def test_joints_slow_the_wave_and_less_so_as_pf_grows():
    """The joint penalty adds compliance: the speed rises with pf/E towards c_p, and stays below the bound
    c_p sqrt(pf / (E + pf)) of one joint in series per cell (DESIGN 7; measured figures in docs/solid-verification.md)."""
    c = p_wave_speed(E, NU, RHO)
    speeds = [measured_speed(r) for r in (1.0, 10.0, 100.0)]
    assert speeds[0] < speeds[1] < speeds[2] < 1.01 * c
    for r, v in zip((1.0, 10.0, 100.0), speeds):
        assert v < c * math.sqrt(r / (1.0 + r)) * 1.01, (r, v / c)
    assert speeds[2] > 0.95 * c


def test_free_vibration_conserves_energy_over_10000_steps():
    """No damping: kinetic + strain + joint energy drifts by at most 0.5% over 10,000 steps.

    The kinetic energy is taken at the half step (central differences), so the sum oscillates by
    O(omega dt); at 0.4 of the stable step that oscillation is well inside the bound.
    """
    sim = fdem.Simulation(strip(10.0, velocity_bc=False, init_v=[0.2, 0.0], steps=10000, safety=0.4))
    def total():
        r = sim.monitors()
        # the held left end stops its nodes in the first step: that work is the reaction's, counted in external_work
        return r["kinetic_energy"] + r["elastic_energy"] + r["joint_work"] - r["external_work"]
    E0 = total()
    energies = []
    for _ in range(20):
        sim.run(steps=500)
        energies.append(total())
    drift = np.abs(np.array(energies) - E0).max() / E0
    assert drift < 0.005, drift
    assert sim.step_count == 10000


def test_results_repeat_bit_for_bit_at_a_fixed_thread_count():
    """Same scene, same threads: identical positions after a run with joints breaking and contact."""
    from fdem.scene import load_scene
    import os
    path = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "block_pull.toml")
    runs = []
    for _ in range(2):
        sim = fdem.Simulation(load_scene(path))
        sim.run(steps=600)
        runs.append(sim.node_x.copy())
    assert np.array_equal(runs[0], runs[1])
