"""The cold compile of each kernel group (issue #26, item 1): a shipped example's first steps from an empty Numba
cache, in a child process with a fresh NUMBA_CACHE_DIR and no contact helper, with numba's compile events recorded
and each compile's exclusive time (its own, less the compiles it triggered) summed per kernel module.

    fdem bench --cold [SCENE ...]        (default: Example 3, the `make run` scene)

A compile of a function outside fdem (numpy's implementations, numba's helpers) counts towards the fdem function
whose compile triggered it. Seconds are of this machine under its present load: compare groups within one run.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

DEFAULT_SCENES = ("examples/example3_network.toml",)
TOP_FUNCTIONS = 10      # the slowest compiles listed by function


def group_of(module: str | None) -> str | None:
    """The kernel group of a function's module: the module's name under fdem.kernels, the module's own name elsewhere
    in fdem, None outside fdem."""
    if not module or not (module == "fdem" or module.startswith("fdem.")):
        return None
    parts = module.split(".")
    return parts[2] if len(parts) > 2 and parts[1] == "kernels" else ".".join(parts[1:]) or "fdem"


def exclusive_by(events, label):
    """events: [(timestamp s, "start" | "end", module[, qualname])] of nested compiles, in time order; label(module,
    qualname) names a compile's entry, None outside fdem. Returns {entry: [compiles, exclusive seconds]}; a compile
    outside fdem is charged to its nearest fdem ancestor, or to "(outside fdem)" when it has none."""
    stack, out = [], {}
    for ev in events:
        ts, kind = ev[0], ev[1]
        if kind == "start":
            stack.append([ts, label(ev[2], ev[3] if len(ev) > 3 else None), 0.0])   # start, entry, children's time
            continue
        start, entry, children = stack.pop()
        own = ts - start - children
        if stack:
            stack[-1][2] += ts - start
        if entry is None:     # charge it to the nearest fdem compile that is running
            entry = next((e for _, e, _ in reversed(stack) if e is not None), None) or "(outside fdem)"
            out.setdefault(entry, [0, 0.0])[1] += own
        else:
            counts = out.setdefault(entry, [0, 0.0])
            counts[0] += 1
            counts[1] += own
    return out


def exclusive_by_group(events):
    """exclusive_by with one entry per kernel group (group_of the module)."""
    return exclusive_by(events, lambda module, qualname: group_of(module))


def exclusive_by_function(events):
    """exclusive_by with one entry per fdem function ("group.qualname"), each of its specialisations together."""
    return exclusive_by(events, lambda module, qualname: f"{group_of(module)}.{qualname}" if group_of(module) else None)


def profile(scene_path: str, steps: int = 2) -> dict:
    """In this process (whose Numba cache should be empty): build the scene, run `steps` steps, and return the
    compile seconds per kernel group, the time to the end of the first step and the peak resident memory."""
    import resource

    from numba.core import event

    t0 = time.perf_counter()
    events = []

    class Listener(event.Listener):
        def on_start(self, ev):
            events.append((time.perf_counter(), "start") + _function(ev))

        def on_end(self, ev):
            events.append((time.perf_counter(), "end") + _function(ev))

    listener = Listener()
    event.register("numba:compile", listener)
    try:
        import fdem
        sim = fdem.Simulation(fdem.load_scene(scene_path))
        t_built = time.perf_counter() - t0
        sim.run(steps=1)
        t_first = time.perf_counter() - t0
        if steps > 1:
            sim.run(steps=steps - 1)
    finally:
        event.unregister("numba:compile", listener)
    groups = exclusive_by_group(events)
    functions = sorted(exclusive_by_function(events).items(), key=lambda x: -x[1][1])
    return {"scene": scene_path, "built_s": t_built, "first_step_s": t_first,
            "compile_s": sum(v[1] for v in groups.values()),
            "groups": {g: {"compiles": n, "seconds": s} for g, (n, s) in sorted(groups.items(), key=lambda x: -x[1][1])},
            "functions": {f: {"compiles": n, "seconds": s} for f, (n, s) in functions[:TOP_FUNCTIONS]},
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}


def _function(ev) -> tuple:
    """(module, qualname) of the function a compile event is of (None, None when it names none)."""
    fn = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
    return getattr(fn, "__module__", None), getattr(fn, "__qualname__", None)


def cold(scene_path: str, threads: int | None = None, timeout: float = 900.0) -> dict:
    """profile() of a scene in a child process with an empty cache folder of its own and no contact helper."""
    with tempfile.TemporaryDirectory(prefix="fdem-cold-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, FDEM_NO_WARMUP="1")
        if threads:
            env["NUMBA_NUM_THREADS"] = str(threads)
        r = subprocess.run([sys.executable, "-m", "fdem.bench.cold", "--child", scene_path], env=env,
                           capture_output=True, text=True, timeout=timeout)
        if r.returncode != 0:
            raise RuntimeError(f"fdem bench --cold: {scene_path}: the child exited {r.returncode}: "
                               f"{r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ''}")
        return json.loads(r.stdout.strip().splitlines()[-1])


def report_lines(rec: dict) -> list[str]:
    lines = [f"{rec['scene']}: first step {rec['first_step_s']:.1f} s after the start (scene and mesh built at "
             f"{rec['built_s']:.1f} s), {rec['compile_s']:.1f} s of compile, peak {rec['peak_rss_mb']:.0f} MB",
             f"  {'kernel group':<24}{'compiles':>9}{'compile s':>11}"]
    for g, v in rec["groups"].items():
        lines.append(f"  {g:<24}{v['compiles']:>9}{v['seconds']:>11.2f}")
    if rec.get("functions"):
        lines.append(f"  {'slowest functions':<40}{'compiles':>9}{'compile s':>11}")
        for f, v in rec["functions"].items():
            lines.append(f"  {f:<40}{v['compiles']:>9}{v['seconds']:>11.2f}")
    return lines


def main(scenes=None, json_path=None) -> int:
    from ..provenance import record
    prov = record("fdem bench --cold " + " ".join(scenes or DEFAULT_SCENES))
    out = []
    for s in scenes or DEFAULT_SCENES:
        if not os.path.exists(s):
            print(f"fdem bench --cold: {s}: no such scene file", file=sys.stderr)
            return 2
        rec = dict(cold(s), **prov)
        out.append(rec)
        print("\n".join(report_lines(rec)), flush=True)
    if json_path:
        with open(json_path, "w") as f:
            json.dump(out, f, indent=1)
        print(f"wrote {json_path}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child":
        print(json.dumps(profile(sys.argv[2])))
    else:
        sys.exit(main(sys.argv[1:] or None))
