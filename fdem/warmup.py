"""Compile the contact kernels in a second process while the run compiles the rest (issue #26: the cold start).

Numba compiles a kernel at its first call, one after another: from an empty cache, Example 3's first step spends
some 18 s compiling the contact pair kernels and some 14 s on everything else, on one core while the other idles.
`fdem run` therefore starts `python -m fdem.warmup contact` beside itself when the scene has contact and the contact
kernels are not in Numba's cache yet: that process builds a tiny jointed block with broken joints, calls the contact
effect once (which compiles the pair kernels with the same argument types as any run, and writes them to the cache)
and exits. The run meanwhile meshes and compiles its other kernels; the contact effect waits for the process before
its first pair kernel, then loads them from the cache. The kernels the contact effect calls before that wait (the
broad phase, the carried slip, the triangles' boxes) the run compiles itself: the helper runs their Python source.

Only the command line starts the helper (`fdem run`, `fdem resume`); a script that builds a Simulation compiles as
before. FDEM_NO_WARMUP=1 turns it off. If the helper fails, or runs past WAIT_S, the run compiles the kernels itself
(it only ever loses the helper's head start).
"""
from __future__ import annotations

import logging
import os
import subprocess
import sys
import time

log = logging.getLogger("fdem")
WAIT_S = 600.0       # the longest the run waits for the helper before compiling the kernels itself
_helpers = {}        # group -> (Popen, start time)


def _cold(group):
    """Whether the group's kernels look missing from Numba's cache: the index file of its largest kernel."""
    from .kernels import contact as ck
    try:
        index = ck._normal_rows._cache._cache_file._index_path
    except AttributeError:       # NUMBA_DISABLE_JIT, or a numba without this layout: do not guess
        return False
    return not os.path.exists(index)


def start_for(scene):
    """Start the contact helper if scene has contact, the JIT is on, the kernels are not cached and it is allowed."""
    if "contact" not in scene.effects or os.environ.get("FDEM_NO_WARMUP") == "1" or "contact" in _helpers:
        return
    if os.environ.get("NUMBA_DISABLE_JIT") == "1" or not _cold("contact"):
        return
    try:
        proc = subprocess.Popen([sys.executable, "-m", "fdem.warmup", "contact"], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=os.environ.copy())
    except OSError as e:
        log.info(f"no contact compile helper ({e}); the run compiles the contact kernels itself")
        return
    _helpers["contact"] = (proc, time.perf_counter())
    log.info("compiling the contact kernels in a second process (an empty Numba cache; FDEM_NO_WARMUP=1 turns this off)")


def wait(group):
    """Wait for the group's helper, if one was started; afterwards the kernels load from the cache."""
    entry = _helpers.pop(group, None)
    if entry is None:
        return
    proc, t0 = entry
    t_wait = time.perf_counter()
    try:
        _, err = proc.communicate(timeout=WAIT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        log.warning(f"the {group} compile helper ran past {WAIT_S:.0f} s and was stopped; the run compiles them itself")
        return
    if proc.returncode != 0:
        tail = err.decode(errors="replace").strip().splitlines()[-1:] if err else []
        log.warning(f"the {group} compile helper failed (exit {proc.returncode}{': ' + tail[0] if tail else ''}); "
                    f"the run compiles them itself")
        return
    now = time.perf_counter()
    log.info(f"the {group} kernels compiled in the second process ({now - t0:.1f} s after its start; the run waited "
             f"{now - t_wait:.1f} s for them)")


def compile_contact():
    """The helper's work: one contact call on a tiny block with half its joints broken and its pieces shaken."""
    from .bench import block_scene, fragment
    from .kernels import contact as ck
    from .simulation import Simulation
    # the run compiles these itself (it calls them before it waits); here their Python source does
    for name in ("broad_phase", "carry_slip", "triangle_boxes"):
        setattr(ck, name, getattr(ck, name).py_func)
    sim = Simulation(block_scene(0.2))
    fragment(sim)
    co = sim.effect("contact")
    co.solid_forces(sim)
    co.after_step(sim)
    if len(co.pairs) == 0:
        raise RuntimeError("the helper's block has no contact pairs: nothing was compiled")


if __name__ == "__main__":
    if sys.argv[1:] != ["contact"]:
        print("usage: python -m fdem.warmup contact", file=sys.stderr)
        sys.exit(2)
    compile_contact()
