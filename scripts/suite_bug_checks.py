"""Deliberate physics bugs in the permeable matrix, its coupling and leak-off (issue #27) that the test suite must
catch (docs/verification.md, "What the suite catches"), applied one at a time to this tree's source:

    .venv/bin/python scripts/suite_bug_checks.py [--out DIR] [NUMBER ...]

For each bug (or the numbered ones): the source line is replaced, the tests of TESTS run (`pytest -x`, two
workers), and the file is restored (always, and checked byte for byte, by quick_bug_checks.bug_applied). Each result
is appended to DIR/log.jsonl (default runs/suite-bug-checks): whether a test failed (it must) and which. Run it on a
clean tree; it leaves the tree as it found it.
"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from quick_bug_checks import ROOT, bug_applied, out_option  # noqa: E402

TESTS = ["tests/unit/test_matrix_flow.py", "tests/unit/test_pore_joints.py", "tests/unit/test_pore_joint_handover.py",
         "tests/unit/test_leak_off.py", "tests/verification/test_terzaghi.py", "tests/verification/test_mandel.py",
         "tests/verification/test_permeable_borehole.py", "tests/verification/test_matrix_exchange.py"]
# (the bug in words, file, the source as it is, the source with the bug)
BUGS = [
    ("the triangles' pore-pressure force reversed", "fdem/kernels/poro.py",
     "s = 0.5 * tri_alpha[t] * dp", "s = -0.5 * tri_alpha[t] * dp"),
    ("the content alpha (A - A0) lumped as 1/2 per vertex for 1/3", "fdem/kernels/poro.py",
     "tri_area0[t]) / 3.0", "tri_area0[t]) / 2.0"),
    ("the force alpha^2 (p - p0) for alpha (p - p0)", "fdem/kernels/poro.py",
     "s = 0.5 * tri_alpha[t] * dp", "s = 0.5 * tri_alpha[t] * tri_alpha[t] * dp"),
    ("the force of the absolute p for p - p0", "fdem/kernels/poro.py",
     "tri_vertices[t, 2]]) / 3.0 - pore_p0", "tri_vertices[t, 2]]) / 3.0"),
    ("the storage A0 / (2 M) per vertex for A0 / (3 M)", "fdem/matrix_flow.py",
     "area0[permeable] / (3.0 * M[permeable])", "area0[permeable] / (2.0 * M[permeable])"),
    ("the Darcy stiffness doubled", "fdem/matrix_flow.py",
     "Ke = (self.mobility[permeable] * area0[permeable])", "Ke = (2.0 * self.mobility[permeable] * area0[permeable])"),
    ("the crack faces' exchange conductance halved", "fdem/matrix_flow.py",
     "self.mobility[t] * L * SKIN / altitude", "0.5 * self.mobility[t] * L * SKIN / altitude"),
    ("the pore push inside the joints halved at one end", "fdem/kernels/poro.py",
     "_push_end(node_f, p0,", "_push_end(node_f, 0.5 * p0,"),
    ("Carter's leak-off volume times sqrt 2", "fdem/kernels/leakoff.py",
     "return 2.0 * C_L * (math.sqrt(t + dt - t0) - math.sqrt(t - t0))",
     "return 2.0 * 1.4142 * C_L * (math.sqrt(t + dt - t0) - math.sqrt(t - t0))"),
    ("the undrained modulus alpha^2 M left out of the stable step", "fdem/matrix_flow.py",
     "+ self.tri_alpha ** 2 * np.where(permeable, M, 0.0)", "+ 0.0 * np.where(permeable, M, 0.0)"),
]


def main(argv):
    out = out_option(argv, "runs/suite-bug-checks")
    chosen = [int(a) for a in argv if a.isdigit()] or list(range(1, len(BUGS) + 1))
    if len(chosen) != len(argv) and argv or any(not 1 <= k <= len(BUGS) for k in chosen):
        print(f"suite_bug_checks.py: bugs are numbered 1-{len(BUGS)}, not {argv}", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    log = open(os.path.join(out, "log.jsonl"), "a")
    for k in chosen:
        what, rel, old, new = BUGS[k - 1]
        try:
            with bug_applied(rel, old, new):
                r = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-n", "2",
                                    *TESTS], cwd=ROOT, capture_output=True, text=True,
                                   env=dict(os.environ, FDEM_NO_WARMUP="1"))
        except ValueError as e:
            print(f"suite_bug_checks.py: {e} (bug {k}): update BUGS", file=sys.stderr)
            return 2
        # a test that failed (with -x under xdist pytest exits 2, "interrupted"); a collection error is no catch
        # caught: a test failed (pytest -x under xdist exits 2, "interrupted", then); a collection error, which
        # lists no FAILED test, is no catch
        failed = re.findall(r"^FAILED (\S+)", r.stdout, re.M)
        rec = {"bug": k, "what": what, "file": rel, "rc": r.returncode, "caught": bool(failed),
               "failed": failed, "summary": (r.stdout.strip().splitlines() or [""])[-1]}
        log.write(json.dumps(rec) + "\n")
        log.flush()
        print(f"{k}: {'CAUGHT' if rec['caught'] else 'NOT CAUGHT'} ({what}): {', '.join(failed) or rec['summary']}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
