"""The verification report engine: results.json schema, a failing case shown as failed, observed orders."""
import json
import types

import pytest

from verification import cases, report


def test_observed_order_is_the_log_log_slope():
    runs = [{"h": h, "error": {"q": 3.0 * h ** 2}, "failed": None} for h in (0.1, 0.05, 0.025)]
    assert report.observed_order(runs, "q") == pytest.approx(2.0, abs=1e-12)
    assert report.observed_order(runs[:2], "q") is None          # two points are not a fit


def _fake_case(monkeypatch, run):
    mod = types.SimpleNamespace(NAME="fake", TITLE="fake case", ABOUT="a case for the engine's tests",
                                TOLERANCE={"q": 0.1}, REASON={"q": "because"},
                                tasks=lambda quick: [{"method": "fdem", "resolution": f"h = {h}", "h": h, "target": h == 0.25}
                                                     for h in (1.0, 0.5, 0.25)],
                                run=run)
    real = cases.load
    monkeypatch.setattr(cases, "load", lambda name: mod if name == "fake" else real(name))
    monkeypatch.setattr(cases, "CASES", cases.CASES + ["fake"])


def _verify(tmp_path, name):
    args = types.SimpleNamespace(quick=True, cases=[name], out=str(tmp_path), scheduler=None, workers=0, no_progress=True)
    return report.main(args), json.load(open(tmp_path / "results.json"))


def test_results_json_schema_and_pass(monkeypatch, tmp_path):
    _fake_case(monkeypatch, lambda t: {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3 / t["h"], "steps": 10, "elements": 4})
    rc, res = _verify(tmp_path, "fake")
    assert rc == 0
    c = res["cases"][0]
    assert set(c) >= {"name", "passed", "tolerance", "runs", "observed_order"}
    assert c["passed"] and c["tolerance"] == {"q": 0.1}
    assert c["observed_order"]["q"] == pytest.approx(2.0)
    for r in c["runs"]:
        assert set(r) >= {"resolution", "error", "wall_s", "steps", "elements"}
    for f in ("index.html", "report.md", "fake_cost.png"):
        assert (tmp_path / f).exists()
    assert "data:image/png;base64," in (tmp_path / "index.html").read_text()


def test_a_case_outside_its_tolerance_or_raising_is_reported_failed(monkeypatch, tmp_path):
    def run(t):
        if t["h"] == 1.0:
            raise RuntimeError("diverged")
        return {"error": {"q": t["h"]}, "wall_s": 0.1, "steps": 1, "elements": 1}
    _fake_case(monkeypatch, run)
    rc, res = _verify(tmp_path, "fake")
    assert rc == 1
    c = res["cases"][0]
    assert not c["passed"]
    assert any("diverged" in f for f in c["failures"]) and any("0.25 > 0.1" in f for f in c["failures"])
    assert "**FAIL**" in (tmp_path / "report.md").read_text()


def test_unknown_case_is_refused(tmp_path, capsys):
    args = types.SimpleNamespace(quick=True, cases=["nope"], out=str(tmp_path), scheduler=None, workers=0, no_progress=True)
    assert report.main(args) == 2
    assert "nope" in capsys.readouterr().err


def test_a_case_left_out_of_quick_is_shown_as_skipped(monkeypatch, tmp_path):
    _fake_case(monkeypatch, lambda t: {"error": {"q": 0.0}, "wall_s": 0.1, "steps": 1, "elements": 1})
    monkeypatch.setattr(cases.load("fake"), "QUICK", False, raising=False)
    rc, res = _verify(tmp_path, "fake")
    c = res["cases"][0]
    assert rc == 0 and c["passed"] is None and "quick" in c["skipped"] and c["runs"] == []
    assert "SKIPPED" in (tmp_path / "report.md").read_text()


def test_a_task_with_its_own_bounds_is_judged_against_them():
    """A CI variant carries its own tolerance: judged against it (and said so), not against the case's."""
    mod = types.SimpleNamespace(TITLE="t", ABOUT="a", TOLERANCE={"q": 0.01}, REASON={"q": "r"})
    rows = [("case", "fake", {"method": "fdem", "resolution": "coarse", "h": 1.0, "target": True,
                              "tolerance": {"q": 0.2}, "tolerance_reason": "CI bound"}, {"error": {"q": 0.1}, "failed": None})]
    orig = cases.load
    try:
        cases.load = lambda name: mod
        c = report.assemble_case("fake", rows)
        rows[0][2]["tolerance"] = {"q": 0.05}
        c2 = report.assemble_case("fake", rows)
    finally:
        cases.load = orig
    assert c["passed"] and c["runs"][0]["tolerance"] == {"q": 0.2}
    assert not c2["passed"] and "0.05" in c2["failures"][0]


def test_a_known_failure_is_reported_failed_and_counted_only_if_it_passes_or_another_fails(monkeypatch, tmp_path):
    """A task's known_failures (docs/verification.md, "Known failures"): the case is still FAILED, with the failure
    and its reason in the report; the exit status ignores it; a known failure that passes (strict, as pytest's
    xfail) or a second quantity that fails sets the exit status."""
    def setup(q, r, known):
        mod = types.SimpleNamespace(NAME="fake", TITLE="fake case", ABOUT="a", TOLERANCE={"q": 0.1, "r": 0.1},
                                    REASON={"q": "because", "r": "because"},
                                    tasks=lambda quick: [{"method": "fdem", "resolution": "coarse", "h": 1.0,
                                                          "target": True, "tolerance": {"q": 0.1, "r": 0.1},
                                                          "known_failures": known}],
                                    run=lambda t: {"error": {"q": q, "r": r}, "wall_s": 0.1, "steps": 1, "elements": 1})
        monkeypatch.setattr(cases, "load", lambda name, real=cases.load: mod if name == "fake" else real(name))
        monkeypatch.setattr(cases, "CASES", [c for c in cases.CASES if c != "fake"] + ["fake"])

    setup(0.3, 0.0, {"q": "the measured reason"})
    rc, res = _verify(tmp_path, "fake")
    c = res["cases"][0]
    assert rc == 0 and c["passed"] is False and c["known_failures"] == c["failures"] and "0.3 > 0.1" in c["failures"][0]
    md = (tmp_path / "report.md").read_text()
    assert "FAIL (known)" in md and "the measured reason" in md
    monkeypatch.undo()
    setup(0.3, 0.2, {"q": "the measured reason"})                  # another quantity fails too
    rc, res = _verify(tmp_path, "fake")
    assert rc == 1 and len(res["cases"][0]["failures"]) == 2
    monkeypatch.undo()
    setup(0.05, 0.0, {"q": "the measured reason"})                 # the known failure passes: the list is wrong
    rc, res = _verify(tmp_path, "fake")
    assert rc == 1 and "take it off known_failures" in res["cases"][0]["failures"][0]


def test_every_record_and_the_report_name_their_commit(monkeypatch, tmp_path):
    """Issue #23: each run record carries its provenance (commit, dirty flag, machine, versions, date) and the
    header names the report's commit; a report of one clean commit lists no foreign record."""
    from fdem.provenance import run_record
    _fake_case(monkeypatch, lambda t: {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3, "steps": 10, "elements": 4})
    rc, res = _verify(tmp_path, "fake")
    here = run_record()
    assert res["commit"] == here["commit"] and res["versions"]["numpy"]
    for r in res["cases"][0]["runs"]:
        p = r["provenance"]
        assert p["commit"] == here["commit"] and p["machine"] == here["machine"] and p["date"]
        assert set(p["versions"]) >= {"fdem", "numpy", "numba", "scipy", "gmsh", "fenics-dolfinx", "petsc4py"}
    md = (tmp_path / "report.md").read_text()
    assert f"at commit {here['commit'][:7]}" in md
    assert bool(report.foreign_records(res)) == bool(here["dirty"])


def test_a_judged_quantity_no_target_run_gives_is_a_failure(monkeypatch, tmp_path):
    """A tolerance whose quantity is missing from every target run fails the case (it was silently skipped)."""
    mod_tol = {"q": 0.1, "r": 0.1}
    _fake_case(monkeypatch, lambda t: {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3, "steps": 10, "elements": 4})
    monkeypatch.setattr(cases.load("fake"), "TOLERANCE", mod_tol)
    monkeypatch.setattr(cases.load("fake"), "REASON", {"q": "because", "r": "because"})
    rc, res = _verify(tmp_path, "fake")
    c = res["cases"][0]
    assert rc == 1 and c["passed"] is False and any("no target run gives r" in f for f in c["failures"])


def test_add_runs_refuses_to_merge_into_another_commits_report():
    """The committed results.json is of another commit (or of none): merging into it is refused with exit 2."""
    import os
    import subprocess
    import sys
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    r = subprocess.run([sys.executable, os.path.join(root, "scripts", "add_runs.py"), "sneddon"], cwd=root,
                       capture_output=True, text=True, timeout=300, env={**os.environ, "PYTHONPATH": root})
    assert r.returncode == 2 and "one commit" in r.stderr, r.stderr


def test_the_cost_figure_has_a_row_per_quantity_six_series_a_panel_the_tolerance_and_the_target_ringed():
    """#23 item 7: one row of panels per judged quantity, at most six methods a panel (a seventh goes to a row of its
    own), the tolerance a dotted line in every panel, each target run ringed, the legend outside the axes."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    methods = [f"fdem variant {k}" for k in range(7)]
    runs = [{"method": m, "h": h, "wall_s": 1.0 / h, "target": (m == methods[0] and h == 0.25), "error": {"a": h, "b": h / 2}}
            for m in methods for h in (1.0, 0.5, 0.25)]
    case = {"name": "fake", "tolerance": {"a": 0.1, "b": 0.2}}
    have = [(q, runs) for q in ("a", "b")]
    fig = report._cost_figure(plt, case, have)
    axes = fig.axes
    assert len(axes) == 2 * 4                   # two quantities, each 7 methods -> 6 + 1: four rows of two panels
    for ax in axes:
        data = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 1 and ln.get_linestyle() != ":"]
        assert 1 <= len(data) <= report.MAX_SERIES_PER_PANEL
        tol = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
        assert len(tol) == 1 and tol[0].get_ydata()[0] in (0.1, 0.2)
    ringed = [ax for ax in axes if ax.collections]
    assert len(ringed) == 4                     # the target's method sits in the first row of each quantity: 2 x 2
    assert fig.legends and not any(ax.get_legend() for ax in axes)
    plt.close(fig)


def test_a_cost_panel_within_one_decade_keeps_labels_on_its_error_axis():
    """A quantity whose errors and tolerance lie within one decade (0.03-0.06 against 0.05) has no major tick on its
    log axis: its minor ticks must carry the labels, or the panel has no scale at all."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = [{"method": "fdem", "h": h, "wall_s": 1.0 / h, "target": h == 0.25, "error": {"p": 0.03 + 0.03 * h}}
            for h in (1.0, 0.5, 0.25)]
    fig = report._cost_figure(plt, {"name": "fake", "tolerance": {"p": 0.05}}, [("p", runs)])
    fig.canvas.draw()
    for ax in fig.axes:
        lo, hi = ax.get_ylim()
        shown = [t.get_text() for minor in (False, True) for t in ax.get_yticklabels(minor=minor)
                 if lo <= t.get_position()[1] <= hi and t.get_text()]
        assert hi < 10 * lo and shown
    plt.close(fig)


def _fixed_provenance(monkeypatch, commit="c0ffee", machine="CPU A, 2 cores"):
    import fdem.provenance as prov
    monkeypatch.setattr(prov, "run_record", lambda: {"commit": commit, "dirty": False, "machine": machine,
                                                     "versions": {}})
    monkeypatch.setattr(prov, "git_commit", lambda ignore_docs=True: (commit, False))


def _verify_resume(tmp_path, resume):
    args = types.SimpleNamespace(quick=False, cases=["fake"], out=str(tmp_path), scheduler=None, workers=0,
                                 no_progress=True, resume=resume)
    return report.main(args), json.load(open(tmp_path / "results.json"))


def test_an_interrupted_report_keeps_its_finished_tasks_and_resume_runs_only_the_rest(monkeypatch, tmp_path):
    _fixed_provenance(monkeypatch)
    ran = []

    def run(t):
        ran.append(t["h"])
        if t["h"] == 0.25 and len(ran) == 3:
            raise KeyboardInterrupt          # the session ends during the third task
        return {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3, "steps": 10, "elements": 4}
    _fake_case(monkeypatch, run)
    with pytest.raises(KeyboardInterrupt):
        _verify_resume(tmp_path, resume=True)
    lines = (tmp_path / report.JOURNAL).read_text().splitlines()
    assert [json.loads(x)["row"][2]["h"] for x in lines] == [1.0, 0.5]     # what it finished, kept
    ran.clear()
    rc, res = _verify_resume(tmp_path, resume=True)
    assert rc == 0 and ran == [0.25]
    assert sorted(r["h"] for r in res["cases"][0]["runs"]) == [0.25, 0.5, 1.0]
    assert res["engine"]["resumed"] == 2
    assert "taken from the journal" in (tmp_path / "report.md").read_text()
    assert len((tmp_path / report.JOURNAL).read_text().splitlines()) == 3


def test_resume_takes_nothing_of_another_commit_or_machine_or_a_failed_task(monkeypatch, tmp_path):
    ran = []

    def run(t):
        ran.append(t["h"])
        if t["h"] == 1.0:
            raise RuntimeError("diverged")
        return {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3, "steps": 10, "elements": 4}
    _fake_case(monkeypatch, run)
    _fixed_provenance(monkeypatch)
    _verify_resume(tmp_path, resume=False)
    assert sorted(ran) == [0.25, 0.5, 1.0]
    ran.clear()
    _verify_resume(tmp_path, resume=True)
    assert ran == [1.0]                           # the failed task is run again, the others taken
    for kw in ({"commit": "beef00"}, {"machine": "CPU B, 2 cores"}):
        _fixed_provenance(monkeypatch, **kw)
        ran.clear()
        _verify_resume(tmp_path, resume=True)
        assert sorted(ran) == [0.25, 0.5, 1.0], kw


def test_a_resume_of_some_cases_keeps_the_journal_lines_of_the_others(monkeypatch, tmp_path):
    """`fdem verify --resume --cases A` takes A's lines and must leave another case's lines of the same journal for a
    later `--resume` of that case (it once dropped them)."""
    _fixed_provenance(monkeypatch)
    _fake_case(monkeypatch, lambda t: {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3, "steps": 10, "elements": 4})
    _verify_resume(tmp_path, resume=False)
    path = tmp_path / report.JOURNAL
    line = json.loads(path.read_text().splitlines()[0])
    line["key"] = line["key"].replace('"fake"', '"another_case"')     # a task of a case this invocation lacks
    other = json.dumps(line) + "\n"
    with open(path, "a") as f:
        f.write(other)
        f.write("{not json\n")                                        # an interrupted write: dropped
    _verify_resume(tmp_path, resume=True)
    lines = path.read_text().splitlines(keepends=True)
    assert other in lines and len(lines) == 4


def test_without_resume_the_earlier_journal_is_kept_one_level_back(monkeypatch, tmp_path):
    _fixed_provenance(monkeypatch)
    _fake_case(monkeypatch, lambda t: {"error": {"q": t["h"] ** 2}, "wall_s": 1e-3, "steps": 10, "elements": 4})
    _verify_resume(tmp_path, resume=False)
    first = (tmp_path / report.JOURNAL).read_text()
    _verify_resume(tmp_path, resume=False)
    assert (tmp_path / "journal.prev.jsonl").read_text() == first
    assert len((tmp_path / report.JOURNAL).read_text().splitlines()) == 3


def test_add_runs_merges_a_journals_finished_rows_last_line_winning(tmp_path):
    import importlib.util
    import os
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    spec = importlib.util.spec_from_file_location("add_runs", os.path.join(root, "scripts", "add_runs.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)          # its body runs only as a script
    task = {"method": "fdem", "resolution": "h = 1", "h": 1.0, "target": True}
    key = report.job_key(("case", "fake", task), False)
    lines = [{"key": key, "row": ["case", "fake", task, {"failed": "RuntimeError: x"}]},
             {"key": key, "row": ["case", "fake", task, {"failed": None, "error": {"q": 0.1}}]},
             {"key": "other", "row": ["case", "fake", task, {"failed": "ValueError: y"}]}]
    path = tmp_path / "journal.jsonl"
    path.write_text("\n".join(json.dumps(x) for x in lines) + "\n{not json\n")
    assert mod.finished_rows is report.finished_rows      # add_runs --from FILE.jsonl reads it so
    rows = report.finished_rows(str(path))
    assert list(rows) == [key] and rows[key][3]["error"] == {"q": 0.1}


def test_the_default_workers_are_the_cores_this_process_may_use(monkeypatch):
    import os
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {1}, raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 16)
    assert report.usable_cores() == 1           # taskset -c 1 on a 16-core machine: one worker, not 16


def test_a_task_that_resets_sigpipe_leaves_its_worker_ignoring_it(monkeypatch):
    """gmsh's initialisation (continuum_ref meshes in the worker's own process) and importing dolfinx reset SIGPIPE
    to its default, after which a write to a closed socket kills a Dask worker instead of raising: report.execute
    sets it back to ignored after each task."""
    import ctypes
    import signal

    def ignored():
        mask = int(next(l for l in open("/proc/self/status") if l.startswith("SigIgn")).split()[1], 16)
        return bool(mask >> (signal.SIGPIPE - 1) & 1)

    libc = ctypes.CDLL(None)
    libc.signal.restype = ctypes.c_void_p
    libc.signal.argtypes = (ctypes.c_int, ctypes.c_void_p)

    def run(t):
        libc.signal(int(signal.SIGPIPE), 0)      # SIG_DFL, as gmsh.initialize leaves it
        assert not ignored()
        return {"error": {"q": 0.0}, "wall_s": 1e-3, "steps": 1, "elements": 1}
    _fake_case(monkeypatch, run)
    try:
        report.execute("case", "fake", {"method": "fdem", "resolution": "h = 1", "h": 1.0, "target": True})
        assert ignored()
    finally:
        libc.signal(int(signal.SIGPIPE), 1)      # this process as Python starts it, whatever happened


def test_a_cluster_slow_to_shut_down_does_not_lose_the_report(capsys):
    """Dask's close raising a TimeoutError (an OSError: tornado's, on a loaded machine) after every task finished once
    ended `fdem verify` as a file error with no report written; report.shut_down reports it and goes on."""
    class Slow:
        def close(self):
            raise TimeoutError()
    report.shut_down(Slow(), Slow())
    assert "did not shut down cleanly" in capsys.readouterr().err


def test_a_second_report_beside_one_that_holds_port_8787_says_nothing_of_it(tmp_path):
    """The local cluster's scheduler serves its HTTP routes on a free local port: a quick report run while another
    report's scheduler (or anything) holds Dask's default 8787 prints no warning of it (CI's quick report beside a
    full one on the same machine did)."""
    import socket
    import subprocess
    import sys
    holder = socket.socket()
    try:
        holder.bind(("127.0.0.1", 8787))
        holder.listen(1)
    except OSError:
        pass                     # held already, by another report or something else: as the test wants
    try:
        r = subprocess.run([sys.executable, "-m", "fdem.cli", "verify", "--quick", "--cases", "example2_crack",
                            "--workers", "1", "--no-progress", "--out", str(tmp_path / "out")],
                           capture_output=True, text=True, timeout=300)
    finally:
        holder.close()
    assert r.returncode == 0, r.stdout + r.stderr
    assert "already in use" not in r.stdout + r.stderr, r.stderr
