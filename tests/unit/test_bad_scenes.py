"""Every scene in tests/bad_scenes/ must be refused with exit code 2, a message naming the key, no traceback."""
import glob
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
BAD = sorted(glob.glob(os.path.join(HERE, "..", "bad_scenes", "*.toml")))


def test_there_are_at_least_20_bad_scenes():
    assert len(BAD) >= 20


@pytest.mark.parametrize("path", BAD, ids=[os.path.basename(p) for p in BAD])
def test_bad_scene_is_refused_clearly(path, tmp_path):
    expect = open(path, errors="replace").readline().split("expect:", 1)[1].strip()
    folder = tmp_path / "run"
    for cmd in (["info", path], ["run", path, "--out", str(folder)]):
        r = subprocess.run([sys.executable, "-m", "fdem.cli", *cmd], capture_output=True, text=True, timeout=120)
        out = r.stdout + r.stderr
        assert r.returncode == 2, out
        assert expect in out, out
        assert "Traceback" not in out
        assert os.path.basename(path) in out   # the message names the file
    assert not folder.exists()                  # refused before the run folder is claimed


REFUSED_WITHOUT_NUMBA = r"""
import sys
from fdem.cli import main
codes = [main([cmd, sys.argv[1]] + (["--out", sys.argv[2]] if cmd == "run" else [])) for cmd in ("info", "run")]
print(codes, sorted(m for m in sys.modules if m == "numba" or m.startswith(("fdem.simulation", "fdem.kernels"))))
"""


def test_a_scene_refused_at_parsing_loads_no_numba(tmp_path):
    """`fdem info` and `fdem run` read the scene before they import the simulation (and with it Numba and the
    kernels, some 0.6 s): a file refused at parsing exits 2 at once (docs/performance.md, "A refused scene")."""
    path = os.path.join(HERE, "..", "bad_scenes", "unknown_top_key.toml")
    r = subprocess.run([sys.executable, "-c", REFUSED_WITHOUT_NUMBA, path, str(tmp_path / "run")], capture_output=True,
                       text=True, timeout=120)
    assert r.stdout.strip().splitlines()[-1] == "[2, 2] []", r.stdout + r.stderr
