"""Deliberate physics bugs that the test suite must catch (docs/verification.md, "What the suite catches"), applied
one at a time to this tree's source:

    .venv/bin/python scripts/suite_bug_checks.py [--out DIR] [NUMBER ...]
    .venv/bin/python scripts/suite_bug_checks.py --publish DIR/log.jsonl    # docs/data/suite_bug_checks.json

Bugs 1-10 are in the permeable matrix, its coupling and leak-off (issue #27), and run the matrix's tests
(MATRIX_TESTS); bugs 11 on are in the core (the triangles, the joints, contact, the integrator, the fracture flow and
the network: a sign, a factor, an exponent, a swapped parameter, a lumping, a stable step) and run the whole unit and
verification suite (CORE_TESTS). For each bug (or the numbered ones): the source line is replaced, its tests run
(`pytest -x`, two workers), and the file is restored (always, and checked byte for byte, by
quick_bug_checks.bug_applied). Each result is appended to DIR/log.jsonl (default runs/suite-bug-checks): whether a
test failed (it must) and which. Run it on a clean tree; it leaves the tree as it found it.
"""
import datetime
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from quick_bug_checks import ROOT, bug_applied, out_option  # noqa: E402
from fdem.provenance import cpu_model  # noqa: E402

MATRIX_TESTS = ["tests/unit/test_matrix_flow.py", "tests/unit/test_pore_joints.py",
                "tests/unit/test_pore_joint_handover.py", "tests/unit/test_leak_off.py",
                "tests/verification/test_terzaghi.py", "tests/verification/test_mandel.py",
                "tests/verification/test_permeable_borehole.py", "tests/verification/test_matrix_exchange.py"]
# the whole suite but the test that the bugs apply (which fails on every bug, as the bug's source has gone)
CORE_TESTS = ["tests/unit", "tests/verification", "--ignore=tests/unit/test_bug_checks.py"]
# (the bug in words, file, the source as it is, the source with the bug)
MATRIX_BUGS = [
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
CORE_BUGS = [
    # the triangles
    ("the Lame parameters swapped (lambda for mu)", "fdem/kernels/elastic.py",
     "    return lam, mu\n", "    return mu, lam\n"),
    ("the shear strain E01 doubled (the engineering strain for the tensor's)", "fdem/kernels/elastic.py",
     "E01 = 0.5 * (F00 * F01 + F10 * F11)", "E01 = (F00 * F01 + F10 * F11)"),
    ("the Cauchy stress without 1/J (the Kirchhoff stress)", "fdem/kernels/elastic.py",
     "s00 = (FS00 * F00 + FS01 * F01) / J", "s00 = (FS00 * F00 + FS01 * F01)"),
    ("Munjiza's viscous shear stress reversed", "fdem/kernels/elastic.py",
     "s01 += visc * D01", "s01 -= visc * D01"),
    ("the lumped mass 1/2, 1/4, 1/4 per triangle for 1/3 each (the same total)", "fdem/model.py",
     "        node_mass = np.repeat(rho * area / 3.0, 3)\n",
     "        node_mass = (rho * area)[:, None] * np.array([0.5, 0.25, 0.25])[None, :]\n"
     "        node_mass = node_mass.ravel()\n"),
    ("the triangles' stable step doubled (h / c_p for the P-wave crossing)", "fdem/effects.py",
     "dt = sim.model.tri_h / self.p_wave", "dt = 2.0 * sim.model.tri_h / self.p_wave"),
    # the joints
    ("Mohr-Coulomb: compression weakens the joint's shear strength", "fdem/kernels/joints.py",
     "fs = c - k_n * o * tanphi", "fs = c + k_n * o * tanphi"),
    ("the mixed-mode damage as max(opening, slip) for their root sum of squares", "fdem/kernels/joints.py",
     "d = math.sqrt(ro * ro + rs * rs)", "d = max(ro, rs)"),
    ("Munjiza's softening exponent 5 for 6 (its integral, and so GI, kept consistent)", "fdem/kernels/joints.py",
     "SOFT_C = 6.0", "SOFT_C = 5.0"),
    ("the pre-peak tensile curve 2x - x^3 for 2x - x^2", "fdem/kernels/joints.py",
     "sig = ft * (2.0 * x - x * x) * z", "sig = ft * (2.0 * x - x * x * x) * z"),
    ("the shear traction's sign lost (always along +t)", "fdem/kernels/joints.py",
     "return sig, (-tau if sl < 0.0 else tau)", "return sig, tau"),
    ("the joint's shear force on the normal component reversed", "fdem/kernels/joints.py",
     "fx0, fy0 = 0.5 * (sig0 * ty + tau0 * tx), 0.5 * (tau0 * ty - sig0 * tx)",
     "fx0, fy0 = 0.5 * (sig0 * ty - tau0 * tx), 0.5 * (tau0 * ty - sig0 * tx)"),
    ("the joints' stable step from pf / 4 per end for pf / 2", "fdem/effects.py",
     "np.repeat(self.pf / 2.0, 4)", "np.repeat(self.pf / 4.0, 4)"),
    # contact
    ("the contact potential's force halved (3 pn I / 2)", "fdem/kernels/contact.py",
     "g = 3.0 * pn * I if pos else 0.0", "g = 1.5 * pn * I if pos else 0.0"),
    ("Coulomb's limit at 2 mu |Fn|", "fdem/kernels/contact.py", "cap = mu * Fn", "cap = 2.0 * mu * Fn"),
    # the integrator
    ("the mass-proportional damping's sign reversed", "fdem/kernels/integrate.py",
     "a = 0.5 * damping_c * dt", "a = -0.5 * damping_c * dt"),
    ("Cundall's local damping pushing along the motion", "fdem/kernels/integrate.py",
     "(1.0 if v_old > 0.0 else (-1.0 if v_old < 0.0 else 0.0))",
     "(-1.0 if v_old > 0.0 else (1.0 if v_old < 0.0 else 0.0))"),
    ("explicit Euler: the position advanced with the old velocity", "fdem/kernels/integrate.py",
     "x[k] += dt * v_new", "x[k] += dt * v_old"),
    # the fracture flow
    ("the saturation weight s (3 - 2 s) for s^2 (3 - 2 s) (Eq. 5)", "fdem/kernels/fluid.py",
     "return s * s * (3.0 - 2.0 * s)", "return s * (3.0 - 2.0 * s)"),
    ("gravity's sign reversed in the explicit cubic-law flow", "fdem/kernels/fluid.py",
     "q = k * (p_i - p_j + rho_g * (y_i - y_j))", "q = k * (p_i - p_j + rho_g * (y_j - y_i))"),
    ("the saturation weight of the downstream node", "fdem/kernels/fluid.py",
     "        return q * saturation_weight(s_i)\n    return q * saturation_weight(s_j)",
     "        return q * saturation_weight(s_j)\n    return q * saturation_weight(s_i)"),
    ("the fluid's stable step doubled (Eq. 10)", "fdem/kernels/fluid.py",
     "d = fluid_V[n] / (fluid_Kw[n] * fluid_ksum[n])", "d = 2.0 * fluid_V[n] / (fluid_Kw[n] * fluid_ksum[n])"),
    ("the pressure Kw e / V doubled (Eq. 9)", "fdem/kernels/fluid.py",
     "return e, supply, Kw * e / V, 1.0", "return e, supply, 2.0 * Kw * e / V, 1.0"),
    ("an unsaturated node's saturation 1 + e / (2 V) for 1 + e / V", "fdem/kernels/fluid.py",
     "return e, supply, 0.0, 1.0 + e / V", "return e, supply, 0.0, 1.0 + 0.5 * e / V"),
    ("the mechanical aperture a0 + u_n / 2 for a0 + u_n", "fdem/kernels/fluid.py",
     "    a = a0 + u_n\n", "    a = a0 + 0.5 * u_n\n"),
    ("gravity's sign reversed in the implicit step's flows", "fdem/kernels/fluid.py",
     "q = crack_w[c] * (fluid_p[i] - fluid_p[j] + rho_g * (fluid_y[i] - fluid_y[j]))",
     "q = crack_w[c] * (fluid_p[i] - fluid_p[j] + rho_g * (fluid_y[j] - fluid_y[i]))"),
    # the network
    ("the network grows into cracks that are not active (not broken)", "fdem/kernels/network.py",
     "if crack_active[cc] and not crack_in_network[cc]:", "if not crack_in_network[cc]:"),
    # gravity on the solid
    ("gravity on the solid at half its weight", "fdem/effects.py",
     "self.force = sim.model.node_mass[:, None] * g[None, :]",
     "self.force = 0.5 * sim.model.node_mass[:, None] * g[None, :]"),
]
# (the bug in words, file, the source as it is, the source with the bug, the tests that must catch it)
BUGS = [b + (MATRIX_TESTS,) for b in MATRIX_BUGS] + [b + (CORE_TESTS,) for b in CORE_BUGS]


PUBLISHED = os.path.join(ROOT, "docs", "data", "suite_bug_checks.json")


def publish(log_path):
    """docs/data/suite_bug_checks.json from a log: the last record of every bug, all of one clean commit and of the
    bugs as this script lists them now; the rows of docs/verification.md's tables printed (bug, what, file, the
    first test that failed). Refused (exit 2, the reason printed) if a bug has no record, a record is of another
    commit, a dirty tree or another wording, or a bug was not caught: a run that is not the whole set, at one
    commit, is not published."""
    last = {}
    for line in open(log_path):
        rec = json.loads(line)
        last[rec["bug"]] = rec
    problems = [f"bug {k}: no record" for k in range(1, len(BUGS) + 1) if k not in last]
    recs = [last[k] for k in sorted(last)]
    commits = {r.get("commit") for r in recs}
    if len(commits) != 1 or None in commits:
        problems.append(f"the records are of commits {sorted(map(str, commits))}, not one")
    for r in recs:
        what, rel = BUGS[r["bug"] - 1][:2] if r["bug"] <= len(BUGS) else (None, None)
        if (r["what"], r["file"]) != (what, rel):
            problems.append(f"bug {r['bug']}: recorded as {r['what']!r} in {r['file']}, listed as {what!r} in {rel}")
        if r.get("dirty") is not False:
            problems.append(f"bug {r['bug']}: run on a tree with uncommitted changes (dirty: {r.get('dirty')})")
        if not r["caught"]:
            problems.append(f"bug {r['bug']} ({r['what']}) was not caught: fix the suite, then run it again")
    if problems:
        print("suite_bug_checks.py --publish: " + "; ".join(problems), file=sys.stderr)
        return 2
    keep = ("bug", "what", "file", "failed", "reasons", "date")
    out = {"commit": recs[0]["commit"], "machine": recs[0]["machine"], "command": recs[0]["command"],
           "bugs": [{k: r[k] for k in keep} for r in recs]}
    with open(PUBLISHED, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    for r in recs:
        print(table_row(r))
    return 0


def table_row(rec):
    """The row of docs/verification.md for one bug's record: number, what (file), the tests that failed (`-x` under two
    workers: each worker's first)."""
    tests = ", ".join(f"`{re.sub(r'^tests/[a-z]+/', '', t)}`" for t in rec["failed"])
    return f"| {rec['bug']} | {rec['what']} ({rec['file']}) | {tests} |"


def main(argv):
    if argv[:1] == ["--publish"] and len(argv) == 2:
        return publish(argv[1])
    out = out_option(argv, "runs/suite-bug-checks")
    chosen = [int(a) for a in argv if a.isdigit()] or list(range(1, len(BUGS) + 1))
    if len(chosen) != len(argv) and argv or any(not 1 <= k <= len(BUGS) for k in chosen):
        print(f"suite_bug_checks.py: bugs are numbered 1-{len(BUGS)}, not {argv}", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    log = open(os.path.join(out, "log.jsonl"), "a")
    # the tree the bugs go into, taken before the first is applied (this clone's, not the fdem that python imports)
    git = lambda *a: subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    where = {"commit": git("rev-parse", "HEAD"), "dirty": bool(git("status", "--porcelain", "--untracked-files=no")),
             "machine": f"{cpu_model()}, {os.cpu_count()} cores",
             "command": "scripts/suite_bug_checks.py " + " ".join(argv)}
    for k in chosen:
        what, rel, old, new, tests = BUGS[k - 1]
        try:
            with bug_applied(rel, old, new):
                r = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-n", "2",
                                    *tests], cwd=ROOT, capture_output=True, text=True,
                                   # pytest cuts the summary line's message to the terminal's width, and drops it
                                   # when the test's name alone fills 80 columns
                                   env=dict(os.environ, FDEM_NO_WARMUP="1", COLUMNS="1000"))
        except ValueError as e:
            print(f"suite_bug_checks.py: {e} (bug {k}): update BUGS", file=sys.stderr)
            return 2
        # caught: a test failed (pytest -x under xdist exits 2, "interrupted", then); a collection error, which
        # lists no FAILED test, is no catch
        failed = re.findall(r"^FAILED (\S+)", r.stdout, re.M)
        # the short summary's line, "FAILED test - the error's first line": why the test failed
        reasons = re.findall(r"^FAILED \S+ - (.*)$", r.stdout, re.M)
        rec = {"bug": k, "what": what, "file": rel, "rc": r.returncode, "caught": bool(failed),
               "failed": failed, "reasons": reasons, "summary": (r.stdout.strip().splitlines() or [""])[-1],
               **where, "date": datetime.datetime.now().isoformat(timespec="seconds")}
        log.write(json.dumps(rec) + "\n")
        log.flush()
        print(f"{k}: {'CAUGHT' if rec['caught'] else 'NOT CAUGHT'} ({what}): {', '.join(failed) or rec['summary']}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
