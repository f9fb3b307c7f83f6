"""A size and memory estimate of a scene before anything is meshed or allocated, and the refusal that uses it.

The triangle count of a gmsh mesh is estimated from the area and the local target size: a mesh of edge h holds
about 2.31 triangles per h^2 of area (equilateral triangles of area sqrt(3)/4 h^2), and each refined feature (a
hole, crack, shape or refine disc with its own mesh_size) adds the triangles of its graded zone, where the size grows
from the feature's to the background's at `geometry.grading` per unit distance. Overlapping zones are counted twice,
so the estimate errs high; it is a guard against runs 10-1000x too large, not a prediction (docs/runs.md).
"""
from __future__ import annotations

import logging
import math
import re

from .errors import SceneError

TRIANGLES_PER_H2 = 4.0 / math.sqrt(3.0)       # 2.31: equilateral triangles of edge h per unit area
# peak resident memory of a run: a fixed part (Python, NumPy, the compiled kernels) and a part per triangle. Measured
# on Example 3 (jointed, fluid-filled, in contact) by scripts/measure_memory.py: 272 MiB at 3,235 triangles, and a
# slope of 1.65-1.88 kB per triangle from 3k to 165k (docs/runs.md). The estimate takes about twice the slope, for
# the contact pair lists of a fragmenting scene (several pairs per triangle) and gmsh's own arrays while it meshes.
BASE_BYTES = 300 * 2 ** 20
BYTES_PER_TRIANGLE = 4000
GMSH_TRIANGLES_PER_S = 2.0e5                  # order of gmsh's 2D meshing speed, for the notice before a long mesh
NOTICE_TRIANGLES = 300_000


def _shape_area(s):
    if "corner" in s:
        return abs(s["size"][0] * s["size"][1])
    p = s["points"]
    return 0.5 * abs(sum(p[i][0] * p[i - 1][1] - p[i - 1][0] * p[i][1] for i in range(len(p))))


def _perimeter(s):
    p = [(s["corner"][0], s["corner"][1]), (s["corner"][0] + s["size"][0], s["corner"][1]),
         (s["corner"][0] + s["size"][0], s["corner"][1] + s["size"][1]), (s["corner"][0], s["corner"][1] + s["size"][1])] \
        if "corner" in s else s["points"]
    return sum(math.dist(p[i], p[i - 1]) for i in range(len(p)))


def _disc_zone(R, hs, h, g, inside):
    """Triangles of a disc of radius R at size hs (if `inside` is meshed) and of its graded annulus, in excess of
    the background size h over the same area."""
    if hs >= h:
        return 0.0
    D = (h - hs) / g
    ring = (2.0 * math.pi / g) * ((R - hs / g) * (1.0 / hs - 1.0 / h) + math.log(h / hs) / g)
    n = ring - math.pi * ((R + D) ** 2 - R ** 2) / h ** 2
    if inside:
        n += math.pi * R ** 2 * (1.0 / hs ** 2 - 1.0 / h ** 2)
    return TRIANGLES_PER_H2 * max(n, 0.0)


def _strip_zone(L, hs, h, g):
    """Triangles of the graded strip on both sides of a segment of length L at size hs, in excess of size h."""
    if hs >= h:
        return 0.0
    D = (h - hs) / g
    return TRIANGLES_PER_H2 * max(2.0 * L * ((1.0 / g) * (1.0 / hs - 1.0 / h) - D / h ** 2), 0.0)


def estimate_triangles(scene):
    """Estimated triangle count of the scene's mesh, or None for a mesh file (its size is the file's)."""
    parts = triangle_parts(scene)
    return None if parts is None else sum(parts.values())


def triangle_parts(scene):
    """{scene key: estimated triangles it adds}: the background (geometry.mesh_size or geometry.grid) and each
    refined feature's graded zone; None for a mesh file."""
    g = scene["geometry"]
    if g["mesh_file"]:
        return None
    shapes = g["rectangles"] + g["polygons"]
    if g["structured"]:
        if g["grid"]:
            return {"geometry.grid": 2.0 * g["grid"][0] * g["grid"][1]}
        w, hgt = shapes[0]["size"]
        return {"geometry.mesh_size": 2.0 * math.ceil(w / g["mesh_size"]) * math.ceil(hgt / g["mesh_size"])}
    h, grading = g["mesh_size"], g["grading"]
    area = sum(_shape_area(s) for s in shapes) - sum(math.pi * z["radius"] ** 2 for z in g["holes"])
    parts = {"geometry.mesh_size": TRIANGLES_PER_H2 * max(area, 0.0) / h ** 2}
    for kind in ("rectangles", "polygons"):
        for i, s in enumerate(g[kind]):
            if s.get("mesh_size"):
                # the shape at its size, and the graded zone outside its outline (one side of a strip)
                parts[f"geometry.{kind}[{i}].mesh_size"] = TRIANGLES_PER_H2 * _shape_area(s) * \
                    max(1.0 / s["mesh_size"] ** 2 - 1.0 / h ** 2, 0.0) + \
                    _strip_zone(0.5 * _perimeter(s), s["mesh_size"], h, grading)
    for i, z in enumerate(g["holes"]):
        parts[f"geometry.holes[{i}].mesh_size"] = _disc_zone(z["radius"], z["mesh_size"] or h, h, grading, inside=False)
    for i, z in enumerate(g["refine"]):
        parts[f"geometry.refine[{i}].mesh_size"] = _disc_zone(z["radius"], z["mesh_size"], h, grading, inside=True)
    for i, c in enumerate(g["cracks"]):
        parts[f"geometry.cracks[{i}].mesh_size"] = _strip_zone(math.dist(c["start"], c["end"]), c["mesh_size"] or h, h, grading)
    return parts


def available_memory():
    """Bytes this process may still use: the smaller of MemAvailable and the cgroup's limit less its usage."""
    avail = None
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    avail = int(line.split()[1]) * 1024
    except OSError:
        pass
    for limit_file, usage_file in (("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
                                   ("/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes")):
        try:
            with open(limit_file) as f:
                lim = f.read().strip()
            with open(usage_file) as f:
                use = int(f.read().strip())
            if lim != "max" and int(lim) < 2 ** 60:
                free = int(lim) - use
                avail = free if avail is None else min(avail, free)
            break
        except (OSError, ValueError):
            continue
    return avail


def parse_memory(text, key="--max-memory"):
    """Bytes from '4G', '500M', '1.5GB', '2e9'; a SceneError names the option otherwise."""
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([kKmMgGtT]?)(i?[bB])?\s*", str(text))
    if not m:
        raise SceneError("<command line>", key, text, "a size such as 4G, 500M or 2e9 (bytes)")
    v = float(m.group(1)) * {"": 1, "k": 2 ** 10, "m": 2 ** 20, "g": 2 ** 30, "t": 2 ** 40}[m.group(2).lower()]
    if not v > 0:
        raise SceneError("<command line>", key, text, "a positive size")
    return v


def size_estimate(scene):
    """{triangles, memory_bytes, meshing_s, largest_part}: the estimate before meshing (None for a mesh file)."""
    parts = triangle_parts(scene)
    n = None if parts is None else sum(parts.values())
    return {"triangles": n, "memory_bytes": None if n is None else BASE_BYTES + n * BYTES_PER_TRIANGLE,
            "meshing_s": None if n is None else n / GMSH_TRIANGLES_PER_S,
            "largest_part": None if parts is None else max(parts, key=parts.get)}


def _value_at(scene, key):
    v = scene.data
    for part in key.replace("]", "").replace("[", ".").split("."):
        v = v[int(part)] if part.isdigit() else v[part]
    return v


def check_size(scene, max_memory=None):
    """Refuse (SceneError, exit 2) a scene whose estimated memory exceeds `max_memory` (bytes or '4G'; default the
    memory available), before meshing; print a notice before a long mesh. Returns the estimate."""
    est = size_estimate(scene)
    n = est["triangles"]
    if n is None:
        return est
    limit = parse_memory(max_memory) if isinstance(max_memory, str) else max_memory
    source = "--max-memory" if limit is not None else "the memory available"
    if limit is None:
        limit = available_memory()
    if limit is not None and est["memory_bytes"] > limit:
        key = est["largest_part"]
        raise SceneError(scene.path, key, None,
                         message=f"{scene.path}: key '{key}' = {_value_at(scene, key)!r}: the mesh would hold about "
                                 f"{n:.3g} triangles (most from {key}) and need about {est['memory_bytes'] / 2 ** 30:.3g} "
                                 f"GiB, more than {source} ({limit / 2 ** 30:.3g} GiB); expected a coarser size")
    if n > NOTICE_TRIANGLES:
        logging.getLogger("fdem").info(f"meshing about {n:.3g} triangles (about {est['meshing_s']:.0f} s)")
    return est
