"""The FDEM discretisation of a mesh, held as a struct of NumPy arrays.

Every triangle owns 3 nodes (node 3t+k is corner k of triangle t), unless `model.continuous` makes the
triangles share one node per vertex (a plain CST finite-element mesh, for comparison: no joints).
A 4-node joint sits on every internal mesh edge of a deformable scene; joints inside breakable
material may break, pre-set cracks are joints that start broken. Fluid nodes are mesh vertices on crack-capable edges (shared by all
the solid nodes of that vertex). CSR indices give race-free per-node gathers.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from .mesh import Mesh, pair_codes, signed_areas, unique_rows


def csr_from_pairs(owner: np.ndarray, n_owner: int):
    """CSR (indptr (n_owner+1,), order (k,)) listing, for each owner, the positions i with owner[i] == owner."""
    order = np.argsort(owner, kind="stable").astype(np.int64)
    counts = np.bincount(owner, minlength=n_owner)
    indptr = np.zeros(n_owner + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    return indptr, order


@dataclass
class Model:
    """Arrays of the FDEM model. Shapes: nt triangles, nn = 3 nt nodes, ne mesh edges, nj joints."""
    mesh: Mesh
    # nodes and triangles
    node_x0: np.ndarray        # (nn, 2) m, reference positions
    node_vertex: np.ndarray    # (nn,) mesh vertex of each node
    node_mass: np.ndarray      # (nn,) kg per unit thickness
    tri_nodes: np.ndarray      # (nt, 3)
    tri_material: np.ndarray   # (nt,)
    tri_area0: np.ndarray      # (nt,) m^2
    tri_Dinv0: np.ndarray      # (nt, 2, 2) inverse of the reference edge matrix [x1-x0, x2-x0]
    tri_h: np.ndarray          # (nt,) m, smallest altitude (sets the stable step)
    # mesh edges
    edge_vertices: np.ndarray  # (ne, 2) vertex pairs (sorted)
    edge_tris: np.ndarray      # (ne, 2) the triangles on each side, -1 for none
    edge_internal: np.ndarray  # (ne,) bool
    edge_preset: np.ndarray    # (ne,) bool: on a pre-set crack
    tri_edges: np.ndarray = None       # (nt, 3) mesh edge of each triangle's local edge k (corners k and k+1)
    # joints (None in rigid scenes)
    joint_edge: np.ndarray = None      # (nj,) mesh edge of each joint
    joint_nodes: np.ndarray = None     # (nj, 4): n0, n1 on triangle A; m0, m1 on triangle B (m_k coincides with n_k)
    joint_breakable: np.ndarray = None  # (nj,) bool
    joint_preset: np.ndarray = None    # (nj,) bool: starts broken
    joint_material: np.ndarray = None  # (nj,) material index (of triangle A)
    joint_length0: np.ndarray = None   # (nj,) m
    edge_joint: np.ndarray = None      # (ne,) joint index on each edge, -1 for none
    # model.continuous: triangles share the nodes of their vertices (plain CST finite elements, no joints)
    continuous: bool = False
    node_corner_ptr: np.ndarray = None   # (nn+1,) CSR over the corner slots 3 t + k of each node
    node_corner_slot: np.ndarray = None  # (3 nt,)

    @property
    def n_triangles(self):
        return len(self.tri_nodes)

    @property
    def n_nodes(self):
        return len(self.node_x0)

    @property
    def n_joints(self):
        return 0 if self.joint_nodes is None else len(self.joint_nodes)


def build_model(mesh: Mesh, scene) -> Model:
    """Duplicate nodes per triangle, find edges, place joints, lump masses and prepare the CSR gathers
    (model.continuous: one node per vertex shared by its triangles, and no joints)."""
    pts, tris = mesh.points, mesh.triangles
    nt = len(tris)
    mats = [scene["materials"][n] for n in mesh.material_names]
    area = signed_areas(pts, tris)
    rho = np.array([m["density"] for m in mats])[mesh.tri_material]
    continuous = bool(scene["model"]["continuous"])
    if continuous:
        tri_nodes = tris.astype(np.int64).copy()
        node_vertex = np.arange(len(pts), dtype=np.int64)
        node_mass = np.bincount(tri_nodes.ravel(), weights=np.repeat(rho * area / 3.0, 3), minlength=len(pts))
    else:
        tri_nodes = np.arange(3 * nt, dtype=np.int64).reshape(nt, 3)
        node_vertex = tris.ravel().copy()
        node_mass = np.repeat(rho * area / 3.0, 3)
    node_x0 = pts[node_vertex].copy()

    p = pts[tris]
    D = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]], axis=2)  # columns are edges
    # one LAPACK call per 2x2 matrix: OpenBLAS's threads cost some 17 us a call (1.8 s for 100k triangles on 2
    # cores), one thread 0.3 us, and a 2x2 solve is not split between threads, so the bits are the same
    with threadpool_limits(limits=1, user_api="blas"):
        Dinv = np.linalg.inv(D)
    elen = np.stack([np.linalg.norm(p[:, (k + 1) % 3] - p[:, k], axis=1) for k in range(3)], axis=1)
    tri_h = 2.0 * area / elen.max(axis=1)

    # edges: local edge k of triangle t joins corners k and k+1
    loc = np.vstack([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    loc_tri = np.concatenate([np.arange(nt)] * 3)
    loc_k = np.repeat(np.arange(3), nt)
    key = np.sort(loc, axis=1)
    edge_vertices, inv = unique_rows(key, return_inverse=True)
    ne = len(edge_vertices)
    edge_tris = -np.ones((ne, 2), dtype=np.int64)
    edge_k = -np.ones((ne, 2), dtype=np.int64)
    order = np.argsort(inv, kind="stable")
    slot = np.zeros(len(inv), dtype=np.int64)
    _, first = np.unique(inv[order], return_index=True)
    rank = np.arange(len(order)) - np.repeat(first, np.diff(np.append(first, len(order))))
    slot[order] = rank
    if (slot > 1).any():
        raise ValueError("non-manifold mesh: an edge is shared by more than two triangles")
    edge_tris[inv, slot] = loc_tri
    edge_k[inv, slot] = loc_k
    edge_internal = edge_tris[:, 1] >= 0

    weak_names = {c["name"] for c in scene["geometry"]["cracks"] if not c["broken"]}
    preset_edges = [e for name, e in mesh.crack_edges.items() if name not in weak_names]
    weak_edges = [e for name, e in mesh.crack_edges.items() if name in weak_names]
    edge_preset = _edges_in(edge_vertices, preset_edges, len(pts))

    model = Model(mesh=mesh, node_x0=node_x0, node_vertex=node_vertex, node_mass=node_mass, tri_nodes=tri_nodes,
                  tri_material=mesh.tri_material.copy(), tri_area0=area, tri_Dinv0=Dinv, tri_h=tri_h,
                  edge_vertices=edge_vertices, edge_tris=edge_tris, edge_internal=edge_internal, edge_preset=edge_preset,
                  tri_edges=inv.reshape(3, nt).T.copy())
    if continuous:
        model.continuous = True
        model.node_corner_ptr, model.node_corner_slot = csr_from_pairs(tri_nodes.ravel(), len(node_x0))
        return model
    if scene["model"]["rigid"]:
        return model

    je = np.flatnonzero(edge_internal)
    # joints in the order of their triangles (which the mesh numbers by locality), so the joint sweep reads the
    # nodes nearly in sequence
    je = je[np.argsort(np.minimum(edge_tris[je, 0], edge_tris[je, 1]), kind="stable")]
    A, B = edge_tris[je, 0], edge_tris[je, 1]
    kA, kB = edge_k[je, 0], edge_k[je, 1]
    n0, n1 = tri_nodes[A, kA], tri_nodes[A, (kA + 1) % 3]
    # in B the same edge runs the other way: corner kB is at n1's vertex, kB+1 at n0's
    m1, m0 = tri_nodes[B, kB], tri_nodes[B, (kB + 1) % 3]
    joint_nodes = np.column_stack([n0, n1, m0, m1]).astype(np.int64)
    where = scene["model"]["joints"]
    breakable_mat = np.array([m["breakable"] for m in mats], dtype=bool)
    if where == "nowhere":
        breakable_mat[:] = False
    elif isinstance(where, list):
        breakable_mat &= np.array([n in where for n in mesh.material_names], dtype=bool)
    joint_breakable = breakable_mat[mesh.tri_material[A]] & breakable_mat[mesh.tri_material[B]]
    if weak_edges and where != "nowhere":
        # a weak plane (a crack with broken = false) may break whatever its materials say
        joint_breakable |= _edges_in(edge_vertices[je], weak_edges, len(pts))
    edge_joint = -np.ones(ne, dtype=np.int64)
    edge_joint[je] = np.arange(len(je))
    model.joint_edge = je
    model.joint_nodes = joint_nodes
    model.joint_breakable = joint_breakable
    model.joint_preset = edge_preset[je].copy()
    model.joint_material = mesh.tri_material[A].copy()
    model.joint_length0 = np.linalg.norm(node_x0[n1] - node_x0[n0], axis=1)
    model.edge_joint = edge_joint
    return model


def _edges_in(edges, edge_lists, n_vertices):
    """(k,) bool: whether each edge (k, 2) of vertex pairs (smaller first) is among the edges of edge_lists (arrays
    (m, 2), either order)."""
    pairs = [np.asarray(e, dtype=np.int64).reshape(-1, 2) for e in edge_lists]
    if not pairs:
        return np.zeros(len(edges), dtype=bool)
    e = np.sort(np.concatenate(pairs), axis=1)
    return np.isin(pair_codes(np.asarray(edges), n_vertices), pair_codes(e, n_vertices))


def boundary_nodes(model: Model, edges: np.ndarray):
    """Solid nodes (sorted, unique) lying on the given boundary edges (k,2) of vertex pairs."""
    verts = np.unique(edges)
    mask = np.isin(model.node_vertex, verts)
    return np.flatnonzero(mask)


def boundary_faces(model: Model, edges: np.ndarray):
    """For boundary (or crack) edges, the (triangle, local edge k) faces they belong to, as node pairs (k,2) CCW."""
    want = {tuple(sorted(e)) for e in edges}
    faces = []
    for t, tri in enumerate(model.mesh.triangles):
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            if (min(a, b), max(a, b)) in want:
                faces.append((model.tri_nodes[t, k], model.tri_nodes[t, (k + 1) % 3]))
    return np.array(faces, dtype=np.int64).reshape(-1, 2)
