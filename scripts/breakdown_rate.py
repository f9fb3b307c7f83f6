"""Does FDEM's borehole breakdown depend on the pressurisation rate? The scene of the report's case borehole_breakdown
(verification/cases/borehole_breakdown.py) at one mesh, its permeability divided by SCALE, the wall's pressure ramped
from the in-situ 5 MPa to 14 MPa in each RAMP s (penetrating: the pore pressure held at the wall too), beside one
non-penetrating run at 5 ms;
each run's onset (the wall pressure when the first joint starts to soften) against Detournay & Cheng's flaw criterion
with the flaw as long as the wall's first element (verification/analytical/breakdown.py, rate_breakdown_pressure):
    .venv/bin/python scripts/breakdown_rate.py N SCALE RAMP [RAMP ...]      (h = a / N; one thread)
Prints, per run, the damage at the end points of the first joint to soften; per ramp, the onset, its ratio to the non-penetrating onset, the reference and its ratio to the dry flaw's
level, and the reach sqrt(c t_b) / h of the pore pressure at breakdown. With --broken each run goes on past its onset
to the wall pressure at which the first joint breaks (D = 1: a crack, after the cohesive zone has formed over its
length), printed beside the onset with its ratio to the non-penetrating run's; --to P (MPa) carries each ramp on,
at the same rate, to P instead of the case's 14 MPa.
"""
import os
import sys
import time

import numba

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def first_broken(bb, sim):
    """The wall pressure (Pa) when the first joint not broken at the start breaks, or None by the ramp's end."""
    import numpy as np
    co = sim.effect("cohesion")
    grown = lambda: bool((co.broken & ~sim.model.joint_preset).any())   # noqa: E731
    while sim.time < bb.RAMP - 1e-15 and not grown():
        sim.run(steps=20)
    return bb.wall_pressure(sim.time) if grown() else None


def onset(bb, h, ramp, penetrating):
    import fdem
    bb.RAMP = ramp * (bb.P_END + bb.SIG) / (14e6 + bb.SIG)    # the rate of the case's ramp (5 to 14 MPa) in `ramp` s
    t = time.perf_counter()
    sim = fdem.Simulation(bb.scene(h, penetrating))
    found = bb.onset(sim)
    if found is None:
        sys.exit(f"breakdown_rate.py: no joint softened by {bb.P_END / 1e6:g} MPa in the {ramp:g} s ramp")
    if BROKEN:
        found = found + (first_broken(bb, sim),)
    # where along the first softened joint: the damage at its two end points (n0, n1) and their radii
    import numpy as np
    damage = sim.effect("cohesion").damage
    j = int(np.argmax(damage.max(axis=1)))
    radii = np.hypot(*sim.model.node_x0[sim.model.joint_nodes[j, :2]].T) / bb.A
    print(f"  first softened joint {j}: damage {damage[j, 0]:.2g} at r = {radii[0]:.3f} a, {damage[j, 1]:.2g} at "
          f"r = {radii[1]:.3f} a", flush=True)
    return found, time.perf_counter() - t


BROKEN = False


def main(argv):
    global BROKEN
    BROKEN = "--broken" in argv
    argv = [a for a in argv if a != "--broken"]
    to = None
    if "--to" in argv:
        k = argv.index("--to")
        to = float(argv[k + 1]) * 1e6
        argv = argv[:k] + argv[k + 2:]
    if len(argv) < 3:
        sys.exit(__doc__)
    numba.set_num_threads(1)
    from verification.analytical import breakdown as bd
    from verification.analytical import poroelastic as pe
    from verification.cases import borehole_breakdown as bb
    n, scale, ramps = int(argv[0]), float(argv[1]), [float(x) for x in argv[2:]]
    if to is not None:
        bb.P_END = to
    h = bb.A / n
    bb.K = bb.K / scale
    c = pe.terzaghi_parameters(bb.E, bb.NU, bb.ALPHA, bb.M, bb.K / 1e-3, 1.0, 1.0)["c_v"]   # scene viscosity 1e-3
    fast, slow = bd.averaged_limits(bb.A, h, -bb.SIG, bb.FT, bb.ALPHA, bb.NU)
    print(f"h = a/{n}, c = {c:.4g} m^2/s, h^2/c = {h * h / c:.3g} s; the flaw's dry and wet levels {fast / 1e6:.3f} "
          f"and {slow / 1e6:.3f} MPa; Hubbert & Willis {bd.hubbert_willis(-bb.SIG, -bb.SIG, bb.FT) / 1e6:.3f}, "
          f"Haimson & Fairhurst {bd.haimson_fairhurst(-bb.SIG, -bb.SIG, bb.FT, bb.ALPHA, bb.NU) / 1e6:.3f} MPa",
          flush=True)
    dry, wall = onset(bb, h, 5e-3, False)
    p_dry, r_dry = dry[:2]
    print(f"non-penetrating, 5 ms ramp: onset {p_dry / 1e6:.3f} MPa, joint at r = {r_dry / bb.A:.3f} a ({wall:.0f} s)",
          flush=True)
    if BROKEN:
        print(f"  first joint broken at {_mpa(dry[2])}", flush=True)
    for ramp in ramps:
        found, wall = onset(bb, h, ramp, True)
        p, r = found[:2]
        if BROKEN:
            ratio = f", / non-penetrating {found[2] / dry[2]:.4f}" if found[2] and dry[2] else ""
            print(f"  first joint broken at {_mpa(found[2])}{ratio}", flush=True)
        rate = (14e6 + bb.SIG) / ramp
        # the wall's pressure starts at the in-situ -SIG, held from t = 0, as the scene's does
        ref = bd.rate_breakdown_pressure(rate, bb.A, c, h, -bb.SIG, bb.FT, bb.ALPHA, bb.NU, step=-bb.SIG)
        reach = (c * (ref + bb.SIG) / rate) ** 0.5 / h
        print(f"penetrating, {ramp * 1e3:g} ms ramp: onset {p / 1e6:.3f} MPa, joint at r = {r / bb.A:.3f} a "
              f"({wall:.0f} s), / non-penetrating {p / p_dry:.4f}; reference {ref / 1e6:.3f} MPa, / dry flaw "
              f"{ref / fast:.4f}, reach {reach:.2f}", flush=True)


def _mpa(p):
    return f"{p / 1e6:.3f} MPa" if p is not None else "none by the ramp's end"


if __name__ == "__main__":
    main(sys.argv[1:])
