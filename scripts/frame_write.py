"""What writing a run's VTU frames costs beside its stepping, at each output.compression setting (a benchmark
script: it prints figures).

    .venv/bin/python scripts/frame_write.py [SCENE] [STEPS]    # default examples/example3_network.toml 3000

Steps the scene STEPS steps (cracks and fluid as a run has them by then), then writes its frames (solid, cracks,
fluid, as `fdem run` does: RunWriter.frame) in rounds, each round one frame at every setting in turn (zlib at levels
1, 6 and 9, and none), into a temporary folder. Prints per setting the median and fastest milliseconds of a frame
over the rounds and its bytes, the stepping's milliseconds per step, and what a frame every output.interval steps
of the scene adds to the stepping; then the commit, machine and date.
"""
import os
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from fdem.output import RunWriter                   # noqa: E402
from fdem.provenance import record                  # noqa: E402
from fdem.scene import load_scene                   # noqa: E402
from fdem.simulation import Simulation              # noqa: E402

ROUNDS = 9
SETTINGS = (("zlib, level 1", {"output.compression": "zlib", "output.compression_level": 1}),
            ("zlib, level 6", {"output.compression": "zlib", "output.compression_level": 6}),
            ("zlib, level 9", {"output.compression": "zlib", "output.compression_level": 9}),
            ("none", {"output.compression": "none"}))


def main(path, steps):
    scene = load_scene(path)
    sim = Simulation(scene)
    sim.step()
    t0 = time.perf_counter()
    sim.run(steps=steps - 1)
    step_ms = 1e3 * (time.perf_counter() - t0) / (steps - 1)
    interval = scene["output"]["interval"]
    with tempfile.TemporaryDirectory() as tmp:
        writers = {name: RunWriter(os.path.join(tmp, str(k)), scene.with_changes(changes))
                   for k, (name, changes) in enumerate(SETTINGS)}
        for w in writers.values():
            w.frame(sim)           # fields.json and the first frame's imports outside the timing
        ms = {name: [] for name in writers}
        size = {}
        for _ in range(ROUNDS):
            for name, w in writers.items():
                k = w.frame_index
                t0 = time.perf_counter()
                w.frame(sim)
                ms[name].append(1e3 * (time.perf_counter() - t0))
                frames = os.path.join(w.out, "frames")
                size[name] = sum(os.path.getsize(os.path.join(frames, f)) for f in os.listdir(frames)
                                 if f.endswith(f"_{k:05d}.vtu"))
    prov = record(f"scripts/frame_write.py {path} {steps}")
    print(f"{path}: {sim.model.n_triangles} triangles, after {steps} steps; stepping {step_ms:.2f} ms a step; "
          f"a frame every {interval} steps")
    print(f"  {'setting':<16s}{'median ms':>10s}{'fastest':>9s}{'KiB':>8s}{'of stepping':>13s}")
    for name in writers:
        med = statistics.median(ms[name])
        share = med / (interval * step_ms) if interval else float("nan")
        print(f"  {name:<16s}{med:10.1f}{min(ms[name]):9.1f}{size[name] / 1024:8.0f}{100 * share:12.0f}%")
    print(f"(medians and fastest of {ROUNDS} rounds; a frame is every file of one output: solid, cracks, fluid)")
    print(f"commit {prov['commit'][:7]}{' (dirty)' if prov['dirty'] else ''}, {prov['machine']}, {prov['date'][:10]}")


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) > 2 or (len(args) == 2 and (not args[1].isdigit() or int(args[1]) < 2)):
        sys.exit("usage: scripts/frame_write.py [SCENE] [STEPS] (STEPS a whole number, 2 or more)")
    main(args[0] if args else "examples/example3_network.toml", int(args[1]) if len(args) == 2 else 3000)
