"""`fdem examples DIR`: copy the shipped example scenes and scripts into a folder of the user's own.

The examples live in the repository's examples/ folder; a wheel carries the same files as package data under
fdem/_examples (setup.py copies them at build time), so an installed fdem without the source tree has them too.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

# what an example folder holds: scenes, their meshes and the Python scripts (nothing built or run)
SUFFIXES = (".toml", ".py", ".msh", ".geo", ".md")


def examples_source() -> Path:
    """The folder the examples are copied from: the package's own copy (a wheel), else the source tree's."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "_examples", here.parent / "examples"):
        if candidate.is_dir() and any(candidate.glob("*.toml")):
            return candidate
    raise FileNotFoundError(f"no examples in {here / '_examples'} or {here.parent / 'examples'} "
                            "(this installation carries none)")


def example_files(source: Path | None = None) -> list[Path]:
    """Every example file, relative to the examples folder, in a stable order."""
    source = source or examples_source()
    return sorted(p.relative_to(source) for p in source.rglob("*")
                  if p.is_file() and p.suffix in SUFFIXES and "__pycache__" not in p.parts)


def copy_examples(dest, overwrite: bool = False) -> list[Path]:
    """Copy every example into dest (created if missing); refuse to replace an existing file unless overwrite.
    Returns the files written, as paths under dest."""
    from .errors import SceneError
    from .runfolder import RunFolderError
    source = examples_source()
    dest = Path(dest)
    files = example_files(source)
    if dest.exists() and not dest.is_dir():
        raise RunFolderError(dest, "not a folder")
    clashes = [f for f in files if (dest / f).exists()]
    if clashes and not overwrite:
        raise SceneError("<command line>", "DIR", str(dest),
                         message=f"{dest}: already holds {len(clashes)} of the example files (e.g. {clashes[0]}); "
                                 "pass --overwrite to replace them, or give another folder")
    written = []
    for f in files:
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(target.name + ".part")
        shutil.copyfile(source / f, tmp)
        os.replace(tmp, target)
        written.append(target)
    return written
