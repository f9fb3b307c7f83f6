"""Where the contact time of the fragmenting bench scene goes (a benchmark script: it prints figures).

    .venv/bin/python scripts/profile_contact.py [THREADS]

Builds fdem.bench's fragmenting case (10k triangles, half the joints broken, the nodes shaken), steps it 50 times,
then times the pair kernel alone on the listed pairs split by what the kernel does with them: boxes apart,
separated by an edge line, penetrating (the potential integral and friction). Prints ms per call and ns per pair.
"""
import sys
import time

import numba
import numpy as np

numba.set_num_threads(int(sys.argv[1]) if len(sys.argv) > 1 else 1)

from fdem.bench import FAMILY, block_scene   # noqa: E402
from fdem.kernels import contact as ck       # noqa: E402
from fdem.simulation import Simulation       # noqa: E402


def timed(f, n=50):
    f()
    t0 = time.perf_counter()
    for _ in range(n):
        f()
    return (time.perf_counter() - t0) / n


def main():
    h = next(h for name, h, frag in FAMILY if frag)
    sim = Simulation(block_scene(h))
    coh = sim.effect("cohesion")
    rng = np.random.default_rng(0)          # the bench's own breakage and shaking
    js = np.flatnonzero(rng.random(sim.model.n_joints) < 0.5)
    coh.broken[js] = True
    coh.damage[js] = 1.0
    sim.joints_broken(js)
    sim.node_v[:] = rng.normal(0.0, 0.05, sim.node_v.shape)
    for _ in range(50):
        sim.step()
    co, m = sim.effect("contact"), sim.model
    x, tn = sim.node_x, m.tri_nodes

    def kernel(sel):
        P = co.pairs[sel].copy()
        n = len(P)
        f, su, to, sl = np.zeros((n, 6, 2)), np.zeros((n, 6)), np.zeros(n, np.uint8), co.slip[sel].copy()
        pn, pt, mu = co.pair_pn[sel].copy(), co.pair_pt[sel].copy(), co.pair_mu[sel].copy()
        return n, timed(lambda: ck.pair_forces(x, sim.node_v, tn, P, pn, pt, mu, sl, sim.dt, f, su, to))

    everything = np.ones(len(co.pairs), dtype=bool)
    ck.pair_forces(x, sim.node_v, tn, co.pairs, co.pair_pn, co.pair_pt, co.pair_mu, co.slip.copy(), sim.dt, co.force,
                   co.summary, co.touch)
    touching = co.touch.astype(bool)
    lo, hi = x[tn].min(axis=1), x[tn].max(axis=1)
    a, b = co.pairs[:, 0], co.pairs[:, 1]
    apart = (lo[b] > hi[a]).any(axis=1) | (lo[a] > hi[b]).any(axis=1)
    print(f"threads {numba.get_num_threads()}, {m.n_triangles} triangles, {len(co.pairs)} listed pairs")
    for name, sel in (("all listed", everything), ("boxes apart", apart), ("separated by an edge line", ~apart & ~touching),
                      ("penetrating", touching)):
        n, s = kernel(sel)
        print(f"  pair kernel, {name:<26s} {n:>7d} pairs {1e3 * s:8.3f} ms {1e9 * s / max(n, 1):8.1f} ns/pair")
    s = timed(lambda: ck.gather_pairs(co.tri_ptr, co.tri_entry, co.touch, co.force, tn, co.node_force))
    print(f"  gather                                             {1e3 * s:8.3f} ms")
    sim.kernel_seconds = {}
    n = 50
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step()
    step = (time.perf_counter() - t0) / n
    print(f"  whole step {1e3 * step:.3f} ms, of which contact {1e3 * sim.kernel_seconds.get('contact', 0.0) / n:.3f} ms")


if __name__ == "__main__":
    main()
