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
