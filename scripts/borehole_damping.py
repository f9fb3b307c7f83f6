"""The permeable borehole's pore-pressure error by time under each damping (verification/cases/permeable_borehole.py):
    .venv/bin/python scripts/borehole_damping.py N [--local ALPHA ...] [--global C ...]

Runs the case's FDEM scene at h = a/N (its own global damping c = 300 1/s unless --global or --local replace it)
and prints, at T = c t / a^2 = 0.05 ... 2, the largest error of the pore pressure within 10 a over p_w, where it is,
and the mean error in rings of r / a. A measurement, not a test: the case's judged rows are the report's.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(n, changes):
    import fdem
    from verification.analytical import poroelastic as pe
    from verification.cases import permeable_borehole as case
    from verification.cases import run_to_times
    A, P_W, c = case.A, case.P_W, case.c_diffusion()
    sim = fdem.Simulation(case.scene(n).with_changes(changes))
    mf = sim.effect("matrix_flow")
    r = np.linalg.norm(sim.mesh.points, axis=1)
    near = np.flatnonzero(mf.active & (r < 10 * A))
    Ts = (0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0)
    samples, t_at = run_to_times(sim, [T * A * A / c for T in Ts], lambda sim: mf.pore_p[near].copy())
    rings = np.array([1, 1.5, 2, 3, 4, 6, 10]) * A
    ring = np.digitize(r[near], rings)
    for T, p, t in zip(Ts, samples, t_at):
        e = (p - pe.radial_diffusion_pressure(r[near], t, A, c, P_W)) / P_W
        i = int(np.argmax(np.abs(e)))
        means = " ".join(f"{np.mean(e[ring == k]):+.4f}" for k in range(1, len(rings)))
        print(f"  T = {T:4.2f}: max |e| {abs(e[i]):.4f} at r/a = {r[near][i] / A:.2f}; mean e in rings "
              f"1-1.5-2-3-4-6-10 a: {means}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int, help="h = a/N")
    ap.add_argument("--local", type=float, nargs="*", default=[], help="local damping alphas (global set to 0)")
    ap.add_argument("--global", dest="glob", type=float, nargs="*", default=[], help="global damping c (1/s)")
    a = ap.parse_args(argv)
    from fdem.provenance import record
    print(record(" ".join(["scripts/borehole_damping.py"] + (argv if argv is not None else sys.argv[1:]))))
    runs = [({"model.global_damping": 0.0, "model.local_damping": x}, f"local damping alpha = {x:g}") for x in a.local]
    runs += [({"model.global_damping": x}, f"global damping c = {x:g} 1/s") for x in a.glob]
    for changes, label in runs or [({}, "the case's scene (global damping c = 300 1/s)")]:
        print(f"h = a/{a.n}, {label}:", flush=True)
        run(a.n, changes)
    return 0


if __name__ == "__main__":
    sys.exit(main())
