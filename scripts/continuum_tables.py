"""Print the convergence tables of docs/continuum_ref.md: .venv/bin/python scripts/continuum_tables.py"""
import numpy as np

import continuum_ref.seepage as s
from verification.analytical import carslaw_jaeger

print("| cells | dT | BE max err (T=0.1, 0.3, 0.5) | CN max err | BE wall s | CN wall s |")
print("|---|---|---|---|---|---|")
for n, st in ((20, 200), (40, 400), (80, 800), (160, 1600)):
    row, ws = [], []
    for sch in ("be", "cn"):
        r = s.crack_diffusion(n=n, steps_per_unit_T=st, scheme=sch)
        row.append(", ".join(f"{np.abs(p / 9.5e6 - carslaw_jaeger(1 - r['x'], T)).max():.2e}" for T, p in zip(r["T"], r["p"])))
        ws.append(r["wall_s"])
    print(f"| {n} | 1/{st} | {row[0]} | {row[1]} | {ws[0]:.2f} | {ws[1]:.2f} |")
print()
print("| cells (height) | discharge error | exit height (m) | h(6 m) | SNES its | wall s |")
print("|---|---|---|---|---|---|")
for n in (16, 32, 64, 128):
    d = s.dam(n=n)
    print(f"| {n} | {d['discharge'] / d['discharge_exact'] - 1:.1e} | {d['exit_height']:.4f} | "
          f"{np.interp(6.0, d['free_surface']['x'], d['free_surface']['h']):.4f} | {d['snes_iterations']} | {d['wall_s']:.2f} |")

print()
from continuum_ref.elasticity import kirsch
from verification.analytical import kirsch_stresses
print("| h at the wall | dofs | hoop error at the wall (uniaxial, y axis) | max ray error r >= 2a | wall s |")
print("|---|---|---|---|---|")
for f in (4, 8, 16, 32):
    r = kirsch(radius=0.1, pressure=0.0, sxx=-1e6, syy=0.0, h_wall=0.1 / f)
    d = r["y_axis"]
    srr, stt = kirsch_stresses(d["r"], np.pi / 2, 0.1, 0.0, -1e6, 0.0)
    far = d["r"] >= 0.2
    ray = max(np.abs(d["srr"][far] - srr[far]).max(), np.abs(d["stt"][far] - stt[far]).max()) / 3e6
    print(f"| a/{f} | {r['dofs']} | {d['stt'][0] / stt[0] - 1:+.2%} | {ray:.2%} | {r['wall_s']:.2f} |")
