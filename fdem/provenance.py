"""Where a recorded number came from: the commit (and whether the code differed from it), the machine's CPU model and
cores, the command and the date. `fdem bench` and every script that writes numbers for the docs record this beside
them."""
from __future__ import annotations

import datetime
import os
import platform
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpu_model() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> str:
    return f"{cpu_model()}, {os.cpu_count()} cores"


def git_commit(ignore_docs: bool = True) -> tuple[str | None, bool | None]:
    """(commit, dirty) of the git checkout fdem is imported from, or (None, None) outside one. dirty: whether a
    tracked file differs from the commit; with ignore_docs, a file outside docs/ (which the scripts write into), so
    that what decides results is judged. Take it when a run starts."""
    status = ["git", "status", "--porcelain", "--untracked-files=no"] + (["--", ".", ":!docs"] if ignore_docs else [])
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, timeout=10)
        if commit.returncode != 0:
            return None, None
        dirty = subprocess.run(status, cwd=ROOT, capture_output=True, text=True, timeout=10)
        return commit.stdout.strip(), bool(dirty.stdout.strip())
    except (OSError, subprocess.SubprocessError):
        return None, None


def record(command: str) -> dict:
    """The provenance fields of a record, taken now (at the start of the run)."""
    commit, dirty = git_commit()
    return {"command": command, "commit": commit, "dirty": dirty, "machine": machine(),
            "date": datetime.datetime.now().isoformat(timespec="seconds")}


def versions() -> dict:
    """The versions of the software a result depends on (None for what is not installed)."""
    import importlib.metadata as md
    import platform as pf
    out = {"python": pf.python_version()}
    for name in ("fdem", "numpy", "numba", "scipy", "gmsh", "fenics-dolfinx", "petsc4py"):
        try:
            out[name] = md.version(name)
        except md.PackageNotFoundError:
            out[name] = None
    if out["fenics-dolfinx"] is None:       # Debian's dolfinx has no distribution metadata
        try:
            import dolfinx
            out["fenics-dolfinx"] = dolfinx.__version__
        except ImportError:
            pass
    if out["petsc4py"] is None:
        try:
            import petsc4py
            out["petsc4py"] = petsc4py.__version__
        except ImportError:
            pass
    return out


_RUN = None


def run_record() -> dict:
    """commit, dirty, machine and versions of this process, computed once (a report task's provenance)."""
    global _RUN
    if _RUN is None:
        commit, dirty = git_commit()
        _RUN = {"commit": commit, "dirty": dirty, "machine": machine(), "versions": versions()}
    return dict(_RUN)
