"""The size-effect case (verification/cases/griffith_size_effect.py): its sizes are what it says, computed here from
the definition l_cz = (pi / 8) E' GI / ft^2 (Rice 1968) and not from the case's helpers; every FDEM size resolves its
zone with h = l_cz / 5; the target is the largest size; the scene changes the strength and nothing of the LEFM
problem; the sentence on the smallest passing size reads the tolerances."""
import math

import pytest

from verification.cases import griffith_size_effect as g


def test_each_size_is_a0_over_l_cz_and_h_is_a_fifth_of_the_zone():
    Ep = 10e9 / (1 - 0.25 ** 2)
    for n in g.SIZES:
        ft = g.strength(n)
        l_cz = math.pi / 8 * Ep * 93.75 / ft ** 2
        assert abs(0.44 / l_cz - n) < 1e-9 * n
    fdem = [t for t in g.tasks(False) if t["method"] == "fdem"]
    assert [t["size"] for t in fdem] == list(g.SIZES)
    for t in fdem:
        assert abs(t["h"] - 0.44 / t["size"] / 5) < 1e-15
    assert [t["size"] for t in fdem if t["target"]] == [40]
    assert not [t for t in g.tasks(False) if t["method"] != "fdem" and t["target"]]
    assert g.tasks(True) == [] and g.QUICK is False


def test_the_scene_changes_the_strength_and_the_strips_only():
    from verification.cases.griffith_volume import scaled_scene
    t = [t for t in g.tasks(False) if t["method"] == "fdem" and t["size"] == 20][0]
    mine, base = g.size_scene(t).data, scaled_scene({"h": t["h"]}).data
    assert mine["materials"]["path"]["tensile_strength"] == pytest.approx(g.strength(20))
    assert mine["materials"]["rock"] == base["materials"]["rock"]
    # griffith_volume's 16 m plate (the 48 m plate is the continuum's further reference only)
    rock = lambda d: next(r for r in d["geometry"]["rectangles"] if r["name"] == "rock")
    assert rock(mine) == rock(base) and rock(mine)["size"] == [16.0, 16.0]
    assert mine["geometry"]["mesh_size"] == base["geometry"]["mesh_size"]
    wide = [t for t in g.tasks(False) if t["method"] == "cohesive continuum, 48 m plate"]
    assert [t["size"] for t in wide] == list(g.CONTINUUM_SIZES) and all(t["width"] == 48.0 and not t["target"] for t in wide)
    for k in ("GI", "youngs_modulus", "poisson_ratio", "pf"):
        assert mine["materials"]["path"][k] == base["materials"]["path"][k]
    strips = [r for r in mine["geometry"]["rectangles"] if r["name"].startswith("path_")]
    assert all(r["corner"][0] == -1.3 and r["size"][0] == 2.6 and r["mesh_size"] == t["h"] for r in strips)
    assert mine["geometry"]["cracks"] == base["geometry"]["cracks"]
    assert mine["fluid"] == base["fluid"] and mine["hydraulic_bc"] == base["hydraulic_bc"]
    # the end is griffith_volume's (its file's 0.024 s), the volume at which the continuum stops too: the first runs
    # (20eb012) took kgd_toughness's default end time, 0.033 s, and compared with a continuum stopped at 0.024 s
    assert mine["time"]["end_time"] == base["time"]["end_time"] == g.END_TIME == 0.024


def test_the_smallest_passing_size_reads_every_tolerance():
    ok = {q: 0.5 * tol for q, tol in g.TOLERANCE.items()}
    runs = [{"method": "fdem", "h": 0.44 / n / 5, "error": dict(ok, a_after=0.05 if n < 20 else 0.01),
             "wall_s": 10.0 * n * n, "elements": 700 * n, "steps": 27000 * n} for n in (5, 10, 20, 40)]
    assert ("fdem (sizes run: 5, 10, 20, 40): every judged quantity within tolerance from a0 / l_cz = 20 (its run: "
            "4000 s, 14,000 elements, 540,000 steps)") in g.smallest_passing_size(runs)
    runs[-1]["error"]["energy"] = 0.021
    runs[-2]["error"]["energy"] = 0.021
    assert "from a0 / l_cz = 20" not in g.smallest_passing_size(runs)
    assert "at none of them" in g.smallest_passing_size(runs[:2])


def test_what_propagation_md_says_of_the_committed_runs_holds():
    import json
    import os
    root = os.path.join(os.path.dirname(__file__), "..", "..")
    res = json.load(open(os.path.join(root, "docs", "verification", "results.json")))
    case = next(c for c in res["cases"] if c["name"] == "griffith_size_effect")
    doc = " ".join(open(os.path.join(root, "docs", "propagation.md")).read().split())
    target = [r for r in case["runs"] if r["target"]]
    if not target:
        assert "the FDEM run at the target size 40 is not" in doc
        return
    t = target[0]
    assert case["passed"] and "**PASS at the target size 40**" in doc
    assert (f"(the FDEM run at 40: {t['elements']:,} elements, {t['steps'] / 1e6:.2f}M steps, {t['wall_s']:,.0f} s "
            "of one core)") in doc
    at20 = next(r for r in case["runs"] if r["method"] == "fdem" and "a0 = 20 l_cz" in r["resolution"])
    assert f"at 20 the D = 1 tip is {-100 * at20['error']['a_after']:.1f}% short" in doc
    assert abs(at20["error"]["a_after"]) > g.TOLERANCE["a_after"]


def test_a_panel_fits_each_series_rate_and_legends_what_it_plotted():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # |e| = 2 n^-1.5 exactly, so the fitted rate is -1.50; the second method has no runs
    runs = [{"method": "fdem", "h": 1.0 / n, "error": {"q": 2 * n ** -1.5}} for n in (5, 10, 20, 40)]
    styles = [("fdem", "o-", "fdem"), ("continuum", "s--", "continuum")]
    fig, (a, b) = plt.subplots(1, 2)
    g.size_panel(a, runs, "q", styles, lambda r, m: 1.0 / r["h"], 0.05, "n", "e")
    assert [t.get_text() for t in a.get_legend().get_texts()] == ["fdem (|e| ~ n^-1.50)"]
    assert [float(x) for x in a.get_xticks()] == [5, 10, 20, 40]
    g.size_panel(b, [], "q", styles, lambda r, m: 1.0 / r["h"], 0.05, "n", "e")
    assert b.get_legend() is None          # the tolerance line alone is no series
    plt.close(fig)


def test_the_damaged_zone_recorder_measures_on_the_path_and_stops_at_the_strips_end():
    import numpy as np
    from types import SimpleNamespace
    # joints along y = 0 between x = -1, -0.5, ..., 1 (and one off the path, at y = 0.2, damaged further out)
    xs = np.linspace(-1.0, 1.0, 5)
    node_x0 = np.array([[x, 0.0] for x in xs] + [[2.0, 0.2], [2.5, 0.2]])
    joint_nodes = np.array([[i, i + 1, 0, 0] for i in range(4)] + [[5, 6, 0, 0]])
    damage = np.zeros((5, 2))
    damage[1] = [0.3, 0.0]                      # joint 1's end at x = -0.5
    damage[2] = [0.0, 0.3]                      # joint 2's end at x = 0.5
    sim = SimpleNamespace(model=SimpleNamespace(node_x0=node_x0, joint_nodes=joint_nodes),
                          effect=lambda name: SimpleNamespace(damage=damage))
    series = {}
    g.damaged_zone_recorder("zone", 1.0, "test")(sim, series)
    assert series == {"zone": [0.5]}            # the damaged ends span x = -0.5 .. 0.5; the off-path joint is not counted
    damage[0] = [0.1, 0.0]                      # x = -1 and
    damage[3] = [0.0, 0.1]                      # x = 1: a half length of 1, within 5 cm of a strip ending at 1.0
    with pytest.raises(RuntimeError, match="test: the damaged zone reached x = 1.000"):
        g.damaged_zone_recorder("zone", 1.0, "test")(sim, series)
