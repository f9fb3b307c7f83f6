"""`fdem examples DIR` copies the shipped examples, byte for byte, into a folder of the user's own, and the wheel
carries the same files (setup.py's build step), so an installation without the source tree has them too."""
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fdem.cli import main
from fdem.examples import example_files, examples_source

ROOT = Path(__file__).resolve().parents[2]


def test_the_source_is_the_repository_examples_and_holds_the_scenes_and_scripts():
    files = example_files()
    assert examples_source() == ROOT / "examples"
    names = {str(f) for f in files}
    assert {"example3_network.toml", "kgd_toughness.toml", "python/read_a_run.py"} <= names
    tracked = subprocess.run(["git", "ls-files", "examples"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    if tracked:          # a git checkout: every tracked example is copied, nothing else
        assert sorted(names) == sorted(t[len("examples/"):] for t in tracked)


def test_copy_gives_identical_files_and_runnable_relative_paths(tmp_path, capsys):
    dest = tmp_path / "mine"
    assert main(["examples", str(dest)]) == 0
    for f in example_files():
        assert (dest / f).read_bytes() == (ROOT / "examples" / f).read_bytes(), f
    assert "fdem run" in capsys.readouterr().out
    # the scripts find their scenes relative to themselves (../example2_crack.toml): the copy keeps the layout
    assert (dest / "python" / ".." / "example2_crack.toml").exists()


def test_a_second_copy_is_refused_unless_overwrite_and_a_file_is_not_a_folder(tmp_path, capsys):
    dest = tmp_path / "mine"
    assert main(["examples", str(dest)]) == 0
    (dest / "kgd_toughness.toml").write_text("# my edits\n")
    assert main(["examples", str(dest)]) == 2
    err = capsys.readouterr().err
    assert "already holds" in err and "--overwrite" in err and "Traceback" not in err
    assert (dest / "kgd_toughness.toml").read_text() == "# my edits\n"      # nothing replaced by the refusal
    assert main(["examples", str(dest), "--overwrite"]) == 0
    assert (dest / "kgd_toughness.toml").read_bytes() == (ROOT / "examples" / "kgd_toughness.toml").read_bytes()
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert main(["examples", str(afile)]) == 4
    assert "not a folder" in capsys.readouterr().err


def test_the_wheel_carries_every_example(tmp_path):
    """Built as pip builds it (an isolated build with setuptools from the index); skipped only when that index is
    unreachable, which the message says."""
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(tmp_path), str(ROOT)],
                       capture_output=True, text=True, timeout=600)
    offline = ("No matching distribution", "Could not find a version", "NewConnectionError", "Network is unreachable",
               "Temporary failure in name resolution", "Max retries exceeded", "ProxyError", "SSLError",
               "ReadTimeoutError", "ConnectionError")
    if r.returncode != 0 and any(s in r.stdout + r.stderr for s in offline):
        pytest.skip("the package index (for setuptools>=77) is unreachable: " + (r.stdout + r.stderr)[-300:])
    assert r.returncode == 0, r.stdout + r.stderr
    wheel, = tmp_path.glob("fdem-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in example_files():
        assert f"fdem/_examples/{f.as_posix()}" in names, f
    assert "fdem/examples.py" in names


def test_setup_copies_the_same_kinds_of_file_the_command_does():
    """setup.py cannot import fdem in an isolated build (no numpy there), so it repeats SUFFIXES: they must agree."""
    import ast
    from fdem import examples
    tree = ast.parse((ROOT / "setup.py").read_text())
    value, = [ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
              and any(getattr(t, "id", "") == "SUFFIXES" for t in n.targets)]
    assert value == examples.SUFFIXES
