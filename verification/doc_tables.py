"""Tables of the committed report's runs, written into the user docs between markers, so that the numbers a page
quotes are the report's and a test keeps them equal (tests/unit/test_docs.py).

A block in a Markdown page:

    <!-- results: CASE -->                      (CASE errors=all: every error measure the runs record, not only the
                                                 judged ones; percent: relative errors in %; values=KEY,KEY: also
                                                 these entries of each run's values)
    ... generated ...
    <!-- end results -->

`python -m verification.doc_tables` rewrites every block of docs/*.md from docs/verification/results.json (and the
`<!-- bench: docs/bench.json -->` block from `make bench`'s docs/bench.json, and each `<!-- table:
data/FILE.json#NAME -->` block from the file a script wrote, e.g. scripts/continuum_tables.py);
`--check` exits 1 naming the blocks that differ. `make report` runs it after the report.
"""
from __future__ import annotations

import glob
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "docs", "verification", "results.json")
BLOCK = re.compile(r"(<!-- results: (?P<case>[a-z0-9_]+)(?P<all> errors=all)?(?P<pct> percent)?(?: values=(?P<values>[a-zA-Z0-9_,]+))? "
                   r"-->\n)(?P<body>.*?)(<!-- end results -->)", re.S)


def _num(v):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, int):
        return f"{v:,}"
    if isinstance(v, float):
        if v == 0:
            return "0"
        a = abs(v)
        return f"{v:.3g}" if 1e-3 <= a < 1e4 else f"{v:.2e}"
    return str(v)


def _values(run):
    """A run's `values` dict (a value the table asks for that is not there is looked up in the record itself)."""
    v = run.get("values") or {}
    if isinstance(v, str):          # the report stores some runs' values as the repr of a dict of numbers
        import ast
        try:
            v = ast.literal_eval(v)
        except (ValueError, SyntaxError):
            v = {}
    return v


def _pct(v):
    return "-" if v is None else f"{100 * v:+.1f}%"


def case_table(results: dict, name: str, values=(), all_errors=False, percent=False) -> str:
    """The runs of one case as a Markdown table: method, resolution, elements, each error measure, the named
    entries of the runs' values, wall time; the target runs in bold; the verdict and tolerances above it, the
    report's date and machine below."""
    case = next(c for c in results["cases"] if c["name"] == name)
    keys = list(case["tolerance"])
    if all_errors:
        for r in case["runs"]:
            keys += [k for k in (r.get("error") or {}) if k not in keys]
    verdict = "PASS" if case["passed"] else "FAILED"
    tol = ", ".join(f"`{k}` {_num(v)}" for k, v in case["tolerance"].items())
    lines = [f"**{verdict}** against the tolerances {tol} (units and reasons in the report; target runs in bold).", "",
             "| method | resolution | elements | " + " | ".join(f"`{k}`" for k in list(keys) + list(values))
             + " | wall time (s) |",
             "|---|---|---|" + "---|" * (len(keys) + len(values)) + "---|"]
    for r in case["runs"]:
        err = r.get("error") or {}
        vals = _values(r)
        cells = [r["method"], r["resolution"], _num(r.get("elements"))] + [(_pct if percent else _num)(err.get(k)) for k in keys] \
            + [_num(vals[k] if k in vals else r.get(k)) for k in values] + [_num(r.get("wall_s"))]
        if r.get("failed"):
            cells[-1] += f" (failed: {r['failed']})"
        if r.get("target"):
            cells = [f"**{c}**" for c in cells]
        lines.append("| " + " | ".join(cells) + " |")
    prov = [r.get("provenance") for r in case["runs"]]
    if prov and all(prov):
        # runs merged into the report with their own provenance: name where they came from, not the report's header
        dates = sorted(q["date"][:10] for q in prov)
        commits = {}
        for q in prov:
            key = f"{q['commit'][:7]}{' with uncommitted changes' if q['dirty'] else ''}"
            commits[key] = commits.get(key, 0) + 1
        machines = sorted({q["machine"] for q in prov})
        which = (f"commit {next(iter(commits))}" if len(commits) == 1 else
                 "commits " + ", ".join(f"{k} ({n} run{'s' if n != 1 else ''})" for k, n in commits.items()))
        origin = (f"runs of {which} on {', '.join(machines)}, "
                  f"{dates[0]}{'' if dates[0] == dates[-1] else ' to ' + dates[-1]}")
    else:
        origin = f"generated {results['generated']} on {results['machine']}"
    lines += ["", f"*From [the committed report](verification/report.md) (docs/verification/results.json, {origin}); "
                  f"`make report` regenerates it and this table.*"]
    return "\n".join(lines) + "\n"


BENCH = os.path.join(ROOT, "docs", "bench.json")
BENCH_BLOCK = re.compile(r"(<!-- bench: docs/bench.json -->\n)(?P<body>.*?)(<!-- end bench -->)", re.S)


def bench_table(bench: list) -> str:
    """docs/bench.json (`make bench`) as the table of docs/performance.md: each scene's fastest run, the median of
    its runs, the per-kernel split (ns per element-step) and the peak memory."""
    import statistics
    lines = ["| scene | triangles | joints | threads | ns / element-step | median run | ns / triangle-step | triangles "
             "| joints | contact | node update | matrix | fluid | peak RSS MB |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for b in bench:
        k = b["kernels"]
        matrix = f"{k['matrix']:.1f}" if "matrix" in k else "-"      # records written before the permeable block
        fluid = f"{k['fluid']:.1f}" if "fluid" in k else "-"         # before the step's clock split the fluid
        lines.append(f"| {b['scene']} | {b['triangles']:,} | {b['joints']:,} | {b['threads']} | "
                     f"{b['ns_per_element_step']:.1f} | {statistics.median(b['ns_per_element_step_runs']):.1f} | "
                     f"{b['ns_per_triangle_step']:.1f} | {k['triangles']:.1f} | {k['joints']:.1f} | {k['contact']:.1f} | "
                     f"{k['node_update']:.1f} | {matrix} | {fluid} | {b['peak_rss_mb']:.0f} |")
    refs = [b for b in bench if "over_reference_median" in b]
    if refs:
        lines += ["", "Against the reference loop (fdem/bench/reference.c: the same step in C, one loop per part, compiled "
                      "by the bench), one thread, timed block for block in the same runs:", ""]
        lines += [f"- {b['scene']}: fdem {b['ns_per_element_step_median']:.1f}, reference "
                  f"{b['reference_ns_per_element_step_median']:.1f} ns per element-step (medians of the runs); "
                  f"fdem / reference **{b['over_reference_median']:.2f}** (the median of the runs' block-for-block "
                  f"ratios; fastest runs {b['over_reference']:.2f})" for b in refs]
    lines += _provenance(bench, "docs/bench.json")
    return "\n".join(lines) + "\n"


def _provenance(bench: list, file: str) -> list:
    b = bench[0]
    if "commit" not in b:       # records written since fdem bench names where they came from
        return []
    return ["", f"*`{b['command']}` at commit {b['commit'][:7]}{' (with uncommitted changes)' if b['dirty'] else ''} "
                f"on {b['machine']}, {b['date'][:10]}; the fastest of each scene's runs, their median beside it "
                f"({file}).*"]


COUPLED = os.path.join(ROOT, "docs", "bench_coupled.json")
COUPLED_BLOCK = re.compile(r"(<!-- bench: docs/bench_coupled.json -->\n)(?P<body>.*?)(<!-- end bench -->)", re.S)


def coupled_table(bench: list) -> str:
    """docs/bench_coupled.json (`make bench`, `fdem bench --coupled`) as a table: each coupled scene beside its dry
    twin (the same mesh and broken joints without the fluid), the fluid's sub-steps and the per-kernel split (ns per
    element-step, of the fastest run)."""
    med = {(b["scene"], b["threads"]): b["ns_per_element_step_median"] for b in bench}
    lines = ["| scene | triangles | threads | fluid | sub-steps per step | ns / element-step | median run | / dry twin "
             "(medians) | triangles | joints | contact | fluid | coupling | network | node update |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for b in bench:
        k = b["kernels"]
        dry = med.get((f"{b['base_scene']}_dry", b["threads"]))
        wet = b.get("fluid_scheme")
        ratio = f"{med[(b['scene'], b['threads'])] / dry:.2f}" if wet and dry else "-"
        lines.append(f"| {b['scene']} | {b['triangles']:,} | {b['threads']} | {wet or 'none'} | "
                     f"{b['fluid_substeps_per_step']:.1f} | " if wet else
                     f"| {b['scene']} | {b['triangles']:,} | {b['threads']} | none | - | ")
        lines[-1] += (f"{b['ns_per_element_step']:.1f} | {b['ns_per_element_step_median']:.1f} | {ratio} | "
                      f"{k['triangles']:.1f} | {k['joints']:.1f} | {k['contact']:.1f} | {k['fluid']:.1f} | "
                      f"{k['coupling']:.1f} | {k['network']:.1f} | {k['node_update']:.1f} |")
    return "\n".join(lines + _provenance(bench, "docs/bench_coupled.json")) + "\n"


TABLE_BLOCK = re.compile(r"(<!-- table: data/(?P<file>[a-z0-9_]+\.json)#(?P<name>[a-z0-9_]+) -->\n)(?P<body>.*?)"
                         r"(<!-- end table -->)", re.S)


def render_table(table: dict) -> str:
    """A {header, rows} table of a docs/data/*.json file (the scripts that compute them write it) as Markdown."""
    lines = ["| " + " | ".join(table["header"]) + " |", "|" + "---|" * len(table["header"])]
    lines += ["| " + " | ".join(r) + " |" for r in table["rows"]]
    return "\n".join(lines) + "\n"


def _data_table(file: str, name: str) -> str:
    rec = json.load(open(os.path.join(ROOT, "docs", "data", file)))["tables"][name]
    return (render_table(rec) + f"\n*`{rec['command']}` at commit {rec['commit'][:7]}"
            f"{' (with uncommitted changes)' if rec['dirty'] else ''} on {rec['machine']}, {rec['date'][:10]} "
            f"([data/{file}](data/{file})).*\n")


def rewrite(text: str, results: dict, bench: list | None = None, coupled: list | None = None) -> str:
    text = TABLE_BLOCK.sub(lambda m: m.group(1) + _data_table(m.group("file"), m.group("name")) + m.group(5), text)
    if bench is not None:
        text = BENCH_BLOCK.sub(lambda m: m.group(1) + bench_table(bench) + m.group(3), text)
    if coupled is not None:
        text = COUPLED_BLOCK.sub(lambda m: m.group(1) + coupled_table(coupled) + m.group(3), text)
    def one(m):
        values = m.group("values").split(",") if m.group("values") else ()
        return m.group(1) + case_table(results, m.group("case"), values, bool(m.group("all")), bool(m.group("pct"))) \
            + m.group(7)
    return BLOCK.sub(one, text)


def pages():
    return sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    results = json.load(open(RESULTS))
    bench = json.load(open(BENCH)) if os.path.exists(BENCH) else None
    coupled = json.load(open(COUPLED)) if os.path.exists(COUPLED) else None
    stale = []
    for p in pages():
        text = open(p).read()
        new = rewrite(text, results, bench, coupled)
        if new != text:
            stale.append(os.path.relpath(p, ROOT))
            if "--check" not in argv:
                with open(p, "w") as f:
                    f.write(new)
    if "--check" in argv and stale:
        print("stale results blocks (run python -m verification.doc_tables): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
