"""A seeded scene fuzzer: mutants of the shipped examples, each run from the command line's entry point, must end
with exit 0, 2 (bad input, named), 3 (numerical trouble, diagnosed) or 4 (a file error), never a traceback or exit 1.

    python -m fdem.fuzz --n 1000 --seed 0 [--examples DIR] [--keep DIR]

Mutations (one to three per mutant, docs/runs.md): a value of another type; a number scaled by 1e-300 ... 1e300,
negated, zeroed, inf or nan; an integer of 1e20 or -1; a key removed (any depth, whole sections too); an unknown key
added; geometry extremes (a coordinate far out, a crack of zero or 1e-13 length, a radius beyond the domain, a
mesh_size of 1e-9 or negative); a table entry duplicated; and, for one mutant in eight, the file's bytes damaged
(a byte that is not UTF-8, UTF-16, truncation, a random byte). Each mutant runs a few steps under a memory cap, so
a mutant that asks for a huge mesh is refused by the size estimate rather than run.
"""
from __future__ import annotations

import argparse
import contextlib
import copy
import io
import json
import math
import os
import random
import re
import sys
import tempfile
import tomllib

ACCEPTED = {0, 2, 3, 4}
BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def toml_text(data):
    """A TOML document for a dict of TOML values (every table inline, so any mutated shape stays writable)."""
    return "".join(f"{_key(k)} = {_value(v)}\n" for k, v in data.items())


def _key(k):
    return k if BARE_KEY.match(k) else json.dumps(k)


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else ("-inf" if v == -math.inf else repr(v)))
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def _paths(d, prefix=()):
    """Every (path, value) below d: dict keys and list indices."""
    items = d.items() if isinstance(d, dict) else enumerate(d)
    for k, v in items:
        p = prefix + (k,)
        yield p, v
        if isinstance(v, (dict, list)):
            yield from _paths(v, p)


def _parent(d, path):
    for k in path[:-1]:
        d = d[k]
    return d


OTHER_TYPES = ["x", True, 7, -3, 0.0, [], {}, [1.0, 2.0], {"a": 1}, "auto", [[0.0, 0.0]], "left"]
SCALES = [1e-300, 1e-40, 1e-20, 1e-8, 1e-3, 1e3, 1e8, 1e20, 1e40, 1e300]


def mutate(data, rng):
    """Apply one random mutation to data (in place); return its description."""
    paths = list(_paths(data))
    op = rng.choice(["type", "number", "number", "number", "int", "delete", "add", "geometry", "geometry", "duplicate"])
    if op == "type" and paths:
        p, _ = rng.choice(paths)
        _parent(data, p)[p[-1]] = copy.deepcopy(rng.choice(OTHER_TYPES))
        return f"type {p}"
    nums = [(p, v) for p, v in paths if isinstance(v, (int, float)) and not isinstance(v, bool)]
    if op == "number" and nums:
        p, v = rng.choice(nums)
        how = rng.choice(["scale", "scale", "negate", "zero", "inf", "nan"])
        new = {"scale": float(v) * rng.choice(SCALES) if v else rng.choice(SCALES), "negate": -v, "zero": 0 * v,
               "inf": math.inf, "nan": math.nan}[how]
        _parent(data, p)[p[-1]] = new
        return f"number {how} {p}"
    ints = [(p, v) for p, v in nums if isinstance(v, int)]
    if op == "int" and ints:
        p, v = rng.choice(ints)
        _parent(data, p)[p[-1]] = rng.choice([10 ** 20, -1, 0, 2 ** 31, 10 ** 9])
        return f"int {p}"
    if op == "delete" and paths:
        p, _ = rng.choice(paths)
        parent = _parent(data, p)
        del parent[p[-1]]
        return f"delete {p}"
    if op == "add":
        tables = [()] + [p for p, v in paths if isinstance(v, dict)]
        p = rng.choice(tables)
        t = data if not p else _parent(data, p)[p[-1]]
        t[rng.choice(["colour", "mesh_sise", "unknown", "rate_per_step"])] = rng.choice([1.0, "x", [1, 2]])
        return f"add {p}"
    g = data.get("geometry")
    if op == "geometry" and isinstance(g, dict):
        kinds = [k for k in ("rectangles", "polygons", "holes", "cracks", "refine") if isinstance(g.get(k), list) and g[k]]
        if not kinds or rng.random() < 0.2:
            g["mesh_size"] = rng.choice([1e-9, -0.1, 1e6, 1e-4, 0.0])
            return "geometry mesh_size"
        kind = rng.choice(kinds)
        item = rng.choice(g[kind])
        if not isinstance(item, dict):
            return "geometry (not a table)"
        how = rng.choice(["far", "collapse", "tiny", "radius", "mesh_size", "swap"])
        if how == "far":
            for k in ("corner", "center", "start", "end", "size"):
                if isinstance(item.get(k), list) and item[k]:
                    item[k][rng.randrange(len(item[k]))] = rng.choice([1e300, -1e300, 1e9, 1e-300])
        elif how == "collapse" and "start" in item:
            item["end"] = copy.deepcopy(item["start"])
        elif how == "tiny" and isinstance(item.get("start"), list) and len(item["start"]) == 2:
            try:
                item["end"] = [item["start"][0] + 1e-13, item["start"][1]]
            except TypeError:
                pass
        elif how == "radius":
            item["radius"] = rng.choice([1e3, -1.0, 0.0, 1e-12])
        elif how == "mesh_size":
            item["mesh_size"] = rng.choice([-0.01, 1e-9, 0.0, 1e3])
        elif how == "swap" and "size" in item:
            item["size"] = [-1.0, 1.0]
        return f"geometry {how} {kind}"
    lists = [(p, v) for p, v in paths if isinstance(v, list) and v and isinstance(v[0], dict)]
    if op == "duplicate" and lists:
        p, v = rng.choice(lists)
        v.append(copy.deepcopy(rng.choice(v)))
        return f"duplicate {p}"
    return "none"


def damage_bytes(text, rng):
    raw = text.encode("utf-8")
    how = rng.choice(["latin1", "utf16", "truncate", "byte"])
    if how == "latin1":
        i = rng.randrange(len(raw))
        raw = raw[:i] + b"\xb0\xff" + raw[i:]
    elif how == "utf16":
        raw = text.encode("utf-16")
    elif how == "truncate":
        raw = raw[: rng.randrange(len(raw))]
    else:
        i = rng.randrange(len(raw))
        raw = raw[:i] + bytes([rng.randrange(256)]) + raw[i + 1:]
    return raw, f"bytes {how}"


def mutants(examples, n, seed):
    """Yield (example, description, bytes) for n mutants of the example scenes, reproducibly from seed."""
    rng = random.Random(seed)
    bases = []
    for path in examples:
        with open(path, "rb") as f:
            data = tomllib.load(f)
        data.setdefault("output", {})["pictures"] = False      # the pictures are tested elsewhere; they cost seconds
        bases.append((path, data))
    for _ in range(n):
        path, base = rng.choice(bases)
        data = copy.deepcopy(base)
        what = [mutate(data, rng) for _ in range(rng.choice([1, 1, 2, 3]))]
        text = toml_text(data)
        if rng.random() < 0.125:
            raw, how = damage_bytes(text, rng)
            what.append(how)
        else:
            raw = text.encode("utf-8")
        yield path, "; ".join(what), raw


def run_one(scene_path, out_dir, steps=3, max_memory="1G"):
    """(exit code, output) of `fdem run` on a scene, in this process, with nothing escaping."""
    from .cli import main
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        try:
            rc = main(["run", scene_path, "--out", out_dir, "--steps", str(steps), "--max-memory", max_memory])
        except BaseException as e:       # noqa: BLE001 - anything escaping the entry point is what we look for
            import traceback
            traceback.print_exc(file=buf)
            rc = f"escaped {type(e).__name__}"
    return rc, buf.getvalue()


def fuzz(examples, n, seed, keep=None, steps=3, progress=False):
    """Run n mutants; return (counts by exit code, failures [(example, mutation, rc, output tail)])."""
    counts, failures = {}, []
    with tempfile.TemporaryDirectory(prefix="fdem-fuzz-") as tmp:
        for i, (path, what, raw) in enumerate(mutants(examples, n, seed)):
            scene = os.path.join(os.path.dirname(path), f".fuzz_{os.getpid()}_{i}.toml")
            with open(scene, "wb") as f:       # beside the example, so relative mesh files resolve as they do there
                f.write(raw)
            try:
                rc, out = run_one(scene, os.path.join(tmp, f"run{i}"), steps=steps)
            finally:
                if keep is None:
                    os.unlink(scene)
                else:
                    os.makedirs(keep, exist_ok=True)
                    os.replace(scene, os.path.join(keep, f"mutant_{i:04d}.toml"))
            counts[rc] = counts.get(rc, 0) + 1
            if rc not in ACCEPTED or "Traceback" in out:
                failures.append((os.path.basename(path), what, rc, out[-2000:]))
            if progress and (i + 1) % max(1, n // 20) == 0:
                print(f"fuzz: {i + 1}/{n} mutants, exit codes {counts}", file=sys.__stderr__, flush=True)
    return counts, failures


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m fdem.fuzz", description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--examples", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples"))
    ap.add_argument("--keep", default=None, help="keep every mutant's scene file in this folder")
    ap.add_argument("--steps", type=int, default=20, help="steps each mutant runs")
    args = ap.parse_args(argv)
    examples = sorted(os.path.join(args.examples, f) for f in os.listdir(args.examples) if f.endswith(".toml"))
    counts, failures = fuzz(examples, args.n, args.seed, args.keep, steps=args.steps, progress=True)
    print(f"fuzz: {args.n} mutants of {len(examples)} examples (seed {args.seed}): exit codes {counts}")
    for ex, what, rc, out in failures:
        print(f"\n--- {ex}: {what}: exit {rc}\n{out}")
    print(f"fuzz: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
