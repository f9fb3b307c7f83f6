"""Edge orientations in a corridor of the mesh (fdem.mesh.edge_orientations_deg), and the decision they support:
Example 4's scenes mesh with gmsh's Delaunay algorithm, whose edges ahead of the pre-set tips point every way,
because the frontal mesher lays a lattice there whose rows steer the fractures (docs/examples.md)."""
import math

import numpy as np
import pytest

from fdem.mesh import build_mesh, edge_orientations_deg


def grid(n):
    """n x n unit cells, each split by its rising diagonal: (points, triangles)."""
    ij = np.array([(i, j) for j in range(n + 1) for i in range(n + 1)], dtype=float)
    tris = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            tris += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return ij, np.array(tris)


def test_orientations_of_a_grid_exactly():
    n = 4
    pts, tris = grid(n)
    a = edge_orientations_deg(pts, tris, origin=(-1.0, n / 2), direction=(1.0, 0.0), length=n + 2, half_width=n)
    values, counts = np.unique(np.round(a, 9), return_counts=True)
    # horizontal n (n + 1), vertical (n + 1) n (at -90: the range is [-90, 90)), rising diagonals n^2
    assert dict(zip(values.tolist(), counts.tolist())) == {-90.0: n * (n + 1), 0.0: n * (n + 1), 45.0: n * n}


def test_orientations_are_measured_from_the_direction_and_the_corridor_selects():
    pts, tris = grid(4)
    t = math.radians(30.0)
    a = edge_orientations_deg(pts, tris, (-1.0, 2.0), (math.cos(t), math.sin(t)), 10.0, 10.0)
    assert sorted(set(np.round(a, 9).tolist())) == [-30.0, 15.0, 60.0]
    # along y = 2: within 0.4 only the 4 edges on the line; within 0.6 also the 5 vertical and 4 diagonal edges of
    # each row of cells beside it (midpoints 0.5 off); a corridor that starts at x = 2.2 keeps 2 of the 4
    assert np.round(edge_orientations_deg(pts, tris, (-1.0, 2.0), (1.0, 0.0), 10.0, 0.4), 9).tolist() == [0.0] * 4
    assert len(edge_orientations_deg(pts, tris, (-1.0, 2.0), (1.0, 0.0), 10.0, 0.6)) == 4 + 2 * (5 + 4)
    assert len(edge_orientations_deg(pts, tris, (2.2, 2.0), (1.0, 0.0), 10.0, 0.4)) == 2


@pytest.mark.parametrize("angle", [0, 30])
def test_example4_meshes_have_no_lattice_ahead_of_the_tips(angle):
    """No 20-degree band of orientations holds more than 22% of the edges within 3 cm ahead of either pre-set tip
    (uniform: 11%; the shipped Delaunay meshes at 3 mm: 15-17%; the frontal mesher's lattice: 28-31%, and 30-32% at
    2 mm, where Model I's fractures followed its rows at -20 deg: docs/examples.md)."""
    from verification.cases import _example4 as ex
    mesh = build_mesh(ex.scene_for(angle, 0.003, 5e7))
    for tip, d in ex.preset_tips(angle):
        a = edge_orientations_deg(mesh.points, mesh.triangles, tip, d, 0.03, 0.01)
        share = np.histogram(a, bins=np.arange(-90, 91, 20))[0] / len(a)
        assert len(a) > 200
        assert share.max() <= 0.22, (angle, tip, share.round(2))


def test_path_joints_are_those_joined_to_a_preset_crack():
    """Example 4 judges the path on the broken joints joined to a pre-set crack through broken joints; a crack that
    opened beside the path (here 5-6-7) is counted apart, and an intact joint (4-5) joins nothing."""
    from verification.cases._example4 import grown_from_presets
    edges = np.array([(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 7), (8, 9), (9, 10)])
    broken = np.array([1, 1, 1, 1, 0, 1, 1, 1, 1], dtype=bool)
    preset = np.array([1, 1, 0, 0, 0, 0, 0, 1, 0], dtype=bool)
    on_path, detached = grown_from_presets(edges, broken, preset)
    assert np.flatnonzero(on_path).tolist() == [2, 3, 8]        # from the first pre-set crack, and the second's
    assert np.flatnonzero(detached).tolist() == [5, 6]
    perm = np.random.default_rng(1).permutation(len(edges))     # the numbering of the joints does not matter
    on_p, det_p = grown_from_presets(edges[perm], broken[perm], preset[perm])
    assert np.array_equal(on_p, on_path[perm]) and np.array_equal(det_p, detached[perm])


@pytest.mark.parametrize("angle", [0, 30])
def test_path_direction_is_the_fitted_line_through_each_tip_with_its_sign(angle):
    """Points on straight lines from each tip, turned by known angles (tip a +6 deg, to the left of its growth
    direction; tip b -8 deg): the fit returns each turn with its sign to 1e-9 deg and the judged direction is the
    larger magnitude. With an alternating +-0.5 mm offset added (a path of mesh edges zigzags about its line) the
    turns stay within 1 deg: the least-squares line averages the zigzag out."""
    from verification.cases._example4 import path_measures, preset_tips
    turns = (6.0, -8.0)
    pts = []
    for (tip, d), turn in zip(preset_tips(angle), turns):
        t = math.radians(turn)
        u = math.cos(t) * d + math.sin(t) * np.array([-d[1], d[0]])
        pts += [tip + s * u for s in np.linspace(0.006, 0.029, 24)]
    exact = path_measures(np.array(pts), angle)
    assert exact["turn_deg"] == pytest.approx(list(turns), abs=1e-9)
    assert exact["direction_deg"] == pytest.approx(8.0, abs=1e-9) and exact["count"] == 48
    zig = np.array(pts) + 0.0005 * np.array([[0.0, (-1) ** k] for k in range(len(pts))])
    rough = path_measures(zig, angle)
    assert rough["turn_deg"] == pytest.approx(list(turns), abs=1.0)
    # nothing ahead of a tip: that tip's turn is None and the other is still measured
    one = path_measures(np.array(pts[:24]), angle)
    assert one["turn_deg"][0] == pytest.approx(6.0, abs=1e-9) and one["turn_deg"][1] is None


@pytest.mark.parametrize("angle", [0, 30])
def test_meander_amplitude_and_front_speed_of_known_paths(angle):
    """A path of sinusoidal meanders of amplitude A ahead of each tip has the rms lateral offset A / sqrt(2) (to the
    sampling's 1%), points outside the 5-60 mm window or 15 mm off the line are left out, and a front that reaches
    x at 1 ms + x / v gives each tip's speed v over the judged window to the sampling (None where it stopped short)."""
    from verification.cases._example4 import front_speeds, meander_rms_mm, preset_tips
    amp = 0.004

    def path(x_end, speeds, extras=True):
        pts, times = [], []
        for (tip, d), v in zip(preset_tips(angle), speeds):
            n = np.array([-d[1], d[0]])
            x = np.linspace(0.005, x_end, 2201)
            pts += list(tip + np.outer(x, d) + np.outer(amp * np.sin(2 * math.pi * x / 0.011), n))
            times += list(1e-3 + x / v)
            if extras:      # beyond the rms window, and 20 mm off the line
                pts += [tip + 0.08 * d, tip + 0.02 * d + 0.02 * n]
                times += [1e-3 + 0.08 / v, 0.0]
        return np.array(pts), np.array(times)

    pts, times = path(0.06, (50.0, 120.0))
    assert meander_rms_mm(pts, angle) == pytest.approx(amp / math.sqrt(2) * 1e3, rel=0.01)
    assert front_speeds(pts, times, angle) == pytest.approx([50.0, 120.0], rel=2e-3)    # one 25 um sample
    assert front_speeds(*path(0.025, (50.0, 120.0), extras=False), angle) == [None, None]


def test_example4_material_overrides():
    """The experiments' material overrides: the values replace Table 2's, a damping ratio above the scene's 0.5 lowers
    the automatic step's safety factor by the damped stability limit's ratio (0.5 x 0.414 / 0.618 at ratio 1), a
    lower one keeps 0.5, and a key the plaster does not have is refused by name."""
    from verification.cases import _example4 as ex
    s = ex.scene_for(0, 0.008, 5e7, {"damping_ratio": 1.0, "GI": 0.25}).data
    assert s["materials"]["plaster"]["GI"] == 0.25 and s["materials"]["plaster"]["damping_ratio"] == 1.0
    assert s["time"]["dt"] == "auto"
    assert s["time"]["safety"] == pytest.approx(0.5 * (math.sqrt(2) - 1) / (math.sqrt(1.25) - 0.5), rel=1e-12)
    assert ex.scene_for(0, 0.008, 5e7, {"damping_ratio": 0.25}).data["time"]["safety"] == 0.5
    with pytest.raises(KeyError, match="GIc"):
        ex.scene_for(0, 0.008, 5e7, {"GIc": 1.0})


def test_jitter_moves_free_vertices_within_the_radius_keeps_shapes_and_repeats():
    """jitter_vertices on a grid: fixed vertices stay bit for bit, every move is within fraction x the mean edge
    length, no triangle inverts or falls below min(15 deg, its angle before), the same seed gives the same points
    and another seed others, and the straight lines of edges through the grid's vertices are broken up (a grid
    vertex has 3 pairs of opposite edges; after a 0.3 jitter under a third stay within 5 deg of straight)."""
    from fdem.mesh import jitter_vertices, min_angles_deg, signed_areas, all_edge_pairs
    pts, tris = grid(12)
    fixed = (pts[:, 0] == 0) | (pts[:, 0] == 12) | (pts[:, 1] == 0) | (pts[:, 1] == 12) | (pts[:, 1] == 6)
    out = jitter_vertices(pts, tris, fixed, 0.3, seed=7)
    assert (out[fixed] == pts[fixed]).all()
    assert (out[~fixed] != pts[~fixed]).any(axis=1).mean() > 0.9       # nearly all kept their move
    e = all_edge_pairs(tris)
    mean_len = np.bincount(e.ravel(), np.repeat(np.linalg.norm(pts[e[:, 1]] - pts[e[:, 0]], axis=1), 2)) \
        / np.bincount(e.ravel())
    assert (np.linalg.norm(out - pts, axis=1) <= 0.3 * mean_len + 1e-12).all()
    assert (signed_areas(out, tris) > 0).all()
    assert (min_angles_deg(out, tris) >= np.minimum(min_angles_deg(pts, tris), 15.0) - 1e-9).all()
    assert (jitter_vertices(pts, tris, fixed, 0.3, seed=7) == out).all()
    assert (jitter_vertices(pts, tris, fixed, 0.3, seed=8) != out).any()

    def straight_pairs(p):
        nb = [[] for _ in range(len(p))]
        for a, b in e:
            nb[a].append(b)
            nb[b].append(a)
        count = 0
        for v in np.flatnonzero(~fixed):
            u = p[nb[v]] - p[v]
            u /= np.linalg.norm(u, axis=1)[:, None]
            count += int((u @ u.T < -math.cos(math.radians(5))).sum()) // 2
        return count / (~fixed).sum()
    assert straight_pairs(pts) == 3.0 and straight_pairs(out) < 1.0      # 0.69 with this seed


def test_scene_jitter_keeps_boundaries_holes_and_cracks_in_place():
    """geometry.node_jitter through build_mesh: the same triangles, the vertices on the outer boundary, the borehole
    and the pre-set cracks where gmsh put them, the others moved, and the mesh passes the quality check."""
    from verification.cases import _example4 as ex
    plain = build_mesh(ex.scene_for(0, 0.008, 5e7))
    moved = build_mesh(ex.scene_for(0, 0.008, 5e7, geometry={"node_jitter": 0.3, "jitter_seed": 3}))
    assert (moved.triangles == plain.triangles).all()
    on = np.unique(np.concatenate([plain.boundary_edges["all"].ravel()]
                                  + [c.ravel() for c in plain.crack_edges.values()]))
    assert len(on) > 100 and (moved.points[on] == plain.points[on]).all()
    free = np.setdiff1d(np.arange(len(plain.points)), on)
    assert (moved.points[free] != plain.points[free]).any(axis=1).mean() > 0.9


def test_example4_ramp_changes_rate_without_a_jump():
    """set_ramp: after 30 steps at 5 Pa a step, a switch to 0.5 Pa a step continues from the pressure reached, on
    the borehole wall's faces and at the network's boundary nodes alike (the pre-ramp of the rate-free runs)."""
    import fdem
    from verification.cases import _example4 as ex
    sim = fdem.Simulation(ex.scene_for(0, 0.008, 5e7))
    ex.set_ramp(sim, 0.0, 5.0 / sim.dt)
    sim.run(steps=30)
    ex.set_ramp(sim, 150.0, 0.5 / sim.dt)
    sim.run(steps=10)
    loads, fluid = sim.effect("loads"), sim.effect("fluid_flow")
    assert np.allclose(loads.face_pressure, 150.0 + 0.5 * 9, rtol=1e-12)       # the forces of step 40 used step 39
    fixed = fluid.bc_kind == 1
    assert fixed.any() and np.allclose(fluid.bc_p[fixed], 150.0 + 0.5 * 9, rtol=1e-12)


def test_refine_disc_sets_the_size_inside_and_lays_no_line_on_its_rim(tmp_path):
    """geometry.refine: the edges inside the disc are about its mesh_size, those beyond the grading's reach about h,
    and no vertex sits on the rim (a curve there would put a ring of them on it, a row of edges a fracture follows)."""
    from tests.conftest import scene_from_text
    from fdem.mesh import all_edge_pairs
    text = """
[geometry]
mesh_size = 0.1
grading = 0.5
mesh_algorithm = "delaunay"
rectangles = [{ name = "block", corner = [0.0, 0.0], size = [2.0, 2.0], material = "rock" }]
refine = [{ name = "zone", center = [1.0, 1.0], radius = 0.4, mesh_size = 0.025 }]
[materials.rock]
density = 2000.0
youngs_modulus = 1e9
poisson_ratio = 0.25
[time]
steps = 2
"""
    mesh = build_mesh(scene_from_text(tmp_path, text))
    ev = all_edge_pairs(mesh.triangles)
    p = mesh.points[:, :2]
    length = np.linalg.norm(p[ev[:, 0]] - p[ev[:, 1]], axis=1)
    r = np.linalg.norm(0.5 * (p[ev[:, 0]] + p[ev[:, 1]]) - 1.0, axis=1)
    inside, far = length[r < 0.35].mean(), length[(r > 0.4 + 0.075 / 0.5 + 0.1) & (r < 0.85)].mean()
    assert 0.8 * 0.025 < inside < 1.25 * 0.025
    assert 0.75 * 0.1 < far < 1.25 * 0.1
    on_rim = np.abs(np.linalg.norm(p - 1.0, axis=1) - 0.4) < 1e-6
    assert on_rim.sum() <= 2          # a rim curve at this size would hold about 100 vertices
    # without the disc, the same scene is uniform: the refinement is the disc's doing
    coarse = build_mesh(scene_from_text(tmp_path, text.replace("refine = [", "# refine = ["), "plain.toml"))
    assert len(coarse.triangles) * 2 < len(mesh.triangles)


def test_example4_refine_discs_put_the_wall_and_cracks_at_half_the_finest_size():
    import verification.cases._example4 as ex
    g = ex.scene_for(0, 0.006, 5e7, geometry={"refine": ex.tip_discs(0, 0.03, 0.002)}).data["geometry"]
    assert [x["mesh_size"] for x in g["holes"] + g["cracks"]] == [0.001] * 3
    assert [x["mesh_size"] for x in ex.scene_for(0, 0.006, 5e7).data["geometry"]["cracks"]] == [0.003] * 2
