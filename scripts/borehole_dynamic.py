"""permeable_borehole's FDEM pore pressure beside the quasi-static reference (the case's judge) and beside the
dynamic one (verification/analytical/poroelastic_dynamic.py: the same borehole with inertia and the scene's mass
damping, in one radial dimension), at the case's judged times:

    .venv/bin/python scripts/borehole_dynamic.py [N ...] [--uniform R] [--ramp S] [--dt-scale F]

For each N (the mesh size a/N; default 4): FDEM's run of the case's scene (`permeable_borehole.scene(N)`; with
--uniform R its uniform mesh reaches R m instead of 0.6 m, with --ramp S the wall's pressures rise linearly over S s
instead of at once, with --dt-scale F its step is F times the automatic one), sampled at every vertex within 10 a;
for each judged T: the largest |p - p_ref| / p_w against the quasi-static and the dynamic reference (interpolated
to the vertices' radii), its radius, the same within 6 a, and the spread of p over the vertices at about the radius
of the largest error (which an axisymmetric solution has none of); with --ramp the quasi-static reference is that
of a step at S / 2 (the ramp's own effect on it is of order S / t), and the dynamic one is not computed. A measurement script: it prints, and asserts nothing.
"""
import sys

import numpy as np

from verification.analytical import poroelastic as pe
from verification.analytical import poroelastic_dynamic as pd
from verification.cases import permeable_borehole as pb
from verification.cases import run_to_times

UNIFORM = 6.0      # the scene's mesh is uniform within 6 a and grows outside (examples/permeable_borehole.toml)


def dynamic_reference(times, h_near=1e-3):
    """The dynamic reference at times (s), h_near m at the wall: {"r", "p", ...} of borehole_dynamic."""
    return pd.borehole_dynamic(pb.A, 200 * pb.A, pb.E, pb.NU, pb.ALPHA, pb.M, pb.KAPPA, 2000.0, 300.0, pb.P_W,
                               times, h_near=h_near, r_near=1.0)


def scene(n, uniform=None, ramp=None, dt_scale=None):
    """The case's scene at a/n, with the script's options (see the module's docstring)."""
    import fdem
    sc = pb.scene(n)
    changes = {}
    if uniform:
        changes["geometry.refine[0].radius"] = uniform
    if ramp:
        changes.update({"mechanical_bc[1].value": None, "hydraulic_bc[0].value": None,
                        "mechanical_bc[1].schedule": [[0.0, 0.0], [ramp, pb.P_W]],
                        "hydraulic_bc[0].schedule": [[0.0, 0.0], [ramp, pb.P_W]]})
    if dt_scale:
        changes["time.dt"] = dt_scale * fdem.Simulation(sc).dt
    return sc.with_changes(changes) if changes else sc


def main(argv):
    import argparse
    import fdem
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="*", type=int, default=[4])
    ap.add_argument("--uniform", type=float, default=None)
    ap.add_argument("--ramp", type=float, default=None)
    ap.add_argument("--dt-scale", type=float, default=None)
    args = ap.parse_args(argv)
    c = pb.c_diffusion()
    times = [T * pb.A ** 2 / c for T in pb.TIMES_T]
    dyn = None
    if not args.ramp:
        dyn = dynamic_reference(times)
        print(f"dynamic reference: {len(dyn['r'])} radii, dt {dyn['dt']:.3g} s, {dyn['steps']} steps")
    shift = 0.5 * args.ramp if args.ramp else 0.0
    for n in args.n:
        sim = fdem.Simulation(scene(n, args.uniform, args.ramp, args.dt_scale))
        mf = sim.effect("matrix_flow")
        r = np.linalg.norm(sim.mesh.points, axis=1)
        near = np.flatnonzero(mf.active & (r < 10 * pb.A))
        samples, reached = run_to_times(sim, times, lambda s: mf.pore_p[near].copy())
        rn = r[near]
        for k, (T, t, p) in enumerate(zip(pb.TIMES_T, reached, samples)):
            qs = pe.radial_diffusion_pressure(rn, t - shift, pb.A, c, pb.P_W)
            e_qs = (p - qs) / pb.P_W
            i = np.argmax(np.abs(e_qs))
            ring = np.abs(rn - rn[i]) < 0.25 * pb.A / n       # the vertices at about the radius of the largest error
            inner = rn < UNIFORM * pb.A
            line = (f"a/{n} T = {T}: FDEM - quasi-static {e_qs[i]:+.4f} at r/a {rn[i] / pb.A:.2f} "
                    f"(within {UNIFORM:.0f} a: {np.abs(e_qs[inner]).max():.4f}; there: p over {ring.sum()} "
                    f"vertices spans {np.ptp(p[ring]) / pb.P_W:.4f} p_w)")
            if dyn is not None:
                dy = np.interp(rn, dyn["r"], dyn["p"][k])
                e_dy = (p - dy) / pb.P_W
                j = np.argmax(np.abs(e_dy))
                line += (f"; FDEM - dynamic {e_dy[j]:+.4f} at r/a {rn[j] / pb.A:.2f}; "
                         f"dynamic - quasi-static {np.abs(dy - qs).max() / pb.P_W:.4f}")
            print(line, flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
