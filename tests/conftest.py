import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = os.path.join(ROOT, "examples")
sys.path.insert(0, ROOT)
# `fdem run`'s contact compile helper (fdem/warmup.py) is for a user's first run; the suite's many short runs share
# one cache and compile as before (tests/unit/test_warmup.py runs the helper itself)
os.environ.setdefault("FDEM_NO_WARMUP", "1")
# pytest-xdist runs one worker per core: each worker's Numba kernels on every core as well would put two OpenMP teams
# on each core, whose spin-waits made the parallel tests 5-7x slower (test_sneddon: 81-132 s in a worker against
# 8-11 s alone); the workers share the cores instead. (Before numba is imported: it reads the variable once.)
_workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
if _workers > 1 and "NUMBA_NUM_THREADS" not in os.environ:
    os.environ["NUMBA_NUM_THREADS"] = str(max(1, (os.cpu_count() or 1) // _workers))


@pytest.fixture
def examples_dir():
    return EXAMPLES


def scene_from_text(tmp_path, text, name="scene.toml"):
    from fdem.scene import load_scene
    p = tmp_path / name
    p.write_text(text)
    return load_scene(str(p))
