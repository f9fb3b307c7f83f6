"""The implicit fluid step's cost per solid step, for a before/after comparison run back to back (docs/performance.md,
"the coupled family"):
    .venv/bin/python scripts/implicit_step.py
One thread. The 3k network block of `fdem bench --coupled` (network_3k_implicit: 100 steps timed after 20) and
examples/kgd_toughness.toml (3,000 steps timed after 200); prints ms per step, the network's size, and a digest of
the network block's pressures after 300 steps, so that two commits can be compared for the same results too.
"""
import hashlib
import os
import sys
import time

import numba

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)


def timed(sim, warm, steps):
    for _ in range(warm):
        sim.step()
    t = time.perf_counter()
    for _ in range(steps):
        sim.step()
    return (time.perf_counter() - t) / steps * 1e3


def main():
    numba.set_num_threads(1)
    from fdem.bench import coupled
    from fdem.scene import load_scene
    from fdem.simulation import Simulation
    sim = Simulation(coupled.network_scene(coupled.NETWORK[0][1], "implicit"))
    coupled.fill_network(sim)
    ms = timed(sim, 20, 100)
    fl = sim.effect("fluid_flow")
    for _ in range(180):
        sim.step()
    digest = hashlib.sha1(fl.p.round(3).tobytes()).hexdigest()[:12]
    print(f"network_3k_implicit: {ms:.3f} ms a step ({len(fl.net_nodes)} network nodes); pressures after 300 steps, "
          f"rounded to 1 mPa: sha1 {digest}")
    sim = Simulation(load_scene(os.path.join(ROOT, "examples", "kgd_toughness.toml")))
    ms = timed(sim, 200, 3000)
    print(f"kgd_toughness.toml: {ms:.3f} ms a step ({len(sim.effect('fluid_flow').net_nodes)} network nodes)")


if __name__ == "__main__":
    main()
