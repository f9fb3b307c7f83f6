"""`fdem bench`: cost of the solid kernels per element-step on a named family of scenes.

Scenes: a 1.0 m x 0.5 m jointed block (E = 30 GPa, nu = 0.25, rho = 2700), left edge fixed, right edge
pulled slowly, at about 2k, 10k and 40k triangles, plus a fragmenting case (half the joints broken, so
contact is busy) and a permeable case (the 10k block as a poroelastic matrix, `matrix_flow`, drained on its left
edge: the matrix's cost is its own column). Each runs on 1 and 2 threads. Timing excludes set-up and the first (JIT) step; the steps run in
five blocks and the figures are the fastest block's (the median block's is recorded too).
"""
from __future__ import annotations

import json
import resource
import sys
import time

import numba
import numpy as np

from .scene import parse_scene
from .simulation import Simulation

BLOCKS = 5       # timed blocks per scene and thread count
FAMILY = [("block_2k", 0.024, False), ("block_10k", 0.0107, False), ("block_40k", 0.0054, False),
          ("block_10k_fragmenting", 0.0107, True), ("block_10k_permeable", 0.0107, False)]
# the permeable block's matrix: a sandstone-like k = 1e-15 m^2, alpha = 0.8, M = 10 GPa, water
PERMEABLE = {"permeability": 1e-15, "biot_coefficient": 0.8, "biot_modulus": 10e9}


def block_scene(h, permeable=False):
    raw = {
        "scene": {"name": f"bench_block_h{h}"},
        "geometry": {"mesh_size": h, "rectangles": [{"name": "block", "corner": [0.0, 0.0], "size": [1.0, 0.5], "material": "rock"}]},
        "materials": {"rock": {"density": 2700.0, "youngs_modulus": 30e9, "poisson_ratio": 0.25, "tensile_strength": 5e6,
                               "cohesion": 20e6, "GI": 50.0, "GII": 200.0}},
        "mechanical_bc": [{"boundary": "left", "type": "fixed", "components": ["x"]},
                          {"boundary": "right", "type": "velocity", "value": [0.01, 0.0], "components": ["x"]}],
        "time": {"dt": "auto", "steps": 10},
        "output": {"pictures": False},
    }
    if permeable:
        raw["materials"]["rock"].update(PERMEABLE)
        raw["fluid"] = {"viscosity": 1e-3}
        raw["hydraulic_bc"] = [{"boundary": "left", "type": "pressure", "value": 0.0}]
    return parse_scene(raw, "<bench>")


def fragment(sim, seed=0):
    """The fragmenting case: break half the joints of sim at random and shake the pieces (normal speeds of 0.05 m/s)
    so that contact is busy."""
    coh = sim.effect("cohesion")
    rng = np.random.default_rng(seed)
    js = np.flatnonzero(rng.random(sim.model.n_joints) < 0.5)
    coh.break_joints(sim, js)
    sim.node_v[:] = rng.normal(0.0, 0.05, sim.node_v.shape)


def time_scene(name, h, fragmenting, threads, steps):
    numba.set_num_threads(threads)
    sim = Simulation(block_scene(h, permeable=name.endswith("_permeable")))
    coh = sim.effect("cohesion")
    if fragmenting:
        fragment(sim)
    t0 = time.perf_counter()
    sim.step()
    jit_s = time.perf_counter() - t0
    co = sim.effect("contact") if sim.has("contact") else None
    # the steps in BLOCKS blocks; the figures are the fastest block's, as timeit does: on a shared machine the other
    # load only ever slows a block down (the median block is recorded beside it)
    per_block = max(1, steps // BLOCKS)
    blocks = []
    for _ in range(BLOCKS):
        sim.kernel_seconds = {}
        t0 = time.perf_counter()
        for _ in range(per_block):
            sim.step()
        blocks.append((time.perf_counter() - t0, sim.kernel_seconds))
    wall = sum(b[0] for b in blocks)
    best, ks = min(blocks, key=lambda b: b[0])
    median = sorted(b[0] for b in blocks)[len(blocks) // 2]
    steps = per_block * BLOCKS
    # the step's own clock, mapped to the kernel names of the issue (the clock calls are inside the wall time)
    parts = {"triangles": ks.get("elasticity", 0.0), "joints": ks.get("cohesion", 0.0), "contact": ks.get("contact", 0.0),
             "node_update": ks.get("node_update", 0.0) + ks.get("fluid_and_loads", 0.0),
             "matrix": ks.get("matrix_flow", 0.0)}
    nt, nj = sim.model.n_triangles, sim.model.n_joints
    ne = nt + nj
    return {"scene": name, "triangles": nt, "joints": nj, "threads": threads, "steps": steps, "wall_s": wall,
            "ns_per_element_step": 1e9 * best / (per_block * ne), "ns_per_triangle_step": 1e9 * best / (per_block * nt),
            "ns_per_element_step_median_block": 1e9 * median / (per_block * ne), "blocks": BLOCKS,
            "kernels": {k: 1e9 * v / (per_block * ne) for k, v in parts.items()}, "jit_s": jit_s,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "fragmenting": fragmenting, "contact_pairs": len(co.pairs) if co is not None else 0,
            "broken_joints": int(coh.broken.sum())}


def _row(r):
    k = r["kernels"]
    return (f"{r['scene']:<24s}{r['triangles']:>8d}{r['joints']:>8d}{r['threads']:>4d}{r['ns_per_element_step']:>14.1f}"
            f"{r['ns_per_triangle_step']:>13.1f}{k['triangles']:>7.1f}{k['joints']:>7.1f}{k['contact']:>8.1f}"
            f"{k['node_update']:>8.1f}{k.get('matrix', 0.0):>8.1f}{r['jit_s']:>7.2f}{r['peak_rss_mb']:>8.0f}")


HEADER = (f"{'scene':<24s}{'tri':>8s}{'joints':>8s}{'thr':>4s}{'ns/elem-step':>14s}{'ns/tri-step':>13s}"
          f"{'tri':>7s}{'joint':>7s}{'contact':>8s}{'update':>8s}{'matrix':>8s}{'jit s':>7s}{'RSS MB':>8s}")


def targets(records):
    """Lines with the figures issue #3 sets targets on, from the records (one per scene and thread count)."""
    ns = {(r["scene"], r["threads"]): r["ns_per_element_step"] for r in records}
    lines = []
    for t in sorted({r["threads"] for r in records}):
        if ("block_10k_fragmenting", t) in ns and ("block_10k", t) in ns:
            lines.append(f"fragmenting / intact 10k on {t} thread(s): "
                         f"{ns[('block_10k_fragmenting', t)] / ns[('block_10k', t)]:.2f}x (target <= 3)")
        if ("block_10k_permeable", t) in ns and ("block_10k", t) in ns:
            lines.append(f"permeable / impermeable 10k on {t} thread(s): "
                         f"{ns[('block_10k_permeable', t)] / ns[('block_10k', t)]:.2f}x (the matrix effect's cost)")
        intact = [ns[(n, t)] for n, _, frag in FAMILY if not frag and not n.endswith("_permeable") and (n, t) in ns]
        if len(intact) > 1:
            lines.append(f"intact 2k-40k on {t} thread(s): {min(intact):.1f}-{max(intact):.1f} ns per element-step, "
                         f"spread {100 * (max(intact) / min(intact) - 1):.0f}% (target: <= 35 on one thread, +-20%)")
        if t > 1:
            for n, _, frag in FAMILY:
                if not frag and not n.endswith("_permeable") and (n, 1) in ns and (n, t) in ns:
                    lines.append(f"{n}: {ns[(n, 1)] / ns[(n, t)]:.2f}x faster on {t} threads (target >= 1.7)")
    return lines


def main(args):
    family = FAMILY[:1] + FAMILY[3:] if args.quick else FAMILY     # --quick: the 2k block, fragmenting, permeable
    steps = 50 if args.quick else 400
    repeat = args.repeat
    if repeat < 1:
        print(f"fdem bench: --repeat {repeat}: expected a whole number of runs, 1 or more", file=sys.stderr)
        return 2
    max_threads = numba.config.NUMBA_NUM_THREADS
    from .provenance import record
    prov = record("fdem bench" + (" --quick" if args.quick else "") + (f" --repeat {repeat}" if repeat > 1 else ""))
    runs = {}       # (scene, threads) -> its records, one per run
    for run in range(repeat):
        print(HEADER if repeat == 1 else f"run {run + 1} of {repeat}\n{HEADER}")
        for name, h, frag in family:
            for threads in sorted({1, min(2, max_threads)}):
                r = time_scene(name, h, frag, threads, steps)
                print(_row(r), flush=True)
                runs.setdefault((name, threads), []).append(r)
    # whole runs of the family, repeated: the scenes interleave in time, so a slow spell of a shared machine
    # (seconds long, longer than one scene's blocks) does not fall on one scene only; the fastest run is kept, with
    # the first run's compile time
    records = []
    for rs in runs.values():
        r = dict(min(rs, key=lambda x: x["ns_per_element_step"]))
        r.update(ns_per_element_step_runs=[x["ns_per_element_step"] for x in rs], runs=len(rs), jit_s=rs[0]["jit_s"],
                 ns_per_element_step_median=float(np.median([x["ns_per_element_step"] for x in rs])), **prov)
        records.append(r)
    if repeat > 1:
        print(f"fastest of {repeat} runs\n{HEADER}")
        for r in records:
            print(_row(r))
    for line in targets(records):
        print(line)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(records, f, indent=1)
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    import argparse
    p = argparse.ArgumentParser()
    p.add_argument("--quick", action="store_true")
    p.add_argument("--json")
    p.add_argument("--repeat", type=int, default=1)
    sys.exit(main(p.parse_args()))
