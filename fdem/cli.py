"""Command line: `fdem run SCENE --out DIR`, `fdem info SCENE [--json]`, `fdem verify`, `fdem bench`.

Bad input exits with code 2 and a one-paragraph message (no traceback); numerical trouble exits 3
with its diagnostic, after the run folder has been completed with summary.json.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import traceback


def _progress_wanted():
    return sys.stderr.isatty() and not os.environ.get("CI")


def cmd_run(args):
    from .errors import NumericalError, SceneError
    from .output import RunWriter
    from .scene import load_scene
    from .simulation import Simulation

    scene = load_scene(args.scene)
    writer = RunWriter(args.out, scene)
    sim = None
    try:
        sim = Simulation(scene)
        print(f"fdem: {scene['scene']['name']}: {sim.model.n_triangles} triangles, {sim.model.n_joints} joints, "
              f"effects {', '.join(sim._effects)}; dt = {sim.dt:.3e} s ({sim.dt_reason})", flush=True)
        sim.run(steps=args.steps, writer=writer, progress=_progress_wanted())
    except NumericalError as e:
        writer.finish(sim, "failed", str(e))
        print(f"fdem: run stopped: {e}\nfdem: results so far are in {writer.out}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        writer.finish(sim, "interrupted", "interrupted by the user")
        print(f"fdem: interrupted; results so far are in {writer.out}", file=sys.stderr)
        return 130
    except SceneError as e:
        writer.finish(sim, "failed", str(e))
        raise
    except Exception as e:
        with open(os.path.join(writer.out, "error.log"), "w") as f:
            traceback.print_exc(file=f)
        writer.finish(sim, "failed", f"internal error: {type(e).__name__}: {e}")
        print(f"fdem: internal error: {type(e).__name__}: {e} (details in {writer.out}/error.log)", file=sys.stderr)
        return 1
    summary = writer.finish(sim, "completed", sim.stop_reason)
    print(f"fdem: {sim.step_count} steps in {sim.stepping_s:.2f} s stepping "
          f"({summary.get('ns_per_element_step') or 0:.1f} ns per element-step); results in {writer.out}")
    return 0


def scene_info(path):
    from .scene import load_scene
    from .simulation import Simulation

    scene = load_scene(path)
    sim = Simulation(scene)
    return {"scene": os.path.abspath(path), "name": scene["scene"]["name"], "counts": sim.counts(),
            "effects": list(sim._effects), "effects_inferred": scene.effects_inferred,
            "dt_stable": sim.dt_stable, "dt_limited_by": sim.dt_reason, "dt": sim.dt, "steps": sim.n_steps,
            "dt_estimates": {k: {"dt": v[0], "reason": v[1]} for k, v in sim.dt_candidates.items()}}


def cmd_info(args):
    info = scene_info(args.scene)
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    c = info["counts"]
    print(f"scene      {info['name']} ({info['scene']})")
    print(f"mesh       {c['vertices']} vertices, {c['triangles']} triangles, min angle {c['min_angle_deg']:.1f} deg")
    print(f"edges      {c['edges']} ({c['internal_edges']} internal, {c['preset_crack_edges']} on pre-set cracks)")
    print(f"joints     {c['joints']} ({c['breakable_joints']} breakable)")
    if "fluid_nodes" in c:
        print(f"fluid      {c['fluid_nodes']} fluid nodes, {c['crack_elements']} candidate crack elements")
    print(f"effects    {', '.join(info['effects'])} ({'inferred' if info['effects_inferred'] else 'from the scene'})")
    for k, v in info["dt_estimates"].items():
        print(f"dt {k:<11s} {v['dt']:.4e} s  ({v['reason']})")
    print(f"dt         {info['dt']:.4e} s, {info['steps']} steps")
    return 0


def cmd_verify(args):
    try:
        from verification.report import main as verify_main
    except ImportError as e:
        print(f"fdem verify: the verification report is not available in this build ({e}); it is issue #6", file=sys.stderr)
        return 2
    return verify_main(args)


def cmd_bench(args):
    try:
        from .bench import main as bench_main
    except ImportError as e:
        print(f"fdem bench: the benchmark is not available in this build ({e}); it is issue #3", file=sys.stderr)
        return 2
    return bench_main(args)


def build_parser():
    p = argparse.ArgumentParser(prog="fdem", description="FDEM hydraulic-fracturing simulator (after Yan et al. 2016)")
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene file")
    r.add_argument("scene")
    r.add_argument("--out", required=True, help="run folder")
    r.add_argument("--steps", type=int, default=None, help="override the number of steps")
    r.set_defaults(func=cmd_run)
    i = sub.add_parser("info", help="counts, stable steps and effects of a scene")
    i.add_argument("scene")
    i.add_argument("--json", action="store_true")
    i.set_defaults(func=cmd_info)
    v = sub.add_parser("verify", help="run the verification catalogue and write the report")
    v.add_argument("--quick", action="store_true", help="coarse resolutions only (what CI runs)")
    v.add_argument("--cases", nargs="*", default=None, help="case names (default: all, and the stability suite)")
    v.add_argument("--out", required=True)
    v.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a local cluster)")
    v.add_argument("--workers", type=int, default=None,
                   help="local Dask workers (default: one per core); 0 runs every task in this process")
    v.add_argument("--no-progress", action="store_true", help="no progress bar")
    v.set_defaults(func=cmd_verify)
    b = sub.add_parser("bench", help="time the solid kernels on a family of scenes")
    b.add_argument("--quick", action="store_true")
    b.add_argument("--json", default=None)
    b.add_argument("--repeat", type=int, default=1,
                   help="run the whole family this many times and keep each scene's fastest run (a shared machine)")
    b.set_defaults(func=cmd_bench)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    from .errors import SceneError
    try:
        return args.func(args)
    except SceneError as e:
        print(f"fdem: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
