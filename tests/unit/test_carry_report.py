"""scripts/carry_report.sh: a report's journal and checkpoints packed and unpacked byte for byte, and refused into a
checkout of another commit (the carried records name their commit); scripts/land_report.sh: a finished report of the
carried commit replaces docs/verification/ and the carry, any other is refused with nothing changed."""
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


LAND = os.path.join(ROOT, "scripts", "land_report.sh")


def _landing_repo(tmp_path, commit):
    """A repository as main is while a report is carried: an old report in docs/verification, report-under-way/."""
    repo = checkout(tmp_path / "main")
    (repo / "docs" / "verification").mkdir(parents=True)
    (repo / "docs" / "verification" / "old_case.png").write_bytes(b"old figure")
    (repo / "docs" / "verification" / "results.json").write_text("{}")
    (repo / "report-under-way").mkdir()
    (repo / "report-under-way" / "COMMIT").write_text(commit + "\n")
    (repo / "report-under-way" / "state.tar.xz").write_bytes(b"carried")
    git(repo, "add", "-A")
    git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "carry")
    return repo


def _finished_report(path, commit, record_commit=None, dirty=False):
    import json
    path.mkdir(parents=True)
    run = {"method": "fdem", "resolution": "h = 1", "provenance": {"commit": record_commit or commit, "dirty": dirty}}
    (path / "results.json").write_text(json.dumps({"commit": commit, "dirty": False,
                                                   "cases": [{"name": "case", "runs": [run]}]}))
    (path / "case.png").write_bytes(b"new figure")
    (path / "journal.jsonl").write_text("{}\n")
    (path / "tasks" / "abc").mkdir(parents=True)
    (path / "tasks" / "abc" / "checkpoint.npz").write_bytes(b"state")
    return path


def test_landing_a_finished_report_replaces_the_old_one_and_the_carry(tmp_path):
    commit = "a" * 40
    repo = _landing_repo(tmp_path, commit)
    out = _finished_report(tmp_path / "rep" / "docs" / "verification", commit)
    env = dict(os.environ, LAND_ROOT=str(repo))
    r = subprocess.run(["bash", LAND, str(out)], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    got = repo / "docs" / "verification"
    assert (got / "case.png").read_bytes() == b"new figure"
    assert (got / "results.json").read_text() == (out / "results.json").read_text()
    assert not (got / "old_case.png").exists()                 # the old report's files go with it
    assert not (got / "journal.jsonl").exists() and not (got / "tasks").exists()
    assert not (repo / "report-under-way").exists()
    staged = git(repo, "status", "--porcelain")
    assert "D  report-under-way/COMMIT" in staged and "A  docs/verification/case.png" in staged


@pytest.mark.parametrize("case", ["another commit", "a foreign record", "a dirty record"])
def test_landing_refuses_a_report_that_is_not_the_carried_one(tmp_path, case):
    commit = "a" * 40
    repo = _landing_repo(tmp_path, commit)
    kw = {"another commit": dict(commit="b" * 40), "a foreign record": dict(commit=commit, record_commit="c" * 40),
          "a dirty record": dict(commit=commit, dirty=True)}[case]
    out = _finished_report(tmp_path / "rep", **kw)
    before = git(repo, "status", "--porcelain")
    r = subprocess.run(["bash", LAND, str(out)], env=dict(os.environ, LAND_ROOT=str(repo)), capture_output=True,
                       text=True)
    said = "is the report of" if case == "another commit" else "are not of"
    assert r.returncode == 2 and said in r.stderr, (r.returncode, r.stderr)
    assert git(repo, "status", "--porcelain") == before and (repo / "docs" / "verification" / "old_case.png").exists()
