"""What one implicit fluid step costs in explicit sub-steps (the threshold of fluid.scheme = 'auto', fdem.effects.
AUTO_SUBSTEPS; docs/physics.md):
    .venv/bin/python scripts/implicit_substeps.py
One thread. The bench's three confined network blocks (fdem.bench.coupled): the fluid's time per solid step (the
simulation's kernel timers, the best of three blocks of 150 steps) implicit, and explicit at 10 and at 60 fixed
sub-steps; a sub-step's cost is the difference over 50, and the implicit step is written as the explicit step's
fixed part plus that many sub-steps.
"""
import os
import sys

import numba

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fluid_ms(h, variant, nsub=0, steps=150):
    from fdem.bench import coupled
    from fdem.simulation import Simulation
    sim = Simulation(coupled.network_scene(h, variant))
    if nsub:
        sim.fluid_subcycles_fixed = nsub
    coupled.fill_network(sim)
    for _ in range(20):
        sim.step()
    best = float("inf")
    for _ in range(3):
        sim.kernel_seconds = {}
        for _ in range(steps):
            sim.step()
        best = min(best, sim.kernel_seconds["fluid"] / steps * 1e3)
    return best, len(sim.effect("fluid_flow").net_nodes)


def main():
    numba.set_num_threads(1)
    from fdem.bench import coupled
    for name, h in coupled.NETWORK:
        implicit, n = fluid_ms(h, "implicit")
        lo, _ = fluid_ms(h, "explicit", 10)
        hi, _ = fluid_ms(h, "explicit", 60)
        sub = (hi - lo) / 50
        fixed = lo - 10 * sub
        print(f"{name}: {n} network nodes; the fluid's ms a step: implicit {implicit:.3f}, explicit at 10 sub-steps "
              f"{lo:.3f}, at 60 {hi:.3f}; a sub-step {sub * 1e3:.1f} us; implicit = the explicit step's fixed part "
              f"{fixed:.3f} ms + {(implicit - fixed) / sub:.0f} sub-steps")


if __name__ == "__main__":
    main()
