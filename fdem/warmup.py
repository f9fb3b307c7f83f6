"""Compile the contact kernels in a second process while the run compiles the rest (issue #26: the cold start).

Numba compiles a kernel at its first call, one after another: from an empty cache, Example 3's first step spends
some 18 s compiling the contact pair kernels and some 14 s on everything else, on one core while the other idles.
`fdem run` therefore starts `python -m fdem.warmup contact` beside itself when the scene has contact and the contact
kernels are not in Numba's cache yet: that process builds a tiny jointed block with broken joints, calls the contact
effect once (which compiles the pair kernels with the same argument types as any run, and writes them to the cache)
and exits. The run meanwhile meshes and compiles its other kernels; the contact effect waits for the process before
its first pair kernel, then loads them from the cache. The kernels the contact effect calls before that wait (the
broad phase, the carried slip, the triangles' boxes) the run compiles itself, and so it does those the step calls
after the pair kernels (the contact forces' sum and power, the node update), on empty arrays while it waits
(Contact.compile_after_pairs): the helper runs their Python source.

Only `fdem run` starts the helper (not `fdem resume`, and not a script that builds a Simulation); runs started
together share one (a lock file in the cache folder), and FDEM_NO_WARMUP=1 turns it off (the test suite does, except
in the test of the helper). If the helper fails, or runs past WAIT_S, the run compiles the kernels itself: it only
ever loses the helper's head start. A run that never calls the pair kernels does not wait: its helper finishes on
its own and leaves the kernels in the cache.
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


def _lock_path():
    """A file beside Numba's cache that one helper holds while it compiles (None: no cache folder to lock)."""
    cache = os.environ.get("NUMBA_CACHE_DIR")
    return os.path.join(cache, "fdem-contact-helper.lock") if cache else None


def _take_lock(path):
    """Create the lock (True), or False if another helper holds it: runs started together (a job array, the test
    suite) start one helper between them, not one each compiling the same kernels. A lock older than WAIT_S is a
    crashed helper's and is taken over."""
    for _ in range(2):
        try:
            os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
            return True
        except FileExistsError:
            try:
                if time.time() - os.path.getmtime(path) < WAIT_S:
                    return False
                os.unlink(path)
            except OSError:
                return False
        except OSError:
            return False
    return False


def start_for(scene):
    """Start the contact helper if scene has contact, the JIT is on, the kernels are not cached, it is allowed and
    no other run's helper is compiling them."""
    if "contact" not in scene.effects or os.environ.get("FDEM_NO_WARMUP") == "1" or "contact" in _helpers:
        return
    if os.environ.get("NUMBA_DISABLE_JIT") == "1" or not _cold("contact"):
        return
    lock = _lock_path()
    if lock is None or not _take_lock(lock):
        return
    try:
        proc = subprocess.Popen([sys.executable, "-m", "fdem.warmup", "contact", lock], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=os.environ.copy())
    except OSError as e:
        os.unlink(lock)
        log.info(f"no contact compile helper ({e}); the run compiles the contact kernels itself")
        return
    _helpers["contact"] = (proc, time.perf_counter())
    log.info("compiling the contact kernels in a second process (an empty Numba cache; FDEM_NO_WARMUP=1 turns this off)")


def pending(group):
    """Whether the group's helper was started and not yet waited for."""
    return group in _helpers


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
    done = err.decode(errors="replace").strip().splitlines()[-1:] if err else []
    # which of the two was the longer path: the helper's compile, or the run's own work before it asked
    log.info(f"the {group} kernels compiled in the second process ({done[0] + '; ' if done else ''}the run asked "
             f"for them {t_wait - t0:.1f} s after the helper's start and waited {now - t_wait:.1f} s)")


def compile_contact():
    """The helper's work: one contact call on a tiny block with half its joints broken and its pieces shaken."""
    from .bench import block_scene, fragment
    from .kernels import contact as ck
    from .simulation import Simulation
    t0 = time.perf_counter()
    # the run compiles these itself (it calls them before it waits, or while it waits: Contact.compile_after_pairs);
    # here their Python source does
    for name in ("broad_phase", "carry_slip", "triangle_boxes", "add_forces", "power"):
        setattr(ck, name, getattr(ck, name).py_func)
    sim = Simulation(block_scene(0.2))
    fragment(sim)
    co = sim.effect("contact")
    co.solid_forces(sim)
    co.after_step(sim)
    if len(co.pairs) == 0:
        raise RuntimeError("the helper's block has no contact pairs: nothing was compiled")
    try:          # the last line of stderr, which the run's log quotes
        print(f"the helper compiled them in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    except BrokenPipeError:
        pass      # the run ended before it (it called no pair kernel): nobody reads it


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3) or sys.argv[1] != "contact":
        print("usage: python -m fdem.warmup contact [LOCK]", file=sys.stderr)
        sys.exit(2)
    try:
        compile_contact()
    finally:
        if len(sys.argv) == 3:          # the lock start_for took for this helper
            try:
                os.unlink(sys.argv[2])
            except OSError:
                pass
