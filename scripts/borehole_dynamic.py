"""permeable_borehole's FDEM pore pressure beside the quasi-static reference (the case's judge) and beside the
dynamic one (verification/analytical/poroelastic_dynamic.py: the same borehole with inertia and the scene's mass
damping, in one radial dimension), at the case's judged times:

    .venv/bin/python scripts/borehole_dynamic.py [N ...]        (the mesh sizes a/N; default 4)

For each N: FDEM's run of the case's scene (`permeable_borehole.scene(N)`), sampled at every vertex within 10 a;
for each judged T: the largest |p - p_ref| / p_w against the quasi-static and the dynamic reference (interpolated
to the vertices' radii), its radius, the same within the uniform mesh (6 a), and the spread of p over the vertices
at about the radius of the largest error (which an axisymmetric solution has none of). A measurement script: it prints, and asserts nothing.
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


def main(argv):
    import fdem
    ns = [int(a) for a in argv] or [4]
    c = pb.c_diffusion()
    times = [T * pb.A ** 2 / c for T in pb.TIMES_T]
    dyn = dynamic_reference(times)
    print(f"dynamic reference: {len(dyn['r'])} radii, dt {dyn['dt']:.3g} s, {dyn['steps']} steps")
    for n in ns:
        sim = fdem.Simulation(pb.scene(n))
        mf = sim.effect("matrix_flow")
        r = np.linalg.norm(sim.mesh.points, axis=1)
        near = np.flatnonzero(mf.active & (r < 10 * pb.A))
        samples, reached = run_to_times(sim, times, lambda s: mf.pore_p[near].copy())
        rn = r[near]
        for T, t, p, pdyn in zip(pb.TIMES_T, reached, samples, dyn["p"]):
            qs = pe.radial_diffusion_pressure(rn, t, pb.A, c, pb.P_W)
            dy = np.interp(rn, dyn["r"], pdyn)
            e_qs, e_dy = (p - qs) / pb.P_W, (p - dy) / pb.P_W
            i, j = np.argmax(np.abs(e_qs)), np.argmax(np.abs(e_dy))
            ring = np.abs(rn - rn[i]) < 0.25 * pb.A / n       # the vertices at about the radius of the largest error
            inner = rn < UNIFORM * pb.A
            print(f"a/{n} T = {T}: FDEM - quasi-static {e_qs[i]:+.4f} at r/a {rn[i] / pb.A:.2f} "
                  f"(within {UNIFORM:.0f} a, the uniform mesh: {np.abs(e_qs[inner]).max():.4f}) "
                  f"(there: p over {ring.sum()} vertices spans {np.ptp(p[ring]) / pb.P_W:.4f} p_w); "
                  f"FDEM - dynamic {e_dy[j]:+.4f} at r/a {rn[j] / pb.A:.2f}; "
                  f"dynamic - quasi-static {np.abs(dy - qs).max() / pb.P_W:.4f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
