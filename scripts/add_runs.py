"""Run the tasks of CASE that docs/verification/results.json lacks (all of them for a case it does not have yet)
and merge them in (then re-render):
    .venv/bin/python scripts/add_runs.py [--rerun] [--from OTHER/results.json] [--allow-mixed] [--skip TEXT ...]
                                         CASE [CASE ...]
(--rerun: drop the runs the file has for these cases and run all their tasks again; --from: first take these
cases' runs from another results.json, such as a worktree's that ran them, or from a journal (a .jsonl file: the
tasks it finished, of whatever commit or machine; each record keeps its provenance, so the report lists the foreign
ones); runs of tasks the case no longer has
are dropped either way; --skip TEXT: leave the tasks whose "method resolution" contains TEXT unrun for now, each
named on stderr: the report then shows them missing, and a missing target fails the case. The largest tasks, by
their "cost", start first. Each task is appended to docs/verification/journal.jsonl as it finishes, and a rerun
after an interruption takes from it the tasks of this commit, clean, on this machine, as `fdem verify --resume`
does.)

A report is of one commit (issue #23): merging into a results.json of another commit, or from a tree with
uncommitted changes, is refused (exit 2) unless --allow-mixed, and then every record of another commit is listed
in the report's header. Stored numbers are never re-judged against a new reference: rerun the case instead."""
import json
import os
import sys

from verification import cases
from verification.report import JOURNAL, TASKS, assemble_case, finished_rows, job_key, read_journal, run_jobs, write_report


def stored_rows(case):
    """The stored runs of a case as assemble_case rows, each with its task as the case now gives it (so a changed
    target resolution is judged as the module says, not as the run was recorded)."""
    now = {(t["method"], t["resolution"]): t for t in cases.load(case["name"]).tasks(False)}
    rows = []
    for r in case["runs"]:
        task = dict(now.get((r["method"], r["resolution"]), {k: r[k] for k in ("method", "resolution", "h", "target")}))
        rec = {k: v for k, v in r.items() if k not in ("method", "resolution", "h", "target", "tolerance",
                                                       "tolerance_reason")}
        rows.append(("case", case["name"], task, rec))
    return rows


def main():
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    out = os.path.join(os.path.dirname(__file__), "..", "docs", "verification")
    res = json.load(open(os.path.join(out, "results.json")))
    args = sys.argv[1:]
    rerun = "--rerun" in args
    if "--refresh" in args:
        print("add_runs.py: --refresh is gone: stored numbers are not re-judged; rerun the case (--rerun)", file=sys.stderr)
        return 2
    from fdem.provenance import run_record  # noqa: E402
    here = run_record()
    if not ("--allow-mixed" in args) and (here["dirty"] or res.get("commit") != here["commit"]):
        print(f"add_runs.py: docs/verification/results.json is of commit {res.get('commit') or 'unknown'} and this tree is "
              f"{here['commit']}{' with uncommitted changes' if here['dirty'] else ''}: a report is of one commit; run "
              "`make report`, or pass --allow-mixed (every foreign record is then listed in the report)", file=sys.stderr)
        return 2
    other, other_rows = None, {}
    if "--from" in args:
        k = args.index("--from")
        if args[k + 1].endswith(".jsonl"):      # a journal: its finished rows, whatever their machine or commit
            other_rows = finished_rows(args[k + 1])
        else:
            other = json.load(open(args[k + 1]))
        del args[k:k + 2]
    skip = []
    while "--skip" in args:
        k = args.index("--skip")
        if k + 1 >= len(args):
            print("add_runs.py: --skip needs a TEXT (part of a task's \"method resolution\")", file=sys.stderr)
            return 2
        skip.append(args[k + 1])
        del args[k:k + 2]
    names = [a for a in args if a not in ("--rerun", "--allow-mixed")]
    if other is not None:
        for name in names:
            src = next((c for c in other["cases"] if c["name"] == name), None)
            dst = next((c for c in res["cases"] if c["name"] == name), None)
            if src is not None and dst is not None:
                dst["runs"] = src["runs"]
            elif src is not None:            # a case new to this file: take it whole
                res["cases"].append({"name": name, "runs": src["runs"]})
    jobs, from_journal = [], []
    for name in names:
        case = next((c for c in res["cases"] if c["name"] == name), None)
        if case is None:                     # a case new to the catalogue: all its tasks
            case = {"name": name, "runs": []}
            res["cases"].append(case)
        if rerun:
            case["runs"] = []
        wanted = cases.load(name).tasks(False)
        keys = {(t["method"], t["resolution"]) for t in wanted}
        case["runs"] = [r for r in case["runs"] if (r["method"], r["resolution"]) in keys]   # the case as it now is
        have = {(r["method"], r["resolution"]) for r in case["runs"]}
        for t in wanted:
            if (t["method"], t["resolution"]) in have:
                continue
            if job_key(("case", name, t), False) in other_rows:
                from_journal.append(other_rows[job_key(("case", name, t), False)])
                continue
            if any(text in f"{t['method']} {t['resolution']}" for text in skip):
                print(f"add_runs.py: left unrun (--skip): {name} {t['method']} {t['resolution']}", file=sys.stderr)
                continue
            jobs.append(("case", name, t))
    jobs.sort(key=lambda j: -float(j[2].get("cost", 1.0)))
    print(f"{len(jobs)} new tasks")
    # the journal: the tasks an interrupted add_runs.py (or fdem verify) of this commit finished are taken, not rerun,
    # and each task run now is appended the moment it finishes
    journal_path = os.path.join(out, JOURNAL)
    taken = []
    if jobs and os.path.exists(journal_path):
        taken, notes = read_journal(journal_path, jobs, False, here)
        for n in notes:
            if "tasks this invocation does not have" not in n:
                print(f"add_runs.py: {n}", file=sys.stderr)
        keys = {job_key(r[:3], False) for r in taken}
        jobs = [j for j in jobs if job_key(j, False) not in keys]
        print(f"{len(taken)} of them taken from {journal_path}")
    with open(journal_path, "a") as journal:
        # one Dask worker per core this process may use (taskset limits it), one thread each (run_jobs)
        new = from_journal + taken + (run_jobs(jobs, journal=journal, tasks_dir=os.path.join(os.path.abspath(out), TASKS))[0]
                                      if jobs else [])
    for i, c in enumerate(res["cases"]):
        if c["name"] not in names:
            continue
        res["cases"][i] = assemble_case(c["name"], stored_rows(c) + [n for n in new if n[1] == c["name"]])
    # the catalogue's order (a case new to the file was appended)
    res["cases"].sort(key=lambda c: cases.CASES.index(c["name"]) if c["name"] in cases.CASES else len(cases.CASES))
    write_report(res, out)
    for c in res["cases"]:
        print(c["name"], c["passed"], c["failures"])
    return 0


if __name__ == "__main__":      # Dask's spawned workers import this file: run only as a script
    sys.exit(main())
