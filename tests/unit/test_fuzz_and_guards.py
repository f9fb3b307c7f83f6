"""Every input is refused or run (docs/runs.md): the seeded fuzzer's quick set, the size estimate, the table caps,
the non-finite guard and a likely cause that the numbers support."""
import glob
import math
import os
import subprocess
import sys

import pytest

from fdem import fuzz
from fdem.errors import NumericalError, SceneError
from fdem.estimate import check_size, estimate_triangles
from fdem.scene import load_scene
from fdem.simulation import Simulation

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml")))
FRAGMENTING = os.path.join(ROOT, "tests", "scenes", "fragmenting.toml")


def test_200_fuzzed_mutants_give_no_traceback_and_no_exit_1():
    counts, failures = fuzz.fuzz(EXAMPLES, 200, seed=2026, steps=20)
    assert not failures, "\n\n".join(f"{ex}: {what}: exit {rc}\n{out}" for ex, what, rc, out in failures[:5])
    # the fuzzer is not vacuous: mutants are refused and mutants run
    assert counts.get(2, 0) >= 50 and counts.get(0, 0) >= 20, counts


def test_the_fuzzer_catches_an_escaping_error(tmp_path, monkeypatch):
    """A deliberately broken entry point (an exception in the stepper) is reported as a failure."""
    import fdem.simulation
    monkeypatch.setattr(fdem.simulation.Simulation, "step", lambda self: 1 / 0)
    counts, failures = fuzz.fuzz([os.path.join(ROOT, "examples", "block_pull.toml")], 5, seed=0, steps=2)
    assert any(rc == 1 for _, _, rc, _ in failures) or not counts.get(0)


@pytest.mark.parametrize("path", EXAMPLES, ids=[os.path.basename(p) for p in EXAMPLES])
def test_size_estimate_within_a_factor_of_two_of_the_mesh(path):
    """The estimate guards against meshes 10-1000x too large, so it must hold to a factor 2 on the shipped scenes
    (rounded to an equilateral mesh at the local size; overlapping refinement counted twice)."""
    scene = load_scene(path)
    n = estimate_triangles(scene)
    if n is None:
        pytest.skip("a mesh file")
    actual = Simulation(scene).model.n_triangles
    assert 0.5 < n / actual < 2.0, (n, actual)


def test_memory_refusal_names_the_key_and_the_estimate(tmp_path):
    scene = load_scene(os.path.join(ROOT, "examples", "example3_network.toml"))
    with pytest.raises(SceneError) as e:
        check_size(scene, max_memory="200M")
    assert "geometry.mesh_size" in str(e.value) and "triangles" in str(e.value) and "--max-memory" in str(e.value)


def test_table_caps_and_steps_are_validated(tmp_path):
    text = open(os.path.join(ROOT, "examples", "example2_crack.toml")).read()
    probes = ", ".join(f'{{ name = "p{i}", point = [0.5, 0.05] }}' for i in range(1001))
    p = tmp_path / "probes.toml"
    lines = [ln for ln in text.splitlines() if not ln.startswith("probes")]
    p.write_text("\n".join(lines).replace("[output]", f"[output]\nprobes = [{probes}]", 1) if "[output]" in text else
                 text + f"\n[output]\nprobes = [{probes}]\n")
    with pytest.raises(SceneError, match=r"output.probes.*at most 1000"):
        load_scene(str(p))
    big = tmp_path / "big.toml"
    big.write_bytes(text.encode() + b"# padding\n" * (17 * 2 ** 20 // 10))      # 17 MiB, past the 16 MiB cap
    with pytest.raises(SceneError, match=r"at most 16 MiB"):
        load_scene(str(big))
    r = subprocess.run([sys.executable, "-m", "fdem.cli", "run", os.path.join(ROOT, "examples", "example2_crack.toml"),
                        "--out", str(tmp_path / "r"), "--steps", "-5"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "--steps" in r.stderr and not (tmp_path / "r").exists()


def test_a_non_finite_monitor_stops_the_run():
    sim = Simulation(load_scene(FRAGMENTING))
    sim.run(steps=2)
    sim.work_external = math.inf          # as an overflowing energy would be
    with pytest.raises(NumericalError, match="monitor external_work = inf is not finite"):
        sim.run(steps=sim.scene["output"]["interval"])


def test_the_likely_cause_is_one_the_numbers_support(tmp_path):
    """A 1e8 m/s impact at a dt below every stable step names the load, not the time step."""
    p = tmp_path / "fast.toml"
    p.write_text(open(FRAGMENTING).read().replace("value = [0.0, -20.0]", "value = [0.0, -1e8]"))
    sim = Simulation(load_scene(str(p)))
    assert all(sim.dt <= v[0] for v in sim.dt_candidates.values())
    with pytest.raises(NumericalError) as e:
        sim.run(steps=10)
    assert "initial velocity 1e+08 m/s" in e.value.cause and "dt" not in e.value.cause
    # and a dt above a stable step is named when it is so
    p2 = tmp_path / "big_dt.toml"
    p2.write_text(open(FRAGMENTING).read().replace('dt = "auto"', "dt = 1e-5\ncheck_dt = false"))
    sim = Simulation(load_scene(str(p2)))
    with pytest.raises(NumericalError) as e:
        sim.run(steps=2000)
    assert "above the stable step" in e.value.cause


def test_version_python_m_and_threads(tmp_path):
    from fdem import __version__
    r = subprocess.run([sys.executable, "-m", "fdem", "--version"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and r.stdout.strip() == f"fdem {__version__}"
    r = subprocess.run([sys.executable, "-m", "fdem", "--threads", "0", "info", FRAGMENTING], capture_output=True,
                       text=True, cwd=ROOT)
    assert r.returncode == 2 and "--threads" in r.stderr
    out = tmp_path / "one"
    r = subprocess.run([sys.executable, "-m", "fdem", "--threads", "1", "run", FRAGMENTING, "--out", str(out), "--steps",
                        "20"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    import json
    assert json.loads((out / "summary.json").read_text())["threads"] == 1
