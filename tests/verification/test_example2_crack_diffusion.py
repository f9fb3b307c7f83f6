"""Example 2: pressure diffusion in one rigid crack against the Carslaw-Jaeger series (Eq. 13)."""
import numpy as np
import pytest

import fdem
from fdem.scene import load_scene
from verification.analytical import carslaw_jaeger, crack_diffusion_time


def run_to(T_values, path, segments=20):
    scene = load_scene(path)
    scene.data["geometry"]["mesh_size"] = 1.0 / segments
    scene.data["geometry"]["grid"] = [float(segments), 2.0]
    sim = fdem.Simulation(scene)
    fl = sim.effect("fluid_flow")
    on = np.abs(sim.mesh.points[fl.vertex, 1] - 0.05) < 1e-9
    x = sim.mesh.points[fl.vertex[on], 0]
    out = []
    for T in T_values:
        t = crack_diffusion_time(T, 1.0, 3e-5, 2.2e9, 1e-3)
        n = int(round((t - sim.time) / sim.dt))
        sim.run(steps=n)
        T_done = 2.2e9 * (3e-5 ** 2 / 12e-3) * sim.time
        exact = carslaw_jaeger(1.0 - x, T_done)
        out.append(np.abs(fl.p[on] / 9.5e6 - exact).max())
    return out


def test_example2_within_one_percent_with_20_segments(examples_dir):
    """Issue #4: max |P/P0 error| <= 0.01 at T = 0.1, 0.3, 0.5 with 20 segments (the paper's mesh).

    0.01 is the issue's bound; the scheme's truncation error at 0.5 x the stable step is about 1e-3 here.
    """
    errs = run_to([0.1, 0.3, 0.5], f"{examples_dir}/example2_crack.toml", 20)
    assert max(errs) <= 0.01, errs


def test_example2_error_falls_under_refinement(examples_dir):
    """The error at T = 0.1 must fall from 10 to 40 segments (the scheme is second order in h at fixed dt/dt_f)."""
    e = [run_to([0.1], f"{examples_dir}/example2_crack.toml", n)[0] for n in (10, 20, 40)]
    assert e[0] > e[1] > e[2], e
    order = np.polyfit(np.log([1 / 10, 1 / 20, 1 / 40]), np.log(e), 1)[0]
    assert order > 1.5, (e, order)
