"""The Python API for studies (docs/api.md): sweeps that validate, scenes from dicts, reading run folders, and
the example scripts under examples/python/, run as they are shipped (as dolfinx runs its demos)."""
import glob
import os
import subprocess
import sys

import numpy as np
import pytest

import fdem

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = sorted(glob.glob(os.path.join(ROOT, "examples", "python", "*.py")))


@pytest.mark.parametrize("script", SCRIPTS, ids=[os.path.basename(s) for s in SCRIPTS])
def test_example_script_runs(script, tmp_path):
    r = subprocess.run([sys.executable, script, "--out", str(tmp_path)], capture_output=True, text=True, cwd=ROOT,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr


def test_there_are_example_scripts():
    assert len(SCRIPTS) >= 3


@pytest.mark.parametrize("change, key", [({"fluid.a0": 0.5}, "fluid.amax"), ({"fluid.bulk_modulus": 0}, "fluid.bulk_modulus"),
                                         ({"fluid.viscosity": -1.0}, "fluid.viscosity"),
                                         ({"materials.rock.poisson_ratio": 0.5}, "materials.rock.poisson_ratio"),
                                         ({"hydraulic_bc[3].value": 1.0}, "hydraulic_bc[3].value")])
def test_with_changes_validates_again(change, key):
    scene = fdem.load_scene(os.path.join(ROOT, "examples", "example3_network.toml"))
    with pytest.raises(fdem.SceneError) as e:
        scene.with_changes(change)
    assert e.value.key == key, str(e.value)


def test_with_changes_keeps_derived_defaults_derived():
    scene = fdem.load_scene(os.path.join(ROOT, "examples", "block_pull.toml"))
    assert scene["materials"]["rock"]["pn"] == 10 * 30e9
    stiffer = scene.with_changes({"materials.rock.youngs_modulus": 60e9, "time.steps": None, "time.end_time": 1e-3})
    assert stiffer["materials"]["rock"]["pn"] == 10 * 60e9 and stiffer["time"]["steps"] is None
    assert scene["materials"]["rock"]["youngs_modulus"] == 30e9          # the original is untouched


def test_a_simulation_from_a_dict_and_load_run(tmp_path):
    from fdem.output import RunWriter
    raw = {"geometry": {"mesh_size": 0.25, "rectangles": [{"name": "b", "corner": [0.0, 0.0], "size": [1.0, 0.5],
                                                            "material": "rock"}]},
           "materials": {"rock": {"density": 2400.0, "youngs_modulus": 20e9, "poisson_ratio": 0.2}},
           "mechanical_bc": [{"boundary": "left", "type": "fixed"},
                             {"boundary": "right", "type": "velocity", "value": [0.01, 0.0], "components": ["x"]}],
           "time": {"dt": "auto", "steps": 300}, "output": {"interval": 50, "pictures": False}}
    sim = fdem.Simulation(raw)
    assert sim.effect_names[0] == "elasticity"
    writer = RunWriter(str(tmp_path / "run"), sim.scene)
    sim.run(writer=writer)
    writer.finish(sim, "completed", sim.stop_reason)
    run = fdem.load_run(str(tmp_path / "run"))
    assert run.status == "completed" and list(run.history["step"]) == [0, 50, 100, 150, 200, 250, 300]
    assert np.allclose(run.time, run.history["step"] * sim.dt)
    last = run.frame("solid")
    assert last.points.shape[0] == sim.model.n_nodes and run.frame_times("solid")[-1] == pytest.approx(sim.time)
    with pytest.raises(fdem.SceneError):
        fdem.Simulation({**raw, "fluid": {"viscosity": -1.0}})
    with pytest.raises(fdem.SceneError):
        fdem.load_run(str(tmp_path))
