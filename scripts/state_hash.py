"""Step a scene and print a digest of its state, to show that a change leaves a run the same to the bit, and the
stepping time (a benchmark script: it prints figures).

    .venv/bin/python scripts/state_hash.py SCENE STEPS      # run in a checkout of each commit, from its root

Prints the digest (SHA-1 of the nodes' positions and velocities, the joints' damage and the fluid's pressures where
there is a fluid), the joints that have softened, the stepping seconds (set-up and the first, JIT, step apart), the
commit, machine and date.
"""
import hashlib
import os
import sys
import time

import numpy as np

# the checkout this script is in, not the one an editable install points to: the comparison runs it in two
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from fdem.provenance import record                  # noqa: E402
from fdem.scene import load_scene                   # noqa: E402
from fdem.simulation import Simulation              # noqa: E402


def main(path, steps):
    sim = Simulation(load_scene(path))
    sim.step()
    t0 = time.perf_counter()
    sim.run(steps=steps - 1)
    wall = time.perf_counter() - t0
    coh = sim.effect("cohesion") if sim.has("cohesion") else None
    digest = hashlib.sha1()
    for a in (sim.node_x, sim.node_v, coh.damage if coh is not None else np.zeros(0),
              sim.effect("fluid_flow").p if sim.has("fluid_flow") else np.zeros(0)):
        digest.update(np.ascontiguousarray(a).tobytes())
    softened = int((coh.damage.max(axis=1) > 0.0).sum()) if coh is not None else 0
    prov = record(f"scripts/state_hash.py {path} {steps}")
    print(f"{path}, {steps} steps: state {digest.hexdigest()[:16]}, {softened} joints softened, stepping {wall:.1f} s")
    print(f"commit {prov['commit'][:7]}{' (dirty)' if prov['dirty'] else ''}, {prov['machine']}, {prov['date'][:10]}")


if __name__ == "__main__":
    if len(sys.argv) != 3 or not sys.argv[2].isdigit() or int(sys.argv[2]) < 1:
        sys.exit("usage: scripts/state_hash.py SCENE STEPS (a whole number of steps, 1 or more)")
    main(sys.argv[1], int(sys.argv[2]))
