"""Where the contact time of the fragmenting bench scene goes (a benchmark script: it prints figures).

    .venv/bin/python scripts/profile_contact.py [THREADS]

Builds fdem.bench's fragmenting case (10k triangles, half the joints broken, the nodes shaken), steps it 50 times,
then times each pass of the pair kernels (fdem.kernels.contact) on its list: the triangles' boxes, pass 1 (boxes
apart), pass 2 (separated by an edge line), pass 3 (the potential's normal force and friction), pass 4 (the scatter).
Prints ms per call (the fastest of 20 blocks) and how many pairs each pass leaves.
"""
import sys
import time

import numba
import numpy as np

numba.set_num_threads(int(sys.argv[1]) if len(sys.argv) > 1 else 1)

from fdem.bench import FAMILY, block_scene, fragment   # noqa: E402
from fdem.kernels import contact as ck       # noqa: E402
from fdem.simulation import Simulation       # noqa: E402


def timed(f, blocks=20, n=5):
    """Seconds per call of f: the fastest of `blocks` blocks of n calls (timeit's rule: on a shared machine other
    load only ever slows a block down)."""
    f()
    best = float("inf")
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def main():
    h = next(h for name, h, frag in FAMILY if frag)
    sim = Simulation(block_scene(h))
    fragment(sim)                           # the bench's own breakage and shaking
    for _ in range(50):
        sim.step()
    co, m = sim.effect("contact"), sim.model
    x, v, tn, P, S = sim.node_x, sim.node_v, m.tri_nodes, co.pairs, co.scratch
    slip, stamp = co.slip.copy(), co.stamp.copy()
    passes = [
        ("boxes of the triangles", lambda: ck.triangle_boxes(x, tn, S.tri_box, S.tri_xy, co.x_build, S.pair_tris)),
        ("pass 1, boxes", lambda: ck.screen_boxes(P, S.tri_box, S.chunk_lo, S.chunk_n, S.cand)),
        ("pass 2, edge lines", lambda: ck.screen_edges(S.tri_xy, P, S.chunk_lo, S.chunk_n, S.cand, S.edge_x, S.keep)),
        ("pass 3, normal, friction", lambda: ck.normal_forces(S.tri_xy, v, tn, P, co.pair_pn, co.pair_pt, co.pair_mu, slip,
                                                            stamp, co.calls, sim.dt, S.chunk_lo, S.chunk_n, S.cand,
                                                            S.cand_x, S.cand_row)),
        ("pass 4, scatter", lambda: ck.scatter_forces(tn, P, slip, stamp, co.calls, S.chunk_lo, S.chunk_n, S.cand,
                                                      S.cand_row, S.node_lo, S.part_pairs,
                                                      S.row_lost, co.node_force)),
    ]
    print(f"threads {numba.get_num_threads()}, {m.n_triangles} triangles, {len(P)} listed pairs, {len(S.chunk_n)} chunks")
    for name, f in passes:
        # pass 2 compacts the list in place: each timed call starts from the list pass 1 left
        state = [a.copy() for a in (S.chunk_n, S.cand)]

        def again(f=f, state=state):
            if name == "pass 2, edge lines":
                S.chunk_n[:] = state[0]
                S.cand[:] = state[1]
            f()
        s = timed(again)
        n = int(S.chunk_n.sum()) if name != "boxes of the triangles" else m.n_triangles
        print(f"  {name:<24s} {n:>7d} left {1e3 * s:8.3f} ms")
    touching = int((S.cand_row.reshape(-1, ck.ROW_W)[:, 14][np.concatenate(
        [np.arange(lo, lo + n) for lo, n in zip(S.chunk_lo[:-1], S.chunk_n)]).astype(np.int64)] > 0).sum())
    print(f"  of the {int(S.chunk_n.sum())} rows of pass 3, {touching} touch")
    step = timed(sim.step, blocks=10)
    contact = timed(lambda: co.solid_forces(sim))
    print(f"  whole step {1e3 * step:.3f} ms; the contact effect alone {1e3 * contact:.3f} ms")


if __name__ == "__main__":
    main()
