"""Peak resident memory per triangle of a fractured, fluid-filled jointed scene, for fdem.estimate.BYTES_PER_TRIANGLE.

Runs Example 3 at two mesh sizes, each in a fresh process (build, then 50 steps), and prints the peak resident set
of each and the slope between them (bytes per triangle: the JIT's fixed cost cancels). Usage:
    .venv/bin/python scripts/measure_memory.py [h_coarse h_fine]
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHILD = r"""
import resource, sys, json
sys.path.insert(0, {root!r})
from fdem.scene import load_scene
from fdem.simulation import Simulation
import tomllib
from fdem.scene import parse_scene
raw = tomllib.load(open({scene!r}, "rb"))
raw["geometry"]["mesh_size"] = {h}
sim = Simulation(parse_scene(raw, {scene!r}))
sim.run(steps=50)
print(json.dumps({{"triangles": sim.model.n_triangles, "joints": sim.model.n_joints,
                  "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}}))
"""


def measure(h):
    scene = os.path.join(ROOT, "examples", "example3_network.toml")
    r = subprocess.run([sys.executable, "-c", CHILD.format(root=ROOT, scene=scene, h=h)], capture_output=True, text=True)
    if r.returncode:
        sys.exit(r.stderr)
    return json.loads(r.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    hs = [float(x) for x in sys.argv[1:3]] or [0.12, 0.03]
    a, b = measure(hs[0]), measure(hs[1])
    for h, m in zip(hs, (a, b)):
        print(f"h = {h} m: {m['triangles']} triangles, {m['joints']} joints, peak RSS {m['peak_rss_bytes'] / 2 ** 20:.0f} MiB")
    slope = (b["peak_rss_bytes"] - a["peak_rss_bytes"]) / (b["triangles"] - a["triangles"])
    print(f"bytes per triangle (slope): {slope:.0f}")
