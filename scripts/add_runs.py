"""Run the tasks of CASE that docs/verification/results.json lacks (all of them for a case it does not have yet)
and merge them in (then re-render):
    .venv/bin/python scripts/add_runs.py [--rerun] [--from OTHER/results.json] CASE [CASE ...]
(--rerun: drop the runs the file has for these cases and run all their tasks again; --refresh: recompute the stored
runs' errors with the case's refresh(record, task) from what each record holds, for a changed reference, without
repeating the runs (a case without refresh() is left as it is); --from: first take these
cases' runs from another results.json, such as a worktree's that ran them; runs of tasks the case no longer has
are dropped either way.) For adding resolutions to a case without rerunning the whole report; `make report` gives the same."""
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor

from verification import cases
from verification.report import assemble_case, execute, write_report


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


os.environ.setdefault("NUMBA_NUM_THREADS", "1")
out = os.path.join(os.path.dirname(__file__), "..", "docs", "verification")
res = json.load(open(os.path.join(out, "results.json")))
args = sys.argv[1:]
rerun = "--rerun" in args
refresh = "--refresh" in args
other = None
if "--from" in args:
    k = args.index("--from")
    other = json.load(open(args[k + 1]))
    del args[k:k + 2]
names = [a for a in args if a not in ("--rerun", "--refresh")]
if other is not None:
    for name in names:
        src = next((c for c in other["cases"] if c["name"] == name), None)
        dst = next((c for c in res["cases"] if c["name"] == name), None)
        if src is not None and dst is not None:
            dst["runs"] = src["runs"]
jobs = []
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
    mod = cases.load(name)
    if refresh and hasattr(mod, "refresh"):
        by_key = {(t["method"], t["resolution"]): t for t in wanted}
        case["runs"] = [mod.refresh(r, by_key[(r["method"], r["resolution"])]) if not r.get("failed") else r
                        for r in case["runs"]]
    have = {(r["method"], r["resolution"]) for r in case["runs"]}
    jobs += [("case", name, t) for t in wanted if (t["method"], t["resolution"]) not in have]
print(f"{len(jobs)} new tasks")
with ProcessPoolExecutor(max_workers=len(os.sched_getaffinity(0))) as pool:   # taskset limits it
    new = list(pool.map(execute, *zip(*jobs))) if jobs else []
for i, c in enumerate(res["cases"]):
    if c["name"] not in names:
        continue
    res["cases"][i] = assemble_case(c["name"], stored_rows(c) + [n for n in new if n[1] == c["name"]])
write_report(res, out)
for c in res["cases"]:
    print(c["name"], c["passed"], c["failures"])
