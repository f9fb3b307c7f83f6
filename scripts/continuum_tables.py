"""The convergence tables of docs/continuum_ref.md, computed: .venv/bin/python scripts/continuum_tables.py

Writes docs/data/continuum_tables.json (every table, each with the commit, machine, command and date that made it)
and rewrites the
`<!-- table: data/continuum_tables.json#NAME -->` blocks of the docs from it (verification/doc_tables.py);
`tests/unit/test_docs.py` keeps the pages equal to the file. `--only NAME ...` recomputes some tables and keeps the
others, each table with the commit, machine and date of its own computation.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
DATA = os.path.join(ROOT, "docs", "data", "continuum_tables.json")


def crack_diffusion():
    import continuum_ref.seepage as s
    from verification.analytical import carslaw_jaeger
    rows = []
    for n, st in ((20, 200), (40, 400), (80, 800), (160, 1600)):
        errs, walls = [], []
        for sch in ("be", "cn"):
            r = s.crack_diffusion(n=n, steps_per_unit_T=st, scheme=sch)
            errs.append(", ".join(f"{np.abs(p / 9.5e6 - carslaw_jaeger(1 - r['x'], T)).max():.2e}"
                                  for T, p in zip(r["T"], r["p"])))
            walls.append(f"{r['wall_s']:.2f}")
        rows.append([str(n), f"1/{st}", errs[0], errs[1], walls[0], walls[1]])
    return {"header": ["cells", "dT", "BE max err (T=0.1, 0.3, 0.5)", "CN max err", "BE wall s", "CN wall s"],
            "rows": rows}


def dam():
    import continuum_ref.seepage as s
    rows = []
    for n in (16, 32, 64, 128):
        d = s.dam(n=n)
        rows.append([str(n), f"{d['discharge'] / d['discharge_exact'] - 1:.1e}", f"{d['exit_height']:.4f}",
                     f"{np.interp(6.0, d['free_surface']['x'], d['free_surface']['h']):.4f}", str(d["snes_iterations"]),
                     f"{d['wall_s']:.2f}"])
    return {"header": ["cells (height)", "discharge error", "exit height (m)", "h(6 m)", "SNES its", "wall s"],
            "rows": rows}


def kirsch():
    from continuum_ref.elasticity import kirsch as run
    from verification.analytical import kirsch_stresses
    rows = []
    for f in (4, 8, 16, 32):
        r = run(radius=0.1, pressure=0.0, sxx=-1e6, syy=0.0, h_wall=0.1 / f)
        d = r["y_axis"]
        srr, stt = kirsch_stresses(d["r"], np.pi / 2, 0.1, 0.0, -1e6, 0.0)
        far = d["r"] >= 0.2
        ray = max(np.abs(d["srr"][far] - srr[far]).max(), np.abs(d["stt"][far] - stt[far]).max()) / 3e6
        rows.append([f"a/{f}", str(r["dofs"]), f"{d['stt'][0] / stt[0] - 1:+.2%}", f"{ray:.2%}", f"{r['wall_s']:.2f}"])
    return {"header": ["h at the wall", "dofs", "hoop error at the wall (uniaxial, y axis)", "max ray error r >= 2a",
                       "wall s"], "rows": rows}


def sneddon():
    from continuum_ref.elasticity import sneddon as run
    c, p, E, nu = 0.1, 1e6, 10e9, 0.25
    rows = []
    for f in (10, 20, 40, 80):
        r = run(c=c, pressure=p, E=E, nu=nu, h_tip=c / f)
        w0 = 4 * p * (1 - nu ** 2) / E * c
        V = 2 * math.pi * c * c * p * (1 - nu ** 2) / E
        rows.append([f"c/{f}", str(r["dofs"]), f"{r['K_I'] / (p * math.sqrt(math.pi * c)) - 1:+.2%}",
                     f"{r['w_centre'] / w0 - 1:+.2%}", f"{r['volume'] / V - 1:+.2%}", f"{r['wall_s']:.2f}"])
    return {"header": ["h at the crack", "dofs", "K_I error (J-integral)", "centre opening error", "volume error",
                       "wall s"], "rows": rows}


def notched_borehole():
    from continuum_ref.elasticity import notched_borehole as run
    Kic = math.sqrt(1.0 * 4e9 / (1 - 0.3 ** 2))       # Example 4's plaster: K_Ic = sqrt(GI E')
    p = 1e6                                          # the solver's default pressure; K_I and T are linear in it
    rows = []
    for ang in (0.0, 30.0):
        for f in (10, 20, 40, 80):
            r = run(angle_deg=ang, h_tip=0.02 / f, pressure=p)
            k1, k2 = r["K_I_tips"]
            t1, t2 = r["T_eff_tips"]
            m1, m2 = r["K_II_over_K_I_tips"]
            a1, a2 = r["kink_angle_deg_tips"]
            rows.append([f"{ang:g} deg", f"L/{f}", str(r["dofs"]), f"{k1 / p:.4f}, {k2 / p:.4f}",
                         f"{r['initiation_pressure'](Kic) / 1e3:.1f}", f"{t1 / p:.3f}, {t2 / p:.3f}",
                         f"{m1:.1e}, {m2:.1e}", f"{a1:.2f}, {a2:.2f}", f"{r['wall_s']:.2f}"])
    return {"header": ["angle", "h at the crack", "dofs", "K_I/p (m^0.5), tips 1 and 2", "p_i = K_Ic/(K_I/p) (kPa)",
                       "T_eff / p, tips 1 and 2", "K_II / K_I, tips 1 and 2", "kink (deg), tips 1 and 2", "wall s"],
            "rows": rows}


BIOT = dict(E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=1e-10)     # the rock of tests/continuum/test_poroelastic_ref.py
SCHEME = {"bdf2": "BDF2", "euler": "backward Euler"}


def terzaghi():
    from continuum_ref.poroelasticity import terzaghi as run
    from verification.analytical.poroelastic import terzaghi_parameters, terzaghi_pressure, terzaghi_settlement
    load = 1e6
    c = terzaghi_parameters(BIOT["E"], BIOT["nu"], BIOT["alpha"], BIOT["M"], BIOT["kappa"], load, 1.0)
    rows = []
    for scheme, n, spd in ((s, n, spd) for s in ("bdf2", "euler") for n, spd in ((8, 10), (16, 20), (32, 40), (64, 80))):
        r = run(ny=n, steps_per_decade=spd, load=load, scheme=scheme, **BIOT)
        ep = max(np.abs(p - terzaghi_pressure(r["depth"], t, c["p0"], c["c_v"], 1.0)).max() for p, t in zip(r["p"], r["t"]))
        es = max(abs(s - terzaghi_settlement(t, c["s0"], c["s_inf"], c["c_v"], 1.0)) for s, t in zip(r["settlement"], r["t"]))
        rows.append([SCHEME[scheme], str(n), str(spd), str(r["dofs"]), f"{ep / load:.2e}", f"{es / c['s_inf']:.2e}",
                     f"{r['wall_s']:.1f}"])
    return {"header": ["scheme", "cells over H", "steps per decade of T", "dofs", "max abs(p - series) / load",
                       "max abs(s - series) / s_inf", "wall s"], "rows": rows}


def mandel():
    from continuum_ref.poroelasticity import mandel as run
    from verification.analytical.poroelastic import mandel_parameters, mandel_pressure, mandel_top_displacement
    force = 1e6
    par = mandel_parameters(BIOT["E"], BIOT["nu"], BIOT["alpha"], BIOT["M"], BIOT["kappa"], force, 1.0)
    rows = []
    for scheme, n, spd in ((s, n, spd) for s in ("bdf2", "euler") for n, spd in ((8, 10), (16, 20), (32, 40), (64, 80))):
        r = run(nx=n, ny=n, steps_per_decade=spd, force=force, scheme=scheme, **BIOT)
        exact = [mandel_pressure(r["x"], t, par, 1.0, BIOT["nu"]) for t in r["t"]]
        ec = max(abs(pc - e[0]) for pc, e in zip(r["p_centre"], exact)) / par["p0"]
        ep = max(np.abs(p - e).max() for p, e in zip(r["p"], exact)) / par["p0"]
        eu = max(abs(U / mandel_top_displacement(t, par, 1.0, 1.0, BIOT["nu"], force) - 1) for U, t in zip(r["plate_u"], r["t"]))
        peak, series_peak = max(r["p_centre"]) / par["p0"], max(e[0] for e in exact) / par["p0"]
        rows.append([SCHEME[scheme], f"{n} x {n}", str(spd), str(r["dofs"]), f"{ec:.2e}", f"{ep:.2e}", f"{eu:.2e}",
                     f"{peak:.4f} ({series_peak:.4f})", f"{r['wall_s']:.1f}"])
    return {"header": ["scheme", "cells", "steps per decade of T", "dofs", "centre p error / p0", "max p error on y = 0 / p0",
                       "plate displacement error", "largest centre p / p0 over the output times (series)", "wall s"],
            "rows": rows}


TABLES = {"crack_diffusion": crack_diffusion, "dam": dam, "kirsch": kirsch, "sneddon": sneddon,
          "notched_borehole": notched_borehole, "terzaghi": terzaghi, "mandel": mandel}


def main(argv=None, tables=TABLES, data=DATA, command="python scripts/continuum_tables.py"):
    from verification import doc_tables
    from fdem.provenance import record
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", choices=sorted(tables), default=None)
    args = ap.parse_args(argv)
    out = json.load(open(data)) if args.only and os.path.exists(data) else {"tables": {}}
    prov = record(command + (" --only " + " ".join(args.only) if args.only else ""))
    for name in args.only or tables:
        # each table carries where it came from: a later --only run recomputes some and leaves the others' records
        out["tables"][name] = {**tables[name](), **prov}
        print(doc_tables.render_table(out["tables"][name]))
    os.makedirs(os.path.dirname(data), exist_ok=True)
    with open(data, "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")
    return doc_tables.main([])


if __name__ == "__main__":
    sys.exit(main())
