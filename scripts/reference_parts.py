"""Where fdem's intact step and the reference loop (fdem/bench/reference.c) differ, part by part (a benchmark
script: it prints figures).

    .venv/bin/python scripts/reference_parts.py [H]       # H: the block's mesh size, default 0.0107 (10k triangles)

Builds the bench's intact block on one thread and times, in alternating blocks of 80 steps (the fastest of 10 each):
the reference's whole step and its three loops alone (the triangles, the joints, the node update: the reference
called with the other counts set to zero), and fdem's step split by its own clock (Simulation.kernel_seconds).
Prints ns per element-step (an element is a triangle or a joint) and the commit, machine and date.
"""
import sys
import time

import numba

numba.set_num_threads(1)

from fdem.bench import block_scene                                  # noqa: E402
from fdem.bench.reference import library, reference_arrays          # noqa: E402
from fdem.provenance import record                                  # noqa: E402
from fdem.simulation import Simulation                              # noqa: E402

STEPS, BLOCKS = 80, 10


def main(h):
    sim = Simulation(block_scene(h))
    sim.step()
    a0 = reference_arrays(sim)
    lib = library()
    ne = sim.model.n_triangles + sim.model.n_joints
    nt, nj, nn = a0["tri"].shape[0], a0["jn"].shape[0], a0["x"].shape[0]

    def ref(nt, nj, nn):
        # each call from the same state: a loop alone (the node update without fresh forces, say) would drift it
        a = {k: v.copy() for k, v in a0.items()}
        p = lambda k: a[k].ctypes.data
        t0 = time.perf_counter()
        lib.reference_run(STEPS, sim.dt, nn, p("x"), p("v"), p("f"), p("mass"), p("fixed"), p("vfix"), nt, p("tri"),
                          p("Dinv0"), p("lam"), p("mu"), p("stress"), nj, p("jn"), p("jh"), p("jmat"), p("law"),
                          p("dmg"), p("state"), p("work"), p("soft"), p("out"))
        return 1e9 * (time.perf_counter() - t0) / (STEPS * ne)

    best = {}
    for _ in range(BLOCKS):
        for name, counts in (("reference step", (nt, nj, nn)), ("reference triangles", (nt, 0, 0)),
                             ("reference joints", (0, nj, 0)), ("reference node update", (0, 0, nn))):
            best[name] = min(best.get(name, float("inf")), ref(*counts))
        sim.kernel_seconds = {}
        t0 = time.perf_counter()
        for _ in range(STEPS):
            sim.step()
        wall = 1e9 * (time.perf_counter() - t0) / (STEPS * ne)
        if wall < best.get("fdem step", float("inf")):
            best["fdem step"] = wall
            ks = {k: 1e9 * v / (STEPS * ne) for k, v in sim.kernel_seconds.items()}
            best["fdem triangles"] = ks.get("elasticity", 0.0)
            best["fdem joints"] = ks.get("cohesion", 0.0)
            best["fdem node update, contact, loads"] = ks.get("node_update", 0.0) + ks.get("contact", 0.0) + \
                ks.get("loads", 0.0)
    prov = record("scripts/reference_parts.py" + (f" {h}" if h != 0.0107 else ""))
    print(f"{sim.model.n_triangles} triangles, {sim.model.n_joints} joints, one thread; ns per element-step, the "
          f"fastest of {BLOCKS} blocks of {STEPS} steps")
    for name, v in best.items():
        print(f"  {name:<36s}{v:8.1f}")
    print(f"  fdem / reference: {best['fdem step'] / best['reference step']:.2f}")
    print(f"commit {prov['commit'][:7]}{' (dirty)' if prov['dirty'] else ''}, {prov['machine']}, {prov['date'][:10]}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 0.0107)
