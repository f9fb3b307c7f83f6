"""Run folders that cannot lose data: claim (refuse, overwrite or resume), a lock naming the running pid, and
atomic writes (a temporary name in the same folder, then a rename), so no reader ever sees a half-written file.

Exit-code contract (docs/runs.md): a folder problem the user can fix (another run's results, a live lock) is
bad input (SceneError, exit 2); an operating-system refusal (read-only, not a folder, disk full) is a RunFolderError
(exit 4) naming the path and the OS reason.
"""
from __future__ import annotations

import errno
import json
import os
import shutil

from .errors import SceneError

LOCK_NAME = ".fdem.lock"
# files whose presence marks a folder as a run folder (what --overwrite may clear)
RUN_MARKERS = ("summary.json", "scene.resolved.toml", LOCK_NAME, "checkpoints")


class RunFolderError(Exception):
    """An operating-system error on a run folder's file: `path` and the OS `reason` (exit code 4)."""

    def __init__(self, path, reason):
        self.path, self.reason = str(path), reason
        super().__init__(f"{path}: {reason}")


def file_error(e: OSError, fallback_path=""):
    """A RunFolderError from an OSError: the path it names and its OS reason in words."""
    path = e.filename or fallback_path
    reason = e.strerror or (errno.errorcode.get(e.errno, "") if e.errno else "") or str(e)
    return RunFolderError(path, reason)


def atomic_write_bytes(path, data: bytes):
    """Write `data` to `path` through a temporary name and a rename (the old file stays until the new one is whole)."""
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_text(path, text: str):
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path, obj, default=None):
    atomic_write_text(path, json.dumps(obj, indent=2, default=default))


def is_run_folder(out):
    return any(os.path.exists(os.path.join(out, m)) for m in RUN_MARKERS)


def check_folder(out, mode, scene_file="<command line>"):
    """Refuse an --out that cannot take this run, before any work is done. mode: 'new', 'overwrite' or 'resume'."""
    if os.path.exists(out) and not os.path.isdir(out):
        raise RunFolderError(out, "exists and is not a folder")
    holder = lock_holder(out)
    if holder is not None:
        raise SceneError(scene_file, "--out", out, message=f"{out}: another fdem run (pid {holder}) is writing into this "
                         f"folder (lock {os.path.join(out, LOCK_NAME)}); wait for it, or choose another --out")
    if mode == "resume":
        return
    if os.path.isdir(out) and os.listdir(out):
        if mode == "overwrite" and is_run_folder(out):
            return
        what = "another run's results" if is_run_folder(out) else "files that are not an fdem run (not cleared, even with --overwrite)"
        hint = "--overwrite to replace it, --resume to continue it, or another --out" if is_run_folder(out) else "an empty or new --out"
        raise SceneError(scene_file, "--out", out, message=f"{out}: the folder holds {what}; use {hint}")


def lock_holder(out):
    """The pid named by a live lock in `out`, or None (no lock, or its process is gone: a stale lock after kill -9)."""
    path = os.path.join(out, LOCK_NAME)
    try:
        with open(path) as f:
            pid = int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    if pid == os.getpid():
        return None
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return None
    except PermissionError:
        return pid
    return pid


class RunFolder:
    """A claimed run folder: created (or cleared with overwrite), locked to this pid until `release()`."""

    def __init__(self, out, mode="new", scene_file="<command line>"):
        self.out = os.path.abspath(out)
        self.locked = False
        check_folder(self.out, mode, scene_file)
        try:
            if mode == "overwrite" and os.path.isdir(self.out):
                for name in os.listdir(self.out):
                    p = os.path.join(self.out, name)
                    shutil.rmtree(p) if os.path.isdir(p) and not os.path.islink(p) else os.unlink(p)
            os.makedirs(os.path.join(self.out, "frames"), exist_ok=True)
            self._lock()
        except OSError as e:
            raise file_error(e, self.out) from None

    def _lock(self):
        path = os.path.join(self.out, LOCK_NAME)
        for _ in range(2):
            try:
                fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                holder = lock_holder(self.out)
                if holder is not None:
                    raise SceneError("<command line>", "--out", self.out,
                                     message=f"{self.out}: another fdem run (pid {holder}) holds this folder") from None
                os.unlink(path)      # stale: its process is gone
                continue
            with os.fdopen(fd, "w") as f:
                f.write(f"{os.getpid()}\n")
            self.locked = True
            return

    def release(self):
        if self.locked:
            try:
                os.unlink(os.path.join(self.out, LOCK_NAME))
            except OSError:
                pass
            self.locked = False
