"""The deliberate bugs of scripts/quick_bug_checks.py and scripts/suite_bug_checks.py stay applicable: each one's
source is in its file exactly once, and the file with the bug is still Python. A refactor that moves a line would
otherwise leave the scripts unable to apply the bug that docs/verification.md says the suite catches."""
import ast
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import quick_bug_checks  # noqa: E402
import suite_bug_checks  # noqa: E402

BUGS = ([(f"quick:{b[0]}", b[1], b[2], b[3]) for b in quick_bug_checks.BUGS]
        + [(f"suite:{k}", b[1], b[2], b[3]) for k, b in enumerate(suite_bug_checks.BUGS, 1)])


@pytest.mark.parametrize("name, rel, old, new", BUGS, ids=[b[0] for b in BUGS])
def test_each_bug_applies_once_and_leaves_valid_python(name, rel, old, new):
    src = open(os.path.join(ROOT, rel)).read()
    assert src.count(old) == 1, f"{name}: {rel} holds the bug's source {src.count(old)} times"
    assert new != old
    bugged = src.replace(old, new)
    ast.parse(bugged)
    assert bugged != src


def test_the_suite_bugs_name_existing_tests():
    for _what, _rel, _old, _new, tests in suite_bug_checks.BUGS:
        for t in tests:
            t = t.split("=", 1)[-1]         # an --ignore=PATH names a path too
            assert os.path.exists(os.path.join(ROOT, t)), t
    # every core bug has its own test, an existing file
    core = range(len(suite_bug_checks.MATRIX_BUGS) + 1, len(suite_bug_checks.BUGS) + 1)
    assert sorted(suite_bug_checks.OWN_TESTS) == list(core)
    for t in suite_bug_checks.OWN_TESTS.values():
        assert os.path.exists(os.path.join(ROOT, t)), t


PUBLISHED = os.path.join(ROOT, "docs", "data", "suite_bug_checks.json")


def test_the_published_bug_checks_are_the_whole_sets_of_one_commit_all_caught_and_in_the_docs():
    """docs/data/suite_bug_checks.json (`suite_bug_checks.py --publish`) holds every bug the script lists now, in its
    words and file, all of one commit, each caught by tests that exist, and every core bug caught by its own test;
    docs/verification.md's tables are its rows and its sentences name each set's commit, machine, dates and command."""
    import json
    pub = json.load(open(PUBLISHED))
    listed = [(k, what, rel) for k, (what, rel, *_rest) in enumerate(suite_bug_checks.BUGS, 1)]
    assert [(b["bug"], b["what"], b["file"]) for b in pub["bugs"]] == listed
    own = pub["own"]
    assert [(b["bug"], b["tests"]) for b in own["bugs"]] == [(k, [t]) for k, t in sorted(suite_bug_checks.OWN_TESTS.items())]
    doc = open(os.path.join(ROOT, "docs", "verification.md")).read()
    for ran, row in ((pub, suite_bug_checks.table_row), (own, suite_bug_checks.own_row)):
        assert len(ran["commit"]) == 40 and int(ran["commit"], 16) >= 0
        for b in ran["bugs"]:
            assert b["failed"], f"bug {b['bug']} published as not caught"
            for t in b["failed"]:
                assert os.path.exists(os.path.join(ROOT, t.split("::")[0])), t
            assert row(b) in doc, f"docs/verification.md lacks bug {b['bug']}'s row {row(b)}"
        said = suite_bug_checks.run_line(ran)
        assert said in doc, f"docs/verification.md does not say where the bug checks ran: {said}"


def test_publish_refuses_logs_that_are_not_the_whole_sets_of_one_clean_commit(tmp_path, monkeypatch, capsys):
    import json
    monkeypatch.setattr(suite_bug_checks, "PUBLISHED", str(tmp_path / "out.json"))

    def rec(k, **kw):
        what, rel = suite_bug_checks.BUGS[k - 1][:2]
        r = {"bug": k, "what": what, "file": rel, "caught": True, "failed": ["tests/unit/test_model.py::t"],
             "reasons": [], "date": "2026-12-24T23:00:00", "commit": "a" * 40, "dirty": False, "machine": "m",
             "command": "c", "tests": [suite_bug_checks.OWN_TESTS.get(k, "x")], "summary": "1 failed in 1s"}
        return {**r, **kw}

    def write(name, recs):
        (tmp_path / name).write_text("".join(json.dumps(r) + "\n" for r in recs))
        return str(tmp_path / name)

    n = len(suite_bug_checks.BUGS)
    every, core = range(1, n + 1), sorted(suite_bug_checks.OWN_TESTS)
    good_own = write("own.jsonl", [rec(k) for k in core])
    cases = {"no record": [rec(k) for k in range(1, n)],
             "not one": [rec(k, commit="b" * 40 if k == 2 else "a" * 40) for k in every],
             "uncommitted": [rec(k, dirty=k == 3) for k in every],
             "not caught": [rec(k, caught=k != 4, failed=[] if k == 4 else ["x"]) for k in every],
             "listed as": [rec(k, what="other" if k == 5 else suite_bug_checks.BUGS[k - 1][0]) for k in every]}
    for word, recs in cases.items():
        assert suite_bug_checks.publish(write("log.jsonl", recs), good_own) == 2
        assert word in capsys.readouterr().err
        assert not (tmp_path / "out.json").exists()
    good = write("log.jsonl", [rec(k) for k in every])
    # the own tests' set is judged alike, and its test must be the one the script lists
    for word, recs in {"no record": [rec(k) for k in core[1:]],
                       "its own test run was": [rec(k, tests=["tests/unit/test_api.py"] if k == 20 else rec(k)["tests"])
                                                for k in core]}.items():
        assert suite_bug_checks.publish(good, write("own_bad.jsonl", recs)) == 2
        assert word in capsys.readouterr().err
    # a later record of a bug replaces its earlier one
    log = write("log.jsonl", [rec(4, caught=False, failed=[])] + [rec(k) for k in every])
    assert suite_bug_checks.publish(log, good_own) == 0
    pub = json.load(open(tmp_path / "out.json"))
    assert len(pub["bugs"]) == n and len(pub["own"]["bugs"]) == len(core)
