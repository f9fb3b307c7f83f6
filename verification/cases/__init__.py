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
         "terzaghi", "mandel", "permeable_borehole", "kgd_leakoff", "borehole_breakdown"]


# built and tested, not yet in CASES (none today): a case waits here while its runs are made
PENDING = []


def load(name):
    if name not in CASES and name not in PENDING:
        raise KeyError(name)
    return importlib.import_module(f"verification.cases.{name}")


def fdem_record(sim, error, **extra):
    """The common record of one FDEM run: error, stepping wall time (JIT apart), steps, elements, ns/element-step."""
    steps = max(sim.step_count, 1)
    elements = sim.elements()
    rec = {"error": {k: float(v) for k, v in error.items()}, "wall_s": float(sim.stepping_s), "steps": int(sim.step_count),
           "elements": int(elements),
           "ns_per_element_step": float(sim.stepping_s / max(steps - 1, 1) / max(elements, 1) * 1e9) if sim.step_count > 1 else None}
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
