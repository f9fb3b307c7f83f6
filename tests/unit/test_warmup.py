"""`fdem run`'s contact compile helper (fdem/warmup.py): what it compiles is what a run's contact calls, so the run
loads the pair kernels from the cache instead of compiling them; and it stays off where it must."""
import json
import os
import subprocess
import sys

import pytest

from fdem import warmup

CHECK = r"""
import json
from fdem.bench import block_scene, fragment
from fdem.kernels import contact as ck
from fdem.simulation import Simulation
sim = Simulation(block_scene(0.12))       # another mesh than the helper's: the types, not the sizes, must match
fragment(sim, seed=5)
co = sim.effect("contact")
co.solid_forces(sim)
co.after_step(sim)
kernels = ("pair_forces", "normal_forces", "screen_edges", "screen_boxes", "scatter_forces", "_normal_rows",
           "_separated_rows")
print(json.dumps({k: [sum(getattr(ck, k).stats.cache_hits.values()), sum(getattr(ck, k).stats.cache_misses.values())]
                  for k in kernels}))
"""


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="no JIT, nothing to compile")
def test_the_helper_compiles_what_a_run_loads(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("FDEM_NO_WARMUP", None)
    lock = tmp_path / "cache" / "fdem-contact-helper.lock"
    os.makedirs(lock.parent)
    lock.touch()
    # its run may end first (one that calls no pair kernel): the pipe of its stderr is closed then, and the helper
    # must still finish and give its lock back (gmsh's SIGPIPE default once killed it there, the lock left behind)
    p = subprocess.Popen([sys.executable, "-m", "fdem.warmup", "contact", str(lock)], env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    p.stderr.close()
    assert p.wait(timeout=600) == 0               # not -13 (SIGPIPE)
    assert not lock.exists()                      # the helper gives its lock back
    r = subprocess.run([sys.executable, "-c", CHECK], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    stats = json.loads(r.stdout.strip().splitlines()[-1])
    # every pair kernel the run called came from the cache: no compile of its own (the passes that pair_forces calls
    # come linked into it, and count no call of their own)
    for name, (hits, misses) in stats.items():
        assert not misses, (name, hits, misses)
    assert stats["pair_forces"][0], stats


AHEAD = r"""
import json
import numpy as np
from fdem.bench import block_scene, fragment
from fdem.kernels import contact as ck
from fdem.kernels import integrate
from fdem.simulation import Simulation
sim = Simulation(block_scene(0.2))
fragment(sim, seed=3)
before = sim.node_x.copy(), sim.node_v.copy(), sim.node_f.copy()
kernels = (ck.add_forces, ck.power, integrate.central_difference)
fresh = [len(k.signatures) for k in kernels]
sim.effect("contact").compile_after_pairs(sim)
same = all(np.array_equal(a, b) for a, b in zip(before, (sim.node_x, sim.node_v, sim.node_f)))
ahead = [sorted(map(str, k.signatures)) for k in kernels]
sim.run(steps=2)
print(json.dumps({"fresh": fresh, "same": same, "pairs": len(sim.effect("contact").pairs), "ahead": ahead,
                  "after": [sorted(map(str, k.signatures)) for k in kernels]}))
"""


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="no JIT, nothing to compile")
def test_what_the_run_compiles_while_it_waits_is_what_its_step_calls():
    """Contact.compile_after_pairs (the run's work while the helper compiles the pair kernels) compiles the sums of
    the contact forces and the node update for the step's own argument types, computing nothing: the step then
    compiles none of them again. In a process of its own, so that no earlier test has compiled them."""
    r = subprocess.run([sys.executable, "-c", AHEAD], capture_output=True, text=True, timeout=600,
                       env={k: v for k, v in os.environ.items() if k != "FDEM_NO_WARMUP"})
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["fresh"] == [0, 0, 0] and out["same"] and out["pairs"] > 0
    assert all(out["ahead"]) and out["after"] == out["ahead"], out


def test_the_helper_is_off_where_it_must_be(tmp_path, monkeypatch):
    from types import SimpleNamespace
    started = []
    monkeypatch.setattr(warmup.subprocess, "Popen", lambda *a, **k: started.append(a) or SimpleNamespace())
    monkeypatch.setattr(warmup, "_cold", lambda group: True)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("FDEM_NO_WARMUP", raising=False)
    monkeypatch.delenv("NUMBA_DISABLE_JIT", raising=False)
    jointed, seepage = SimpleNamespace(effects=["elasticity", "cohesion", "contact"]), SimpleNamespace(effects=["fluid_flow"])
    warmup.start_for(seepage)
    assert not started                            # no contact, nothing to compile beside the run
    monkeypatch.setenv("FDEM_NO_WARMUP", "1")
    warmup.start_for(jointed)
    assert not started                            # turned off
    monkeypatch.delenv("FDEM_NO_WARMUP")
    lock = tmp_path / "fdem-contact-helper.lock"
    lock.touch()
    warmup.start_for(jointed)
    assert not started                            # another run's helper holds the lock
    lock.unlink()
    warmup.start_for(jointed)
    try:
        assert len(started) == 1 and "contact" in warmup._helpers and lock.exists()
        assert started[0][0][-2:] == ["contact", str(lock)]
    finally:
        warmup._helpers.clear()
