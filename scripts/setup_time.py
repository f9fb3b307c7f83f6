"""How long building a simulation of the bench's jointed block takes, and how much of it is gmsh's meshing (a
benchmark script: it prints figures).

    .venv/bin/python scripts/setup_time.py [H ...]     # mesh sizes in m; default 0.0034 0.0017 0.00108 (100k-1M)

For each H: the wall time of Simulation(block_scene(H)) (meshing, the model, every effect's arrays), and within it
gmsh's mesh generation, timed by wrapping gmsh.model.mesh.generate. Run it in a checkout of each commit to compare
(it imports fdem from its own checkout). Prints the commit, machine and date.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import gmsh                                          # noqa: E402

from fdem.bench import block_scene                   # noqa: E402
from fdem.provenance import record                   # noqa: E402
from fdem.simulation import Simulation               # noqa: E402

meshing = []
_generate = gmsh.model.mesh.generate


def _timed_generate(*args, **kwargs):
    t0 = time.perf_counter()
    try:
        return _generate(*args, **kwargs)
    finally:
        meshing.append(time.perf_counter() - t0)


gmsh.model.mesh.generate = _timed_generate


def main(sizes):
    prov = record("scripts/setup_time.py " + " ".join(f"{h:g}" for h in sizes))
    for h in sizes:
        meshing.clear()
        t0 = time.perf_counter()
        sim = Simulation(block_scene(h))
        total = time.perf_counter() - t0
        print(f"h = {h:g} m: {sim.model.n_triangles:,} triangles, {sim.model.n_joints:,} joints: set-up {total:.1f} s, "
              f"of which gmsh's meshing {sum(meshing):.1f} s, the rest {total - sum(meshing):.1f} s")
        del sim
    print(f"commit {prov['commit'][:7]}{' (dirty)' if prov['dirty'] else ''}, {prov['machine']}, {prov['date'][:10]}")


if __name__ == "__main__":
    try:
        sizes = [float(a) for a in sys.argv[1:]] or [0.0034, 0.0017, 0.00108]
    except ValueError:
        sys.exit("usage: scripts/setup_time.py [H ...] (mesh sizes in m, positive numbers)")
    if any(not h > 0 for h in sizes):
        sys.exit("usage: scripts/setup_time.py [H ...] (mesh sizes in m, positive numbers)")
    main(sizes)
