"""The cost of the permeable matrix on a whole scene, the table of docs/performance.md, measured:
    .venv/bin/python scripts/permeable_cost.py
Example 3 (examples/example3_network.toml) and its permeable twin (examples/example3_permeable.toml) run to their
end in one process, one after the other, on this machine's default threads: set-up, the first step (the JIT compile
or the cache load) and the stepping, in s, and ns per element-step (triangles + joints + crack elements). Writes
docs/data/permeable_cost.json with the commit, the machine and the command, and the docs' blocks, as
scripts/continuum_tables.py does.
"""
from __future__ import annotations

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
DATA = os.path.join(ROOT, "docs", "data", "permeable_cost.json")


def example3():
    import fdem
    from fdem.scene import load_scene
    rows = []
    for name in ("example3_network.toml", "example3_permeable.toml"):
        sim = fdem.Simulation(load_scene(os.path.join(ROOT, "examples", name)))
        sim.run()
        steps = max(sim.step_count - 1, 1)
        ns = sim.stepping_s / steps / sim.elements() * 1e9
        rows.append([name, f"{sim.model.n_triangles:,}", f"{sim.elements():,}", str(sim.step_count),
                     f"{sim.setup_s:.1f}", f"{sim.first_step_s:.1f}", f"{sim.stepping_s:.1f}", f"{ns:.0f}"])
    return {"header": ["scene", "triangles", "elements", "steps", "set-up s", "first step s", "stepping s",
                       "ns / element-step"], "rows": rows}


if __name__ == "__main__":
    import continuum_tables
    sys.exit(continuum_tables.main(tables={"example3": example3}, data=DATA, command="python scripts/permeable_cost.py"))
