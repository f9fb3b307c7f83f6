"""The deliberate physics bugs that the quick CI cases must catch (issue #23, item 5; docs/verification.md, "What a
quick case catches"), applied one at a time to this tree's source:

    .venv/bin/python scripts/quick_bug_checks.py [--out DIR] [CASE ...]

For each bug (of the named cases, or all): the source line is replaced, `fdem verify --quick --cases CASE` runs,
and the file is restored (always, and checked byte for byte). Each result is appended to DIR/log.jsonl (default
runs/quick-bug-checks): whether the case passed (it must not), its failures and its target runs' errors. Run it on
a clean tree; it leaves the tree as it found it. A bug whose run does not finish is stopped by a ^C of its verify
process; the file is restored all the same.
"""
import contextlib
import json
import os
import shutil
import subprocess
import sys

from verification.report import unknown_failures

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# (case, file, the source as it is, the source with the bug, the bug in words)
BUGS = [
    ("sneddon", "fdem/kernels/integrate.py",
     "face_nodes[k, 1], face_p0[k], face_p1[k], node_f)",
     "face_nodes[k, 1], 0.5 * face_p0[k], 0.5 * face_p1[k], node_f)",
     "the boundary pressure's consistent nodal forces halved (its pressures passed at half)"),
    ("lame_borehole", "fdem/kernels/elastic.py",
     "    S00 = lam * tr + 2.0 * mu * E00\n    S11 = lam * tr + 2.0 * mu * E11\n    S01 = 2.0 * mu * E01",
     "    S00 = lam * tr + mu * E00\n    S11 = lam * tr + mu * E11\n    S01 = mu * E01",
     "Hooke's law with mu for 2 mu"),
    ("wave_speed", "fdem/kernels/elastic.py", "    if plane_stress:\n        lam = 2.0", "    if True:\n        lam = 2.0",
     "plane stress's reduced lambda in a plane-strain scene"),
    ("joint_energy", "fdem/kernels/joints.py", "    zint = SOFTENING_INTEGRAL", "    zint = 0.5",
     "the softening opening from int z dD = 0.5 instead of 0.38631"),
    ("block_stiffness", "fdem/kernels/joints.py", "k_n = law_t[lw + LAW_PF] / h ",
     "k_n = law_t[lw + LAW_PF] * h ", "the joint penalty pf h for pf / h"),
    ("example1_dam", "fdem/effects.py", 'p = self.rho_g * (bc["level"] - self.y[nodes])',
     'p = 0.9 * self.rho_g * (bc["level"] - self.y[nodes])', "the hydrostatic boundary's pressure at 0.9 rho g (level - y)"),
    ("example3_network", "fdem/kernels/network.py", "        if fluid_in_network[a] or fluid_in_network[b]:\n",
     "        if True:\n", "every active crack joins the network, connected to it or not"),
    ("example2_crack", "fdem/kernels/fluid.py", "                V += 0.5 * a * crack_length[c]",
     "                V += a * crack_length[c]",
     "each crack's volume counted whole at both its nodes (a L for a L / 2, Eq. 8): the storage doubled"),
    ("griffith_volume", "fdem/kernels/fluid.py",
     "add_face_pressure(node_x, a, b, p0, p1, node_f)",
     "add_face_pressure(node_x, a, b, 0.9 * p0, 0.9 * p1, node_f)",
     "the crack fluid's face forces at 0.9 p (Eq. 11)"),
    ("kgd_viscosity", "fdem/kernels/fluid.py", "    return a * a * a / (12.0 * viscosity * length)",
     "    return a * a * a / (6.0 * viscosity * length)", "the cubic law with 6 mu for 12 mu"),
    ("notched_borehole", "fdem/kernels/integrate.py",
     "face_nodes[k, 1], face_p0[k], face_p1[k], node_f)",
     "face_nodes[k, 1], 0.5 * face_p0[k], 0.5 * face_p1[k], node_f)",
     "the boundary pressure's consistent nodal forces halved (its pressures passed at half)"),
    ("notched_borehole", "fdem/kernels/joints.py", "        sig = ft * (2.0 * x - x * x) * z if x < 1.0 else ft * z",
     "        sig = 0.8 * ft * (2.0 * x - x * x) * z if x < 1.0 else 0.8 * ft * z",
     "the joints' tensile curve at 0.8 ft (not caught: docs/verification.md)"),
    ("kgd_permeable", "fdem/matrix_flow.py", 'self.mobility = k / sim.scene["fluid"]["viscosity"]',
     'self.mobility = 2.0 * k / sim.scene["fluid"]["viscosity"]', "the matrix's mobility doubled, 2 k / mu"),
]


@contextlib.contextmanager
def bug_applied(rel, old, new):
    """The file rel (relative to the repository) with its one occurrence of old replaced by new while the block runs,
    restored byte for byte afterwards, whatever happens (ValueError, and nothing changed, unless old is there once)."""
    path = os.path.join(ROOT, rel)
    src = open(path).read()
    if src.count(old) != 1:
        raise ValueError(f"{rel}: the line of the bug is not there once ({src.count(old)} times)")
    shutil.copy(path, path + ".bugbak")
    try:
        open(path, "w").write(src.replace(old, new))
        yield
    finally:
        shutil.copy(path + ".bugbak", path)
        os.remove(path + ".bugbak")
    assert open(path).read() == src


def out_option(argv, default):
    """The value of --out DIR in argv (removed from it), or default."""
    if "--out" not in argv:
        return default
    k = argv.index("--out")
    out = argv[k + 1]
    del argv[k:k + 2]
    return out


def main(argv):
    out = out_option(argv, "runs/quick-bug-checks")
    unknown = set(argv) - {b[0] for b in BUGS}
    if unknown:
        print(f"quick_bug_checks.py: no bug listed for {sorted(unknown)}; cases with bugs: "
              f"{sorted({b[0] for b in BUGS})}", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    log = open(os.path.join(out, "log.jsonl"), "a")
    for case, rel, old, new, what in BUGS:
        if argv and case not in argv:
            continue
        case_out = os.path.join(out, case)
        try:
            with bug_applied(rel, old, new):
                shutil.rmtree(case_out, ignore_errors=True)
                r = subprocess.run([sys.executable, "-m", "fdem.cli", "verify", "--quick", "--cases", case,
                                    "--no-progress", "--workers", "0", "--out", case_out], cwd=ROOT,
                                   capture_output=True, text=True,
                                   env=dict(os.environ, FDEM_NO_WARMUP="1", NUMBA_NUM_THREADS="1"))
        except ValueError as e:
            print(f"quick_bug_checks.py: {e} (the bug for {case}): update BUGS", file=sys.stderr)
            return 2
        rec = {"case": case, "bug": what, "file": rel, "rc": r.returncode}
        try:
            c = json.load(open(os.path.join(case_out, "results.json")))["cases"][0]
            # caught: a failure beyond the case's known ones (docs/verification.md, "Known failures")
            rec.update(passed=c["passed"] if c["passed"] else not unknown_failures(c),
                       failures=c["failures"],
                       targets=[{"run": f"{x['method']} {x['resolution']}", "error": x["error"], "failed": x.get("failed")}
                                for x in c["runs"] if x["target"]])
        except (OSError, ValueError, KeyError, IndexError) as e:
            rec.update(passed=None, note=f"no results ({e!r}): the run did not finish", stderr=r.stderr[-2000:])
        log.write(json.dumps(rec) + "\n")
        log.flush()
        print(f"{case}: {'CAUGHT' if rec['passed'] is False else 'NOT CAUGHT' if rec['passed'] else 'no result'} "
              f"({what})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
