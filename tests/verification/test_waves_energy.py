"""Explicit dynamics: P-wave speed, energy conservation in free vibration, bit-for-bit repeatability."""
import math

import numba
import numpy as np
import pytest

import fdem
from fdem.scene import parse_scene
from verification.analytical import p_wave_speed

E, NU, RHO = 30e9, 0.25, 2700.0


def strip(pf_over_E, plane="strain", steps=100, v0=0.1, damping=0.0, velocity_bc=True, init_v=None, safety=0.8):
    d = {
        "geometry": {"mesh_size": 0.025, "structured": True,
                     "rectangles": [{"name": "s", "corner": [0.0, 0.0], "size": [2.0, 0.05], "material": "rock"}]},
        "materials": {"rock": {"density": RHO, "youngs_modulus": E, "poisson_ratio": NU, "pf": pf_over_E * E,
                               "breakable": False, "damping_ratio": damping}},
        "model": {"plane": plane, "joints": "nowhere"},
        "mechanical_bc": [{"boundary": "top", "type": "fixed", "components": ["y"]},
                          {"boundary": "bottom", "type": "fixed", "components": ["y"]}],
        "time": {"dt": "auto", "safety": safety, "steps": steps},
    }
    if velocity_bc:
        d["mechanical_bc"].append({"boundary": "left", "type": "velocity", "value": [v0, 0.0], "components": ["x"]})
    else:
        d["mechanical_bc"].append({"boundary": "left", "type": "fixed", "components": ["x"]})
    if init_v is not None:
        d["initial_velocity"] = [{"material": "rock", "value": init_v}]
    return parse_scene(d, "<strip>")


def front_time(sim, x_probe, v0, t_max):
    nodes = np.flatnonzero(np.abs(sim.model.node_x0[:, 0] - x_probe) < 1e-9)
    prev_t, prev_v = sim.time, 0.0
    while sim.time < t_max:
        sim.step()
        v = sim.node_v[nodes, 0].mean()
        if v >= 0.5 * v0:
            # linear interpolation of the crossing of v0/2
            return prev_t + (0.5 * v0 - prev_v) / (v - prev_v) * (sim.time - prev_t)
        prev_t, prev_v = sim.time, v
    raise AssertionError("front never arrived")


@pytest.mark.parametrize("plane", ["strain", "stress"])
def test_p_wave_speed_in_a_laterally_confined_strip(plane):
    """Uniaxial-strain step wave: the half-amplitude point of the front moves at c_p within 2% (pf = 1000 E,
    so the joints' compliance, about 0.05% in speed, is far below the tolerance)."""
    sim = fdem.Simulation(strip(1000.0, plane))
    c = p_wave_speed(E, NU, RHO, plane)
    t1 = front_time(sim, 0.5, 0.1, 2.0 / c)
    t2 = front_time(sim, 1.5, 0.1, 2.0 / c)
    assert 1.0 / (t2 - t1) == pytest.approx(c, rel=0.02)


def measured_speed(pf_over_E):
    sim = fdem.Simulation(strip(pf_over_E))
    c = p_wave_speed(E, NU, RHO)
    t1 = front_time(sim, 0.5, 0.1, 8.0 / c)
    t2 = front_time(sim, 1.5, 0.1, 8.0 / c)
    return 1.0 / (t2 - t1)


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
