"""scripts/carry_report.sh: a report's journal and checkpoints packed and unpacked byte for byte, and refused into a
checkout of another commit (the carried records name their commit)."""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "carry_report.sh")


def git(repo, *args):
    return subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True, text=True).stdout.strip()


def checkout(path, text="x"):
    path.mkdir()
    git(path, "init", "-q")
    (path / "f").write_text(text)
    git(path, "add", "f")
    git(path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "c")
    return path


@pytest.mark.skipif(subprocess.run(["which", "xz"], capture_output=True).returncode != 0, reason="no xz")
def test_carry_round_trip_and_refusal(tmp_path):
    env = dict(os.environ, CARRY_DIR=str(tmp_path / "carry"))
    src = checkout(tmp_path / "a")
    out = src / "docs" / "verification"
    (out / "tasks" / "abc").mkdir(parents=True)
    (out / "journal.jsonl").write_text('{"key": "k", "row": []}\n')
    blob = os.urandom(100000)
    (out / "tasks" / "abc" / "checkpoint.npz").write_bytes(blob)
    (out / "tasks" / "abc" / "checkpoint.npz.tmp").write_bytes(b"half")       # a write under way: not carried
    r = subprocess.run(["bash", SCRIPT, "save", str(out)], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "carry" / "COMMIT").read_text().strip() == git(src, "rev-parse", "HEAD")
    # into a clone of the same commit
    dst = tmp_path / "b"
    subprocess.run(["git", "clone", "-q", str(src), str(dst)], check=True)
    r = subprocess.run(["bash", SCRIPT, "restore", str(dst / "docs" / "verification")], env=env, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    got = dst / "docs" / "verification"
    assert (got / "tasks" / "abc" / "checkpoint.npz").read_bytes() == blob
    assert (got / "journal.jsonl").read_text() == (out / "journal.jsonl").read_text()
    assert not (got / "tasks" / "abc" / "checkpoint.npz.tmp").exists()
    # into a checkout of another commit: refused, nothing written
    other = checkout(tmp_path / "c", "another commit's tree")
    r = subprocess.run(["bash", SCRIPT, "restore", str(other / "docs" / "verification")], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 2 and "the carried report is of" in r.stderr
    assert not (other / "docs").exists()
    # nothing to carry: a clear error
    r = subprocess.run(["bash", SCRIPT, "save", str(other)], env=env, capture_output=True, text=True)
    assert r.returncode == 2 and "no journal to carry" in r.stderr
