"""Example 4: what decides the fracture path? Runs the case's `run` (the paper's 50 MPa/s ramp) on chosen meshes
with Munjiza's damping ratio, the fracture energy GI or the mesh's vertex jitter changed (docs/examples.md, "What
decides the path"), two runs side by side, and prints per run the path direction, the tips' turns, the meanders'
amplitude, the pressures, the fracture's speed through the judged window, the steps and the wall time. The
records go to docs/data/example4_path_experiments.json (merged by run, so runs can be added):
    .venv/bin/python scripts/example4_path_experiments.py RUN [RUN ...]
RUN is a comma-separated list of key=value among angle (0 = Model I, 30 = Model II; default 0), h (mm, default 2),
damping (default 0.5, the scene's), GI (J/m^2, default 1.0, Table 2's), jitter (geometry.node_jitter, default 0),
seed (geometry.jitter_seed, default 0), rate (MPa/s, default 50, the paper's), preramp (MPa, default 0: the
pressure reached first at 50 MPa/s, below initiation), fine (mm, default 0: none; the mesh size in a disc of radius
disc mm, default 35, centred on each pre-set tip: geometry.refine, h outside it, the wall and the cracks at fine / 2),
e.g. h=2.04,damping=1 or h=2.04,rate=2,preramp=0.18 or h=2,fine=0.75.
With no RUN it prints the table of the stored runs, then the per-tip scatter of the direction by mesh size over
the report's Delaunay runs at 50 MPa/s (docs/verification/results.json) and the stored runs with nothing changed."""
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
OUT = os.path.join(os.path.dirname(__file__), "..", "docs", "data", "example4_path_experiments.json")
DEFAULTS = {"angle": 0, "h": 2.0, "damping": 0.5, "GI": 1.0, "jitter": 0.0, "seed": 0, "rate": 50.0, "preramp": 0.0,
            "fine": 0.0, "disc": 35.0}
LATER = ("rate", "preramp", "fine", "disc")         # keys added later: named in a run's key only where not the default
RHO, E = 1100.0, 4e9


def load():
    """The stored runs: {run key: record}."""
    return json.load(open(OUT)) if os.path.exists(OUT) else {}


def parse(arg):
    spec = dict(DEFAULTS)
    for item in arg.split(","):
        k, eq, v = item.partition("=")
        if not eq or k not in DEFAULTS:
            raise ValueError(f"{item!r}: expected key=value with a key among {', '.join(DEFAULTS)}")
        try:
            spec[k] = type(DEFAULTS[k])(v)
        except ValueError:
            raise ValueError(f"{item!r}: {k} must be {'an integer' if isinstance(DEFAULTS[k], int) else 'a number'}")
    if spec["angle"] not in (0, 30):
        raise ValueError(f"angle={spec['angle']}: expected 0 (Model I) or 30 (Model II)")
    return spec


def key(spec):
    return ",".join(f"{k}={spec[k]:g}" for k in DEFAULTS if k not in LATER or spec[k] != DEFAULTS[k])


def refine_discs(spec):
    """geometry.refine for the spec: a disc of radius spec["disc"] mm and mesh size spec["fine"] mm on each pre-set tip
    (none where fine is 0)."""
    from verification.cases import _example4 as E4
    return E4.tip_discs(spec["angle"], spec["disc"] * 1e-3, spec["fine"] * 1e-3) if spec["fine"] else []


def one(spec):
    from verification.cases import _example4 as E4
    task = {"method": "fdem", "h": spec["h"] * 1e-3, "angle": spec["angle"], "rate_Pa_per_s": spec["rate"] * 1e6,
            "preramp_Pa": spec["preramp"] * 1e6, "target": False,
            "material": {"damping_ratio": spec["damping"], "GI": spec["GI"]},
            "geometry": {"node_jitter": spec["jitter"], "jitter_seed": spec["seed"], "refine": refine_discs(spec)}}
    t0 = time.perf_counter()
    rec = E4.run(task)
    rec["wall_s"] = time.perf_counter() - t0
    rec["spec"] = spec
    rec["window_speed_m_per_s"] = E4.front_speeds(rec["broken_midpoints"], rec["broken_time_s"], spec["angle"])
    return rec


def main(argv):
    try:
        specs = [parse(a) for a in argv]
    except ValueError as e:
        sys.exit(f"example4_path_experiments.py: {e}")
    if specs:
        with ProcessPoolExecutor(2) as pool:
            for spec, rec in zip(specs, pool.map(one, specs)):
                # after each run, so a stopped sweep keeps what it has; read again first, so that runs written
                # meanwhile by another sweep are kept
                store = load()
                store[key(spec)] = rec
                os.makedirs(os.path.dirname(OUT), exist_ok=True)
                with open(OUT, "w") as f:
                    json.dump(store, f)
    store = load()
    print(table(store))
    print()
    print(scatter_table(store))


def scatter_table(store):
    """Per mesh size (sizes within 3% pooled: a size and its realisations), the signed per-tip directions of the
    report's Example 4 runs at 50 MPa/s and of the stored runs that change nothing: their count, rms, mean, largest,
    and how many runs keep both tips within 10 deg."""
    res = json.load(open(os.path.join(os.path.dirname(OUT), "..", "verification", "results.json")))
    runs = [(r["h"] * 1e3, r["values"]) for c in res["cases"] if c["name"].startswith("example4")
            for r in c["runs"] if r["values"].get("ramp_MPa_per_s") == 50.0]
    plain = {k: v for k, v in DEFAULTS.items() if k not in ("angle", "h", "fine", "disc")}
    runs = [(h, "", v) for h, v in runs]
    for r in store.values():
        s = dict(DEFAULTS, **r["spec"])
        if all(s[k] == v for k, v in plain.items()):
            # a refined run is grouped by the size in its discs, where the path is judged
            runs.append((s["fine"], f" in {s['disc']:g} mm discs, {s['h']:g} outside", r["values"]) if s["fine"]
                        else (s["h"], "", r["values"]))
    runs = list({(round(h, 6), where, v["path_turn_tip_a_deg"], v["path_turn_tip_b_deg"]): (h, where, v)
                 for h, where, v in runs}.values())
    groups = {}
    for h, where, v in sorted(runs, key=lambda x: x[0]):
        base = next((b for b in groups if b[1] == where and b[0] <= h <= b[0] * 1.031), (h, where))
        groups.setdefault(base, []).append([np.nan if v[k] is None else v[k]
                                            for k in ("path_turn_tip_a_deg", "path_turn_tip_b_deg")])
    lines = ["| h (mm, with realisations up to 3% larger) | runs | tips grown | rms of the direction (deg) | "
             "mean (deg) | largest (deg) | runs with both tips within 10 deg |", "|" + "---|" * 7]
    for h, where in sorted(groups, reverse=True):
        t = np.array(groups[h, where])
        lines.append(f"| {h:g}{where} | {len(t)} | {int(np.isfinite(t).sum())} | {np.sqrt(np.nanmean(t ** 2)):.1f} | "
                     f"{np.nanmean(t):.1f} | {np.nanmax(np.abs(t)):.1f} | "
                     f"{int((np.abs(np.nan_to_num(t, nan=90.0)).max(axis=1) <= 10).sum())} of {len(t)} |")
    return "\n".join(lines)


def table(store):
    from verification.cases import _example4 as E4
    lines = ["| model | h (mm) | jitter (seed) | damping ratio | eta in the corridor (Pa s) | GI (J/m^2) | "
             "ramp (MPa/s, from MPa) | direction (deg) | tip a / tip b (deg) | meanders, rms 5-60 mm (mm) | "
             "initiation / split (MPa) | front speed 5-30 mm, tip a / b (m/s) | steps | wall (s) |",
             "|" + "---|" * 14]
    specs = {k: dict(DEFAULTS, **store[k]["spec"]) for k in store}
    for k in sorted(store, key=lambda k: tuple(specs[k][x] for x in ("angle", "fine", "jitter", "rate", "h", "damping",
                                                                      "GI", "seed"))):
        r, s = store[k], specs[k]
        v = r["values"]
        eta = s["damping"] * 2 * math.sqrt(3) / 2 * (s["fine"] or s["h"]) * 1e-3 * math.sqrt(E * RHO)   # in the discs
        f = lambda x: "-" if x is None else f"{x:.1f}"
        size = f"{s['fine']:g} in {s['disc']:g} mm discs, {s['h']:g} outside" if s["fine"] else f"{s['h']:g}"
        lines.append(f"| {'I' if s['angle'] == 0 else 'II'} | {size} | {s['jitter']:g} ({s['seed']}) | "
                     f"{s['damping']:g} | {eta:.0f} | {s['GI']:g} | {s['rate']:g} from {s['preramp']:g} | "
                     f"{r['error']['path_direction_deg']:.1f} | "
                     f"{f(v['path_turn_tip_a_deg'])} / {f(v['path_turn_tip_b_deg'])} | "
                     f"{E4.meander_rms_mm(r['broken_midpoints'], s['angle']):.2f} | "
                     f"{v['initiation_MPa'] or float('nan'):.3f} / {v['breakdown_MPa'] or float('nan'):.3f} | "
                     f"{' / '.join(f(x) for x in r['window_speed_m_per_s'])} | {r['steps']} | {r['wall_s']:.0f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    main(sys.argv[1:])
