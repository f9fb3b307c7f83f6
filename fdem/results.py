"""Reading a run folder back: `fdem.load_run(DIR)` gives the summary, the history as NumPy time series, the
breakage events and the VTU frames by time, for post-processing and sweeps without re-running anything."""
from __future__ import annotations

import csv
import json
import os
import re

import numpy as np

from .errors import SceneError


class Run:
    """A run folder (docs/runs.md): `summary` (dict), `history` {column: (n_rows,) array} and `units` {column: unit},
    `events` {column: array},
    `status`, and `frame(kind, time)` for the VTU frame nearest a time."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        summary = os.path.join(self.path, "summary.json")
        if not os.path.isfile(summary):
            raise SceneError(path, "<run folder>", path, "a run folder with a summary.json (written by fdem run)")
        with open(summary) as f:
            self.summary = json.load(f)
        self.units = {}
        self.history = _read_columns(os.path.join(self.path, "history.csv"), units=self.units)
        self.events = _read_columns(os.path.join(self.path, "events.csv"), text=("mode",))

    def __repr__(self):
        n = len(next(iter(self.history.values()))) if self.history else 0
        return f"<fdem run {self.path}: {self.status}, {n} history rows, frames {self.frame_kinds()}>"

    @property
    def status(self):
        return self.summary.get("status")

    @property
    def time(self):
        """(n_rows,) s: the time of each history row."""
        return self.history["time"]

    def scene(self):
        """The resolved scene of the run (scene.resolved.toml), validated."""
        from .scene import load_scene
        return load_scene(os.path.join(self.path, "scene.resolved.toml"))

    def frame_kinds(self):
        return [k for k in ("solid", "cracks", "fluid") if os.path.exists(os.path.join(self.path, f"{k}.pvd"))]

    def frame_times(self, kind="solid"):
        """(n_frames,) s: the times of the frames of one kind ('solid', 'cracks' or 'fluid')."""
        return np.array([t for t, _ in self._pvd(kind)])

    def frame(self, kind="solid", time=None, index=-1):
        """The meshio.Mesh of the frame nearest `time` (s), or the frame at `index` (default the last)."""
        import meshio
        entries = self._pvd(kind)
        if not entries:
            raise SceneError(self.path, kind, None, f"frames of kind {kind!r} (this run has {self.frame_kinds()})")
        if time is not None:
            index = int(np.argmin(np.abs(np.array([t for t, _ in entries]) - time)))
        return meshio.read(os.path.join(self.path, entries[index][1]))

    def dataframe(self):
        """The history as a pandas DataFrame (pandas is not a dependency of fdem: install it to use this)."""
        import pandas as pd
        return pd.DataFrame(self.history)

    def _pvd(self, kind):
        path = os.path.join(self.path, f"{kind}.pvd")
        if not os.path.exists(path):
            return []
        with open(path) as f:
            text = f.read()
        return [(float(t), name) for t, name in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def _read_columns(path, text=(), units=None):
    """{column: array} of a CSV file with a header row (floats; NaN where a cell is empty); {} if there is none.
    A header `name [unit]` gives the column `name`, and its unit in `units`."""
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    if units is not None:
        for h in header:
            m = re.fullmatch(r"(.*) \[(.*)\]", h)
            if m:
                units[m.group(1)] = m.group(2)
    header = [re.sub(r" \[.*\]$", "", h) for h in header]
    out = {}
    for j, name in enumerate(header):
        col = [r[j] if j < len(r) else "" for r in body]
        out[name] = np.array(col) if name in text else np.array([float(x) if x != "" else np.nan for x in col])
    return out


def load_run(path) -> Run:
    """Read the run folder `path` (a finished, failed, interrupted or still running fdem run)."""
    return Run(path)
