"""Invariants of the FDEM model built from a mesh."""
import numpy as np
import pytest

from fdem.kernels.joints import SLOT_OF, gather_slots
from fdem.mesh import build_mesh, signed_areas
from fdem.model import build_model, csr_from_pairs
from tests.conftest import scene_from_text

SCENE = """
[geometry]
mesh_size = 0.1
rectangles = [{ name = "a", corner = [0.0, 0.0], size = [1.0, 0.5], material = "soft" },
              { name = "b", corner = [1.0, 0.0], size = [0.5, 0.5], material = "hard" }]
holes = [{ name = "hole", center = [0.5, 0.25], radius = 0.08, mesh_size = 0.03 }]
cracks = [{ name = "c", start = [1.1, 0.1], end = [1.4, 0.4] }]
[materials.soft]
density = 2000.0
youngs_modulus = 1e9
poisson_ratio = 0.2
[materials.hard]
density = 3000.0
youngs_modulus = 1e11
poisson_ratio = 0.3
breakable = false
[time]
steps = 1
"""


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    scene = scene_from_text(tmp_path_factory.mktemp("m"), SCENE)
    mesh = build_mesh(scene)
    return scene, mesh, build_model(mesh, scene)


def test_triangles_have_positive_area(built):
    _, mesh, model = built
    assert (signed_areas(mesh.points, mesh.triangles) > 0).all()
    assert (model.tri_area0 > 0).all()


def test_every_triangle_owns_three_nodes(built):
    _, _, model = built
    assert model.n_nodes == 3 * model.n_triangles
    assert len(np.unique(model.tri_nodes)) == model.n_nodes


def test_joint_nodes_coincide_pairwise(built):
    _, _, model = built
    jn = model.joint_nodes
    x = model.node_x0
    assert np.array_equal(x[jn[:, 0]], x[jn[:, 2]])
    assert np.array_equal(x[jn[:, 1]], x[jn[:, 3]])
    assert (model.node_vertex[jn[:, 0]] == model.node_vertex[jn[:, 2]]).all()


def test_joints_on_every_internal_edge_breakable_only_in_breakable_regions(built):
    _, mesh, model = built
    assert model.n_joints == int(model.edge_internal.sum())
    mat_a = mesh.tri_material[model.edge_tris[model.joint_edge, 0]]
    mat_b = mesh.tri_material[model.edge_tris[model.joint_edge, 1]]
    soft = mesh.material_names.index("soft")
    assert np.array_equal(model.joint_breakable, (mat_a == soft) & (mat_b == soft))


def test_preset_crack_joints_start_broken(built):
    _, mesh, model = built
    assert model.joint_preset.sum() == len(mesh.crack_edges["c"])


def test_total_mass_is_density_times_area(built):
    _, mesh, model = built
    rho = np.array([2000.0, 3000.0])[mesh.tri_material]
    expected = (rho * signed_areas(mesh.points, mesh.triangles)).sum()
    assert model.node_mass.sum() == pytest.approx(expected, rel=1e-12)


def test_joint_orientation_outward_normal_points_into_B(built):
    _, mesh, model = built
    x = model.node_x0
    jn = model.joint_nodes
    t = x[jn[:, 1]] - x[jn[:, 0]]
    n = np.column_stack([t[:, 1], -t[:, 0]])
    cB = x[model.tri_nodes[model.edge_tris[model.joint_edge, 1]]].mean(axis=1)
    assert ((cB - x[jn[:, 0]]) * n).sum(axis=1).min() > 0


def test_csr_gather_reproduces_scatter_exactly(built):
    _, _, model = built
    rng = np.random.default_rng(1)
    slot_force = rng.standard_normal((4 * model.n_joints, 2))
    scatter = np.zeros((model.n_nodes, 2))
    np.add.at(scatter, model.joint_nodes.ravel(), slot_force)
    ptr, order = csr_from_pairs(model.joint_nodes.ravel(), model.n_nodes)
    gathered = np.zeros((model.n_nodes, 2))
    gather_slots(ptr, order, slot_force, gathered)
    # same terms, summed in the same (slot) order: equal to the last bit
    assert np.allclose(gathered, scatter, rtol=0, atol=1e-13)
    order_scatter = np.zeros((model.n_nodes, 2))
    for s in order:
        order_scatter[model.joint_nodes.ravel()[s]] += slot_force[s]
    assert np.array_equal(gathered, order_scatter)


def test_each_joint_node_writes_its_own_slot(built):
    """joint_forces writes node n's slot SLOT_OF[q] for joint node q without a gather: race-free only if no two
    joints share a (node, slot), here on a mesh with two materials, a hole and a pre-set crack."""
    _, _, model = built
    pairs = np.column_stack([model.joint_nodes.ravel(), np.tile(SLOT_OF, model.n_joints)])
    assert len(np.unique(pairs, axis=0)) == len(pairs)
    # and the slot is the geometric one: 0 where the node starts its triangle's edge (counter-clockwise)
    corner = model.joint_nodes % 3
    nxt = (corner + 1) % 3
    tri = model.joint_nodes // 3
    starts_A = model.joint_nodes[:, 1] == 3 * tri[:, 0] + nxt[:, 0]
    starts_B = model.joint_nodes[:, 2] == 3 * tri[:, 3] + nxt[:, 3]
    assert starts_A.all() and starts_B.all()


def test_triangles_and_joints_are_numbered_by_locality(built):
    """The mesh numbers its triangles by reverse Cuthill-McKee and the model its joints by triangle, so that the
    two triangles of a joint, and consecutive joints, are close in memory (the kernels' cache behaviour)."""
    _, _, model = built
    A, B = model.joint_nodes[:, 0] // 3, model.joint_nodes[:, 2] // 3
    lo = np.minimum(A, B)
    assert np.all(np.diff(lo) >= 0)
    assert np.median(np.abs(A - B)) < 0.1 * model.n_triangles


def test_named_edges_found(built):
    _, mesh, _ = built
    for name in ("a.left", "b.right", "hole", "all"):
        assert len(mesh.boundary_edges[name]) > 0
    assert len(mesh.crack_edges["c"]) >= 3


CONTINUOUS = SCENE.replace('cracks = [{ name = "c", start = [1.1, 0.1], end = [1.4, 0.4] }]\n', "") + """
[model]
continuous = true
"""


def test_continuous_model_shares_one_node_per_vertex_and_has_no_joints(tmp_path):
    """model.continuous: nodes are the mesh vertices, masses lump rho A / 3 onto shared nodes, no joints, and the
    scene infers neither cohesion nor contact."""
    scene = scene_from_text(tmp_path, CONTINUOUS)
    mesh = build_mesh(scene)
    m = build_model(mesh, scene)
    assert m.continuous and m.n_joints == 0
    assert m.n_nodes == len(mesh.points)
    assert np.array_equal(m.tri_nodes, mesh.triangles)
    rho = np.array([2000.0, 3000.0])[mesh.tri_material]
    assert m.node_mass.sum() == pytest.approx((rho * signed_areas(mesh.points, mesh.triangles)).sum(), rel=1e-12)
    # every corner slot 3 t + k appears once, under its own node
    ptr, slot = m.node_corner_ptr, m.node_corner_slot
    owner = np.repeat(np.arange(m.n_nodes), np.diff(ptr))
    assert np.array_equal(np.sort(slot), np.arange(3 * m.n_triangles))
    assert np.array_equal(m.tri_nodes.ravel()[slot], owner)
    assert "cohesion" not in scene.effects and "contact" not in scene.effects


def test_each_node_carries_a_third_of_its_triangle_node_by_node(built):
    """Issue #23: the total mass cannot see a wrong lumping (1/2, 1/4, 1/4 per triangle has the same total). Every
    FDEM node belongs to one triangle corner and carries rho A / 3 of that triangle, computed here from the mesh."""
    _, mesh, model = built
    rho = np.array([2000.0, 3000.0])[mesh.tri_material]
    third = rho * signed_areas(mesh.points, mesh.triangles) / 3.0
    for k in range(3):
        assert np.allclose(model.node_mass[model.tri_nodes[:, k]], third, rtol=1e-12), k


def test_continuous_nodes_carry_a_third_of_each_triangle_around_them(tmp_path):
    """The shared-node mass, vertex by vertex: the sum over the triangles around the vertex of rho A / 3."""
    scene = scene_from_text(tmp_path, CONTINUOUS)
    mesh = build_mesh(scene)
    m = build_model(mesh, scene)
    rho = np.array([2000.0, 3000.0])[mesh.tri_material]
    third = rho * signed_areas(mesh.points, mesh.triangles) / 3.0
    expected = np.zeros(len(mesh.points))
    for k in range(3):
        np.add.at(expected, mesh.triangles[:, k], third)
    assert np.allclose(m.node_mass, expected, rtol=1e-12)


@pytest.mark.parametrize("dtype", [np.int32, np.int64, np.uint64])
def test_unique_rows_is_numpys_unique_over_rows(dtype):
    """The set-up's fast row unique gives what np.unique(axis=0) gives: rows, inverse, counts and dtype."""
    from fdem.mesh import unique_rows
    rng = np.random.default_rng(3)
    pairs = rng.integers(0, 40, size=(500, 2)).astype(dtype)      # many repeats
    rows, inv, cnt = np.unique(pairs, axis=0, return_inverse=True, return_counts=True)
    r2, inv2, cnt2 = unique_rows(pairs, return_inverse=True, return_counts=True)
    assert r2.dtype == rows.dtype and np.array_equal(r2, rows)
    assert np.array_equal(inv2, inv.ravel()) and np.array_equal(cnt2, cnt)
    assert np.array_equal(unique_rows(pairs), rows)
    assert unique_rows(np.zeros((0, 2), dtype=dtype)).shape == (0, 2)


def test_each_local_edge_knows_its_mesh_edge_and_the_triangle_across(built):
    """model.tri_edges and contact's neighbours against a search over the vertex pairs written out here: local edge
    k of triangle t joins corners k and k + 1; across it lies the other triangle with both vertices, or none (-1)."""
    import fdem
    scene, mesh, model = built
    tris = mesh.triangles
    index = {tuple(e): i for i, e in enumerate(model.edge_vertices.tolist())}
    owners = {}
    for t, tri in enumerate(tris.tolist()):
        for k in range(3):
            owners.setdefault(frozenset((tri[k], tri[(k + 1) % 3])), []).append(t)
    sim = fdem.Simulation(scene)                       # a pre-set crack: contact is among its effects
    contact = sim.effect("contact")
    for t, tri in enumerate(tris.tolist()):
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            assert model.tri_edges[t, k] == index[(min(a, b), max(a, b))]
            other = [u for u in owners[frozenset((a, b))] if u != t]
            assert contact.neighbors[t, k] == (other[0] if other else -1)


def test_a_weak_plane_and_a_preset_crack_mark_their_own_edges(tmp_path):
    """edge_preset on the broken crack's edges only; the weak plane's joints breakable in an unbreakable material."""
    text = SCENE.replace('cracks = [{ name = "c", start = [1.1, 0.1], end = [1.4, 0.4] }]',
                         'cracks = [{ name = "c", start = [1.1, 0.1], end = [1.4, 0.4] },\n'
                         '          { name = "w", start = [1.1, 0.45], end = [1.4, 0.15], broken = false }]')
    scene = scene_from_text(tmp_path, text)
    mesh = build_mesh(scene)
    model = build_model(mesh, scene)
    on = lambda name: {frozenset(e) for e in mesh.crack_edges[name].tolist()}
    crack, weak = on("c"), on("w")
    assert crack and weak
    edges = [frozenset(e) for e in model.edge_vertices.tolist()]
    assert [e in crack for e in edges] == model.edge_preset.tolist()
    joint_edges = [edges[e] for e in model.joint_edge]
    in_hard = mesh.tri_material[model.edge_tris[model.joint_edge, 0]] == mesh.material_names.index("hard")
    for j, e in enumerate(joint_edges):
        if in_hard[j] and e not in crack:
            assert model.joint_breakable[j] == (e in weak)
