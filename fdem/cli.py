"""Command line: `fdem run SCENE --out DIR`, `fdem resume DIR`, `fdem info SCENE [--json]`, `fdem examples DIR`,
`fdem verify`, `fdem bench`.

Bad input exits with code 2 and a one-paragraph message (no traceback); numerical trouble exits 3
with its diagnostic, after the run folder has been completed with summary.json.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import logging
import traceback

log = logging.getLogger("fdem")


# the cost of a coupled step (Example 3, 2 threads: 97 ns per element-step, docs/performance.md), for `fdem info`'s
# wall-time estimate; a solid-only scene is about twice as fast
NS_PER_ELEMENT_STEP = 100


def _progress_wanted(args=None):
    """'bar' on a terminal, 'lines' (every 5%, with an ETA, on stdout) in a batch log, None with --quiet."""
    if args is not None and getattr(args, "quiet", False):
        return None
    return "bar" if sys.stderr.isatty() and not os.environ.get("CI") else "lines"


def _setup_logging(args):
    level = logging.WARNING if args.quiet else (logging.DEBUG if args.verbose else logging.INFO)
    log.setLevel(level)
    if not any(getattr(h, "_fdem", False) for h in log.handlers):
        h = logging.StreamHandler(sys.stdout)
        h.setFormatter(logging.Formatter("fdem: %(message)s"))
        h._fdem = True
        log.addHandler(h)
    for h in log.handlers:
        if getattr(h, "_fdem", False):
            h.stream = sys.stdout      # the current stdout (a caller may have redirected it)
    log.propagate = False


class _Terminated(KeyboardInterrupt):
    """SIGTERM, handled as SIGINT is: the run folder is completed with status 'interrupted', exit 130."""


def _on_sigterm(signum, frame):
    raise _Terminated()


def _handle_sigterm():
    import signal
    import threading
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _on_sigterm)


def cmd_run(args):
    from .scene import load_scene
    return _run(load_scene(args.scene), args)


def cmd_resume(args):
    args.resume, args.overwrite = True, False
    return _run(None, args)


def _run(scene, args):
    """Run (or resume) a scene into a run folder under the contract of docs/runs.md (exit codes 0, 2, 3, 4, 130)."""
    from . import checkpoint as ckpt
    from .errors import NumericalError, SceneError
    from .estimate import check_size
    from .output import RunWriter
    from .runfolder import RunFolder, RunFolderError, check_folder, file_error, is_run_folder

    if args.steps is not None and args.steps < 1:
        raise SceneError("<command line>", "--steps", args.steps, "a positive number of steps")
    out = os.path.abspath(args.out)
    mode = "resume" if args.resume else ("overwrite" if args.overwrite else "new")
    scene_file = scene.path if scene is not None else "<command line>"
    check_folder(out, mode, scene_file)
    meta = None
    if mode == "resume":
        path = ckpt.newest_checkpoint(out) if os.path.isdir(out) else None
        if path is None:
            if scene is None or (os.path.isdir(out) and is_run_folder(out)):
                raise SceneError(scene_file, "--resume", out, message=f"{out}: no checkpoint to resume from "
                                 f"(set output.checkpoint_interval or checkpoint_time_interval in the scene; "
                                 f"{'use --overwrite to start again' if scene is not None else 'nothing to resume'})")
            mode = "new"          # nothing there yet: a job script may always pass --resume
        else:
            log.info(f"resuming from {path}")
            sim, meta = ckpt.simulation_from(path, scene)
            scene = sim.scene
            from numba import get_num_threads
            if meta.get("threads") not in (None, get_num_threads()):
                print(f"fdem: warning: the checkpoint was written on {meta['threads']} threads, this run has "
                      f"{get_num_threads()}: the contact scatter's partition differs, so the bits may too "
                      f"(NUMBA_NUM_THREADS={meta['threads']} gives the same bits)", file=sys.stderr, flush=True)
    _compile_notice()
    if meta is None:
        check_size(scene, max_memory=args.max_memory)
        from . import warmup
        warmup.start_for(scene)      # the contact kernels compile beside the meshing and the other kernels
        from .simulation import Simulation
        sim = Simulation(scene)
    target = args.steps if args.steps is not None else (meta["target_steps"] if meta and meta["target_steps"] else sim.n_steps)
    _handle_sigterm()            # again: gmsh's library resets the signal handlers when it meshes
    folder = RunFolder(out, mode, scene.path)
    writer = None
    try:
        writer = RunWriter(folder, scene, mode, resume=meta["writer"] if meta else None)
        writer.target_steps = target
        if meta:
            writer.resumed_from = {"step": meta["step"], "time": meta["time"], "commit": meta["commit"]}
        log.info(f"{scene['scene']['name']}: {sim.model.n_triangles} triangles, {sim.model.n_joints} joints, "
                 f"effects {', '.join(sim.effect_names)}; dt = {sim.dt:.3e} s ({sim.dt_reason})"
                 + (f"; from step {sim.step_count} to {target}" if meta else ""))
        for k, (dt_k, why) in sim.dt_candidates.items():
            log.debug(f"stable step of {k}: {dt_k:.4e} s ({why})")
        sim.run(steps=max(target - sim.step_count, 0), writer=writer, progress=_progress_wanted(args))
        summary = writer.finish(sim, "completed", sim.stop_reason or "completed")
    except NumericalError as e:
        _finish_quietly(writer, sim, "failed", str(e))
        print(f"fdem: run stopped: {e}\nfdem: results so far are in {out}", file=sys.stderr)
        return 3
    except KeyboardInterrupt as e:
        how = "SIGTERM" if isinstance(e, _Terminated) else "SIGINT (Ctrl-C)"
        _finish_quietly(writer, sim, "interrupted", f"interrupted by {how} at step {sim.step_count}")
        print(f"fdem: interrupted by {how} at step {sim.step_count}; results so far are in {out}"
              + ("; continue it with fdem resume" if ckpt.list_checkpoints(out) else ""), file=sys.stderr)
        return 130
    except OSError as e:
        err = file_error(e, out)
        _finish_quietly(writer, sim, "failed", f"file error: {err}", pictures=False)
        print(f"fdem: file error: {err}", file=sys.stderr)
        return 4
    except RunFolderError as e:
        _finish_quietly(writer, sim, "failed", f"file error: {e}", pictures=False)
        print(f"fdem: file error: {e}", file=sys.stderr)
        return 4
    except SceneError as e:
        _finish_quietly(writer, sim, "failed", str(e))
        raise
    except Exception as e:
        try:
            with open(os.path.join(out, "error.log"), "w") as f:
                traceback.print_exc(file=f)
        except OSError:
            pass
        _finish_quietly(writer, sim, "failed", f"internal error: {type(e).__name__}: {e}")
        print(f"fdem: internal error: {type(e).__name__}: {e} (details in {out}/error.log)", file=sys.stderr)
        return 1
    finally:
        folder.release()
    log.info(f"{sim.step_count} steps in {sim.stepping_s:.2f} s stepping "
             f"({summary.get('ns_per_element_step') or 0:.1f} ns per element-step); results in {out}")
    return 0


def _compile_notice():
    from ._env import kernels_compiled
    if not kernels_compiled():
        log.info("compiling the kernels (first run only, up to about two minutes on 2 cores; cached in "
                 f"{os.environ.get('NUMBA_CACHE_DIR') or 'fdem/kernels/__pycache__'})")


def _finish_quietly(writer, sim, status, reason, pictures=True):
    """Complete the run folder after a failure; a second failure (a full disk) must not hide the first."""
    if writer is None:
        return
    try:
        writer.finish(sim, status, reason, pictures=pictures)
    except Exception:
        pass


def scene_info(path, max_memory=None):
    from .estimate import check_size
    from .scene import load_scene
    scene = load_scene(path)
    est = check_size(scene, max_memory=max_memory)
    from .simulation import Simulation          # after the scene is accepted: a bad file is refused without Numba
    sim = Simulation(scene)
    est = dict(est, wall_time_s=sim.elements() * sim.n_steps * NS_PER_ELEMENT_STEP * 1e-9,
               ns_per_element_step_assumed=NS_PER_ELEMENT_STEP)
    return {"estimate": est, "scene": os.path.abspath(path), "name": scene["scene"]["name"], "counts": sim.counts(),
            "effects": sim.effect_names, "effects_inferred": scene.effects_inferred,
            "dt_stable": sim.dt_stable, "dt_limited_by": sim.dt_reason, "dt": sim.dt, "steps": sim.n_steps,
            "dt_estimates": {k: {"dt": v[0], "reason": v[1]} for k, v in sim.dt_candidates.items()}}


def cmd_info(args):
    info = scene_info(args.scene, args.max_memory)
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
    e = info["estimate"]
    if e["triangles"] is not None:
        print(f"estimate   {e['triangles']:.3g} triangles before meshing, about {e['memory_bytes'] / 2 ** 20:.0f} MiB")
    print(f"wall time  about {e['wall_time_s']:.3g} s of stepping (at {NS_PER_ELEMENT_STEP} ns per element-step, "
          f"the coupled Example 3 on 2 threads, docs/performance.md)")
    return 0


def cmd_examples(args):
    from .examples import copy_examples
    written = copy_examples(args.dir, overwrite=args.overwrite)
    scenes = sorted(p.name for p in written if p.suffix == ".toml")
    log.info("copied %d example files to %s: %s; run one with `fdem run %s --out run1`", len(written), args.dir,
             ", ".join(scenes), os.path.join(args.dir, scenes[0]) if scenes else "SCENE")
    return 0


def cmd_verify(args):
    try:
        from verification.report import main as verify_main
    except ImportError as e:
        print(f"fdem verify: the verification report is not available in this build ({e}); it is issue #6", file=sys.stderr)
        return 2
    return verify_main(args)


def cmd_bench(args):
    if getattr(args, "cold", None) is not None:
        from .bench.cold import main as cold_main
        return cold_main(args.cold or None, args.json)
    try:
        from .bench import main as bench_main
    except ImportError as e:
        print(f"fdem bench: the benchmark is not available in this build ({e}); it is issue #3", file=sys.stderr)
        return 2
    return bench_main(args)


def build_parser():
    from . import __version__
    p = argparse.ArgumentParser(prog="fdem", description="FDEM hydraulic-fracturing simulator (after Yan et al. 2016)")
    p.add_argument("--version", action="version", version=f"fdem {__version__}")
    # the same options before or after the command: `fdem --quiet run ...` and `fdem run ... --quiet`; after the
    # command they default to SUPPRESS, so that they do not overwrite what was given before it
    p.add_argument("--quiet", action="store_true", help="only warnings and errors (no progress)")
    p.add_argument("--verbose", action="store_true", help="also the stable steps and other details")
    p.add_argument("--threads", type=int, default=None,
                   help="threads of the Numba kernels (default: NUMBA_NUM_THREADS, or every core)")
    after = argparse.ArgumentParser(add_help=False, argument_default=argparse.SUPPRESS)
    after.add_argument("--quiet", action="store_true")
    after.add_argument("--verbose", action="store_true")
    after.add_argument("--threads", type=int)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene file", parents=[after])
    r.add_argument("scene")
    r.add_argument("--out", required=True, help="run folder")
    r.add_argument("--steps", type=int, default=None, help="override the number of steps (the run's total)")
    r.add_argument("--overwrite", action="store_true", help="clear a run folder that holds another run's results")
    r.add_argument("--resume", action="store_true",
                   help="continue the run in --out from its newest checkpoint (or start it, if --out is empty)")
    r.add_argument("--max-memory", default=None, help="refuse a scene whose estimate exceeds this (e.g. 4G, 500M; "
                   "default: the memory available)")
    r.set_defaults(func=cmd_run)
    rs = sub.add_parser("resume", help="continue a run folder from its newest checkpoint", parents=[after])
    rs.add_argument("out", help="the run folder")
    rs.add_argument("--steps", type=int, default=None, help="a new total number of steps")
    rs.add_argument("--max-memory", default=None)
    rs.set_defaults(func=cmd_resume)
    i = sub.add_parser("info", help="counts, stable steps and effects of a scene", parents=[after])
    i.add_argument("scene")
    i.add_argument("--json", action="store_true")
    i.add_argument("--max-memory", default=None)
    i.set_defaults(func=cmd_info)
    ex = sub.add_parser("examples", help="copy the example scenes and Python scripts into a folder", parents=[after])
    ex.add_argument("dir", help="the folder to copy them into (created if missing)")
    ex.add_argument("--overwrite", action="store_true", help="replace example files already in the folder")
    ex.set_defaults(func=cmd_examples)
    v = sub.add_parser("verify", help="run the verification catalogue and write the report", parents=[after])
    v.add_argument("--quick", action="store_true", help="coarse resolutions only (what CI runs)")
    v.add_argument("--cases", nargs="*", default=None, help="case names (default: all, and the stability suite)")
    v.add_argument("--out", required=True)
    v.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a local cluster)")
    v.add_argument("--workers", type=int, default=None,
                   help="local Dask workers (default: one per core this process may use: taskset and cgroups count); 0 runs every task in this process")
    v.add_argument("--no-progress", action="store_true", help="no progress bar")
    v.add_argument("--resume", action="store_true",
                   help="take the tasks that OUT/journal.jsonl holds from an interrupted run of this commit, clean, "
                        "on this machine, instead of running them again")
    v.set_defaults(func=cmd_verify)
    b = sub.add_parser("bench", help="time the kernels on a family of scenes (solid, or --coupled)", parents=[after])
    b.add_argument("--quick", action="store_true")
    b.add_argument("--json", default=None)
    b.add_argument("--coupled", action="store_true",
                   help="the coupled family (fluid networks beside their dry twins) instead of the solid one")
    b.add_argument("--repeat", type=int, default=1,
                   help="run the whole family this many times and keep each scene's fastest run (a shared machine)")
    b.add_argument("--cold", nargs="*", default=None, metavar="SCENE",
                   help="instead: the cold compile of each kernel group, the first steps of each SCENE (default: "
                        "Example 3) from an empty Numba cache in a child process")
    b.set_defaults(func=cmd_bench)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    _handle_sigterm()
    _setup_logging(args)
    from .errors import SceneError
    from .runfolder import RunFolderError, file_error
    try:
        if args.threads is not None:
            import numba
            if not 1 <= args.threads <= numba.config.NUMBA_NUM_THREADS:
                raise SceneError("<command line>", "--threads", args.threads,
                                 f"a number of threads in [1, {numba.config.NUMBA_NUM_THREADS}]")
            numba.set_num_threads(args.threads)
        return args.func(args)
    except SceneError as e:
        print(f"fdem: error: {e}", file=sys.stderr)
        return 2
    except RunFolderError as e:
        print(f"fdem: file error: {e}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        print("fdem: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of stdout ended (`fdem info SCENE | head`): no file error, nothing to say; stdout goes to
        # /dev/null so that the interpreter's last flush finds nothing to fail on, and the code is a SIGPIPE's
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as e:
        print(f"fdem: file error: {file_error(e)}", file=sys.stderr)
        return 4


if __name__ == "__main__":
    sys.exit(main())
