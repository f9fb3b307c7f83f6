"""`fdem bench`: the cost of a step per element-step on named families of scenes.

The solid family (the default): a 1.0 m x 0.5 m jointed block (E = 30 GPa, nu = 0.25, rho = 2700), left edge fixed,
right edge pulled slowly, at about 2k, 10k and 40k triangles, plus a fragmenting case (half the joints broken, so
contact is busy) and a permeable case (the 10k block as a poroelastic matrix, `matrix_flow`, drained on its left
edge: the matrix's cost is its own column). The intact blocks on one thread are timed beside the reference loop
(fdem/bench/reference.py: C compiled by the bench), block for block. `--coupled`: the coupled family
(fdem/bench/coupled.py), fluid scenes beside their dry twins.

Each scene runs on 1 and 2 threads. Timing excludes set-up and the first (JIT) step; the steps run in five blocks and
the figures are the fastest block's (the median block's is recorded too); `--repeat N` runs the family N times and
records every run's figure and their median. The intact blocks' two-thread speed-up is measured a second way too, in
pairs of blocks on one and two threads that alternate on one simulation, each pair beside a compute-bound and a
memory-bound loop on one and two threads (what the machine gives in that spell): time_threads_paired.
"""
from __future__ import annotations

import json
import resource
import sys
import time

import numba
import numpy as np
from numba import njit, prange

from ..scene import parse_scene
from ..simulation import Simulation
from . import coupled
from .reference import ReferenceUnavailable, library, reference_arrays, reference_run

BLOCKS = 5       # timed blocks per scene and thread count
PAIRS = 6        # pairs of blocks on one and two threads (time_threads_paired)
WARM_STEPS = 5   # untimed steps before each block of a pair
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


def _timed_blocks(sim, steps, reference=None):
    """Step sim in BLOCKS blocks of steps // BLOCKS; with reference (the intact block's reference arrays), each block
    of sim is followed by the same steps of the reference loop, so that both see the same spells of a shared
    machine. Returns (per_block, [(seconds, kernel seconds, fluid sub-steps)], [reference seconds])."""
    per_block = max(1, steps // BLOCKS)
    fl = sim.effect("fluid_flow") if sim.has("fluid_flow") else None
    blocks, ref = [], []
    for _ in range(BLOCKS):
        sim.kernel_seconds = {}
        sub = 0
        t0 = time.perf_counter()
        for _ in range(per_block):
            sim.step()
            if fl is not None:
                sub += fl.subcycles_last
        blocks.append((time.perf_counter() - t0, sim.kernel_seconds, sub))
        if reference is not None:
            t0 = time.perf_counter()
            reference_run(per_block, sim.dt, reference)
            ref.append(time.perf_counter() - t0)
    sim.kernel_seconds = None
    return per_block, blocks, ref


def _record(name, sim, threads, per_block, blocks, jit_s, family):
    """The figures of one scene at one thread count from its timed blocks (the fastest block's, the median's beside)."""
    best, ks, sub = min(blocks, key=lambda b: b[0])
    median = sorted(b[0] for b in blocks)[len(blocks) // 2]
    # the step's own clock, mapped to the kernel names of the issues (the clock calls are inside the wall time)
    parts = {"triangles": ks.get("elasticity", 0.0), "joints": ks.get("cohesion", 0.0), "contact": ks.get("contact", 0.0),
             "node_update": ks.get("node_update", 0.0) + ks.get("gravity", 0.0) + ks.get("loads", 0.0),
             "matrix": ks.get("matrix_flow", 0.0), "fluid": ks.get("fluid", 0.0), "coupling": ks.get("coupling", 0.0),
             "network": ks.get("network", 0.0)}
    nt, nj = sim.model.n_triangles, sim.model.n_joints
    ne = nt + nj
    co = sim.effect("contact") if sim.has("contact") else None
    fl = sim.effect("fluid_flow") if sim.has("fluid_flow") else None
    r = {"scene": name, "family": family, "triangles": nt, "joints": nj, "threads": threads, "steps": per_block * BLOCKS,
         "wall_s": sum(b[0] for b in blocks),
         "ns_per_element_step": 1e9 * best / (per_block * ne), "ns_per_triangle_step": 1e9 * best / (per_block * nt),
         "ns_per_element_step_median_block": 1e9 * median / (per_block * ne), "blocks": BLOCKS,
         "kernels": {k: 1e9 * v / (per_block * ne) for k, v in parts.items()}, "jit_s": jit_s,
         "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
         "contact_pairs": len(co.pairs) if co is not None else 0,
         "broken_joints": int(sim.effect("cohesion").broken.sum())}
    if fl is not None:
        r.update(fluid_scheme="implicit" if fl.implicit else "explicit", fluid_substeps_per_step=sub / per_block,
                 fluid_nodes=int(fl.in_network.sum()), fluid_cracks=int(fl.crack_in_network.sum()))
    return r


def time_scene(name, h, fragmenting, threads, steps):
    """One scene of the solid family at one thread count; the intact blocks on one thread time the reference loop
    (fdem/bench/reference.py) beside them, block for block."""
    numba.set_num_threads(threads)
    sim = Simulation(block_scene(h, permeable=name.endswith("_permeable")))
    if fragmenting:
        fragment(sim)
    t0 = time.perf_counter()
    sim.step()
    jit_s = time.perf_counter() - t0
    intact = _intact(name, fragmenting) and threads == 1
    reference = None
    if intact:
        try:
            library()       # compiled once, outside the timing
            reference = reference_arrays(sim)
        except ReferenceUnavailable as e:
            print(f"fdem bench: no reference loop: {e}", file=sys.stderr)
    per_block, blocks, ref = _timed_blocks(sim, steps, reference)
    r = _record(name, sim, threads, per_block, blocks, jit_s, "solid")
    r["fragmenting"] = fragmenting
    if ref:
        ne = sim.model.n_triangles + sim.model.n_joints
        ratios = sorted(b[0] / t for b, t in zip(blocks, ref))
        r.update(reference_ns_per_element_step=1e9 * min(ref) / (per_block * ne),
                 reference_ns_per_element_step_median_block=1e9 * sorted(ref)[len(ref) // 2] / (per_block * ne),
                 over_reference=r["ns_per_element_step"] / (1e9 * min(ref) / (per_block * ne)),
                 over_reference_median_block=ratios[len(ratios) // 2])
    return r


@njit(parallel=True, cache=True)
def _ceiling_work(a, reps):
    """A compute-bound parallel loop over a (n,) that moves no memory: what two threads of this machine give at best."""
    s = 0.0
    for i in prange(a.shape[0]):
        x = a[i]
        for r in range(reps):
            x = x * 0.999999 + 1e-7 * np.sqrt(x + r)
        s += x
    return s


@njit(parallel=True, cache=True)
def _stream_work(a, b, c):
    """A memory-bound parallel loop, c = a + 0.5 b over (n,): what two threads give for work that moves memory."""
    for i in prange(a.shape[0]):
        c[i] = a[i] + 0.5 * b[i]


def _intact(name, fragmenting):
    """Whether a solid-family scene is an intact block (the reference loop's and the two-thread targets' scenes)."""
    return not fragmenting and not name.endswith("_permeable")


def _seconds(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def time_threads_paired(name, h, steps, threads=2):
    """The two-thread speed-up of an intact block, measured in PAIRS pairs of blocks of steps // BLOCKS on one thread
    and on `threads`, alternating on one simulation (one then two, two then one), so that both halves of a pair see
    the same spell of a shared machine (a whole run on two threads after a whole run on one does not), each block
    after WARM_STEPS untimed steps at its thread count; each pair
    also times _ceiling_work, as many calls as the block has steps, each as long as a step on one thread: the
    machine's speed-up in that spell for work that no memory traffic or synchronisation within the step slows (the
    step has several parallel loops per step, so this is a ceiling, not a reference), and _stream_work as often over
    three arrays of 64 bytes per element of the block each (about what a step moves): the speed-up of memory traffic
    in that spell. Returns {scene, threads, speedup_pairs, speedup_median, ceiling_pairs, ceiling_median,
    stream_pairs, stream_median}."""
    numba.set_num_threads(threads)
    sim = Simulation(block_scene(h))
    per_block = max(1, steps // BLOCKS)
    a = np.random.default_rng(0).random(4096)
    n = 8 * (sim.model.n_triangles + sim.model.n_joints)        # 64 bytes per element in each of three arrays
    sa, sb, sc = np.ones(n), np.ones(n), np.zeros(n)
    for t in (1, threads):      # compile both (one specialisation) and warm each thread count
        numba.set_num_threads(t)
        sim.step()
        _ceiling_work(a, 1)
        _stream_work(sa, sb, sc)
    numba.set_num_threads(1)
    step_s = _seconds(lambda: [sim.step() for _ in range(per_block)]) / per_block
    reps = max(1, int(step_s / (_seconds(lambda: _ceiling_work(a, 200)) / 200)))

    def block(t):
        numba.set_num_threads(t)
        # a few untimed steps and passes first, so that each thread's share of the arrays is in its own core's cache
        # before the clock starts, not where the other thread count's block left it
        for _ in range(WARM_STEPS):
            sim.step()
            _stream_work(sa, sb, sc)
        return _seconds(lambda: [sim.step() for _ in range(per_block)]), \
            _seconds(lambda: [_ceiling_work(a, reps) for _ in range(per_block)]), \
            _seconds(lambda: [_stream_work(sa, sb, sc) for _ in range(per_block)])

    speedup, ceiling, stream = [], [], []
    for k in range(PAIRS):
        order = (1, threads) if k % 2 == 0 else (threads, 1)
        got = {t: block(t) for t in order}
        speedup.append(got[1][0] / got[threads][0])
        ceiling.append(got[1][1] / got[threads][1])
        stream.append(got[1][2] / got[threads][2])
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return {"scene": name, "threads": threads, "speedup_pairs": speedup, "speedup_median": _median(speedup),
            "ceiling_pairs": ceiling, "ceiling_median": _median(ceiling), "stream_pairs": stream,
            "stream_median": _median(stream), "steps_per_block": per_block}


def time_coupled(name, size, variant, threads, steps):
    """One scene of the coupled family (fdem/bench/coupled.py) in one variant at one thread count."""
    numba.set_num_threads(threads)
    if name.startswith("network"):
        sim = Simulation(coupled.network_scene(size, variant))
        coupled.fill_network(sim)
    else:
        sim = Simulation(coupled.example3_scene(size, variant))
    t0 = time.perf_counter()
    sim.step()
    jit_s = time.perf_counter() - t0
    per_block, blocks, _ = _timed_blocks(sim, steps)
    r = _record(f"{name}_{variant}", sim, threads, per_block, blocks, jit_s, "coupled")
    r.update(base_scene=name, variant=variant)
    return r


def _row(r):
    k = r["kernels"]
    return (f"{r['scene']:<24s}{r['triangles']:>8d}{r['joints']:>8d}{r['threads']:>4d}{r['ns_per_element_step']:>14.1f}"
            f"{r['ns_per_triangle_step']:>13.1f}{k['triangles']:>7.1f}{k['joints']:>7.1f}{k['contact']:>8.1f}"
            f"{k['node_update']:>8.1f}{k['matrix']:>8.1f}{k['fluid']:>7.1f}{k['coupling']:>7.1f}{k['network']:>7.1f}"
            f"{r.get('fluid_substeps_per_step', 0.0):>6.1f}{r['jit_s']:>7.2f}{r['peak_rss_mb']:>8.0f}"
            + (f"   reference {r['reference_ns_per_element_step']:.1f} ns, fdem / reference {r['over_reference']:.2f}"
               if "over_reference" in r else ""))


HEADER = (f"{'scene':<24s}{'tri':>8s}{'joints':>8s}{'thr':>4s}{'ns/elem-step':>14s}{'ns/tri-step':>13s}"
          f"{'tri':>7s}{'joint':>7s}{'contact':>8s}{'update':>8s}{'matrix':>8s}{'fluid':>7s}{'coupl':>7s}{'netw':>7s}"
          f"{'sub':>6s}{'jit s':>7s}{'RSS MB':>8s}")


def _median(values):
    return float(np.median(values))


def targets(records):
    """Lines with the figures issues #3 and #26 set targets on, from the records (one per scene and thread count):
    the medians of the runs where there are several (issue #26, item 4), the fastest run beside."""
    med = {(r["scene"], r["threads"]): r.get("ns_per_element_step_median", r["ns_per_element_step"]) for r in records}
    rec = {(r["scene"], r["threads"]): r for r in records}
    lines = []
    for t in sorted({r["threads"] for r in records}):
        if ("block_10k_fragmenting", t) in med and ("block_10k", t) in med:
            lines.append(f"fragmenting / intact 10k on {t} thread(s): "
                         f"{med[('block_10k_fragmenting', t)] / med[('block_10k', t)]:.2f}x (target <= 3)")
        if ("block_10k_permeable", t) in med and ("block_10k", t) in med:
            lines.append(f"permeable / impermeable 10k on {t} thread(s): "
                         f"{med[('block_10k_permeable', t)] / med[('block_10k', t)]:.2f}x (the matrix effect's cost)")
        intact = [med[(n, t)] for n, _, frag in FAMILY if _intact(n, frag) and (n, t) in med]
        if len(intact) > 1:
            lines.append(f"intact 2k-40k on {t} thread(s): {min(intact):.1f}-{max(intact):.1f} ns per element-step, "
                         f"spread {100 * (max(intact) / min(intact) - 1):.0f}% (target: <= 35 on one thread, +-20%)")
        for n, _, frag in FAMILY:
            r = rec.get((n, t))
            if r is not None and "over_reference" in r:
                lines.append(f"{n}: fdem / reference loop on one thread {r.get('over_reference_median', r['over_reference']):.2f}"
                             f" (fastest runs {r['over_reference']:.2f}; target <= 1.15)")
        if t > 1:
            for n, _, frag in FAMILY:
                if _intact(n, frag) and (n, 1) in med and (n, t) in med:
                    lines.append(f"{n}: {med[(n, 1)] / med[(n, t)]:.2f}x faster on {t} threads (target >= 1.8)")
                    r = rec[(n, t)]
                    if "speedup_paired_median" in r:
                        lines.append(f"{n}: {r['speedup_paired_median']:.2f}x faster on {t} threads in paired blocks, "
                                     f"median of {len(r['speedup_paired'])} pairs (in the same pairs a compute-bound "
                                     f"loop {r['ceiling_paired_median']:.2f}x, a memory-bound one "
                                     f"{r['stream_paired_median']:.2f}x; target >= 1.8)")
        for r in records:
            if r["threads"] == t and r.get("variant") in ("explicit", "implicit"):
                dry = med.get((f"{r['base_scene']}_dry", t))
                if dry:
                    lines.append(f"{r['scene']} / {r['base_scene']}_dry on {t} thread(s): {med[(r['scene'], t)] / dry:.2f}x "
                                 f"({r['fluid_substeps_per_step']:.1f} fluid sub-steps per step; target <= 1.5)")
    return lines


def main(args):
    coupled_family = getattr(args, "coupled", False)
    if coupled_family:
        runs_of = [(name, size, v) for group, scenes in (("network", coupled.NETWORK), ("example3", coupled.EXAMPLE3))
                   for name, size in (scenes[:1] if args.quick else scenes) for v in coupled.VARIANTS[group]]
        steps = 40 if args.quick else 200
    else:
        family = FAMILY[:1] + FAMILY[3:] if args.quick else FAMILY     # --quick: the 2k block, fragmenting, permeable
        steps = 50 if args.quick else 400
    repeat = args.repeat
    if repeat < 1:
        print(f"fdem bench: --repeat {repeat}: expected a whole number of runs, 1 or more", file=sys.stderr)
        return 2
    max_threads = numba.config.NUMBA_NUM_THREADS
    from ..provenance import record
    prov = record("fdem bench" + (" --coupled" if coupled_family else "") + (" --quick" if args.quick else "")
                  + (f" --repeat {repeat}" if repeat > 1 else ""))
    runs = {}       # (scene, threads) -> its records, one per run
    paired = {}     # scene -> its time_threads_paired records, one per run
    for run in range(repeat):
        print(HEADER if repeat == 1 else f"run {run + 1} of {repeat}\n{HEADER}")
        for threads in sorted({1, min(2, max_threads)}):
            if coupled_family:
                todo = [lambda n=n, s=s, v=v: time_coupled(n, s, v, threads, steps) for n, s, v in runs_of]
            else:
                todo = [lambda n=n, h=h, f=f: time_scene(n, h, f, threads, steps) for n, h, f in family]
            for job in todo:
                r = job()
                print(_row(r), flush=True)
                runs.setdefault((r["scene"], threads), []).append(r)
        if not coupled_family and max_threads >= 2:
            for n, h, frag in family:
                if _intact(n, frag):
                    p = time_threads_paired(n, h, steps)
                    print(f"{n}: paired blocks, 1 / 2 threads {' '.join(f'{x:.2f}' for x in p['speedup_pairs'])}; "
                          f"the compute-bound loop beside them {' '.join(f'{x:.2f}' for x in p['ceiling_pairs'])}; "
                          f"the memory-bound one {' '.join(f'{x:.2f}' for x in p['stream_pairs'])}", flush=True)
                    paired.setdefault(n, []).append(p)
    # whole runs of the family, repeated: the scenes interleave in time, so a slow spell of a shared machine
    # (seconds long, longer than one scene's blocks) does not fall on one scene only; the fastest run is kept, with
    # the first run's compile time, and the median of the runs beside it (the figure for a claim)
    records = []
    for rs in runs.values():
        r = dict(min(rs, key=lambda x: x["ns_per_element_step"]))
        r.update(ns_per_element_step_runs=[x["ns_per_element_step"] for x in rs], runs=len(rs), jit_s=rs[0]["jit_s"],
                 ns_per_element_step_median=_median([x["ns_per_element_step"] for x in rs]),
                 kernels_median={k: _median([x["kernels"][k] for x in rs]) for k in r["kernels"]}, **prov)
        if "over_reference" in r:
            r.update(reference_ns_per_element_step_runs=[x["reference_ns_per_element_step"] for x in rs],
                     reference_ns_per_element_step_median=_median([x["reference_ns_per_element_step"] for x in rs]),
                     over_reference_runs=[x["over_reference_median_block"] for x in rs],
                     over_reference_median=_median([x["over_reference_median_block"] for x in rs]))
        p = paired.get(r["scene"]) if r["threads"] >= 2 else None
        if p:
            sp = [x for q in p for x in q["speedup_pairs"]]
            ce = [x for q in p for x in q["ceiling_pairs"]]
            st = [x for q in p for x in q["stream_pairs"]]
            r.update(speedup_paired=sp, speedup_paired_median=_median(sp), ceiling_paired=ce,
                     ceiling_paired_median=_median(ce), stream_paired=st, stream_paired_median=_median(st))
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
    p.add_argument("--coupled", action="store_true")
    sys.exit(main(p.parse_args()))
