"""A parameter sweep from Python: the paper's Example 2 (pressure diffusion along one crack) at three viscosities.

The scene file is loaded once; `Scene.with_changes` gives each variant, validated again as a file would be. Rigid
fracture flow is linear diffusion with D = Kw a^2 / (12 mu), so the pressure at mid-crack after a fixed time falls as
mu grows; the table shows it, with the diffusion time l^2 / D of each variant.

    .venv/bin/python examples/python/sweep_viscosity.py [--out DIR]
"""
import argparse
import os

import numpy as np

import fdem

HERE = os.path.dirname(os.path.abspath(__file__))

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--out", default=None, help="write the table here as sweep.csv")
args = ap.parse_args()

base = fdem.load_scene(os.path.join(HERE, "..", "example2_crack.toml"))
t_end = 1.0e-3                                      # s of simulated time, the same for every variant
rows = []
for mu in (0.5e-3, 1e-3, 2e-3):
    scene = base.with_changes({"fluid.viscosity": mu, "time.end_time": t_end})
    sim = fdem.Simulation(scene)
    sim.run()
    fl = sim.effect("fluid_flow")
    x = sim.mesh.points[fl.vertex, 0]
    p_mid = float(np.interp(0.5, np.sort(x), fl.p[np.argsort(x)]))
    a, Kw = scene["fluid"]["a0"], scene["fluid"]["bulk_modulus"]
    D = Kw * a * a / (12 * mu)
    rows.append((mu, D, 1.0 / D, sim.step_count, p_mid))

print(f"{'mu (Pa s)':>10} {'D (m^2/s)':>10} {'l^2/D (s)':>10} {'steps':>6} {'p(0.5 m) (MPa)':>15}")
for mu, D, tD, n, p in rows:
    print(f"{mu:10.2e} {D:10.4g} {tD:10.3e} {n:6d} {p / 1e6:15.4f}")
assert rows[0][4] > rows[1][4] > rows[2][4], "a more viscous fluid diffuses more slowly"
if args.out:
    os.makedirs(args.out, exist_ok=True)
    np.savetxt(os.path.join(args.out, "sweep.csv"), np.array(rows), delimiter=",",
               header="viscosity_Pa_s,diffusivity_m2_per_s,diffusion_time_s,steps,p_mid_Pa", comments="")
