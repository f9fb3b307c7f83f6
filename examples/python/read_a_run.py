"""Reading a finished run from Python: run Example 2 from its scene file into a run folder, then load the folder
with `fdem.load_run` and plot the probes' pressure over time and the last frame's pressure along the crack.

    .venv/bin/python examples/python/read_a_run.py --out DIR
"""
import argparse
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fdem  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--out", required=True, help="a folder for the run and the picture")
args = ap.parse_args()

run_dir = os.path.join(args.out, "example2")
if not os.path.exists(os.path.join(run_dir, "summary.json")):
    subprocess.run([sys.executable, "-m", "fdem", "run", os.path.join(HERE, "..", "example2_crack.toml"),
                    "--out", run_dir], check=True)

run = fdem.load_run(run_dir)
print(run)
t = run.time
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
for name in [k for k in run.history if k.startswith("p_")]:
    ax1.plot(t * 1e3, run.history[name] / 1e6, label=name[2:])
ax1.set_xlabel("time (ms)")
ax1.set_ylabel("fluid pressure (MPa)")
ax1.legend(title="probe at x (m)")
last = run.frame("fluid")
x, p = last.points[:, 0], last.point_data["fluid_pressure"]
order = np.argsort(x)
ax2.plot(x[order], p[order] / 1e6, "o-", ms=3)
ax2.set_xlabel("x along the crack (m)")
ax2.set_ylabel("fluid pressure (MPa)")
ax2.set_title(f"t = {run.frame_times('fluid')[-1] * 1e3:.3g} ms")
fig.tight_layout()
png = os.path.join(args.out, "example2_pressure.png")
fig.savefig(png, dpi=100)
print(f"{png}: the probes over {len(t)} history rows and the last of {len(run.frame_times('fluid'))} frames")
assert run.status == "completed" and run.history["p_x0.25"][-1] > run.history["p_x1"][-1] > 0
