"""What one call of a parallel Numba kernel costs before it computes anything, on one and on two threads (a
benchmark script: it prints figures).

    .venv/bin/python scripts/parfor_launch.py

A `prange` sum over ten elements, called 20,000 times in a row per thread count (the fastest of five rounds): the
dispatch from Python and the threading layer's launch and join. fdem's solid step calls three such kernels (the
triangles, the joints, the node update), so three launches are a fixed cost per step beside the work that divides
between the threads. Then the same for fdem's whole step on the bench's block at h = 0.1 m (128 triangles, 177
joints), its right edge held still instead of pulled so that it stays intact through the rounds: its work is next to nothing, so its time is the step's fixed cost (the launches and the Python between the
kernels). Prints microseconds per call and per step, the threading layer, the commit, machine and date.
"""
import os
import sys
import time

import numba
import numpy as np
from numba import njit, prange

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from fdem.provenance import record                  # noqa: E402

CALLS, ROUNDS = 20000, 9


@njit(parallel=True)
def _tiny_sum(a):
    s = 0.0
    for i in prange(a.shape[0]):
        s += a[i]
    return s


def main():
    prov = record("scripts/parfor_launch.py")
    a = np.ones(10)
    _tiny_sum(a)
    print(f"threading layer {numba.threading_layer()}, {numba.config.NUMBA_NUM_THREADS} threads available")
    for n in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)}):
        numba.set_num_threads(n)
        _tiny_sum(a)
        best = float("inf")
        for _ in range(ROUNDS):
            t0 = time.perf_counter()
            for _ in range(CALLS):
                _tiny_sum(a)
            best = min(best, (time.perf_counter() - t0) / CALLS)
        print(f"  {n} thread{'s' if n > 1 else ''}: {1e6 * best:.2f} us a call (the fastest of {ROUNDS} rounds of "
              f"{CALLS:,})")
    from fdem.bench import block_scene
    from fdem.simulation import Simulation
    sim = Simulation(block_scene(0.1).with_changes({"mechanical_bc[1].value": [0.0, 0.0]}))
    sim.run(steps=100)
    steps = CALLS // 10
    times = {1: [], 2: []} if numba.config.NUMBA_NUM_THREADS >= 2 else {1: []}
    for _ in range(ROUNDS):           # the thread counts alternate, so that a slow spell of the host hits both
        for n in times:
            numba.set_num_threads(n)
            sim.run(steps=20)
            t0 = time.perf_counter()
            sim.run(steps=steps)
            times[n].append((time.perf_counter() - t0) / steps)
    broken = int(sim.effect("cohesion").broken.sum())
    for n, ts in times.items():
        print(f"  fdem's step, {sim.model.n_triangles} triangles and {sim.model.n_joints} joints ({broken} broken), "
              f"{n} thread{'s' if n > 1 else ''}: {1e6 * float(np.median(ts)):.1f} us a step (median of {ROUNDS} "
              f"rounds of {steps:,}; fastest {1e6 * min(ts):.1f})")
    print(f"commit {prov['commit'][:7]}{' (dirty)' if prov['dirty'] else ''}, {prov['machine']}, {prov['date'][:10]}")


if __name__ == "__main__":
    main()
