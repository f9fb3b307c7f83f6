"""`fdem verify [--quick] [--cases ...] [--scheduler ADDRESS] [--workers N] --out DIR`.

Runs every task of the selected cases (and the stability suite) as independent Dask tasks, then writes
DIR/results.json (every number), DIR/report.md, DIR/index.html (figures embedded) and DIR/*.png.
Exit status 0 when every case and every stability run passed, 1 when one failed (it is shown as failed).
"""
from __future__ import annotations

import base64
import datetime
import json
import math
import os
import platform
import sys
import time
import traceback

import numpy as np

from . import cases as catalogue
from . import stability


# -- one task, wherever it runs --------------------------------------------------------------------------------
def execute(kind, name, task, folder=None):
    """Run one task in this process; never raises, so that a failed task is reported, not lost. folder: where the
    task may keep its checkpoints (verification.cases.Resumable: a long run an interrupted report resumes); removed
    once the task has finished."""
    from fdem.provenance import run_record
    started = run_record()      # the tree that runs the task; a change while it runs marks the record dirty too
    t0 = time.perf_counter()
    catalogue.set_task_folder(folder)
    try:
        if kind == "case":
            rec = catalogue.load(name).run(dict(task))
        else:
            rec = stability.run(name, dict(task))
        rec["failed"] = None
    except Exception as e:   # noqa: BLE001 - a failing case must become a failed row, with its reason
        rec = {"failed": f"{type(e).__name__}: {e}", "traceback": traceback.format_exc(limit=6)}
    from fdem.mesh import ignore_sigpipe_again
    ignore_sigpipe_again()      # a task's gmsh (continuum_ref's too) left SIGPIPE at its default in this worker
    rec["task_wall_s"] = time.perf_counter() - t0 + catalogue.resumed_wall_s()
    if catalogue.resumed_wall_s():
        rec["resumed_after_s"] = catalogue.resumed_wall_s()     # this much of it ran before an interruption
    catalogue.set_task_folder(None)
    if folder is not None:
        import shutil
        shutil.rmtree(folder, ignore_errors=True)
    rec["host"] = platform.node()
    from fdem.provenance import git_commit
    commit, dirty = git_commit()          # run_record() is the process's first state; this is the tree now
    if commit != started["commit"] or dirty:
        started["dirty"] = True
    rec["provenance"] = {**started, "date": datetime.datetime.now().isoformat(timespec="seconds")}
    return kind, name, dict(task), rec


def skipped(name, quick):
    """Why case `name` does not run in this mode, or None."""
    if quick and name != "stability" and not getattr(catalogue.load(name), "QUICK", True):
        return "not in --quick (full report only)"
    return None


def _jobs(selected, quick):
    jobs = []
    for name in selected:
        if name == "stability":
            jobs += [("stability", n, t) for n, t in stability.tasks(quick)]
        elif not skipped(name, quick):
            jobs += [("case", name, t) for t in catalogue.load(name).tasks(quick)]
    return jobs


# -- the journal: each finished task, written as it finishes ------------------------------------------------------
JOURNAL = "journal.jsonl"


def job_key(job, quick):
    """The identity of a task across invocations: the mode, the kind, the case and the whole task dict."""
    return json.dumps([bool(quick), *job], sort_keys=True, default=float)


TASKS = "tasks"      # OUT/tasks/<digest>/: the checkpoints of the long tasks while they run


def journal_entries(path):
    """(line number, task key, (kind, name, task, record)) for each line of a journal; key and row None for a line
    that is not an entry (an interrupted write)."""
    with open(path) as f:
        for i, line in enumerate(f, 1):
            try:
                entry = json.loads(line)
                kind, name, task, rec = entry["row"]
                yield i, entry["key"], (kind, name, task, rec)
            except (ValueError, KeyError, TypeError):
                yield i, None, None


def finished_rows(path):
    """{task key: row} of a journal's tasks that did not fail, of whatever commit or machine (the last line of a
    task wins): what `scripts/add_runs.py --from FILE.jsonl` merges, each record keeping its provenance."""
    return {key: row for _, key, row in journal_entries(path) if row is not None and not row[3].get("failed")}


def read_journal(path, jobs, quick, here):
    """The rows of an earlier, interrupted `fdem verify --out` that this invocation may take instead of rerunning:
    those of a task it still has, run at this commit from a clean tree on this CPU model, that did not fail. Returns
    (rows, notes), notes saying why each other line of the journal was not taken."""
    wanted = {job_key(j, quick): j for j in jobs}
    rows, notes, unwanted = {}, [], 0
    if here.get("commit") is None or here.get("dirty"):
        return [], [f"{path}: not resumed: this tree is "
                    + ("not a git checkout" if here.get("commit") is None else "dirty (uncommitted changes)")
                    + ", so its records could not be told apart from the journal's"]
    for i, key, row in journal_entries(path):
        if row is None:
            notes.append(f"{path}:{i}: not a journal entry (an interrupted write?), rerun")
            continue
        kind, name, task, rec = row
        p = rec.get("provenance") or {}
        if key not in wanted:
            unwanted += 1
            continue
        why = (f"of commit {str(p.get('commit'))[:7]}" if p.get("commit") != here["commit"] else
               "from a dirty tree" if p.get("dirty") else
               f"from another machine ({p.get('machine')})" if p.get("machine") != here["machine"] else
               f"failed ({rec['failed']})" if rec.get("failed") else None)
        if why:
            notes.append(f"{path}:{i}: {name} {task.get('method', '')} {task.get('resolution', '')}: {why}, "
                         "not taken")
        else:
            rows[key] = (kind, name, task, rec)
    if unwanted:
        notes.append(f"{path}: {unwanted} line(s) of tasks this invocation does not have (other cases, or tasks a "
                     "case no longer has), not taken")
    return list(rows.values()), notes


def _journal_key(line):
    try:
        return json.loads(line)["key"]
    except (ValueError, KeyError, TypeError):
        return None


def usable_cores():
    """The cores this process may run on (taskset, a batch system's cgroup), not the machine's count."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:      # no affinity call on this platform
        return os.cpu_count() or 1


def task_folder(tasks_dir, job, quick):
    """The folder of a task's checkpoints under tasks_dir (None: none), named by its key's digest."""
    import hashlib
    return os.path.join(tasks_dir, hashlib.sha1(job_key(job, quick).encode()).hexdigest()[:16]) if tasks_dir else None


def run_jobs(jobs, scheduler=None, workers=None, progress=True, journal=None, quick=False, tasks_dir=None):
    """Run the jobs (on Dask unless workers == 0); each finished row is appended to the open file `journal` (a JSON
    line {"key", "row"}) at once, so that an interrupted report keeps what it ran; a long task keeps checkpoints in
    its folder under tasks_dir (task_folder) while it runs, so that it resumes after an interruption."""
    from tqdm import tqdm
    bar = tqdm(total=len(jobs), unit="task", disable=not progress, file=sys.stderr)
    out = []

    def done(job, row):
        out.append(row)
        bar.update(1)
        if journal is not None:
            journal.write(json.dumps({"key": job_key(job, quick), "row": list(row)}, default=float) + "\n")
            journal.flush()

    if workers == 0 and scheduler is None:
        for j in jobs:
            done(j, execute(*j, task_folder(tasks_dir, j, quick)))
        bar.close()
        return out, {"engine": "in-process", "workers": 1}
    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if scheduler:
        client = Client(scheduler)
        engine = {"engine": "dask", "scheduler": scheduler}
    else:
        # one Numba thread per worker, one worker per core: the sweeps are embarrassingly parallel
        os.environ["NUMBA_NUM_THREADS"] = "1"
        n = workers or usable_cores()
        # no dashboard; the scheduler's own HTTP routes on a free local port, not on 8787, which a second report on
        # the machine (CI's quick one beside a full one) found taken and warned of
        cluster = LocalCluster(n_workers=min(n, len(jobs)), threads_per_worker=1, processes=True,
                               dashboard_address=None, scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                               silence_logs=40)
        client = Client(cluster)
        client.wait_for_workers(min(n, len(jobs)))      # the tasks in flight are as many as the workers seen
        engine = {"engine": "dask LocalCluster", "workers": min(n, len(jobs)), "threads_per_worker": 1}
    try:
        # longest first, so that the slow tasks do not end up last on one worker; and no more tasks in flight than
        # the workers have threads, since Dask hands out what it holds by its own estimates, not in this order (a
        # quick report once ran its second-longest task last, alone, for two minutes)
        order = sorted(range(len(jobs)), key=lambda i: -float(jobs[i][2].get("cost", 1.0)))
        pending = list(reversed(order))
        futures = {}
        running = as_completed()

        def top_up():
            # the workers' threads now (an outside scheduler's cluster may grow); none yet: one task waits for them
            while pending and len(futures) < max(sum(client.nthreads().values()), 1):
                i = pending.pop()
                f = client.submit(execute, *jobs[i], task_folder(tasks_dir, jobs[i], quick), pure=False,
                                  key=f"{jobs[i][1]}-{i}")
                futures[f] = jobs[i]
                running.add(f)

        top_up()
        for f in running:
            done(futures.pop(f), f.result())
            top_up()
    finally:
        bar.close()
        shut_down(client, cluster)
    return out, engine


def shut_down(client, cluster):
    """Close the Dask client and the local cluster (None: an outside scheduler's). Every task's row is in hand by
    then (and in the journal): a cluster slow to shut down on a loaded machine is reported, not raised (a tornado
    TimeoutError, an OSError, once lost a finished report so, as "fdem: file error")."""
    try:
        client.close()
        if cluster is not None:
            cluster.close()
    except OSError as e:
        print(f"fdem verify: the Dask cluster did not shut down cleanly ({type(e).__name__}: {e}); the results are "
              "kept", file=sys.stderr)


# -- assembling the results ------------------------------------------------------------------------------------
def observed_order(runs, quantity):
    """Slope of log|e| against log h (scikit-fem style), over the runs that have both; None if fewer than 3."""
    pts = [(r["h"], abs(r["error"][quantity])) for r in runs
           if not r.get("failed") and r.get("h") and quantity in r.get("error", {}) and abs(r["error"][quantity]) > 0]
    if len({h for h, _ in pts}) < 3:
        return None
    h, e = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(h, e, 1)[0])


def assemble_case(name, rows, skip=None):
    mod = catalogue.load(name)
    if skip:
        return {"name": name, "title": mod.TITLE, "about": mod.ABOUT, "passed": None, "skipped": skip, "failures": [],
                "tolerance": dict(mod.TOLERANCE), "tolerance_reason": dict(mod.REASON), "runs": [], "observed_order": {},
                "observed_order_by_method": {}}
    runs = []
    for _, _, task, rec in rows:
        r = {"method": task["method"], "resolution": task["resolution"], "h": task.get("h"), "target": bool(task.get("target"))}
        if task.get("tolerance"):
            # a task's own bounds (the CI variant of a case whose full target needs a finer mesh)
            r["tolerance"], r["tolerance_reason"] = dict(task["tolerance"]), task.get("tolerance_reason", "")
        if task.get("known_failures"):
            # a quantity known to fail this task's bound, with its measured reason (docs/verification.md, "Known
            # failures"): still judged and reported FAILED; the exit status and CI count it only if it passes
            r["known_failures"] = dict(task["known_failures"])
        r.update({k: v for k, v in rec.items() if k not in ("traceback",)})
        r.setdefault("error", {})
        if rec.get("traceback"):
            r["traceback"] = rec["traceback"]
        runs.append(r)
    runs.sort(key=lambda r: (r["method"], -(r["h"] or 0)))
    checks, failures, known = [], [], []
    for r in runs:
        if r["failed"]:
            failures.append(f"{r['method']} {r['resolution']}: {r['failed']}")
            continue
        if not r["target"]:
            continue
        for q, tol in (r.get("tolerance") or mod.TOLERANCE).items():
            if q in r["error"]:
                ok = abs(r["error"][q]) <= tol and math.isfinite(r["error"][q])
                checks.append(ok)
                if not ok:
                    failures.append(f"{r['method']} {r['resolution']}: |{q}| = {abs(r['error'][q]):.3g} > {tol:g}")
                    if q in r.get("known_failures", {}):
                        known.append(failures[-1])
                elif q in r.get("known_failures", {}):
                    # strict, as pytest's xfail(strict=True): a known failure that passes is news, and the list
                    # must be put right
                    failures.append(f"{r['method']} {r['resolution']}: `{q}` is listed as a known failure but passes "
                                    f"(|{q}| = {abs(r['error'][q]):.3g} <= {tol:g}): take it off known_failures")
    # every judged quantity must be checked by a target run: a missing one is a failure, not a silent skip
    for q in mod.TOLERANCE:
        judged = [r for r in runs if r["target"] and not r["failed"] and q in (r.get("tolerance") or mod.TOLERANCE)]
        if judged and not any(q in r["error"] for r in judged):
            failures.append(f"no target run gives {q}")
    for r in runs:
        if r["target"] and not r["failed"] and r.get("tolerance"):
            failures += [f"{r['method']} {r['resolution']}: no {q}" for q in r["tolerance"] if q not in r["error"]]
    if not checks and not failures:
        failures.append("no target run produced a checked quantity")
    methods = sorted({r["method"] for r in runs})
    by_method = {m: {q: observed_order([r for r in runs if r["method"] == m], q) for q in mod.TOLERANCE} for m in methods}
    primary = "fdem" if "fdem" in by_method else (methods[0] if methods else None)
    return {"name": name, "title": mod.TITLE, "about": mod.ABOUT, "passed": not failures and all(checks),
            "failures": failures, "known_failures": known, "tolerance": dict(mod.TOLERANCE), "tolerance_reason": dict(mod.REASON),
            "runs": runs, "observed_order": by_method.get(primary, {}) if primary else {},
            "observed_order_by_method": by_method}


def assemble_stability(rows):
    out = []
    for _, name, task, rec in rows:
        r = {"name": name, "description": stability.DESCRIPTION[name]}
        if rec.get("failed"):
            r.update(outcome=f"task failed: {rec['failed']}", passed=False, max_pressure=None, energy_drift=None,
                     mass_balance_error=None, nan_free=None)
        else:
            r.update(rec)
        r.pop("traceback", None)
        out.append(r)
    order = list(stability.DESCRIPTION)
    out.sort(key=lambda r: order.index(r["name"]))
    return out


# -- figures ---------------------------------------------------------------------------------------------------
def _plots(case, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    runs = [r for r in case["runs"] if not r["failed"]]
    quantities = list(case["tolerance"])
    have = [(q, [r for r in runs if q in r["error"] and r["wall_s"] and abs(r["error"][q]) > 0]) for q in quantities]
    have = [(q, rs) for q, rs in have if rs]
    if have:
        path = os.path.join(outdir, f"{case['name']}_cost.png")
        fig = _cost_figure(plt, case, have)
        fig.savefig(path, dpi=90, bbox_inches="tight")
        plt.close(fig)
        files.append(os.path.basename(path))
    mod = catalogue.load(case["name"])
    if hasattr(mod, "figure") and runs:
        path = os.path.join(outdir, f"{case['name']}.png")
        try:
            if os.path.exists(path):
                os.remove(path)          # a figure() that draws nothing must not leave a stale picture listed
            mod.figure(runs, path)
            if os.path.exists(path):
                files.append(os.path.basename(path))
        except Exception as e:  # noqa: BLE001 - a broken picture must not lose the numbers
            case["failures"].append(f"figure: {type(e).__name__}: {e}")
    case["figures"] = files
    return files


MAX_SERIES_PER_PANEL = 6      # a reader tells about six series apart at a glance (#23); more go to a second panel


def _method_styles(methods):
    """A colour and marker per method, the same in every panel, so that one legend serves the figure."""
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
               "tab:cyan", "tab:gray"]
    markers = {"fdem": "o", "continuum": "s", "cohesive continuum": "D", "dolfinx": "s"}
    others = "^v<>PX*"
    out = {}
    for i, m in enumerate(methods):
        mk = markers.get(m, markers.get(m.split(":")[0], others[i % len(others)]))
        ls = "--" if "continuum" in m or m == "dolfinx" else "-"
        out[m] = (colours[i % len(colours)], mk, ls)
    return out


def _cost_figure(plt, case, have):
    """Error against wall time (left) and against resolution (right), one row of panels per judged quantity and at
    most MAX_SERIES_PER_PANEL methods a panel (a quantity with more gets further rows), the tolerance drawn as a
    dotted line (the CI bound too, where a quick run carries its own), the target runs ringed, one legend beside the
    panels rather than over the data."""
    from matplotlib.lines import Line2D
    from matplotlib.ticker import LogFormatter, NullFormatter
    methods = sorted({r["method"] for _, rs in have for r in rs})
    style = _method_styles(methods)
    rows = []
    for q, rs in have:
        ms = sorted({r["method"] for r in rs})
        for k in range(0, len(ms), MAX_SERIES_PER_PANEL):
            rows.append((q, [r for r in rs if r["method"] in ms[k:k + MAX_SERIES_PER_PANEL]]))
    fig, axes = plt.subplots(len(rows), 2, figsize=(10, 2.6 * len(rows) + 0.4), squeeze=False)
    bounds_drawn = False
    for (q, rs), (ax_cost, ax_h) in zip(rows, axes):
        for m in sorted({r["method"] for r in rs}):
            colour, marker, ls = style[m]
            sel = sorted([r for r in rs if r["method"] == m], key=lambda r: r["wall_s"])
            ax_cost.loglog([r["wall_s"] for r in sel], [abs(r["error"][q]) for r in sel], marker=marker, ls=ls,
                           color=colour, ms=5)
            hs = sorted([r for r in sel if r["h"]], key=lambda r: r["h"])
            if hs:
                ax_h.loglog([r["h"] for r in hs], [abs(r["error"][q]) for r in hs], marker=marker, ls=ls, color=colour,
                            ms=5)
            for r in sel:
                if r["target"]:
                    ax_cost.scatter([r["wall_s"]], [abs(r["error"][q])], s=160, facecolors="none", edgecolors="k",
                                    lw=1.2, zorder=5)
                    if r["h"]:
                        ax_h.scatter([r["h"]], [abs(r["error"][q])], s=160, facecolors="none", edgecolors="k",
                                     lw=1.2, zorder=5)
        quick = {r["tolerance"][q] for r in rs if r.get("tolerance") and q in r["tolerance"]} - {case["tolerance"][q]}
        for ax in (ax_cost, ax_h):
            ax.axhline(case["tolerance"][q], color="k", lw=0.9, ls=":")
            for b in quick:
                ax.axhline(b, color="grey", lw=0.9, ls="-.")
                bounds_drawn = True
            ax.grid(True, which="both", alpha=0.3)
            # decades only, where an axis spans one (minor labels crowd a short panel); within one decade the
            # minor ticks carry the only labels, written short (0.03, not 3 x 10^-2)
            for axis, (lo, hi) in ((ax.yaxis, ax.get_ylim()), (ax.xaxis, ax.get_xlim())):
                axis.set_minor_formatter(NullFormatter() if hi >= 10.0 * lo else LogFormatter(labelOnlyBase=False))
        ax_cost.set_ylabel(f"|error| of {q}", fontsize=8)
        ax_cost.set_title(f"{q}: error against cost", fontsize=9)
        ax_h.set_title(f"{q}: convergence", fontsize=9)
    axes[-1, 0].set_xlabel("wall time of the solve (s)")
    axes[-1, 1].set_xlabel("resolution h (mesh size, or time step)")
    handles = [Line2D([], [], color=style[m][0], marker=style[m][1], ls=style[m][2]) for m in methods]
    labels = list(methods)
    handles += [Line2D([], [], color="k", lw=0.9, ls=":"),
                Line2D([], [], ls="", marker="o", ms=11, mfc="none", mec="k")]
    labels += ["tolerance", "target run"]
    if bounds_drawn:
        handles.append(Line2D([], [], color="grey", lw=0.9, ls="-."))
        labels.append("the CI run's own bound")
    height = fig.get_size_inches()[1]
    fig.suptitle(case["name"], fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / height))     # the title's band above the panels' own titles
    fig.legend(handles, labels, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)
    return fig


# -- writing ---------------------------------------------------------------------------------------------------
def _fmt(v, spec=".3g"):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return format(v, spec)
    return str(v)


def _verdict(case):
    if case["passed"] is None:
        return "SKIPPED"
    if case["passed"]:
        return "PASS"
    return "FAIL (known)" if not unknown_failures(case) else "FAIL"


def unknown_failures(case):
    """The failures of a case other than its target runs' known ones (docs/verification.md, "Known failures"):
    what the exit status counts."""
    known = set(case.get("known_failures") or ())
    return [f for f in case["failures"] if f not in known]


def foreign_records(results):
    """'case method resolution' of each record whose provenance is not the report's commit, clean (or that has none)."""
    out = []
    for c in results["cases"]:
        for r in c["runs"]:
            p = r.get("provenance") or {}
            if p.get("commit") != results.get("commit") or p.get("dirty") or results.get("dirty"):
                out.append(f"{c['name']} {r['method']} {r['resolution']}")
    return out


def report_markdown(results):
    commit = results.get("commit")
    foreign = foreign_records(results)
    L = [f"# Verification report", "",
         f"Generated by `fdem verify{' --quick' if results['quick'] else ''}` on {results['generated']} "
         f"at commit {commit[:7] if commit else 'unknown'}{' (with uncommitted changes)' if results.get('dirty') else ''} "
         f"({results['engine']['engine']}, {results['machine']}). Wall times are of the solve alone "
         f"(JIT compile and meshing apart); they vary from run to run, the errors do not.", ""]
    if results["engine"].get("resumed"):
        L += [f"{results['engine']['resumed']} of the records were taken from the journal of an interrupted "
              f"invocation of this commit on this machine (`--resume`; run on "
              f"{', '.join(results['engine']['resumed_dates'])}); the total wall time is this invocation's.", ""]
    if foreign:
        L += [f"**{len(foreign)} record(s) come from another commit or a dirty tree** (merged on request): "
              + "; ".join(foreign[:20]) + (" ..." if len(foreign) > 20 else ""), ""]
    L += [
         "| case | passed | quantity | tolerance | error at target | observed order (FDEM) |",
         "|---|---|---|---|---|---|"]
    for c in results["cases"]:
        for q, tol in c["tolerance"].items():
            # the target runs that judge q, each with its own bound where it has one (a quick run's)
            tgt = [r for r in c["runs"] if r["target"] and not r["failed"] and q in r["error"]
                   and q in (r.get("tolerance") or c["tolerance"])]
            err = ", ".join(f"{r['method']} {_fmt(r['error'][q])}"
                            + (f" (its bound {r['tolerance'][q]:g})" if r.get("tolerance") and r["tolerance"][q] != tol
                               else "") for r in tgt)
            if not tgt:
                err = "not judged by the target runs here" if any(q in r["error"] for r in c["runs"]) else "-"
            verdict = {"PASS": "PASS", "FAIL": "**FAIL**", "FAIL (known)": "**FAIL** (known)", "SKIPPED": f"skipped: {c.get('skipped')}"}[_verdict(c)]
            L.append(f"| [{c['name']}](#{c['name']}) | {verdict} | {q} | {tol:g} | {err} | "
                     f"{_fmt(c['observed_order'].get(q), '.2f')} |")
    L += ["", "## Stability suite", "",
          "| case | passed | outcome | max pressure (Pa) | energy drift | fluid mass-balance error | NaN-free |",
          "|---|---|---|---|---|---|---|"]
    for s in results["stability"]:
        L.append(f"| {s['name']} | {'PASS' if s['passed'] else '**FAIL**'} | {s['outcome']} | {_fmt(s.get('max_pressure'))} | "
                 f"{_fmt(s.get('energy_drift'))} | {_fmt(s.get('mass_balance_error'))} | {_fmt(s.get('nan_free'))} |")
    L.append("")
    for s in results["stability"]:
        L.append(f"- **{s['name']}**: {s['description']}")
    for c in results["cases"]:
        L += ["", f"## {c['name']}", "", f"**{c['title']}** — {_verdict(c)}", "", c["about"], ""]
        if c["passed"] is None:
            L += [f"Skipped: {c['skipped']}.", ""]
            continue
        for q, tol in c["tolerance"].items():
            L.append(f"- tolerance on `{q}`: {tol:g}. {c['tolerance_reason'].get(q, '')}")
        for r in c["runs"]:
            if r.get("tolerance"):
                L.append(f"- the run `{r['method']}, {r['resolution']}` is judged against its own bounds "
                         f"{', '.join(f'`{q}` {v:g}' for q, v in r['tolerance'].items())}: {r.get('tolerance_reason', '')}")
        for f in c["failures"]:
            L.append(f"- failed: {f}" + (" (a known failure, docs/verification.md)" if f in c.get("known_failures", ()) else ""))
        for r in c["runs"]:
            for q, why in (r.get("known_failures") or {}).items():
                L.append(f"- known failure of `{q}` in `{r['method']}, {r['resolution']}`: {why}")
        qs = list(c["tolerance"])
        extra = sorted({k for r in c["runs"] for k in r["error"] if k not in qs})
        vals = sorted({k for r in c["runs"] for k in (r.get("values") or {})})
        L += ["", "| method | resolution | h | target | " + " | ".join(qs + extra + vals) + " | wall (s) | steps | elements | ns/element-step |",
              "|" + "---|" * (8 + len(qs) + len(extra) + len(vals))]
        for r in c["runs"]:
            if r["failed"]:
                L.append(f"| {r['method']} | {r['resolution']} | {_fmt(r['h'])} | {_fmt(r['target'])} | failed: {r['failed']} |")
                continue
            cells = " | ".join([_fmt(r["error"].get(q)) for q in qs + extra] + [_fmt((r.get("values") or {}).get(k)) for k in vals])
            L.append(f"| {r['method']} | {r['resolution']} | {_fmt(r['h'])} | {_fmt(r['target'])} | {cells} | "
                     f"{_fmt(r.get('wall_s'))} | {_fmt(r.get('steps'), 'd') if r.get('steps') is not None else '-'} | "
                     f"{_fmt(r.get('elements'), 'd') if r.get('elements') is not None else '-'} | {_fmt(r.get('ns_per_element_step'))} |")
        orders = {m: {q: v for q, v in o.items() if v is not None} for m, o in c["observed_order_by_method"].items()}
        orders = {m: o for m, o in orders.items() if o}
        if orders:
            L += ["", "Observed orders (slope of log|e| against log h): " +
                  "; ".join(f"{m}: " + ", ".join(f"{q} {v:.2f}" for q, v in o.items()) for m, o in orders.items())]
        notes = [r["note"] for r in c["runs"] if r.get("note")]
        for n in dict.fromkeys(notes):
            L.append(f"\n{n}")
        for f in c.get("figures", []):
            L += ["", f"![{c['name']}]({f})"]
    return "\n".join(L) + "\n"


def report_html(markdown_text, outdir):
    """A self-contained page: the markdown rendered by a small converter, PNGs embedded as data URIs."""
    import html
    import re
    out, in_table = [], False
    for line in markdown_text.splitlines():
        def inline(s):
            s = html.escape(s)
            s = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)
            s = re.sub(r"`(.+?)`", r"<code>\1</code>", s)
            s = re.sub(r"\[(.+?)\]\(#(.+?)\)", r'<a href="#\2">\1</a>', s)
            return s
        m = re.match(r"!\[(.*?)\]\((.+?)\)", line)
        if in_table and not line.startswith("|"):
            out.append("</table>")
            in_table = False
        if m:
            with open(os.path.join(outdir, m.group(2)), "rb") as f:
                data = base64.b64encode(f.read()).decode()
            out.append(f'<p><img alt="{html.escape(m.group(1))}" src="data:image/png;base64,{data}"></p>')
        elif line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= {"-"} for c in cells):
                continue
            tag = "th" if not in_table else "td"
            if not in_table:
                out.append("<table>")
                in_table = True
            out.append("<tr>" + "".join(f"<{tag}>{inline(c)}</{tag}>" for c in cells) + "</tr>")
        elif line.startswith("## "):
            anchor = line[3:].strip()
            out.append(f'<h2 id="{html.escape(anchor)}">{inline(anchor)}</h2>')
        elif line.startswith("# "):
            out.append(f"<h1>{inline(line[2:])}</h1>")
        elif line.startswith("- "):
            out.append(f"<li>{inline(line[2:])}</li>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
    if in_table:
        out.append("</table>")
    style = ("body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}table{border-collapse:collapse;font-size:13px}"
             "td,th{border:1px solid #ccc;padding:2px 6px}th{background:#eee}img{max-width:100%}")
    return f"<!doctype html><html><head><meta charset='utf-8'><title>FDEM verification report</title><style>{style}</style></head><body>\n" + "\n".join(out) + "\n</body></html>\n"


def _plots_apart(case, outdir):
    """_plots in a process of its own: what it adds to the case (its figures, a figure's failure), returned."""
    _plots(case, outdir)
    return case["figures"], case["failures"]


def write_report(results, outdir, workers=1):
    """results.json, report.md, index.html and the figures in outdir; workers > 1: the cases' figures drawn in that
    many processes (spawned, so that they hold nothing of this one's threads), since matplotlib's layout of the
    log axes takes most of a quick report's last minute on one core."""
    os.makedirs(outdir, exist_ok=True)
    drawn = [c for c in results["cases"] if any(not r["failed"] for r in c["runs"])]
    if workers > 1 and len(drawn) > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor
        with ProcessPoolExecutor(max_workers=min(workers, len(drawn)),
                                 mp_context=multiprocessing.get_context("spawn")) as pool:
            for c, (figures, failures) in zip(drawn, pool.map(_plots_apart, drawn, [outdir] * len(drawn))):
                c["figures"], c["failures"] = figures, failures
        for c in results["cases"]:
            c.setdefault("figures", [])
    else:
        for c in results["cases"]:
            _plots(c, outdir)
    with open(os.path.join(outdir, "results.json"), "w") as f:
        json.dump(results, f, indent=1, default=float)
    md = report_markdown(results)
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write(md)
    with open(os.path.join(outdir, "index.html"), "w") as f:
        f.write(report_html(md, outdir))


def main(args):
    selected = args.cases or (catalogue.CASES + ["stability"])
    unknown = [c for c in selected if c not in catalogue.CASES + ["stability"]]
    if unknown:
        print(f"fdem verify: --cases {' '.join(unknown)}: unknown; expected some of: {', '.join(catalogue.CASES + ['stability'])}",
              file=sys.stderr)
        return 2
    jobs = _jobs(selected, args.quick)
    t0 = time.perf_counter()
    from fdem.provenance import run_record
    here = run_record()
    os.makedirs(args.out, exist_ok=True)
    journal_path = os.path.join(args.out, JOURNAL)
    resumed = []
    if getattr(args, "resume", False) and os.path.exists(journal_path):
        resumed, notes = read_journal(journal_path, jobs, args.quick, here)
        for n in notes:
            print(f"fdem verify --resume: {n}", file=sys.stderr)
        print(f"fdem verify --resume: {len(resumed)} of {len(jobs)} tasks taken from {journal_path}", file=sys.stderr)
        taken = {job_key(r[:3], args.quick) for r in resumed}
        jobs = [j for j in jobs if job_key(j, args.quick) not in taken]
        # the journal goes on: the rows taken are in it already, and so stay the lines of tasks this invocation
        # does not have (other cases: a later --resume of them takes them); its own tasks' other lines (failed, of
        # another commit or machine) go, since it runs those tasks again
        wanted = {job_key(j, args.quick) for j in jobs} | taken
        keep = [line for line in open(journal_path)
                if _journal_key(line) is not None and (_journal_key(line) in taken or _journal_key(line) not in wanted)]
        with open(journal_path, "w") as f:
            f.writelines(keep)
    elif os.path.exists(journal_path):     # an earlier invocation's, kept one level back
        os.replace(journal_path, journal_path[:-len(".jsonl")] + ".prev.jsonl")
    # the long tasks' checkpoints (verification.cases.Resumable): an interrupted task of this commit resumes from
    # its own under --resume; without it a new report starts every task afresh
    tasks_dir = os.path.abspath(os.path.join(args.out, TASKS))
    if not getattr(args, "resume", False) and os.path.isdir(tasks_dir):
        import shutil
        shutil.rmtree(tasks_dir, ignore_errors=True)
    with open(journal_path, "a") as journal:
        rows, engine = (run_jobs(jobs, scheduler=args.scheduler, workers=getattr(args, "workers", None),
                                  progress=not getattr(args, "no_progress", False), journal=journal, quick=args.quick,
                                  tasks_dir=tasks_dir)
                        if jobs else ([], {"engine": "none (every task resumed)"}))
    if resumed:
        engine = dict(engine, resumed=len(resumed),
                      resumed_dates=sorted({r[3]["provenance"]["date"][:10] for r in resumed}))
    rows = resumed + rows
    results = {"generated": datetime.datetime.now().isoformat(timespec="seconds"), "quick": bool(args.quick),
               "engine": engine, **here,
               "total_wall_s": time.perf_counter() - t0,
               "cases": [assemble_case(n, [r for r in rows if r[0] == "case" and r[1] == n], skipped(n, args.quick))
                         for n in selected if n != "stability"],
               "stability": assemble_stability([r for r in rows if r[0] == "stability"])}
    # the figures in as many processes as the tasks had workers (an outside scheduler's: this machine's cores)
    write_report(results, args.out, workers=engine.get("workers", usable_cores() if args.scheduler else 1))
    bad = [c["name"] for c in results["cases"] if c["passed"] is False and unknown_failures(c)] + \
        [s["name"] for s in results["stability"] if not s["passed"]]
    for c in results["cases"]:
        print(f"{_verdict(c)}  {c['name']}" + (f"  ({'; '.join(c['failures'])})" if c["passed"] is False else ""))
    for s in results["stability"]:
        print(f"{'PASS' if s['passed'] else 'FAIL'}  stability/{s['name']}: {s['outcome']}")
    print(f"report: {os.path.join(args.out, 'index.html')} ({results['total_wall_s']:.0f} s)")
    return 1 if bad else 0
