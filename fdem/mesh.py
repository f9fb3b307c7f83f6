"""Geometry to triangles (gmsh, or a structured grid), .msh files in (meshio), named edge sets and a quality check.

A Mesh holds vertex coordinates (nv, 2) m, triangles (nt, 3) counter-clockwise, the material index of
each triangle (nt,), and named edge sets {name: (k, 2) vertex pairs} for boundaries, holes and
pre-set cracks. Edge names are found geometrically from the scene shapes, so they are the same for
gmsh and structured meshes.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import reverse_cuthill_mckee

from .errors import SceneError


@dataclass
class Mesh:
    """Triangulation: points (nv,2) m, triangles (nt,3) CCW, tri_material (nt,), named edge sets."""
    points: np.ndarray
    triangles: np.ndarray
    tri_material: np.ndarray
    material_names: list
    boundary_edges: dict = field(default_factory=dict)   # name -> (k,2) vertex pairs on the outer/hole boundary
    crack_edges: dict = field(default_factory=dict)      # name -> (k,2) vertex pairs on pre-set cracks
    min_angle_deg: float = 0.0


def build_mesh(scene) -> Mesh:
    """Mesh the scene geometry (or read its mesh file), name its edge sets, and check its quality."""
    g = scene["geometry"]
    mats = list(scene["materials"])
    if g["mesh_file"]:
        mesh = _read_msh(scene, mats)
    elif g["structured"]:
        mesh = _structured(scene, mats)
    else:
        try:
            mesh = _gmsh(scene, mats)
        except SceneError:
            raise
        except Exception as e:          # gmsh and OpenCASCADE raise plain Exceptions with their own words
            raise SceneError(scene.path, "geometry", None, message=f"{scene.path}: gmsh could not mesh the geometry "
                             f"(rectangles, polygons, holes, cracks, refine): {e}") from None
    check_quality(mesh, scene.path)
    if not g["mesh_file"]:
        _name_edges(mesh, scene)
    if g["node_jitter"] > 0:
        edges = [mesh.boundary_edges["all"] if "all" in mesh.boundary_edges else _boundary_edge_pairs(mesh.triangles)]
        edges += list(mesh.crack_edges.values()) + [_interface_edge_pairs(mesh.triangles, mesh.tri_material)]
        fixed = np.zeros(len(mesh.points), dtype=bool)
        fixed[np.concatenate([e.ravel() for e in edges])] = True
        mesh.points = jitter_vertices(mesh.points, mesh.triangles, fixed, g["node_jitter"], g["jitter_seed"])
        check_quality(mesh, scene.path)
    _order_triangles(mesh)
    return mesh


def jitter_vertices(points, tris, fixed, fraction, seed, min_angle_deg=15.0):
    """The vertices (nv,2) m moved, each not `fixed` (nv,) bool, by a random offset uniform in a disc of radius
    `fraction` times the mean length of its edges (a numpy Generator seeded with `seed`, so the same mesh each run);
    a move is undone where it inverts a triangle or leaves it with an angle below both min_angle_deg and its angle
    before the move, repeated until no triangle is left so.

    Why: gmsh's meshers lay near-regular patches whose straight chains of edges can steer a fracture (which runs only
    along edges); moving the vertices breaks the chains. On Example 4 it changed the paths but did not straighten
    them (docs/examples.md)."""
    points = np.asarray(points, dtype=float)
    tris = np.asarray(tris)
    e = all_edge_pairs(tris)
    length = np.linalg.norm(points[e[:, 1]] - points[e[:, 0]], axis=1)
    deg = np.bincount(e.ravel(), minlength=len(points))
    size = np.bincount(e.ravel(), np.repeat(length, 2), minlength=len(points)) / np.maximum(deg, 1)
    rng = np.random.default_rng(seed)
    r = fraction * size * np.sqrt(rng.random(len(points)))
    t = 2.0 * math.pi * rng.random(len(points))
    moved = ~np.asarray(fixed, dtype=bool)
    out = points.copy()
    out[moved] += np.column_stack([r * np.cos(t), r * np.sin(t)])[moved]
    sign0 = np.sign(signed_areas(points, tris))
    floor = np.minimum(min_angles_deg(points, tris), min_angle_deg)
    for _ in range(100):
        bad = (np.sign(signed_areas(out, tris)) != sign0) | (min_angles_deg(out, tris) < floor - 1e-9)
        if not bad.any():
            return out
        undo = np.unique(tris[bad])
        undo = undo[moved[undo]]
        out[undo] = points[undo]
        moved[undo] = False
    raise RuntimeError("jitter_vertices: bad triangles remain after undoing moves 100 times")


def _interface_edge_pairs(tris, tri_material):
    """Edges (k,2) between triangles of different materials (kept in place by the jitter)."""
    e = np.sort(_half_edges(tris), axis=1)
    mat = np.tile(np.asarray(tri_material), 3)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, mat = e[order], mat[order]
    same = (e[1:] == e[:-1]).all(axis=1) & (mat[1:] != mat[:-1])
    return e[1:][same]


def _order_triangles(mesh: Mesh):
    """Number the triangles by reverse Cuthill-McKee on their edge adjacency (scipy.sparse.csgraph), in place.

    gmsh's numbering is close to random in space; the kernels then miss the cache on nearly every neighbour they
    read once the mesh outgrows it (a 40k-triangle block: the two triangles of a joint were a median 4,000 indices
    apart). Neighbours numbered close together keep the joint and triangle sweeps in cache. Edge sets name vertex
    pairs, so they are unchanged; the order is deterministic.
    """
    tris = mesh.triangles
    nt = len(tris)
    if nt < 2:
        return
    edges = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    owner = np.tile(np.arange(nt), 3)
    key = edges[:, 0] * (int(tris.max()) + 1) + edges[:, 1]
    order = np.argsort(key, kind="stable")
    same = key[order][1:] == key[order][:-1]
    a, b = owner[order][:-1][same], owner[order][1:][same]
    adj = coo_matrix((np.ones(2 * len(a)), (np.concatenate([a, b]), np.concatenate([b, a]))), shape=(nt, nt)).tocsr()
    perm = reverse_cuthill_mckee(adj, symmetric_mode=True)
    mesh.triangles = tris[perm]
    mesh.tri_material = mesh.tri_material[perm]


# --- structured grid ---------------------------------------------------------------------------------
def _structured(scene, mats):
    g = scene["geometry"]
    r = g["rectangles"][0]
    (x0, y0), (w, hgt) = r["corner"], r["size"]
    if g["grid"]:
        nx, ny = int(g["grid"][0]), int(g["grid"][1])
    else:
        nx = max(1, int(round(w / g["mesh_size"])))
        ny = max(1, int(round(hgt / g["mesh_size"])))
    xs, ys = np.linspace(x0, x0 + w, nx + 1), np.linspace(y0, y0 + hgt, ny + 1)
    X, Y = np.meshgrid(xs, ys)  # (ny+1, nx+1)
    points = np.column_stack([X.ravel(), Y.ravel()])
    vid = np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    a, b, c, d = vid[:-1, :-1].ravel(), vid[:-1, 1:].ravel(), vid[1:, 1:].ravel(), vid[1:, :-1].ravel()
    # alternate the diagonal cell by cell, so the edge network is isotropic on average (K_xy = 0)
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny))
    alt = ((ii + jj) % 2 == 1).ravel()
    t1 = np.where(alt[:, None], np.column_stack([a, b, d]), np.column_stack([a, b, c]))
    t2 = np.where(alt[:, None], np.column_stack([b, c, d]), np.column_stack([a, c, d]))
    tris = np.vstack([t1, t2])
    mat = np.full(len(tris), mats.index(r["material"]), dtype=np.int64)
    return Mesh(points, tris.astype(np.int64), mat, mats)


# --- gmsh ----------------------------------------------------------------------------------------------
# gmsh's 2D algorithm numbers; frontal-delaunay gives the best shapes but rows of edges along a few directions
MESH_ALGORITHMS = {"frontal-delaunay": 6, "delaunay": 5, "meshadapt": 1}

class _meshing_notices:
    """While gmsh meshes, a line every MESHING_NOTICE_S seconds on stderr, so a long mesh never runs silent."""

    def __init__(self, path):
        import threading
        self.path, self.stop, self.t0 = path, threading.Event(), None
        self.thread = threading.Thread(target=self._watch, daemon=True)

    def _watch(self):
        import sys
        import time
        while not self.stop.wait(MESHING_NOTICE_S):
            print(f"fdem: {os.path.basename(self.path)}: gmsh still meshing after {time.perf_counter() - self.t0:.0f} s "
                  f"(fdem info SCENE gives the size estimate; Ctrl-C stops it)", file=sys.stderr, flush=True)

    def __enter__(self):
        import time
        self.t0 = time.perf_counter()
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        return False


MESHING_NOTICE_S = 30.0


def ignore_sigpipe_again():
    """gmsh.initialize resets SIGPIPE to its default action (/proc/self/status shows it), after which a write to a
    closed pipe or socket kills the process instead of raising BrokenPipeError: `fdem run`'s compile helper died so,
    its lock left behind, when its run had ended before it. Set it back to ignored, as Python starts, unless the
    program chose otherwise; through libc, since the disposition is the process's and signal.signal works only on
    the main thread (a Dask worker meshes on another). Called after every gmsh.initialize of fdem's, and by the
    report after each task (continuum_ref's solvers mesh with gmsh in the worker's process too)."""
    import ctypes
    import signal
    if signal.getsignal(signal.SIGPIPE) != signal.SIG_IGN:
        return
    libc = ctypes.CDLL(None)
    libc.signal.restype = ctypes.c_void_p
    libc.signal.argtypes = (ctypes.c_int, ctypes.c_void_p)
    libc.signal(int(signal.SIGPIPE), 1)          # 1: SIG_IGN


def _gmsh(scene, mats):
    import gmsh

    g = scene["geometry"]
    h = g["mesh_size"]
    gmsh.initialize(interruptible=False)
    ignore_sigpipe_again()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("scene")
        occ = gmsh.model.occ
        shapes, shape_mat = [], []
        for r in g["rectangles"]:
            shapes.append((2, occ.addRectangle(r["corner"][0], r["corner"][1], 0, r["size"][0], r["size"][1])))
            shape_mat.append(mats.index(r["material"]))
        for p in g["polygons"]:
            pts = [occ.addPoint(x, y, 0) for x, y in p["points"]]
            lines = [occ.addLine(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))]
            shapes.append((2, occ.addPlaneSurface([occ.addCurveLoop(lines)])))
            shape_mat.append(mats.index(p["material"]))
        holes = [(2, occ.addDisk(hl["center"][0], hl["center"][1], 0, hl["radius"], hl["radius"])) for hl in g["holes"]]
        cracks = [(1, occ.addLine(occ.addPoint(*c["start"], 0), occ.addPoint(*c["end"], 0))) for c in g["cracks"]]
        occ.synchronize()
        # fragment first so overlapping shapes become conforming pieces, remembering where each came from
        out, out_map = occ.fragment(shapes, cracks) if (len(shapes) > 1 or cracks) else (shapes, [[s] for s in shapes])
        piece_mat = {}
        for i, pieces in enumerate(out_map[: len(shapes)]):
            for dt in pieces:
                if dt[0] == 2:
                    piece_mat[dt[1]] = shape_mat[i]  # later shapes override earlier ones
        if holes:
            occ.synchronize()
            surfaces = [(2, t) for t in piece_mat]
            _, cut_map = occ.cut(surfaces, holes, removeObject=True, removeTool=True)
            piece_mat = _pieces_material(surfaces, cut_map, piece_mat)
            if cracks:
                occ.synchronize()
                # re-embed crack pieces that the cut may have detached
                surfaces = [(2, t) for t in piece_mat]
                lines = [dt for dt in gmsh.model.getEntities(1)]
                _, out_map = occ.fragment(surfaces, lines)
                piece_mat = _pieces_material(surfaces, out_map, piece_mat)
        occ.synchronize()
        for mi, name in enumerate(mats):
            tags = [t for t, m in piece_mat.items() if m == mi]
            if tags:
                gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, tags), name)
        # local refinement near holes and cracks that ask for it
        fields = []
        for hl_spec in g["holes"]:
            if hl_spec["mesh_size"]:
                fields.append(_refine_circle(gmsh, hl_spec, h, g["grading"]))
        for c in g["cracks"]:
            if c["mesh_size"]:
                fields.append(_refine_segment(gmsh, c, h, g["grading"]))
        for s in g["rectangles"] + g["polygons"]:
            if s["mesh_size"]:
                fields.append(_box_field(gmsh, s, h, g["grading"]))
        for z in g["refine"]:
            fields.append(_ball_field(gmsh, z, h, g["grading"]))
        fields = [f for f in fields if f is not None]
        if fields:
            fmin = gmsh.model.mesh.field.add("Min")
            gmsh.model.mesh.field.setNumbers(fmin, "FieldsList", fields)
            gmsh.model.mesh.field.setAsBackgroundMesh(fmin)
            gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
            gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.MeshSizeMin", min([h] + [x["mesh_size"] for x in g["holes"] + g["cracks"] + g["rectangles"] + g["polygons"] + g["refine"] if x["mesh_size"]]))
        gmsh.option.setNumber("Mesh.Algorithm", MESH_ALGORITHMS[g["mesh_algorithm"]])
        with _meshing_notices(scene.path):
            gmsh.model.mesh.generate(2)
        node_tags, coords, _ = gmsh.model.mesh.getNodes()
        node_tags = np.asarray(node_tags, dtype=np.int64)
        tag_to_idx = np.full(int(node_tags.max()) + 1 if len(node_tags) else 1, -1, dtype=np.int64)
        tag_to_idx[node_tags] = np.arange(len(node_tags), dtype=np.int64)
        points = coords.reshape(-1, 3)[:, :2].copy()
        tris, tri_mat = [], []
        for stag, mi in piece_mat.items():
            etypes, _, enodes = gmsh.model.mesh.getElements(2, stag)
            for et, en in zip(etypes, enodes):
                if et != 2:
                    raise SceneError(scene.path, "geometry", None, message=f"{scene.path}: gmsh produced non-triangle elements (type {et})")
                conn = tag_to_idx[np.asarray(en, dtype=np.int64)].reshape(-1, 3)
                tris.append(conn)
                tri_mat.append(np.full(len(conn), mi, dtype=np.int64))
    finally:
        gmsh.finalize()
    tris = np.vstack(tris)
    tri_mat = np.concatenate(tri_mat)
    used = np.unique(tris)
    remap = -np.ones(len(points), dtype=np.int64)
    remap[used] = np.arange(len(used))
    points, tris = points[used], remap[tris]
    tris = _orient_ccw(points, tris, strict=False, path=scene.path)
    return Mesh(points, tris, tri_mat, mats)


def _pieces_material(surfaces, out_map, piece_mat):
    """{surface tag: material index} after an OCC boolean operation on surfaces [(2, tag)], whose out_map lists the
    pieces each input became: every surface piece keeps the material of the surface it came from."""
    return {dt[1]: piece_mat[surfaces[i][1]] for i, pieces in enumerate(out_map[: len(surfaces)])
            for dt in pieces if dt[0] == 2}


def _curves_where(gmsh, test):
    """Tags of model curves whose parametric midpoint satisfies test(x, y)."""
    tags = []
    for dim, tag in gmsh.model.getEntities(1):
        lo, hi = gmsh.model.getParametrizationBounds(1, tag)
        x, y, _ = gmsh.model.getValue(1, tag, [0.5 * (lo[0] + hi[0])])
        if test(x, y):
            tags.append(tag)
    return tags


def _threshold(gmsh, curves, hs, h, grading):
    """Size hs on the curves growing linearly (slope `grading`) to h: Distance + Threshold fields."""
    d = gmsh.model.mesh.field.add("Distance")
    gmsh.model.mesh.field.setNumbers(d, "CurvesList", curves)
    gmsh.model.mesh.field.setNumber(d, "Sampling", 200)
    f = gmsh.model.mesh.field.add("Threshold")
    gmsh.model.mesh.field.setNumber(f, "InField", d)
    gmsh.model.mesh.field.setNumber(f, "SizeMin", hs)
    gmsh.model.mesh.field.setNumber(f, "SizeMax", h)
    gmsh.model.mesh.field.setNumber(f, "DistMin", 0.0)
    gmsh.model.mesh.field.setNumber(f, "DistMax", (h - hs) / grading)
    return f


def _refine_circle(gmsh, hole, h, grading):
    cx, cy, r = hole["center"][0], hole["center"][1], hole["radius"]
    curves = _curves_where(gmsh, lambda x, y: abs(math.hypot(x - cx, y - cy) - r) < 1e-6 * max(r, 1.0))
    return _threshold(gmsh, curves, hole["mesh_size"], h, grading) if curves else None


def _refine_segment(gmsh, crack, h, grading):
    a, b = np.asarray(crack["start"]), np.asarray(crack["end"])
    L = float(np.linalg.norm(b - a))
    tol = 1e-6 * L

    def on(x, y):
        return bool(_on_segment(np.array([[x, y]]), a, b, tol)[0])
    curves = _curves_where(gmsh, on)
    return _threshold(gmsh, curves, crack["mesh_size"], h, grading) if curves else None


def _ball_field(gmsh, disc, h, grading):
    """Size disc["mesh_size"] inside the disc (a gmsh Ball field), growing outside it with slope `grading` to h: a
    size field only, no curve, so no row of edges follows the rim."""
    f = gmsh.model.mesh.field.add("Ball")
    for k, v in (("VIn", disc["mesh_size"]), ("VOut", h), ("Radius", disc["radius"]),
                 ("XCenter", disc["center"][0]), ("YCenter", disc["center"][1]), ("ZCenter", 0.0),
                 ("Thickness", max(h - disc["mesh_size"], 0.0) / grading)):
        gmsh.model.mesh.field.setNumber(f, k, v)
    return f


def _box_field(gmsh, shape, h, grading):
    """Size shape["mesh_size"] inside the shape's bounding box (a gmsh Box field), growing outside it with slope
    `grading` to h, as around holes and cracks (without the transition layer the coarse mesh meets the fine one
    in fans of long triangles that stiffen the region next to it)."""
    if "corner" in shape:
        (x0, y0), (w, hh) = shape["corner"], shape["size"]
        x1, y1 = x0 + w, y0 + hh
    else:
        P = np.asarray(shape["points"])
        (x0, y0), (x1, y1) = P.min(axis=0), P.max(axis=0)
    f = gmsh.model.mesh.field.add("Box")
    for k, v in (("VIn", shape["mesh_size"]), ("VOut", h), ("XMin", x0), ("XMax", x1), ("YMin", y0), ("YMax", y1),
                 ("ZMin", -1.0), ("ZMax", 1.0), ("Thickness", max(h - shape["mesh_size"], 0.0) / grading)):
        gmsh.model.mesh.field.setNumber(f, k, v)
    return f


# --- mesh files ------------------------------------------------------------------------------------------
def _read_msh(scene, mats):
    import meshio

    g = scene["geometry"]
    path = g["mesh_file"] if os.path.isabs(g["mesh_file"]) else os.path.join(scene.base_dir, g["mesh_file"])
    try:
        m = meshio.read(path)
    except Exception as e:  # meshio raises many kinds; all mean "not a mesh we can read"
        raise SceneError(scene.path, "geometry.mesh_file", g["mesh_file"], f"a readable mesh file ({type(e).__name__}: {e})")
    points = np.asarray(m.points[:, :2], dtype=np.float64)
    tag_names = {int(v[0]): k for k, v in (m.field_data or {}).items()}
    phys = m.cell_data.get("gmsh:physical")
    tris, tri_mat, lines = [], [], {}
    for bi, block in enumerate(m.cells):
        tags = phys[bi] if phys is not None else np.zeros(len(block.data), dtype=int)
        if block.type == "triangle":
            tris.append(np.asarray(block.data, dtype=np.int64))
            mi = np.zeros(len(block.data), dtype=np.int64)
            for t in np.unique(tags):
                name = tag_names.get(int(t))
                if name is not None and name in mats:
                    mi[tags == t] = mats.index(name)
                elif name is not None and len(mats) > 1:
                    raise SceneError(scene.path, "geometry.mesh_file", g["mesh_file"],
                                     f"surface group '{name}' to be a material name from {mats}")
            tri_mat.append(mi)
        elif block.type == "line":
            for t in np.unique(tags):
                name = tag_names.get(int(t), f"line{int(t)}")
                lines.setdefault(name, []).append(np.asarray(block.data[tags == t], dtype=np.int64))
    if not tris:
        raise SceneError(scene.path, "geometry.mesh_file", g["mesh_file"], "a mesh with triangle cells")
    tris = np.vstack(tris)
    tri_mat = np.concatenate(tri_mat)
    used = np.unique(tris)
    remap = -np.ones(len(points), dtype=np.int64)
    remap[used] = np.arange(len(used))
    points, tris = points[used], remap[tris]
    tris = _orient_ccw(points, tris, strict=True, path=path)
    mesh = Mesh(points, tris, tri_mat, mats)
    # line groups: on the boundary they name boundaries, inside they are pre-set cracks
    bset = {tuple(sorted(e)) for e in _boundary_edge_pairs(tris)}
    for name, blocks in lines.items():
        e = remap[np.vstack(blocks)]
        if (e < 0).any():
            continue
        on_b = np.array([tuple(sorted(x)) in bset for x in e])
        if on_b.all():
            mesh.boundary_edges[name] = e
        else:
            mesh.crack_edges[name] = e[~on_b]
    mesh.boundary_edges["all"] = _boundary_edge_pairs(tris)
    return mesh


# --- quality ------------------------------------------------------------------------------------------------
def signed_areas(points, tris):
    """Signed triangle areas (nt,) m^2, positive for counter-clockwise."""
    p0, p1, p2 = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    return 0.5 * ((p1[:, 0] - p0[:, 0]) * (p2[:, 1] - p0[:, 1]) - (p2[:, 0] - p0[:, 0]) * (p1[:, 1] - p0[:, 1]))


def _orient_ccw(points, tris, strict, path):
    a = signed_areas(points, tris)
    if strict and (a > 0).any() and (a < 0).any():
        bad = int(np.argmin(a)) if (a < 0).sum() < (a > 0).sum() else int(np.argmax(a))
        raise SceneError(path, "mesh", None, message=f"{path}: inverted triangle {bad} (orientation differs from the rest of the mesh)")
    flip = a < 0
    tris = tris.copy()
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return tris


def min_angles_deg(points, tris):
    """Smallest interior angle of each triangle (nt,) degrees."""
    p = points[tris]
    ang = []
    for i in range(3):
        u = p[:, (i + 1) % 3] - p[:, i]
        v = p[:, (i + 2) % 3] - p[:, i]
        c = (u * v).sum(1) / np.maximum(np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1), 1e-300)
        ang.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    return np.min(ang, axis=0)


def edge_orientations_deg(points, tris, origin, direction, length, half_width):
    """Orientation (k,) deg in [-90, 90) of the mesh edges whose midpoints lie in the corridor that runs `length` m
    from `origin` (2,) m along the unit `direction` (2,), `half_width` m to each side, measured from `direction`.

    Fractures run along mesh edges, so a corridor whose edges keep to a few orientations (the rows of a frontal
    mesher's lattice) steers a fracture onto the row nearest its direction (docs/examples.md, Example 4).
    """
    e = all_edge_pairs(np.asarray(tris))
    p = np.asarray(points)[:, :2]
    d = np.asarray(direction, dtype=float)
    n = np.array([-d[1], d[0]])
    rel = 0.5 * (p[e[:, 0]] + p[e[:, 1]]) - np.asarray(origin, dtype=float)
    inside = (rel @ d >= 0.0) & (rel @ d <= length) & (np.abs(rel @ n) <= half_width)
    v = p[e[inside, 1]] - p[e[inside, 0]]
    return (np.degrees(np.arctan2(v @ n, v @ d)) + 90.0) % 180.0 - 90.0


def check_quality(mesh: Mesh, path, min_angle_limit=1.0):
    """Reject degenerate triangles (zero area or an angle below min_angle_limit degrees); record the minimum angle."""
    a = signed_areas(mesh.points, mesh.triangles)
    scale = np.ptp(mesh.points, axis=0).max() ** 2
    if (a <= 1e-14 * scale).any():
        bad = int(np.argmin(a))
        raise SceneError(path, "mesh", None, message=f"{path}: degenerate or inverted triangle {bad} (area {a[bad]:.3e} m^2)")
    ang = min_angles_deg(mesh.points, mesh.triangles)
    mesh.min_angle_deg = float(ang.min())
    if mesh.min_angle_deg < min_angle_limit:
        bad = int(np.argmin(ang))
        raise SceneError(path, "mesh", None,
                         message=f"{path}: degenerate triangle {bad}: minimum angle {mesh.min_angle_deg:.3g} deg < {min_angle_limit} deg")


# --- naming edges ------------------------------------------------------------------------------------------
def _half_edges(tris):
    """The three edges of every triangle (3 nt, 2), as its vertex pairs in order: all first edges, then seconds, thirds."""
    return np.vstack([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])


def pair_codes(pairs, base):
    """One int64 a base + b per row (a, b) of a (k, 2) array of integers below base: ordered as the rows are
    lexicographically."""
    return pairs[:, 0].astype(np.int64) * np.int64(base) + pairs[:, 1].astype(np.int64)


def unique_rows(pairs, return_inverse=False, return_counts=False):
    """np.unique(pairs, axis=0, ...) of a (k, 2) array of non-negative integers, the same arrays (rows in
    lexicographic order, of pairs' dtype; the inverse (k,)), through one int64 code a (max + 1) + b per row: numpy
    sorts rows as a structured view, some 4 s of a 400k-triangle set-up for three calls."""
    pairs = np.asarray(pairs)
    base = np.int64(pairs.max()) + 1 if pairs.size else np.int64(1)
    code = pair_codes(pairs, base)
    out = np.unique(code, return_inverse=return_inverse, return_counts=return_counts)
    codes = out[0] if isinstance(out, tuple) else out
    rows = np.column_stack([codes // base, codes % base]).astype(pairs.dtype, copy=False)
    return (rows,) + tuple(out[1:]) if isinstance(out, tuple) else rows


def _boundary_edge_pairs(tris):
    e = _half_edges(tris)
    key = np.sort(e, axis=1)
    _, inv, cnt = unique_rows(key, return_inverse=True, return_counts=True)
    return e[cnt[inv] == 1]


def all_edge_pairs(tris):
    """Every edge of the triangulation once, as sorted vertex pairs (k,2), in lexicographic order."""
    return unique_rows(np.sort(_half_edges(tris), axis=1))


def _on_segment(p, a, b, tol):
    a, b = np.asarray(a), np.asarray(b)
    d = b - a
    L = math.hypot(*d)
    t = ((p - a) @ d) / (L * L)
    dist = np.abs((p[:, 0] - a[0]) * d[1] - (p[:, 1] - a[1]) * d[0]) / L
    return (dist <= tol) & (t >= -tol / L) & (t <= 1 + tol / L)


def _name_edges(mesh: Mesh, scene):
    g = scene["geometry"]
    pts = mesh.points
    hmin = min([g["mesh_size"]] + [x["mesh_size"] for x in g["holes"] + g["cracks"] if x.get("mesh_size")])
    tol = 1e-6 * hmin
    bnd = _boundary_edge_pairs(mesh.triangles)
    allE = all_edge_pairs(mesh.triangles)
    mesh.boundary_edges["all"] = bnd

    def sel(edges, a, b):
        ok = _on_segment(pts[edges[:, 0]], a, b, tol) & _on_segment(pts[edges[:, 1]], a, b, tol)
        return edges[ok]

    single = len(g["rectangles"]) + len(g["polygons"]) == 1
    for r in g["rectangles"]:
        (x0, y0), (w, hh) = r["corner"], r["size"]
        sides = {"bottom": ((x0, y0), (x0 + w, y0)), "right": ((x0 + w, y0), (x0 + w, y0 + hh)),
                 "top": ((x0, y0 + hh), (x0 + w, y0 + hh)), "left": ((x0, y0), (x0, y0 + hh))}
        for side, (a, b) in sides.items():
            e = sel(bnd, a, b)
            mesh.boundary_edges[f"{r['name']}.{side}"] = e
            if single:
                mesh.boundary_edges[side] = e
    for p in g["polygons"]:
        P = p["points"]
        for i in range(len(P)):
            mesh.boundary_edges[f"{p['name']}.edge{i}"] = sel(bnd, P[i], P[(i + 1) % len(P)])
    for hl in g["holes"]:
        c = np.asarray(hl["center"])
        r0 = np.linalg.norm(pts[bnd[:, 0]] - c, axis=1)
        r1 = np.linalg.norm(pts[bnd[:, 1]] - c, axis=1)
        ok = (np.abs(r0 - hl["radius"]) < 1e-3 * hl["radius"] + tol) & (np.abs(r1 - hl["radius"]) < 1e-3 * hl["radius"] + tol)
        mesh.boundary_edges[hl["name"]] = bnd[ok]
    # `outer`: the boundary without the holes' walls (the rim of a disc with a borehole)
    walls = {tuple(sorted(e)) for h in g["holes"] for e in mesh.boundary_edges[h["name"]]}
    mesh.boundary_edges["outer"] = bnd[np.array([tuple(sorted(e)) not in walls for e in bnd], dtype=bool)]
    bset = {tuple(sorted(x)) for x in bnd}
    for c in g["cracks"]:
        e = sel(allE, c["start"], c["end"])
        e = np.array([x for x in e if tuple(x) not in bset], dtype=np.int64).reshape(-1, 2)
        if len(e) == 0:
            raise SceneError(scene.path, f"geometry.cracks[{c['name']}]", c["start"],
                             "a crack that follows mesh edges inside the domain (with structured = true it must lie on grid lines)")
        mesh.crack_edges[c["name"]] = e
    for b in scene["boundaries"]:
        x0, y0, x1, y1 = b["box"]
        inside = lambda q: (q[:, 0] >= x0 - tol) & (q[:, 0] <= x1 + tol) & (q[:, 1] >= y0 - tol) & (q[:, 1] <= y1 + tol)
        e = bnd[inside(pts[bnd[:, 0]]) & inside(pts[bnd[:, 1]])]
        if len(e) == 0:
            # a box around single vertices (a crack mouth, an injection point) names those vertices
            bv = np.unique(bnd)
            v = bv[inside(pts[bv])]
            if len(v) == 0:
                av = np.unique(mesh.triangles)
                v = av[inside(pts[av])]
            e = np.column_stack([v, v])
        if len(e) == 0:
            raise SceneError(scene.path, f"boundaries[{b['name']}].box", b["box"], "a box that contains at least one mesh vertex")
        mesh.boundary_edges[b["name"]] = e
    for sec in ("mechanical_bc", "hydraulic_bc"):
        for i, bc in enumerate(scene[sec]):
            name = bc["boundary"]
            if name in mesh.crack_edges:
                continue
            if name not in mesh.boundary_edges or len(mesh.boundary_edges[name]) == 0:
                raise SceneError(scene.path, f"{sec}[{i}].boundary", name, "a boundary name that matches at least one mesh edge")
