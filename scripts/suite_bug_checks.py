"""Deliberate physics bugs that the test suite must catch (docs/verification.md, "What the suite catches"), applied
one at a time to this tree's source:

    .venv/bin/python scripts/suite_bug_checks.py [--out DIR] [NUMBER ...]
    .venv/bin/python scripts/suite_bug_checks.py --own [--out DIR] [NUMBER ...]     # each core bug's own test alone
    .venv/bin/python scripts/suite_bug_checks.py --publish DIR/log.jsonl DIR/own.jsonl   # docs/data/suite_bug_checks.json

Bugs 1-10 are in the permeable matrix, its coupling and leak-off (issue #27), and run the matrix's tests
(MATRIX_TESTS); bugs 11 on are in the core (the triangles, the joints, contact, the integrator, the fracture flow and
the network: a sign, a factor, an exponent, a swapped parameter, a lumping, a stable step) and run the whole unit and
verification suite (CORE_TESTS). For each bug (or the numbered ones): the source line is replaced, its tests run
(`pytest -x`, two workers), and the file is restored (always, and checked byte for byte, by
quick_bug_checks.bug_applied). Each result is appended to DIR/log.jsonl (default runs/suite-bug-checks): whether a
test failed (it must) and which. With --own, each core bug runs instead the test file written to see it
(OWN_TESTS), alone and whole (no -x), appended to DIR/own.jsonl. Run it on a clean tree; it leaves the tree as it
found it.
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


# each core bug's own test: the file whose tests are written to see it, run alone with the bug (`--own`, no -x), so
# that a bug the whole suite first sees in a broad test (a speed guard, the borehole's pressure) is shown caught by
# a test of its law too
_U, _V = "tests/unit/", "tests/verification/"
OWN_TESTS = {
    11: _V + "test_solid_kernels.py", 12: _V + "test_solid_kernels.py", 13: _V + "test_solid_kernels.py",
    14: _U + "test_triangle_viscosity.py", 15: _U + "test_model.py", 16: _U + "test_stable_step.py",
    17: _U + "test_joint_law.py", 18: _U + "test_joint_law.py", 19: _U + "test_joint_law.py",
    20: _U + "test_joint_law.py", 21: _U + "test_joint_law.py", 22: _U + "test_joint_law.py",
    23: _U + "test_stable_step.py", 24: _U + "test_contact_potential.py", 25: _V + "test_contact.py",
    26: _U + "test_local_damping.py", 27: _U + "test_local_damping.py", 28: _V + "test_waves_energy.py",
    29: _U + "test_fluid_law.py", 30: _U + "test_fluid_law.py", 31: _U + "test_fluid_law.py",
    32: _U + "test_fluid_law.py", 33: _U + "test_fluid_law.py", 34: _U + "test_fluid_law.py",
    35: _U + "test_fluid_law.py", 36: _U + "test_fluid_law.py", 37: _U + "test_network.py", 38: _V + "test_contact.py"}

PUBLISHED = os.path.join(ROOT, "docs", "data", "suite_bug_checks.json")


def _last_records(log_path, wanted, own):
    """The last record of each bug in wanted from a log, and what stops them being published: a bug without one, more
    than one commit, a dirty tree, a bug or test other than the script lists now, a bug not caught."""
    last = {}
    for line in open(log_path):
        rec = json.loads(line)
        last[rec["bug"]] = rec
    problems = [f"bug {k}: no record" for k in wanted if k not in last]
    recs = [last[k] for k in wanted if k in last]
    commits = {r.get("commit") for r in recs}
    if len(commits) != 1 or None in commits:
        problems.append(f"the records are of commits {sorted(map(str, commits))}, not one")
    for r in recs:
        what, rel = BUGS[r["bug"] - 1][:2]
        if (r["what"], r["file"]) != (what, rel):
            problems.append(f"bug {r['bug']}: recorded as {r['what']!r} in {r['file']}, listed as {what!r} in {rel}")
        if own and r.get("tests") != [OWN_TESTS[r["bug"]]]:
            problems.append(f"bug {r['bug']}: its own test run was {r.get('tests')}, listed as {OWN_TESTS[r['bug']]}")
        if r.get("dirty") is not False:
            problems.append(f"bug {r['bug']}: run on a tree with uncommitted changes (dirty: {r.get('dirty')})")
        if not r["caught"]:
            problems.append(f"bug {r['bug']} ({r['what']}) was not caught: fix the suite, then run it again")
    return recs, problems


def publish(log_path, own_path):
    """docs/data/suite_bug_checks.json from the two logs: the last record of every bug under the whole suite (log_path)
    and of every core bug under its own test (own_path), each set of one clean commit and of the bugs as this script
    lists them now; the rows of docs/verification.md's tables printed. Refused (exit 2, the reasons printed) if a bug
    has no record, a set spans commits, a tree was dirty, a record's wording or test is not the script's, or a bug
    was not caught: what is published is whole sets, each of one commit."""
    recs, problems = _last_records(log_path, range(1, len(BUGS) + 1), own=False)
    own, own_problems = _last_records(own_path, sorted(OWN_TESTS), own=True)
    problems += [f"{own_path}: {p}" for p in own_problems]
    if problems:
        print("suite_bug_checks.py --publish: " + "; ".join(problems), file=sys.stderr)
        return 2
    where = lambda r: {"commit": r["commit"], "machine": r["machine"], "command": r["command"].strip()}
    out = {**where(recs[0]), "bugs": [{k: r[k] for k in ("bug", "what", "file", "failed", "reasons", "date")} for r in recs],
           "own": {**where(own[0]), "bugs": [{k: r[k] for k in ("bug", "tests", "failed", "summary", "date")}
                                             for r in own]}}
    with open(PUBLISHED, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(run_line(out))
    for r in out["bugs"]:
        print(table_row(r))
    print(run_line(out["own"]))
    for r in out["own"]["bugs"]:
        print(own_row(r))
    return 0


def run_line(ran):
    """The line of docs/verification.md that says where a published set ran: commit, machine, dates, command."""
    dates = sorted(b["date"][:10] for b in ran["bugs"])
    when = dates[0] if dates[0] == dates[-1] else f"{dates[0]} to {dates[-1]}"
    return f"commit {ran['commit'][:7]}, {ran['machine']}, {when}, `{ran['command']}`"


def _short(test):
    return f"`{re.sub(r'^tests/[a-z]+/', '', test)}`"


def table_row(rec):
    """The row of docs/verification.md for one bug's record: number, what (file), the tests that failed (`-x` under two
    workers: each worker's first)."""
    return f"| {rec['bug']} | {rec['what']} ({rec['file']}) | {', '.join(map(_short, rec['failed']))} |"


def own_row(rec):
    """The row of docs/verification.md for one bug's own-test record: number, the test file, how many of its tests
    failed (pytest's summary) and the first."""
    return f"| {rec['bug']} | {_short(rec['tests'][0])} | {rec['summary'].split(' in ')[0]} | {_short(rec['failed'][0])} |"


def main(argv):
    if argv[:1] == ["--publish"] and len(argv) == 3:
        return publish(argv[1], argv[2])
    out = out_option(argv, "runs/suite-bug-checks")
    own = "--own" in argv
    argv = [a for a in argv if a != "--own"]
    every = sorted(OWN_TESTS) if own else list(range(1, len(BUGS) + 1))
    chosen = [int(a) for a in argv if a.isdigit()] or every
    if len(chosen) != len(argv) and argv or any(k not in every for k in chosen):
        print(f"suite_bug_checks.py: {'--own takes the core bugs' if own else 'bugs are numbered'} "
              f"{every[0]}-{every[-1]}, not {argv}", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    log = open(os.path.join(out, "own.jsonl" if own else "log.jsonl"), "a")
    # the tree the bugs go into, taken before the first is applied (this clone's, not the fdem that python imports)
    git = lambda *a: subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    where = {"commit": git("rev-parse", "HEAD"), "dirty": bool(git("status", "--porcelain", "--untracked-files=no")),
             "machine": f"{cpu_model()}, {os.cpu_count()} cores",
             "command": " ".join(["scripts/suite_bug_checks.py"] + (["--own"] if own else []) + argv)}
    for k in chosen:
        what, rel, old, new, tests = BUGS[k - 1]
        if own:
            tests = [OWN_TESTS[k]]
        # the whole suite stops at its first failure, on two workers; a bug's own test runs whole, on one
        how = ["-q"] if own else ["-x", "-q", "-n", "2"]
        try:
            with bug_applied(rel, old, new):
                r = subprocess.run([sys.executable, "-m", "pytest", *how, "-p", "no:cacheprovider", *tests], cwd=ROOT,
                                   capture_output=True, text=True,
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
        rec = {"bug": k, "what": what, "file": rel, "rc": r.returncode, "caught": bool(failed), "tests": tests,
               "failed": failed, "reasons": reasons, "summary": (r.stdout.strip().splitlines() or [""])[-1].strip("= "),
               **where, "date": datetime.datetime.now().isoformat(timespec="seconds")}
        log.write(json.dumps(rec) + "\n")
        log.flush()
        print(f"{k}: {'CAUGHT' if rec['caught'] else 'NOT CAUGHT'} ({what}): {', '.join(failed) or rec['summary']}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
