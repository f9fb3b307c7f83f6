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

print()
import math
from continuum_ref.elasticity import notched_borehole, sneddon
c, p, E, nu = 0.1, 1e6, 10e9, 0.25
print("| h at the crack | dofs | K_I error (J-integral) | centre opening error | volume error | wall s |")
print("|---|---|---|---|---|---|")
for f in (10, 20, 40, 80):
    r = sneddon(c=c, pressure=p, E=E, nu=nu, h_tip=c / f)
    w0 = 4 * p * (1 - nu ** 2) / E * c
    V = 2 * math.pi * c * c * p * (1 - nu ** 2) / E
    print(f"| c/{f} | {r['dofs']} | {r['K_I'] / (p * math.sqrt(math.pi * c)) - 1:+.2%} | {r['w_centre'] / w0 - 1:+.2%} | "
          f"{r['volume'] / V - 1:+.2%} | {r['wall_s']:.2f} |")
print()
print("| angle | h at the crack | dofs | K_I/p (m^0.5), tips 1 and 2 | p_i = K_Ic/(K_I/p) for Example 4's plaster (kPa) | wall s |")
print("|---|---|---|---|---|---|")
Kic = math.sqrt(1.0 * 4e9 / (1 - 0.3 ** 2))
for ang in (0.0, 30.0):
    for f in (10, 20, 40, 80):
        r = notched_borehole(angle_deg=ang, h_tip=0.02 / f)
        k1, k2 = r["K_I_tips"]
        print(f"| {ang:g} deg | L/{f} | {r['dofs']} | {k1 / 1e6:.4f}, {k2 / 1e6:.4f} | {r['initiation_pressure'](Kic) / 1e3:.1f} | {r['wall_s']:.2f} |")
