"""The cohesive-crack tables of docs/continuum_ref.md, computed: .venv/bin/python scripts/cohesive_table.py

A Griffith crack (a0 = 0.44 m, the rock of the propagation cases, 16 m fixed plate) with ft varied so that a0 / l_cz
runs from 10 to 160, its zone dry (pressure on the pre-set faces only) or pressurised; then the notched borehole
of verification/cases/notched_borehole.py. Pressures over Griffith's p_c = (E' GI / (pi a0))^(1/2), or over LEFM's
K_Ic / (K_I / p) for the borehole. Writes docs/data/cohesive_tables.json and the docs' blocks, as
scripts/continuum_tables.py does.
"""
from __future__ import annotations

import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
DATA = os.path.join(ROOT, "docs", "data", "cohesive_tables.json")


def griffith_size_effect():
    from continuum_ref.cohesive import cohesive_crack
    rows = []
    for ft in (3e6, 3e6 * math.sqrt(2), 6e6, 12e6):
        dry = cohesive_crack(ft=ft, n_steps=80, tip_opening_max=1.05)
        wet = cohesive_crack(ft=ft, n_steps=80, tip_opening_max=1.6, zone_pressure=True)
        lcz = dry["l_cz"]
        rows.append([f"{0.44 / lcz:.0f}", f"{ft / 1e6:.2f}", f"{dry['p_at_tip_break'] / dry['p_lefm']:.3f}",
                     f"{dry['zone_length_at_tip_break'] / lcz:.2f}", f"{wet['p_at_tip_break'] / wet['p_lefm']:.3f}",
                     f"{wet['p_peak'] / wet['p_lefm']:.3f}", f"{wet['zone_length_at_tip_break'] / lcz:.2f}",
                     f"{dry['wall_s'] + wet['wall_s']:.0f}"])
    return {"header": ["a0 / l_cz", "ft (MPa)", "dry: p at the tip's break / p_c", "zone (l_cz)",
                       "pressurised: p at the tip's break / p_c", "peak / p_c", "zone (l_cz)", "wall s"], "rows": rows}


def notched_borehole():
    from verification.cases import notched_borehole as nb
    p_lefm = nb.K_Ic() / 1.083
    rows = []
    for n in (80, 160, 320):
        p8, r = nb.cohesive_reference(0.008, n)
        rows.append([str(n), f"{r['p_at_tip_break'] / p_lefm:.4f}", f"{p8 / p_lefm:.4f}",
                     f"{1e3 * r['zone_length_at_tip_break']:.1f}", f"{r['wall_s']:.0f}"])
    return {"header": ["notched borehole, segments", "p at the tip's break / p_LEFM", "p at 8 mm advance / p_LEFM",
                       "zone at the break (mm)", "wall s"], "rows": rows}


if __name__ == "__main__":
    import continuum_tables
    sys.exit(continuum_tables.main(tables={"griffith_size_effect": griffith_size_effect,
                                           "notched_borehole": notched_borehole},
                                   data=DATA, command="python scripts/cohesive_table.py"))
