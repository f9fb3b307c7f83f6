"""The verification catalogue: one module per case.

Each case module defines
    NAME, TITLE       identifiers and a one-line title;
    ABOUT             a markdown paragraph: the problem, the reference and what is compared;
    TOLERANCE         {quantity: bound on |relative or absolute error|} at the target resolutions;
    REASON            {quantity: why that bound};
    tasks(quick)      a list of task dicts {"method", "resolution", "h", "target", ...}, each independent;
    run(task)         -> {"error": {quantity: value}, "wall_s", "steps", "elements", ...} (plain data only);
and optionally figure(records, path) for a case-specific picture, and QUICK = False for a case that
`--quick` skips (the report then says so; it is never silently missing).

A task runs in a fresh worker process (Dask), so run() builds everything it needs from the task dict.
"""
import importlib

CASES = ["example1_dam", "example2_crack", "example3_network", "example4_model1", "example4_model2", "sneddon",
         "lame_borehole", "notched_borehole", "joint_energy", "wave_speed", "block_stiffness", "brazilian_disc", "kgd_toughness", "griffith_volume", "griffith_size_effect", "kgd_size_effect",
         "kgd_viscosity",
         "terzaghi", "mandel", "permeable_borehole", "kgd_leakoff", "kgd_permeable", "borehole_breakdown"]


# built and tested, not yet in CASES (none today): a case waits here while its runs are made
PENDING = []


def load(name):
    if name not in CASES and name not in PENDING:
        raise KeyError(name)
    return importlib.import_module(f"verification.cases.{name}")


def fdem_record(sim, error, **extra):
    """The common record of one FDEM run: error, stepping wall time (JIT apart), steps, elements, ns/element-step and,
    for a solid, the largest energy_balance_error of the rows the run monitored (Simulation.energy_balance_largest)."""
    steps = max(sim.step_count, 1)
    elements = sim.elements()
    rec = {"error": {k: float(v) for k, v in error.items()}, "wall_s": float(sim.stepping_s), "steps": int(sim.step_count),
           "elements": int(elements),
           "ns_per_element_step": float(sim.stepping_s / max(steps - 1, 1) / max(elements, 1) * 1e9) if sim.step_count > 1 else None}
    if sim.solid:
        rec["energy_balance_largest"] = float(sim.energy_balance_largest)
    rec.update(extra)
    return rec


def example_scene(file, changes):
    """examples/FILE with the changes (dotted keys, Scene.with_changes), validated as a file would be."""
    import os
    from fdem.scene import load_scene
    return load_scene(os.path.join(os.path.dirname(__file__), "..", "..", "examples", file)).with_changes(changes)


def run_to_times(sim, times, sample):
    """Step sim to the first step at or past each of the times (s), calling sample(sim) there: (samples, times
    reached)."""
    import math
    out, reached = [], []
    for t in times:
        sim.run(steps=max(int(math.ceil((t - sim.time) / sim.dt - 1e-9)), 0))
        out.append(sample(sim))
        reached.append(sim.time)
    return out, reached


# -- long runs that an interrupted report resumes -------------------------------------------------------------------
CHECKPOINT_S = 600.0     # s of wall time between the checkpoints of a long run
_task = {"folder": None, "t0": None, "previous_s": 0.0}    # the task this process runs (verification.report.execute)


def set_task_folder(folder):
    """(verification.report.execute) The folder of the task this process now runs (None: no checkpoints)."""
    import time
    _task.update(folder=folder, t0=time.perf_counter(), previous_s=0.0)


def resumed_wall_s():
    """(verification.report.execute) The wall time, s, that the task's interrupted earlier runs spent (0 unless it
    resumed from a checkpoint)."""
    return _task["previous_s"]


class Resumable:
    """A long FDEM run that an interrupted report (a session's end, a killed worker) resumes instead of starting it
    again. Every CHECKPOINT_S of wall time, at one of its samples, the sampler calls save_if_due: the simulation (an
    fdem checkpoint: every array, so the resumed run steps exactly the arrays that stopped) and the sampler's state
    (its series so far) go to the task's folder. A later run of the same task takes them if they are of this commit,
    from a clean tree, on this CPU model (as the journal does), and carries the stepping time and the task's wall time
    on. Outside a report (a test, a script) there is no folder and nothing is saved.

    rs = Resumable(lambda: Simulation(scene)); rs.sim is the run (new or resumed), rs.state the saved state or None."""

    def __init__(self, build):
        import os
        import time
        folder = _task["folder"]
        self.path = os.path.join(folder, "checkpoint.npz") if folder else None
        self.sim, self.state, self.resumed = None, None, False
        if self.path and os.path.exists(self.path):
            self._resume()
        if self.sim is None:
            self.sim = build()
        self.saved_at = time.perf_counter()

    @staticmethod
    def _here():
        from fdem.provenance import run_record
        r = run_record()
        return {"commit": r["commit"], "dirty": r["dirty"], "machine": r["machine"]}

    def _resume(self):
        import logging
        from fdem import checkpoint
        from fdem.errors import SceneError
        try:
            sim, meta = checkpoint.simulation_from(self.path)
        except (SceneError, OSError, ValueError, KeyError) as e:
            logging.getLogger("fdem").warning(f"{self.path}: not resumed ({e}); the task starts again")
            return
        saved = meta.get("writer") or {}
        here = self._here()
        if here["dirty"] or saved.get("provenance") != here:
            logging.getLogger("fdem").warning(f"{self.path}: of {saved.get('provenance')}, this is {here}: not resumed")
            return
        sim.stepping_s, sim.first_step_s = saved["stepping_s"], saved["first_step_s"]
        self.sim, self.state, self.resumed = sim, saved["state"], True
        _task["previous_s"] = saved["task_s"]

    def save_if_due(self, state, force=False):
        """Checkpoint the run and `state` (JSON data) if CHECKPOINT_S have passed since the last (or if force)."""
        import os
        import time
        if self.path is None or not (force or time.perf_counter() - self.saved_at >= CHECKPOINT_S):
            return
        from fdem import checkpoint
        sim = self.sim
        task_s = _task["previous_s"] + (time.perf_counter() - _task["t0"] if _task["t0"] is not None else 0.0)
        data = checkpoint.checkpoint_bytes(sim, writer_state={
            "state": state, "stepping_s": sim.stepping_s, "first_step_s": sim.first_step_s, "task_s": task_s,
            "provenance": self._here()})
        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        tmp = self.path + ".tmp"
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, self.path)          # a kill during the write leaves the previous checkpoint whole
        self.saved_at = time.perf_counter()
