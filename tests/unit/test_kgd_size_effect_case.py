"""The KGD-K size-effect case (verification/cases/kgd_size_effect.py): its sizes are l_K / l_cz with l_cz from its
definition (pi / 8) E' GI / ft^2 (Rice 1968), l_K the K-vertex's closed form at the end time; h = l_cz / 5; the target
is the largest size; the scene changes the strength only, at the viscosity the issue asks for; the corrections that
ABOUT quotes are the reference's; the sentence on the smallest passing size reads every tolerance."""
import math

import pytest

from verification.cases import kgd_size_effect as g


def test_each_size_is_l_over_l_cz_and_h_is_a_fifth_of_the_zone():
    Ep = 10e9 / (1 - 0.25 ** 2)
    Kp = 4 * math.sqrt(2 / math.pi) * math.sqrt(93.75 * Ep)
    l_K = 0.932388 * (Ep * 1e-2 * 0.033 / Kp) ** (2 / 3)           # Spence & Sharp's K-vertex at the end
    assert g.nominal_length() == pytest.approx(l_K, rel=1e-12)
    for n in g.SIZES:
        l_cz = math.pi / 8 * Ep * 93.75 / g.strength(n) ** 2
        assert abs(l_K / l_cz - n) < 1e-9 * n
    fdem = [t for t in g.tasks(False) if t["method"] == "fdem"]
    assert [t["size"] for t in fdem] == list(g.SIZES)
    for t in fdem:        # h <= l_cz / 5, the largest that divides a0 = 0.3 m into whole segments
        k = round(0.3 / t["h"])
        assert abs(0.3 / k - t["h"]) < 1e-15 and t["h"] <= l_K / t["size"] / 5 < 0.3 / (k - 1)
    assert [t["size"] for t in fdem if t["target"]] == [40]
    assert not [t for t in g.tasks(False) if t["method"] != "fdem" and t["target"]]
    assert g.tasks(True) == [] and g.QUICK is False


def test_the_injection_point_is_a_mesh_vertex_at_the_size_where_l_cz_over_5_leaves_an_odd_seed():
    """At l_K = 10 l_cz, l_cz / 5 = 19.9 mm puts 31 segments on the 0.6 m seed and no vertex at x = 0, where the
    scene's `well` box needs one (the first runs failed there)."""
    from fdem.mesh import build_mesh
    assert math.ceil(0.6 / (g.nominal_length() / 10 / 5)) % 2 == 1
    t = [t for t in g.tasks(False) if t["method"] == "fdem" and t["size"] == 10][0]
    m = build_mesh(g.size_scene(t))
    assert abs(m.points[:, :2]).max(axis=1).min() < 1e-12


def test_the_scene_changes_the_strength_and_the_path_mesh_only_at_the_asked_viscosity():
    from verification.cases.kgd_toughness import scene
    t = [t for t in g.tasks(False) if t["method"] == "fdem" and t["size"] == 10][0]
    mine, base = g.size_scene(t).data, scene(t["h"]).data
    assert mine["materials"]["path"]["tensile_strength"] == pytest.approx(g.strength(10))
    mine["materials"]["path"]["tensile_strength"] = base["materials"]["path"]["tensile_strength"]
    assert mine == base
    assert mine["fluid"]["viscosity"] == 2.8e-6                      # the item 4: viscosity where it was asked
    assert mine["time"]["end_time"] == 0.033


def test_about_quotes_the_references_corrections():
    from verification.analytical import propagation as an
    Ep, K_Ic, Kp, K = g.constants()
    assert f"K = {K:.2f}" in g.ABOUT
    t = 0.033
    rel = {q: g.reference(q, t) / f(t, Ep, Kp, 1e-2) - 1 for q, f in
           (("half_length", an.kgd_k_half_length), ("inlet_opening", an.kgd_k_inlet_opening),
            ("inlet_pressure", an.kgd_k_net_pressure))}
    assert (f"l {100 * rel['half_length']:+.1f}%, w(0) {100 * rel['inlet_opening']:+.1f}%, "
            f"p {100 * rel['inlet_pressure']:+.1f}%") in g.ABOUT
    assert f"+{100 * rel['inlet_pressure']:.1f}% on p" in g.REASON["inlet_pressure"]
    import os
    doc = open(os.path.join(os.path.dirname(__file__), "..", "..", "docs", "propagation.md")).read()
    quoted = (f"l {100 * rel['half_length']:+.1f}%, w(0) {100 * rel['inlet_opening']:+.1f}%, "
              f"p {100 * rel['inlet_pressure']:+.1f}%")
    assert f"lies {quoted} from the\ninviscid one" in doc
    fts = ", ".join(f"{g.strength(n) / 1e6:.2f}" for n in g.SIZES[:-1]) + f" and {g.strength(g.SIZES[-1]) / 1e6:.2f} MPa"
    assert f"(ft = {fts})" in " ".join(doc.split())
    hs = [f"{100 * g.path_h(n):.4g}" for n in g.SIZES]
    assert f"h <= l_cz / 5 on the path: {', '.join(hs[:-1])} and {hs[-1]} cm" in " ".join(doc.split())


def test_the_smallest_passing_size_reads_every_tolerance():
    l_K = g.nominal_length()
    ok = {q: 0.5 * tol for q, tol in g.TOLERANCE.items()}
    runs = [{"method": "fdem", "h": g.path_h(n), "values": {"l_cz_m": l_K / n},
             "error": dict(ok, half_length=0.08 if n < 20 else 0.04)} for n in (5, 10, 20, 40)]
    assert "every judged quantity within tolerance from l_K / l_cz = 20" in g.smallest_passing_size(runs)
    runs[-1]["error"]["inlet_pressure"] = 0.051
    runs[-2]["error"]["inlet_pressure"] = -0.06
    assert "at none of them" in g.smallest_passing_size(runs)


def test_what_propagation_md_and_readme_say_of_the_committed_runs_holds():
    import json
    import os
    root = os.path.join(os.path.dirname(__file__), "..", "..")
    res = json.load(open(os.path.join(root, "docs", "verification", "results.json")))
    case = next(c for c in res["cases"] if c["name"] == "kgd_size_effect")
    doc = " ".join(open(os.path.join(root, "docs", "propagation.md")).read().split())
    readme = " ".join(open(os.path.join(root, "README.md")).read().split())
    fdem = {round(g.size_of(r)): r for r in case["runs"] if r["method"] == "fdem"}
    cont = {round(g.size_of(r)): r for r in case["runs"] if r["method"] == "cohesive continuum"}
    t = fdem[40]
    assert t["target"] and not case["passed"]
    e = t["error"]
    assert abs(e["half_length"]) > g.TOLERANCE["half_length"]
    assert all(abs(e[q]) <= g.TOLERANCE[q] for q in ("energy_length", "inlet_opening", "inlet_pressure"))
    pct = lambda v, d=1: f"{100 * v:+.{d}f}%"
    assert (f"**FAILED at the target size 40**, on the D = 1 tip alone: `half_length` {pct(e['half_length'], 2)} "
            f"against the 5%") in doc
    assert (f"`energy_length` {pct(e['energy_length'])}, `inlet_opening` {pct(e['inlet_opening'])} and "
            f"`inlet_pressure` {pct(e['inlet_pressure'])} pass") in doc
    assert (f"(the FDEM run at 40: {t['elements']:,} elements, {t['steps']:,} steps, {t['wall_s']:,.0f} s of one "
            "core)") in doc
    run = [n for n in g.SIZES if n in fdem]       # 80 waits for the one-commit report
    tips = ", ".join(f"{100 * fdem[n]['error']['half_length']:.{2 if n == 40 else 1}f}" for n in run)
    assert f"FDEM's ({tips}% at {', '.join(map(str, run))})" in doc
    if 80 not in fdem:
        assert "Its run is not in this report yet, so no size of it passes" in doc
    ctips = ", ".join(f"{100 * cont[n]['error']['half_length']:.1f}" for n in g.CONTINUUM_SIZES)
    assert f"the continuum's ({ctips}% at 5 ... 80 against the inviscid K-vertex)" in doc
    p = {n: fdem[n]["error"]["inlet_pressure"] for n in run}
    assert f"(p {pct(p[10])} at 10, {pct(p[5])} at 5)" in doc and f"({pct(p[20])} at 20, {pct(p[40])} at 40)" in doc
    assert {f"{100 * cont[n]['error']['inlet_pressure']:+.1f}%" for n in (20, 40, 80)} <= {"+2.7%", "+2.8%"}
    assert "stops falling at +2.7% from 20 to 80" in doc
    rng = lambda q, sizes: (min(100 * fdem[n]["error"][q] for n in sizes), max(100 * fdem[n]["error"][q] for n in sizes))
    lo, hi = rng("half_length_cohesive", (10, 20, 40))
    assert (f"the tip {hi:.2f} to {lo:.2f}% from 10 on ({100 * fdem[5]['error']['half_length_cohesive']:.1f}% at 5)"
            in doc)
    lo, hi = rng("inlet_opening_cohesive", run)
    assert f"w(0) {lo:+.1f} to {hi:+.1f}%" in doc
    lo, hi = rng("inlet_pressure_cohesive", run)
    assert f"p {lo:+.1f} to {hi:+.1f}%" in doc
    w20, w40 = fdem[20]["wall_s"], fdem[40]["wall_s"]
    assert (f"would cost some {w40 / w20:.1f} times the run at 40 if it grows as from 20 to 40 ({w20:,.0f} s to "
            f"{w40:,.0f} s of stepping)") in doc
    assert f"from about {round(40 * abs(e['half_length']) / 0.05)} l_cz" in doc
    assert f"fails at l = 40 l_cz on the D = 1 tip alone, {-100 * e['half_length']:.2f}% behind the K-vertex" in readme
