"""The documentation that is generated must match the code it documents."""
import json
import os

from fdem.scene import schema_markdown

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_scene_format_doc_matches_the_validator_schema():
    text = open(os.path.join(ROOT, "docs", "scene-format.md")).read()
    assert schema_markdown() in text, "regenerate docs/scene-format.md from fdem.scene.schema_markdown()"


def test_readme_gives_the_two_commands():
    text = open(os.path.join(ROOT, "README.md")).read()
    assert "make run" in text and "make test" in text


def test_committed_report_covers_every_case_and_the_stability_suite():
    """docs/verification/ is the full report (`make report`): every catalogued case and every stability run
    is in it, with its tolerance, runs and figures; none is silently missing."""
    import json
    from verification import cases, stability
    res = json.load(open(os.path.join(ROOT, "docs", "verification", "results.json")))
    assert not res["quick"]
    assert [c["name"] for c in res["cases"]] == cases.CASES
    assert [s["name"] for s in res["stability"]] == list(stability.DESCRIPTION)
    for c in res["cases"]:
        assert c["tolerance"] and c["runs"], c["name"]
        assert isinstance(c["passed"], bool), c["name"]
        for f in c["figures"]:
            assert os.path.exists(os.path.join(ROOT, "docs", "verification", f)), f
    md = open(os.path.join(ROOT, "docs", "verification", "report.md")).read()
    for c in res["cases"]:
        assert f"## {c['name']}" in md


def test_runs_doc_states_the_limits_the_code_applies():
    """docs/runs.md's table of limits and memory model quote the constants the validator and estimate use."""
    from fdem import estimate, scene, simulation
    text = open(os.path.join(ROOT, "docs", "runs.md")).read()
    for quoted in (f"1e{int(round(__import__('math').log10(scene.MIN_MAGNITUDE)))} to 1e{int(round(__import__('math').log10(scene.MAX_MAGNITUDE)))}",
                   "2^53" if scene.MAX_INT == 2 ** 53 else str(scene.MAX_INT), f"within {scene.MAX_COORDINATE:.0e}".replace("+0", ""),
                   f"at least {simulation.MIN_DT:.0e} s".replace("-", "-"), f"{scene.MAX_FILE_BYTES // 2 ** 20} MiB",
                   f"{scene.MAX_ITEMS['geometry.cracks']:,} cracks", f"{scene.MAX_POLYGON_POINTS:,} points",
                   f"{estimate.BASE_BYTES // 2 ** 20} MiB plus {estimate.BYTES_PER_TRIANGLE:,} bytes per triangle",
                   f"{estimate.NOTICE_TRIANGLES:,} estimated triangles"):
        assert quoted in text, quoted


def test_every_scene_key_has_a_unit_and_a_meaning():
    """The scene reference (docs/scene-format.md) gives a unit ('-' for none) and a meaning for every key of every
    section, list section and sub-table: a key documented by its name alone is a defect."""
    from fdem import scene
    specs = [(sec, spec) for sec, spec in scene.SECTIONS.items()] + list(scene.LIST_SECTIONS.items())
    specs += [(f"{sec}.{key}", spec) for (sec, key), spec in scene.TABLE_KEYS.items()]
    specs.append(("materials.NAME", scene.MATERIAL_KEYS))
    missing = [f"{sec}.{k}" for sec, spec in specs for k, s in spec.items()
               if len(s) < 5 or not str(s[3]).strip() or not str(s[4]).strip()]
    assert not missing, missing


def test_results_blocks_in_the_docs_are_the_reports():
    """Every `<!-- results: CASE -->` block of docs/*.md is the table verification.doc_tables makes from the
    committed results.json, performance.md's bench tables are docs/bench.json's and docs/bench_coupled.json's, and each `<!-- table: -->` block
    is its docs/data/ file's, computed by a script from a clean commit (`python -m verification.doc_tables` rewrites
    them all)."""
    from verification import doc_tables
    res = json.load(open(os.path.join(ROOT, "docs", "verification", "results.json")))
    bench = json.load(open(doc_tables.BENCH))
    coupled = json.load(open(doc_tables.COUPLED))
    blocks = bench_blocks = coupled_blocks = data_blocks = 0
    for p in doc_tables.pages():
        text = open(p).read()
        blocks += len(doc_tables.BLOCK.findall(text))
        bench_blocks += len(doc_tables.BENCH_BLOCK.findall(text))
        coupled_blocks += len(doc_tables.COUPLED_BLOCK.findall(text))
        data_blocks += len(doc_tables.TABLE_BLOCK.findall(text))
        assert doc_tables.rewrite(text, res, bench, coupled) == text, f"{p}: run python -m verification.doc_tables"
    assert blocks >= 8 and bench_blocks == 1 and coupled_blocks == 1 and data_blocks >= 7
    for f in ("continuum_tables.json", "cohesive_tables.json"):
        for name, rec in json.load(open(os.path.join(ROOT, "docs", "data", f)))["tables"].items():
            assert len(rec["commit"]) == 40 and not rec["dirty"] and rec["machine"] and rec["command"], (f, name)


def test_what_examples_md_says_of_the_reports_numbers_holds():
    """The sentences of docs/examples.md that summarise the report: Example 4's target directions, rounded, and the
    convergence orders its Examples 1 and 2 state (fitted by the report from log h against log e)."""
    res = json.load(open(os.path.join(ROOT, "docs", "verification", "results.json")))
    cases = {c["name"]: c for c in res["cases"]}
    text = " ".join(open(os.path.join(ROOT, "docs", "examples.md")).read().split())
    for name, model in (("example4_model1", "Model I"), ("example4_model2", "Model II")):
        targets = [r["error"]["path_direction_deg"] for r in cases[name]["runs"] if r["target"]]
        assert len(targets) == 3
        assert " / ".join(f"{d:.1f}" for d in targets) + f" deg ({model})" in text, model
    orders = {n: cases[n]["observed_order_by_method"] for n in ("example1_dam", "example2_crack")}
    assert "The error falls roughly as O(h)" in text and 0.8 <= orders["example1_dam"]["fdem"]["discharge"] <= 1.6
    assert "FDEM's error falls as O(h^2)" in text and 1.8 <= orders["example2_crack"]["fdem"]["max_p_error"] <= 2.2
    assert "fall as O(h)" in text
    for m in ("continuum:be", "continuum:cn"):
        assert 0.8 <= orders["example2_crack"][m]["max_p_error"] <= 1.2, m


def test_verification_md_states_what_the_committed_reports_tasks_cost():
    res = json.load(open(os.path.join(ROOT, "docs", "verification", "results.json")))
    text = open(os.path.join(ROOT, "docs", "verification.md")).read()
    core_hours = sum(r["task_wall_s"] for c in res["cases"] for r in c["runs"]) / 3600
    assert f"the committed records' tasks: {core_hours:.1f} core-hours" in text


def _target(cases, name):
    runs = [r for r in cases[name]["runs"] if r["target"]]
    assert len(runs) == 1, name
    return runs[0]["error"]


def test_what_propagation_md_and_readme_say_of_the_reports_numbers_holds():
    """The propagation page's and the README's summaries of the committed report: KGD-K's target errors as quoted,
    KGD-M's target l, Griffith's 'every quantity within 1%', and FDEM 'within 1.3% of the law'."""
    res = json.load(open(os.path.join(ROOT, "docs", "verification", "results.json")))
    cases = {c["name"]: c for c in res["cases"]}
    text = " ".join(open(os.path.join(ROOT, "docs", "propagation.md")).read().split())
    k = _target(cases, "kgd_toughness")
    pct = lambda v: f"{100 * v:+.1f}%".replace("+-", "-")  # noqa: E731
    assert (f"l {pct(k['half_length'])}, w(0) {pct(k['inlet_opening'])}, p {pct(k['inlet_pressure'])}, "
            f"energy length {pct(k['energy_length'])}") in text
    assert f"to {pct(_target(cases, 'kgd_viscosity')['half_length'])}" in text
    g = _target(cases, "griffith_volume")
    assert "every quantity within 1%" in text and max(abs(g[q]) for q in cases["griffith_volume"]["tolerance"]) < 0.01
    # against the law itself (the cohesive continuum): pressures and the D = 1 tip of Griffith, l, w(0), p of KGD-K
    law = [abs(g[q]) for q in ("p_before", "p_peak", "p_after", "a_after")] + \
          [abs(k[q]) for q in ("half_length", "inlet_opening", "inlet_pressure")]
    readme = " ".join(open(os.path.join(ROOT, "README.md")).read().split())
    assert f"FDEM within {100 * max(law):.1f}% of the law" in readme


def test_what_performance_md_says_of_the_bench_holds():
    """The sentences of docs/performance.md's section on issue #26 that summarise the bench's records: the reference
    ratio's range, and which coupled scenes are within 1.5x their dry twins (medians)."""
    from verification import doc_tables
    text = " ".join(open(os.path.join(ROOT, "docs", "performance.md")).read().split())
    ratios = [b["over_reference_median"] for b in json.load(open(doc_tables.BENCH)) if "over_reference_median" in b]
    assert f"fdem / reference is **{min(ratios):.2f}-{max(ratios):.2f}** on one thread" in text
    coupled = json.load(open(doc_tables.COUPLED))
    med = {(b["scene"], b["threads"]): b["ns_per_element_step_median"] for b in coupled}
    ratio = {(b["scene"], b["threads"]): med[(b["scene"], b["threads"])] / med[(f"{b['base_scene']}_dry", b["threads"])]
             for b in coupled if b["variant"] != "dry"}
    within = {k: r <= 1.5 for k, r in ratio.items()}
    # the exceptions are named: the scenes of each scheme that miss
    name = lambda k: f"{k[0]} on {k[1]} thread{'s' if k[1] > 1 else ''} ({ratio[k]:.2f}x)"

    def verdict(variant):
        missed = [name(k) for k in ratio if k[0].endswith(f"_{variant}") and not within[k]]
        return f"**the {variant} scenes meet it" + (f", but for {', '.join(missed)}**" if missed else "**")
    explicit, implicit = verdict("explicit"), verdict("implicit")
    assert explicit in text and implicit in text, (explicit, implicit)
    # the fluid's share, ns per element-step in each scene's fastest run
    share = lambda variant: [b["kernels"]["fluid"] for b in coupled if b["variant"] == variant]
    ex, im = share("explicit"), share("implicit")
    assert f"The explicit fluid costs {min(ex):.0f}-{max(ex):.0f} ns per element-step" in text
    assert f"costs {min(im):.0f}-{max(im):.0f} ns per element-step, the `fluid` column" in text
    one = [r for k, r in ratio.items() if k[1] == 1]
    assert f"On one thread every coupled scene is within {min(one):.2f}-{max(one):.2f}x" in text


def test_what_performance_md_says_of_two_threads_holds():
    """The two-thread figures of docs/performance.md (item 3 of issue #26) are docs/bench.json's: the whole runs'
    medians, and the table of the paired blocks with the loops beside them."""
    from verification import doc_tables
    text = " ".join(open(os.path.join(ROOT, "docs", "performance.md")).read().split())
    bench = json.load(open(doc_tables.BENCH))
    med = {(b["scene"], b["threads"]): b["ns_per_element_step_median"] for b in bench}
    whole = [f"{med[(f'block_{n}', 1)] / med[(f'block_{n}', 2)]:.2f}x ({n})" for n in ("2k", "10k", "40k")]
    assert f"Whole runs, medians of eight: {whole[0]}, {whole[1]} and {whole[2]} faster" in text
    paired = [b for b in bench if b["threads"] == 2 and "speedup_paired" in b]
    assert len(paired) == 3
    for b in paired:
        n = b["speedup_paired"]
        row = (f"| {b['scene']} | {b['speedup_paired_median']:.2f}x | {b['ceiling_paired_median']:.2f}x | "
               f"{b['stream_paired_median']:.2f}x | {sum(x >= 1.8 for x in n)} of {len(n)} |")
        assert row in text, row
    top = max(x for b in paired if b["scene"] != "block_2k" for x in b["speedup_paired"])
    assert f"where it reaches 1.8x (up to {top:.1f}x)" in text
    low = min(b["ceiling_paired"] for b in paired if b["scene"] == "block_2k")
    assert f"falls as low as {min(low):.1f}x (on the 2k block's pairs)" in text


def test_what_performance_md_says_of_the_cold_start_holds():
    """The verdict under docs/performance.md's cold-start table: the ranges it quotes are the table's (data/cold_start.json),
    and 'not met' while any example's first progress is past 20 s."""
    rows = json.load(open(os.path.join(ROOT, "docs", "data", "cold_start.json")))["tables"]["cold_start"]["rows"]
    text = " ".join(open(os.path.join(ROOT, "docs", "performance.md")).read().split())
    first = lambda r: float(r[2].split()[0])          # the median, before its range (--repeat)
    without = [first(r) for r in rows if r[1] == "no"]
    helper = [first(r) for r in rows if r[1] == "yes"]
    no_helper = [float(r[5]) for r in rows if r[1] == "yes"]
    assert f"The examples without contact start in {min(without):.1f}-{max(without):.1f} s" in text
    assert f"those with contact start in {min(helper):.1f}-{max(helper):.1f} s" in text
    assert f"Without the helper they take {min(no_helper):.1f}-{max(no_helper):.1f} s" in text
    assert ("**not met**" in text.split("cold_start.json#cold_start")[1][:2000]) == (max(without + helper) > 20.0)
    assert f"The largest process peaks at {max(int(r[4]) for r in rows)} MB" in text
    status = " ".join(open(os.path.join(ROOT, "docs", "status.md")).read().split())
    if max(without + helper) <= 20.0:
        assert f"every example at {max(without + helper):.1f} s or less" in status


def test_what_performance_md_says_of_the_scale_holds():
    """The sentences under docs/performance.md's scale table: its ranges and memory figures are the table's."""
    rows = json.load(open(os.path.join(ROOT, "docs", "data", "scale.json")))["tables"]["scale"]["rows"]
    text = " ".join(open(os.path.join(ROOT, "docs", "performance.md")).read().split())
    ns = {k: [float(r[6]) for r in rows if r[1] == k] for k in ("dry", "fluid")}
    assert f"stays within {min(ns['dry']):.1f}-{max(ns['dry']):.1f} ns dry and {min(ns['fluid']):.1f}-" \
           f"{max(ns['fluid']):.1f} with the fluid" in text
    mb = {(r[0], r[1]): (float(r[7]), int(r[3].replace(",", ""))) for r in rows}
    per = lambda k: (mb[("1M", k)][0] - mb[("250k", k)][0]) / (mb[("1M", k)][1] - mb[("250k", k)][1]) * 1e3
    assert f"about {per('dry'):.2f} kB per element" in text and f"{per('fluid'):.2f} with the fluid network" in text
    assert f"1M triangles hold {mb[('1M', 'dry')][0] / 1e3:.1f} GB dry and {mb[('1M', 'fluid')][0] / 1e3:.1f} GB" in text


def test_what_continuum_ref_md_says_of_the_poroelastic_tables_holds():
    """The sentence under docs/continuum_ref.md's Terzaghi and Mandel tables: its errors are the tables' (docs/data/
    continuum_tables.json), the first and last row of each scheme, and the orders it states hold between them."""
    tables = json.load(open(os.path.join(ROOT, "docs", "data", "continuum_tables.json")))["tables"]
    text = " ".join(open(os.path.join(ROOT, "docs", "continuum_ref.md")).read().split())
    for name, col, quoted in (("terzaghi", 4, {"BDF2": "3.10e-02, 1.01e-02, 2.63e-03, 6.48e-04", "backward Euler": "2.90e-02 to 3.91e-03"}),
                              ("mandel", 4, {"BDF2": "7.82e-03 to 1.36e-04", "backward Euler": "3.76e-02 to 5.10e-03"})):
        rows = tables[name]["rows"]
        for scheme, phrase in quoted.items():
            errs = [r[col] for r in rows if r[0] == scheme]
            assert len(errs) == 4 and phrase in text, (name, scheme)
            assert all(e in text for e in (errs[0], errs[-1])) and (len(phrase.split(", ")) < 4 or phrase == ", ".join(errs))
            ratio = float(errs[0]) / float(errs[-1])     # over three halvings of h and of dt
            assert (ratio > 2 ** 5 if scheme == "BDF2" else 2 ** 2.5 < ratio < 2 ** 3.5), (name, scheme, ratio)
