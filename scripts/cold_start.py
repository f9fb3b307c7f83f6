"""The cold start of every shipped example (issue #26, item 1), the table of docs/performance.md, measured:
    .venv/bin/python scripts/cold_start.py [--only cold_start] [--examples NAME ...] [--repeat N]
Each example runs as a user runs it, `fdem run EXAMPLE --steps 20 --out DIR`, in a new process with an empty Numba
cache of its own (NUMBA_CACHE_DIR in a fresh temporary folder), one after the other on this machine's default threads.
The clock starts when the process is started and stops at its first progress line (printed after the first step
that completes a twentieth of the run: here the first step; a steady scene, which prints none, at the end of its
solve); the table gives that time, the whole command's time
(with writing the run folder's pictures), and the largest peak memory of the run and its helper process (the
largest, not their sum: RUSAGE_CHILDREN). With `fdem run`'s contact helper on, as shipped, and, for the examples
with contact, off (FDEM_NO_WARMUP=1) beside it. Writes docs/data/cold_start.json with the commit, the machine and
the command, and the docs' blocks, as scripts/continuum_tables.py does. `--before CMD --after CMD` run around each
cold run (the commands are recorded with the table): on a machine that runs other work, pause it meanwhile.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
DATA = os.path.join(ROOT, "docs", "data", "cold_start.json")
ONLY = None      # --examples
REPEAT = 1       # --repeat
BEFORE = AFTER = None     # --before, --after: shell commands run around each cold run
WRAPPER = ("import resource, subprocess, sys; r = subprocess.call(sys.argv[1:]); "
           "print('PEAK_KB', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, flush=True); sys.exit(r)")


def first_progress(example, helper=True):
    """(s to the first progress line, s to the end, peak RSS MB of the largest process) of a cold `fdem run`, between
    the --before and --after commands."""
    if BEFORE:
        subprocess.run(BEFORE, shell=True, check=True)
    try:
        return _first_progress(example, helper)
    finally:
        if AFTER:
            subprocess.run(AFTER, shell=True, check=True)


def _first_progress(example, helper):
    env = dict(os.environ, NUMBA_CACHE_DIR=tempfile.mkdtemp(prefix="fdem-cold-"))
    if not helper:
        env["FDEM_NO_WARMUP"] = "1"
    with tempfile.TemporaryDirectory(prefix="fdem-cold-run-") as out:
        t0 = time.perf_counter()
        # a wrapper process per run, so that its RUSAGE_CHILDREN holds this run's peak (the run's and its helper's)
        p = subprocess.Popen([sys.executable, "-c", WRAPPER, sys.executable, "-m", "fdem.cli", "run",
                              os.path.join(ROOT, "examples", example), "--steps", "20", "--out",
                              os.path.join(out, "run")], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                             cwd=ROOT)
        first, end, peak, line, log = None, None, None, b"", []
        while True:
            ch = p.stdout.read(1)
            if not ch:
                break
            if ch in (b"\n", b"\r"):
                text = line.decode(errors="replace")
                log.append(text)
                if first is None and "%  step" in text:
                    first = time.perf_counter() - t0
                if end is None and " steps in " in text:       # the end of the stepping
                    end = time.perf_counter() - t0
                if text.startswith("PEAK_KB "):
                    peak = int(text.split()[1]) / 1024.0
                line = b""
            else:
                line += ch
        p.wait()
        total = time.perf_counter() - t0
    # a run that never called the pair kernels left its helper compiling: let it finish before the next measurement
    lock = os.path.join(env["NUMBA_CACHE_DIR"], "fdem-contact-helper.lock")
    while os.path.exists(lock) and time.perf_counter() - t0 < 900:
        time.sleep(0.5)
    if p.returncode != 0 or end is None or peak is None:
        raise RuntimeError(f"{example}: exit {p.returncode}; its output:\n" + "\n".join(log[-20:]))
    # a steady scene solves in one go and prints no progress line: the end of its solve stands for it
    return (first if first is not None else end), total, peak


def cold_start():
    from fdem.scene import load_scene
    rows = []
    names = sorted(f for f in os.listdir(os.path.join(ROOT, "examples")) if f.endswith(".toml"))
    for name in names:
        if ONLY and name not in ONLY:
            continue
        contact = "contact" in load_scene(os.path.join(ROOT, "examples", name)).effects
        runs = [first_progress(name) for _ in range(REPEAT)]
        firsts = sorted(r[0] for r in runs)
        first = firsts[len(firsts) // 2]
        _, total, peak = next(r for r in runs if r[0] == first)     # the median run's whole time and peak
        row = [name, "yes" if contact else "no", f"{first:.1f}"
               + (f" ({firsts[0]:.1f}-{firsts[-1]:.1f})" if REPEAT > 1 else ""), f"{total:.1f}", f"{peak:.0f}"]
        if contact:
            f2, t2, p2 = first_progress(name, helper=False)
            row += [f"{f2:.1f}", f"{p2:.0f}"]
        else:
            row += ["-", "-"]
        print(" | ".join(row), flush=True)
        rows.append(row)
    return {"header": ["example", "contact", "first progress s" + (f", median of {REPEAT} (range)" if REPEAT > 1 else ""),
                       "whole command s", "peak MB",
                       "first progress s, no helper", "peak MB, no helper"], "rows": rows}


if __name__ == "__main__":
    import continuum_tables
    ap = argparse.ArgumentParser()
    ap.add_argument("--examples", nargs="*", default=None)
    ap.add_argument("--repeat", type=int, default=1, help="cold runs per example with the helper: the table gives "
                    "their median first progress (the machine's speed drifts between runs), its range beside")
    ap.add_argument("--before", default=None, help="a shell command run before each cold run (and --after one after "
                    "it): to pause other work on this machine meanwhile, e.g. `kill -STOP PID` and `kill -CONT PID`, "
                    "each run then paused for under a minute")
    ap.add_argument("--after", default=None)
    known, rest = ap.parse_known_args()
    ONLY = known.examples
    REPEAT = max(1, known.repeat)
    BEFORE, AFTER = known.before, known.after
    command = ("python scripts/cold_start.py" + (f" --repeat {REPEAT}" if REPEAT > 1 else "")
               + "".join(f" --{k} {v!r}" for k, v in (("before", BEFORE), ("after", AFTER)) if v))
    sys.exit(continuum_tables.main(rest, tables={"cold_start": cold_start}, data=DATA, command=command))
