"""The permeable matrix's cost per step, for a before/after comparison run back to back (docs/performance.md):
    .venv/bin/python scripts/permeable_step.py
One thread. The block_10k_permeable scene of `fdem bench` (10,196 triangles, every joint in the matrix): 200 steps
timed after 20, the wall time per step and each part's (the simulation's kernel timers), and a digest of the pore
pressure after them (rounded to 1 mPa), so that two commits can be compared for the same results too.
"""
import hashlib
import os
import sys
import time

import numba

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    numba.set_num_threads(1)
    from fdem.bench import block_scene
    from fdem.simulation import Simulation
    sim = Simulation(block_scene(0.0099, permeable=True))
    for _ in range(20):
        sim.step()
    sim.kernel_seconds = {}
    t = time.perf_counter()
    for _ in range(200):
        sim.step()
    ms = (time.perf_counter() - t) / 200 * 1e3
    parts = ", ".join(f"{k} {v / 200 * 1e3:.3f}" for k, v in sim.kernel_seconds.items() if v > 1e-4)
    q = sim.effect("matrix_flow").pore_q
    print(f"block_10k_permeable: {ms:.3f} ms a step ({parts} ms); pore pressure after 220 steps rounded to 1 mPa: "
          f"sha1 {hashlib.sha1(q.round(3).tobytes()).hexdigest()[:12]}")


if __name__ == "__main__":
    main()
