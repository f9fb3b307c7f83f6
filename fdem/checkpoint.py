"""Checkpoints: the whole state of a Simulation in one NumPy .npz (no pickle), written atomically; restart from it.

Format (format_version 1, docs/runs.md): `meta` is a JSON string holding the format, fdem's version, the git commit
(and whether its tree was dirty), the step and time, the resolved scene (TOML), the run writer's position in its
files, and every scalar of the simulation and its effects; every array is stored under `<owner>.<attribute>`:
`sim.node_x`, `effect.cohesion.damage`, `mesh.points`, ... The mesh is stored too, so a restart never re-meshes
(gmsh need not give the same bits on another machine) and the resumed run steps exactly the arrays that stopped.

What is captured is decided by type, not by a list that can go stale: every ndarray attribute and every scalar
(bool, int, float, str, None) of the Simulation and of each effect, plus the lists an effect names in
`checkpoint_lists`; references to other objects (the scene, the mesh, the model, other effects) are rebuilt by
constructing the Simulation again, and an effect rebuilds its derived scratch in `after_restore(sim)`.
"""
from __future__ import annotations

import functools
import io
import json
import os

import numpy as np

from .errors import SceneError

FORMAT = "fdem-checkpoint"
FORMAT_VERSION = 1
# per-process timings: a resumed run measures its own
NOT_RESTORED = {"setup_s", "first_step_s", "stepping_s", "kernel_seconds"}
SCALARS = (bool, int, float, str, type(None), np.bool_, np.integer, np.floating)


@functools.lru_cache(maxsize=1)
def source_commit():
    """(commit, dirty) of the git checkout fdem is imported from, or (None, None) outside one; any changed tracked
    file counts as dirty."""
    from .provenance import git_commit
    return git_commit(ignore_docs=False)


def fdem_version():
    from . import __version__
    return __version__


def _owners(sim):
    yield "sim", sim
    for name, e in sim._effects.items():
        yield f"effect.{name}", e


def _plain(v):
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def capture(sim):
    """(arrays, scalars, lists): the state of `sim` and its effects, by owner.attribute."""
    arrays, scalars, lists = {}, {}, {}
    for owner, obj in _owners(sim):
        keep_lists = getattr(obj, "checkpoint_lists", ())
        for k, v in vars(obj).items():
            if k in NOT_RESTORED:
                continue
            key = f"{owner}.{k}"
            if isinstance(v, np.ndarray):
                if v.dtype == object:
                    raise TypeError(f"checkpoint: {key} is an object array (not storable without pickle)")
                arrays[key] = v
            elif isinstance(v, SCALARS):
                scalars[key] = _plain(v)
            elif k in keep_lists:
                lists[key] = [list(_plain(x) for x in item) if isinstance(item, tuple) else _plain(item) for item in v]
    return arrays, scalars, lists


def _mesh_arrays(mesh):
    a = {"mesh.points": mesh.points, "mesh.triangles": mesh.triangles, "mesh.tri_material": mesh.tri_material}
    for kind in ("boundary_edges", "crack_edges"):
        for i, (name, e) in enumerate(getattr(mesh, kind).items()):
            a[f"mesh.{kind}.{i}"] = e
    info = {"material_names": list(mesh.material_names), "min_angle_deg": float(mesh.min_angle_deg),
            "boundary_edges": list(mesh.boundary_edges), "crack_edges": list(mesh.crack_edges)}
    return a, info


def mesh_from(arrays, info):
    from .mesh import Mesh
    mesh = Mesh(points=arrays["mesh.points"], triangles=arrays["mesh.triangles"], tri_material=arrays["mesh.tri_material"],
                material_names=list(info["material_names"]), min_angle_deg=info["min_angle_deg"])
    for kind in ("boundary_edges", "crack_edges"):
        setattr(mesh, kind, {name: arrays[f"mesh.{kind}.{i}"] for i, name in enumerate(info[kind])})
    return mesh


def checkpoint_bytes(sim, writer_state=None, target_steps=None):
    """The .npz bytes of a checkpoint of `sim` (and of the run writer's position in its files)."""
    arrays, scalars, lists = capture(sim)
    marrays, minfo = _mesh_arrays(sim.mesh)
    commit, dirty = source_commit()
    meta = {"format": FORMAT, "format_version": FORMAT_VERSION, "fdem_version": fdem_version(), "commit": commit,
            "dirty": dirty, "step": sim.step_count, "time": sim.time, "target_steps": target_steps,
            "scene_path": os.path.abspath(sim.scene.path), "scene_toml": sim.scene.to_toml(),
            "threads": _threads(), "mesh": minfo, "scalars": scalars, "lists": lists, "writer": writer_state or {},
            "arrays": sorted(arrays)}
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps(meta)), **arrays, **marrays)
    return buf.getvalue()


def _threads():
    from numba import get_num_threads
    return get_num_threads()


def _read_raw(path, arrays=True):
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            arrays = {k: z[k] for k in z.files if k != "meta"} if arrays else None
    except (OSError, ValueError, KeyError, EOFError, json.JSONDecodeError) as e:
        raise SceneError(path, "<checkpoint>", None, message=f"{path}: not a readable fdem checkpoint ({type(e).__name__}: {e})")
    return meta, arrays


def read(path):
    """(meta, arrays) of a checkpoint file; a SceneError names the file when it is not one this fdem can read."""
    meta, arrays = _read_raw(path)
    if meta.get("format") != FORMAT or meta.get("format_version") != FORMAT_VERSION:
        raise SceneError(path, "<checkpoint>", None, message=f"{path}: checkpoint format {meta.get('format')!r} version "
                         f"{meta.get('format_version')!r}; this fdem reads {FORMAT!r} version {FORMAT_VERSION}")
    if meta.get("fdem_version") != fdem_version():
        raise SceneError(path, "<checkpoint>", None, message=f"{path}: written by fdem {meta.get('fdem_version')}, "
                         f"this is fdem {fdem_version()}; a checkpoint resumes only under the version that wrote it")
    return meta, arrays


def check_scene(path, meta, scene):
    """Refuse a checkpoint written by another scene, naming the first line of the resolved scenes that differs."""
    mine, theirs = scene.to_toml().splitlines(), meta["scene_toml"].splitlines()
    if mine == theirs:
        return
    for i, (a, b) in enumerate(zip(mine + [""] * len(theirs), theirs + [""] * len(mine))):
        if a != b:
            break
    raise SceneError(scene.path, "--resume", path, message=f"{path}: this checkpoint is of another scene (resolved "
                     f"scene line {i + 1}: the checkpoint has {b!r}, {scene.path} gives {a!r}); resume it with its own "
                     f"scene (fdem resume DIR) or start a new run with --overwrite")


def restore(sim, meta, arrays):
    """Put the checkpoint's state into `sim`, a Simulation freshly built from the same scene and mesh."""
    owners = dict(_owners(sim))

    def target(key):
        owner, attr = key.rsplit(".", 1)
        if owner not in owners:
            raise SceneError(sim.scene.path, "<checkpoint>", key, message=f"checkpoint holds {key} but this scene has "
                             f"no {owner} (another scene's checkpoint?)")
        return owners[owner], attr

    for key in meta["arrays"]:
        obj, attr = target(key)
        v = arrays[key]
        cur = getattr(obj, attr, None)
        if isinstance(cur, np.ndarray) and cur.shape == v.shape and cur.dtype == v.dtype and cur.flags.writeable:
            cur[...] = v          # in place: an array another object also holds stays shared
        else:
            setattr(obj, attr, v.copy())
    for key, v in meta["scalars"].items():
        obj, attr = target(key)
        setattr(obj, attr, v)
    for key, v in meta["lists"].items():
        obj, attr = target(key)
        setattr(obj, attr, [tuple(x) if isinstance(x, list) else x for x in v])
    for e in sim.effects:
        f = getattr(e, "after_restore", None)
        if f is not None:
            f(sim)
    return sim


def list_checkpoints(out):
    """The checkpoint files of a run folder, oldest first."""
    d = os.path.join(out, "checkpoints")
    if not os.path.isdir(d):
        return []
    return [os.path.join(d, f) for f in sorted(os.listdir(d)) if f.startswith("step_") and f.endswith(".npz")]


def newest_checkpoint(out):
    """The newest checkpoint that reads whole (a kill during a rename cannot leave a partial one, but a copied folder
    can); its format and version are checked when it is read for the resume."""
    for path in reversed(list_checkpoints(out)):
        try:
            _read_raw(path, arrays=False)
        except SceneError:
            continue
        return path
    return None


def simulation_from(path, scene=None):
    """A Simulation at the state of checkpoint `path`: built from the checkpoint's scene (or `scene`, which must
    resolve to the same) and its stored mesh. Returns (sim, meta)."""
    import tomllib

    from .scene import parse_scene
    from .simulation import Simulation
    meta, arrays = read(path)
    if scene is None:
        scene = parse_scene(tomllib.loads(meta["scene_toml"]), meta["scene_path"])
    check_scene(path, meta, scene)
    sim = Simulation(scene, mesh=mesh_from(arrays, meta["mesh"]))
    return restore(sim, meta, arrays), meta
