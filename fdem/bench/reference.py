"""The reference loop of `fdem bench` (issue #26, item 3): the intact bench block's whole step written once in C for
this one scene (reference.c), compiled by the benchmark itself, and called through ctypes.

It is the tight single-loop step a hand-written code would run: one loop over the triangles, one over the joints
adding their forces straight into the nodes' (serial, so no slots and no gather), one over the nodes, the loop over
the steps inside, every pointer `restrict`. It computes what fdem's step computes for this scene (the same CST
stress, Munjiza's joint law with its softening check, damage and work, the central difference with the held
components' reactions; `test_bench_parts` checks it), and nothing fdem's kernels carry for other scenes (viscosity,
pre-stress, in-situ joint offsets, contact, loads, the guards). A Numba version of the same loops was tried first and
not kept: a serial @njit loop ran the triangles 2x slower than fdem's own prange kernel on one thread (numba marks a
parfor's arrays noalias, a plain function's it cannot), so it measured Numba's aliasing, not fdem's overheads.
"""
from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile

import numpy as np

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference.c")
# what a tuned hand-written build would use on this machine; -fno-math-errno lets sqrt compile to one instruction,
# as Numba's does; no -ffast-math (no reassociation: fdem's kernels allow only contractions and reciprocals)
CFLAGS = ["-O3", "-march=native", "-fno-math-errno", "-shared", "-fPIC"]


class ReferenceUnavailable(RuntimeError):
    """No C compiler, or the reference did not compile: the bench reports no reference ratio, and says why."""


def _compiler():
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if not cc:
        raise ReferenceUnavailable("no C compiler (cc or gcc on PATH, or $CC): install gcc for the reference loop")
    return cc


_LIB = None


def library():
    """The compiled reference (ctypes.CDLL), built once per source and flags in the user's cache folder."""
    global _LIB
    if _LIB is not None:
        return _LIB
    cc = _compiler()
    src = open(SOURCE, "rb").read()
    key = hashlib.sha256(src + " ".join([cc] + CFLAGS).encode()).hexdigest()[:16]
    folder = os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "fdem")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        folder = tempfile.mkdtemp(prefix="fdem-reference-")
    so = os.path.join(folder, f"reference-{key}.so")
    if not os.path.exists(so):
        tmp = f"{so}.{os.getpid()}.tmp"
        r = subprocess.run([cc, *CFLAGS, "-o", tmp, SOURCE, "-lm"], capture_output=True, text=True)
        if r.returncode != 0:
            raise ReferenceUnavailable(f"{cc} {' '.join(CFLAGS)} {SOURCE} failed: {r.stderr.strip()[:500]}")
        os.replace(tmp, so)
    lib = ctypes.CDLL(so)
    P = ctypes.c_void_p
    lib.reference_run.argtypes = [ctypes.c_int64, ctypes.c_double, ctypes.c_int64, P, P, P, P, P, P, ctypes.c_int64,
                                  P, P, P, P, P, ctypes.c_int64, P, P, P, P, P, P, P, P, P]
    lib.reference_run.restype = None
    _LIB = lib
    return lib


def reference_arrays(sim):
    """The reference's state, fresh copies of sim's (the reference steps its own arrays and leaves sim as it was):
    a dict of C-ordered arrays. sim must be the bench's intact block (elasticity, cohesion, idle contact, no loads)."""
    el, coh, m = sim.effect("elasticity"), sim.effect("cohesion"), sim.model
    if sorted(sim.enabled) != ["cohesion", "contact", "elasticity", "loads"] or coh.offset_in_kernel.shape[0] \
            or not m.joint_breakable.all() or coh.broken.any() or sim.damping_c != 0.0 or (el.visc != 0.0).any() \
            or el.sigma0.any() or sim.node_fext.any() or sim.plates or sim.velocity_schedules or m.continuous:
        raise ValueError("the reference loop is written for the bench's intact block only")
    c = np.ascontiguousarray
    return {"x": sim.node_x.copy(), "v": sim.node_v.copy(), "f": np.zeros_like(sim.node_x), "mass": c(m.node_mass),
            "fixed": c(sim.node_fixed.astype(np.uint8)), "vfix": sim.node_vfix.copy(), "tri": c(m.tri_nodes, np.int64),
            "Dinv0": c(m.tri_Dinv0), "lam": c(el.lam), "mu": c(el.mu), "stress": el.stress.copy(),
            "jn": c(coh.nodes, np.int32), "jh": c(coh.h), "jmat": c(coh.joint_law, np.int32), "law": c(coh.law),
            "dmg": coh.damage.copy(), "state": coh.state.copy(), "work": coh.work.copy(), "soft": coh.soft_work.copy(),
            "out": np.zeros(3)}


def reference_run(nsteps, dt, a):
    """Advance the reference state a (reference_arrays) by nsteps steps of dt s. Returns (the work of the held
    components' reactions J/m since the start, the last step's sum of squared speeds m2/s2, joints broken)."""
    p = lambda k: a[k].ctypes.data
    library().reference_run(int(nsteps), float(dt), a["x"].shape[0], p("x"), p("v"), p("f"), p("mass"), p("fixed"),
                            p("vfix"), a["tri"].shape[0], p("tri"), p("Dinv0"), p("lam"), p("mu"), p("stress"),
                            a["jn"].shape[0], p("jn"), p("jh"), p("jmat"), p("law"), p("dmg"), p("state"), p("work"),
                            p("soft"), p("out"))
    return float(a["out"][0]), float(a["out"][1]), int(a["out"][2])
