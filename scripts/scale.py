"""Scale figures (issue #26, item 5), the table of docs/performance.md, measured:
    .venv/bin/python scripts/scale.py [--only scale]
The bench's jointed block (fdem/bench) at about 2k, 40k, 250k and 1M triangles, dry (the intact block) and with fluid
(the coupled family's network block, explicit, fdem/bench/coupled.py), each in a process of its own on this machine's
two threads: the memory the Simulation holds per element (resident memory after it is built and stepped, less the
process's before it, over triangles + joints), and the wall time per step and per element-step (the median of five
blocks of 10 steps, after 2 steps that compile or load the kernels). Writes docs/data/scale.json with the commit, the
machine and the command, and the docs' blocks, as scripts/continuum_tables.py does.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
DATA = os.path.join(ROOT, "docs", "data", "scale.json")
SIZES = [("2k", 0.024), ("40k", 0.0054), ("250k", 0.00216), ("1M", 0.00108)]

ONE = r"""
import json, sys, time
import numpy as np
def rss_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
kind, h = sys.argv[1], float(sys.argv[2])
from fdem.bench import block_scene, coupled
from fdem.simulation import Simulation
base = rss_mb()
t0 = time.perf_counter()
if kind == "dry":
    sim = Simulation(block_scene(h))
else:
    sim = Simulation(coupled.network_scene(h, "explicit"))
    coupled.fill_network(sim)
build = time.perf_counter() - t0
for _ in range(2):
    sim.step()
blocks = []
for _ in range(5):
    t0 = time.perf_counter()
    for _ in range(10):
        sim.step()
    blocks.append((time.perf_counter() - t0) / 10)
ne = sim.model.n_triangles + sim.model.n_joints
step = float(np.median(blocks))
print(json.dumps({"triangles": sim.model.n_triangles, "elements": ne, "build_s": build, "step_s": step,
                  "ns_per_element_step": 1e9 * step / ne, "mb": rss_mb() - base}))
"""


def scale():
    rows = []
    for name, h in SIZES:
        for kind in ("dry", "fluid"):
            r = subprocess.run([sys.executable, "-c", ONE, kind, str(h)], capture_output=True, text=True, cwd=ROOT)
            if r.returncode != 0:
                raise RuntimeError(f"{name} {kind}: {r.stderr[-2000:]}")
            x = json.loads(r.stdout.strip().splitlines()[-1])
            rows.append([name, kind, f"{x['triangles']:,}", f"{x['elements']:,}", f"{x['build_s']:.1f}",
                         f"{1e3 * x['step_s']:.2f}", f"{x['ns_per_element_step']:.1f}",
                         f"{x['mb']:.0f}", f"{1e6 * x['mb'] / x['elements'] / 1e3:.2f}"])
            print(" | ".join(rows[-1]), flush=True)
    return {"header": ["block", "scene", "triangles", "elements", "set-up s", "ms per step", "ns / element-step",
                       "MB held", "kB per element"], "rows": rows}


if __name__ == "__main__":
    import continuum_tables
    sys.exit(continuum_tables.main(tables={"scale": scale}, data=DATA, command="python scripts/scale.py"))
