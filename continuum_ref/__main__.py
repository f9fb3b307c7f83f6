"""python -m continuum_ref CASE --out DIR [--h H] [--scheme bdf2|euler]: run one reference solver and write
result.json and the fields (XDMF); --scheme is the time scheme of the poroelastic cases (terzaghi, mandel). Runs the same under `mpirun -n N`: rank 0 writes result.json, the XDMF is written in parallel
(cohesive-crack: one rank, no fields; --h is its segment length)."""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from . import ContinuumError, SolverError
from . import _dolfinx as dx

CASES = ("dam", "crack-diffusion", "kirsch", "sneddon", "notched-borehole", "cohesive-crack", "terzaghi", "mandel")


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m continuum_ref")
    p.add_argument("case", choices=CASES)
    p.add_argument("--out", required=True)
    p.add_argument("--h", type=float, default=None, help="mesh size (m)")
    p.add_argument("--scheme", choices=("bdf2", "euler"), default=None,
                   help="time scheme of terzaghi and mandel (default bdf2; euler: backward Euler)")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    try:
        if a.h is not None and not a.h > 0:
            raise ContinuumError(f"--h = {a.h!r}: expected a positive mesh size (m)")
        if a.scheme is not None and a.case not in ("terzaghi", "mandel"):
            raise ContinuumError(f"--scheme = {a.scheme}: {a.case} has no time scheme to choose (terzaghi and mandel "
                                 "have)")
        scheme = a.scheme or "bdf2"
        if a.case == "cohesive-crack":
            # the Griffith crack of the propagation cases (a0 = 0.44 m, 16 m fixed plate), its zone dry and pressurised
            from .cohesive import cohesive_crack
            out = {}
            for name, zp in (("dry", False), ("pressurised", True)):
                kw = {"n_segments": max(4, int(round(8 * 0.04363 / a.h)))} if a.h else {}
                r = cohesive_crack(zone_pressure=zp, tip_opening_max=1.5, **kw)
                out[name] = {"path": {k: v.tolist() for k, v in r["path"].items()},
                             **{k: r[k] for k in ("p_at_tip_break", "p_peak", "zone_length_at_tip_break", "p_lefm", "l_cz",
                                                  "w_res", "unloading", "n_segments", "dofs", "wall_s")}}
        elif a.case == "dam":
            from .seepage import dam
            n = 64 if a.h is None else max(2, int(round(4.0 / a.h)))
            r = dam(n=n)
            out = {k: r[k] for k in ("discharge", "discharge_exact", "exit_height", "free_surface", "snes_iterations", "wall_s")}
            out["cells"] = list(r["cells"])
            if dx.COMM.rank == 0:
                np.savetxt(os.path.join(a.out, "w.csv"), np.column_stack([r["coordinates"], r["w"]]), delimiter=",",
                           header="x,y,w", comments="")
        elif a.case == "kirsch":
            from .elasticity import kirsch
            r = kirsch(pressure=1e6, sxx=-2e6, syy=-1e6, h_wall=a.h)
            out = {ax: {k: np.asarray(v).tolist() for k, v in r[ax].items()} for ax in ("x_axis", "y_axis")}
            out.update(hoop_at_wall=r["hoop_at_wall"], wall_s=r["wall_s"], dofs=r["dofs"])
        elif a.case == "sneddon":
            from .elasticity import sneddon
            r = sneddon(h_tip=a.h)
            out = {"x": r["x"].tolist(), "w": r["w"].tolist(), **{k: r[k] for k in ("w_centre", "K_I", "J", "volume", "wall_s", "dofs")}}
        elif a.case == "notched-borehole":
            from .elasticity import notched_borehole
            out = {}
            for ang in (0.0, 30.0):
                r = notched_borehole(angle_deg=ang, h_tip=a.h)
                out[f"{ang:g}deg"] = {k: r[k] for k in ("K_I_tips", "K_I", "K_I_over_p", "K_II_over_K_I_tips",
                                                        "kink_angle_deg_tips", "T_stress_tips", "T_eff_tips",
                                                        "biaxiality_tips", "wall_s", "dofs")}
                dx.write_xdmf(os.path.join(a.out, f"fields_{ang:g}deg.xdmf"), r["fields"])
        elif a.case == "terzaghi":
            # a 1 m column, E = 1 GPa, nu = 0.3, alpha = 0.9, M = 5 GPa, kappa = 1e-10 m^2/(Pa s), 1 MPa load
            from .poroelasticity import terzaghi
            ny = 32 if a.h is None else max(2, int(round(1.0 / a.h)))
            r = terzaghi(ny=ny, steps_per_decade=40, scheme=scheme)
            out = {"depth": r["depth"].tolist(), "T": r["T"], "t": r["t"], "p": [q.tolist() for q in r["p"]],
                   **{k: r[k] for k in ("settlement", "p_initial", "settlement_initial", "c_v", "dofs", "steps", "wall_s")},
                   "scheme": scheme}
            out["p_initial"] = np.asarray(out["p_initial"]).tolist()
        elif a.case == "mandel":
            # a 2 m x 2 m specimen (quarter 1 m x 1 m), the Terzaghi case's rock, 2 MN per m on the plate (1 on the quarter)
            from .poroelasticity import mandel
            n = 32 if a.h is None else max(2, int(round(1.0 / a.h)))
            r = mandel(nx=n, ny=n, steps_per_decade=40, scheme=scheme)
            out = {"x": r["x"].tolist(), "T": r["T"], "t": r["t"], "p": [q.tolist() for q in r["p"]],
                   "p_initial": np.asarray(r["p_initial"]).tolist(),
                   **{k: r[k] for k in ("p_centre", "plate_u", "plate_u_initial", "c", "dofs", "steps", "wall_s")},
                   "scheme": scheme}
        else:
            from .seepage import crack_diffusion
            n = 80 if a.h is None else max(2, int(round(1.0 / a.h)))
            r = crack_diffusion(n=n)
            out = {"x": r["x"].tolist(), "T": r["T"], "t": r["t"], "p": [q.tolist() for q in r["p"]], "wall_s": r["wall_s"]}
        if a.case not in ("notched-borehole", "cohesive-crack"):
            dx.write_xdmf(os.path.join(a.out, "fields.xdmf"), r["fields"])
    except (ContinuumError, SolverError) as e:
        print(f"continuum_ref: error: {e}", file=sys.stderr)
        return 2
    out["mpi_ranks"] = dx.COMM.size
    if dx.COMM.rank == 0:
        with open(os.path.join(a.out, "result.json"), "w") as f:
            json.dump(out, f, indent=1)
        print(f"continuum_ref: {a.case}: wrote {os.path.join(a.out, 'result.json')} and the fields (XDMF, for ParaView)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
