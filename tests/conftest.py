import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = os.path.join(ROOT, "examples")
sys.path.insert(0, ROOT)


@pytest.fixture
def examples_dir():
    return EXAMPLES


def scene_from_text(tmp_path, text, name="scene.toml"):
    from fdem.scene import load_scene
    p = tmp_path / name
    p.write_text(text)
    return load_scene(str(p))
