import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = os.path.join(ROOT, "examples")
sys.path.insert(0, ROOT)
# `fdem run`'s contact compile helper (fdem/warmup.py) is for a user's first run; the suite's many short runs share
# one cache and compile as before (tests/unit/test_warmup.py runs the helper itself)
os.environ.setdefault("FDEM_NO_WARMUP", "1")


@pytest.fixture
def examples_dir():
    return EXAMPLES


def scene_from_text(tmp_path, text, name="scene.toml"):
    from fdem.scene import load_scene
    p = tmp_path / name
    p.write_text(text)
    return load_scene(str(p))
