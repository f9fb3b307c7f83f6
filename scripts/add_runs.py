"""Run the tasks of CASE that docs/verification/results.json lacks (all of them for a case it does not have yet)
and merge them in (then re-render):
    .venv/bin/python scripts/add_runs.py [--rerun] CASE [CASE ...]
(--rerun: drop the runs the file has for these cases and run all their tasks again; runs of tasks the case no
longer has are dropped either way.) For adding resolutions to a case without rerunning the whole report; `make report` gives the same."""
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor

from verification import cases
from verification.report import assemble_case, execute, write_report

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
out = os.path.join(os.path.dirname(__file__), "..", "docs", "verification")
res = json.load(open(os.path.join(out, "results.json")))
rerun = "--rerun" in sys.argv
names = [a for a in sys.argv[1:] if a != "--rerun"]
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
    have = {(r["method"], r["resolution"]) for r in case["runs"]}
    jobs += [("case", name, t) for t in wanted if (t["method"], t["resolution"]) not in have]
print(f"{len(jobs)} new tasks")
with ProcessPoolExecutor(max_workers=os.cpu_count()) as pool:
    new = list(pool.map(execute, *zip(*jobs))) if jobs else []
for i, c in enumerate(res["cases"]):
    if c["name"] not in names:
        continue
    rows = []
    for r in c["runs"]:
        task = {k: r[k] for k in ("method", "resolution", "h", "target")}
        rec = {k: v for k, v in r.items() if k not in task}
        rows.append(("case", c["name"], task, rec))
    rows += [n for n in new if n[1] == c["name"]]
    res["cases"][i] = assemble_case(c["name"], rows)
write_report(res, out)
for c in res["cases"]:
    print(c["name"], c["passed"], c["failures"])
