"""Runs that survive (docs/runs.md): checkpoint and resume give the same bits as not stopping (after kill -9 too),
run folders refuse to mix runs, a lock names the running pid, SIGTERM is an interruption, and every file error is
exit 4 with one line. Each test drives the command line as a user would, in a fresh process."""
import glob
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EX = os.path.join(ROOT, "examples")
FRAGMENTING = os.path.join(ROOT, "tests", "scenes", "fragmenting.toml")


def fdem(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "fdem.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def example3(tmp_path, steps, checkpoint, interval=100, name="ex3.toml"):
    """Example 3 for `steps` steps (the pre-set cracks fill; joints break from about step 2100)."""
    text = open(os.path.join(EX, "example3_network.toml")).read()
    text = text.replace("end_time = 3e-3", f"steps = {steps}")
    text = text.replace("[output]\ninterval = 100", f"[output]\ninterval = {interval}\ncheckpoint_interval = {checkpoint}\n"
                        "pictures = false")
    assert f"steps = {steps}" in text and f"checkpoint_interval = {checkpoint}" in text
    p = tmp_path / name
    p.write_text(text)
    return p


def same_run(a, b):
    """Every result file of run folder b has the bytes of a's: history, events, PVD indexes and every frame."""
    fa = sorted(os.path.relpath(p, a) for p in glob.glob(os.path.join(a, "frames", "*")))
    fb = sorted(os.path.relpath(p, b) for p in glob.glob(os.path.join(b, "frames", "*")))
    assert fa == fb
    for rel in fa + ["history.csv", "events.csv", "solid.pvd", "cracks.pvd", "fluid.pvd"]:
        pa, pb = os.path.join(a, rel), os.path.join(b, rel)
        if not os.path.exists(pa):
            assert not os.path.exists(pb), rel
            continue
        with open(pa, "rb") as x, open(pb, "rb") as y:
            assert x.read() == y.read(), f"{rel} differs"


def test_resume_after_kill_9_is_bit_identical_on_example3(tmp_path):
    scene = example3(tmp_path, steps=4000, checkpoint=2500)
    full = tmp_path / "full"
    r = fdem("run", scene, "--out", full)
    assert r.returncode == 0, r.stderr
    hist = open(full / "history.csv").read().splitlines()
    cols = [c.split(" [")[0] for c in hist[0].split(",")]
    last = dict(zip(cols, hist[-1].split(",")))
    assert int(last["broken_joints"]) > 0 and int(last["contact_pairs"]) > 0 and float(last["max_pressure"]) > 0
    assert int(dict(zip(cols, hist[26].split(",")))["broken_joints"]) > 0   # joints broke before the checkpoint

    killed = tmp_path / "killed"
    kill_9_after_checkpoint(scene, killed, 2500)
    r = fdem("resume", killed)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads((killed / "summary.json").read_text())
    assert s["status"] == "completed" and s["steps"] == 4000 and s["resumed_from"]["step"] == 2500
    same_run(full, killed)


def kill_9_after_checkpoint(scene, out, step):
    """Start `fdem run scene --out out`, kill -9 it as soon as the checkpoint of `step` is written."""
    p = subprocess.Popen([sys.executable, "-m", "fdem.cli", "run", str(scene), "--out", str(out)], cwd=ROOT,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ck = out / "checkpoints" / f"step_{step:09d}.npz"
    t0 = time.time()
    while not ck.exists() and p.poll() is None and time.time() - t0 < 240:
        time.sleep(0.01)
    p.send_signal(signal.SIGKILL)
    p.wait()
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "running", "the run ended before it could be killed"
    assert (out / ".fdem.lock").exists()       # a stale lock: its pid is gone, so resume takes the folder


def test_resume_after_kill_9_is_bit_identical_on_a_fragmenting_scene(tmp_path):
    scene = tmp_path / "frag.toml"
    scene.write_text(open(FRAGMENTING).read().replace("steps = 4000", "steps = 12000"))
    full, killed = tmp_path / "full", tmp_path / "killed"
    assert fdem("run", scene, "--out", full).returncode == 0
    hist = open(full / "history.csv").read().splitlines()
    at_ck = dict(zip([c.split(" [")[0] for c in hist[0].split(",")], hist[1 + 2100 // 100].split(",")))
    assert at_ck["step"] == "2100" and int(at_ck["broken_joints"]) > 100 and int(at_ck["contact_pairs"]) > 100
    kill_9_after_checkpoint(scene, killed, 2100)
    r = fdem("resume", killed)
    assert r.returncode == 0, r.stdout + r.stderr
    same_run(full, killed)


def test_resume_extends_a_fragmenting_run_bit_identically(tmp_path):
    full, split = tmp_path / "full", tmp_path / "split"
    assert fdem("run", FRAGMENTING, "--out", full).returncode == 0
    r = fdem("run", FRAGMENTING, "--out", split, "--steps", 1500)     # checkpoints at 700 and 1400
    assert r.returncode == 0, r.stderr
    r = fdem("run", FRAGMENTING, "--out", split, "--resume", "--steps", 4000)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "from step 1400 to 4000" in r.stdout
    hist = open(full / "history.csv").read().splitlines()
    last = dict(zip([c.split(" [")[0] for c in hist[0].split(",")], hist[-1].split(",")))
    assert int(last["broken_joints"]) > 100 and int(last["contact_pairs"]) > 100     # fragments in contact (docs/runs.md)
    same_run(full, split)


def test_restore_puts_back_every_array_and_scalar(tmp_path):
    """The checkpoint is complete: a simulation restored from it equals, attribute by attribute, the one saved."""
    from fdem import checkpoint as ckpt
    from fdem.scene import load_scene
    from fdem.simulation import Simulation
    sim = Simulation(load_scene(FRAGMENTING))
    sim.run(steps=1500)
    path = tmp_path / "c.npz"
    path.write_bytes(ckpt.checkpoint_bytes(sim))
    again, _ = ckpt.simulation_from(str(path))
    a, b = ckpt.capture(sim), ckpt.capture(again)
    assert sorted(a[0]) == sorted(b[0]) and len(a[0]) > 40
    for k in a[0]:
        assert np.array_equal(a[0][k], b[0][k], equal_nan=True), k
    assert a[1] == b[1] and a[2] == b[2]
    assert len(sim.effect("cohesion").events) > 0 and again.effect("cohesion").events == sim.effect("cohesion").events


def test_a_checkpoint_of_another_scene_or_version_is_refused(tmp_path):
    run = tmp_path / "run"
    assert fdem("run", FRAGMENTING, "--out", run, "--steps", 800).returncode == 0
    other = tmp_path / "other.toml"
    other.write_text(open(FRAGMENTING).read().replace("youngs_modulus = 10e9", "youngs_modulus = 11e9"))
    r = fdem("run", other, "--out", run, "--resume")
    assert r.returncode == 2 and "another scene" in r.stderr and "youngs_modulus" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    ck = sorted(glob.glob(str(run / "checkpoints" / "*.npz")))[-1]
    with np.load(ck) as z:
        d = {k: z[k] for k in z.files}
    meta = json.loads(str(d["meta"]))
    meta["fdem_version"] = "0.0.1"
    d["meta"] = np.array(json.dumps(meta))
    np.savez(ck, **d)
    r = fdem("resume", run)
    assert r.returncode == 2 and "written by fdem 0.0.1" in r.stderr, r.stderr


def test_an_occupied_folder_is_refused_overwrite_clears_it_and_a_live_lock_names_its_pid(tmp_path):
    scene = os.path.join(EX, "example2_crack.toml")
    run = tmp_path / "run"
    assert fdem("run", scene, "--out", run).returncode == 0
    r = fdem("run", scene, "--out", run)
    assert r.returncode == 2 and "another run's results" in r.stderr and "--overwrite" in r.stderr
    stale = run / "frames" / "solid_09999.vtu"
    stale.write_text("stale")
    assert fdem("run", scene, "--out", run, "--overwrite").returncode == 0
    assert not stale.exists()
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (run / ".fdem.lock").write_text(f"{holder.pid}\n")
        for args in (("run", scene, "--out", run, "--overwrite"), ("resume", run)):
            r = fdem(*args)
            assert r.returncode == 2 and f"pid {holder.pid}" in r.stderr, r.stderr
    finally:
        holder.kill()
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("a user's file")
    r = fdem("run", scene, "--out", mine, "--overwrite")
    assert r.returncode == 2 and "not an fdem run" in r.stderr
    assert (mine / "notes.txt").exists()


def test_sigterm_is_an_interruption_with_a_summary(tmp_path):
    scene = example3(tmp_path, steps=100000, checkpoint=0, interval=50)
    run = tmp_path / "run"
    p = subprocess.Popen([sys.executable, "-m", "fdem.cli", "run", str(scene), "--out", str(run)], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while time.time() - t0 < 240 and p.poll() is None:
        try:
            if json.loads((run / "summary.json").read_text()).get("steps", 0) >= 100:
                break
        except (OSError, ValueError):
            pass
        time.sleep(0.02)
    second = fdem("run", scene, "--out", run, "--overwrite")      # a second run into the same folder
    assert second.returncode == 2 and f"pid {p.pid}" in second.stderr, second.stderr
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "Traceback" not in err and "SIGTERM" in err
    s = json.loads((run / "summary.json").read_text())
    assert s["status"] == "interrupted" and "SIGTERM" in s["reason"] and s["steps"] >= 100
    assert not (run / ".fdem.lock").exists()


def _one_line_file_error(r):
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.returncode == 4, r.stdout + r.stderr
    assert "Traceback" not in r.stderr and len(lines) == 1 and lines[0].startswith("fdem: file error: "), r.stderr


def test_out_that_is_a_file_or_below_a_file_is_exit_4(tmp_path):
    f = tmp_path / "afile"
    f.write_text("x")
    scene = os.path.join(EX, "example2_crack.toml")
    for out in (f, f / "run"):
        r = fdem("run", scene, "--out", out)
        _one_line_file_error(r)
        assert str(f) in r.stderr


@pytest.fixture
def small_tmpfs(tmp_path):
    """Mount tmpfs file systems of a given size and options (root only; skipped where mount is refused)."""
    mounted = []

    def make(name, opts):
        d = tmp_path / name
        d.mkdir()
        if subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(d)], capture_output=True).returncode != 0:
            pytest.skip("cannot mount a tmpfs here (needs root)")
        mounted.append(d)
        return d
    yield make
    for d in mounted:
        subprocess.run(["umount", "-l", str(d)], capture_output=True)


def test_a_read_only_folder_is_exit_4(small_tmpfs):
    ro = small_tmpfs("ro", "ro,size=1M")
    r = fdem("run", os.path.join(EX, "example2_crack.toml"), "--out", ro / "run")
    _one_line_file_error(r)
    assert "Read-only file system" in r.stderr


def test_a_full_disk_is_exit_4_and_leaves_no_half_written_file_referenced(small_tmpfs):
    import meshio
    disk = small_tmpfs("full", "size=400k")
    run = disk / "run"
    r = fdem("run", FRAGMENTING, "--out", run)
    _one_line_file_error(r)
    assert "No space left on device" in r.stderr
    for pvd in glob.glob(str(run / "*.pvd")):
        for name in [ln.split('file="')[1].split('"')[0] for ln in open(pvd) if 'file="' in ln]:
            meshio.read(run / name)            # every frame an index names is whole
    rows = open(run / "history.csv").read().splitlines()
    assert len(rows) >= 2 and len({len(x.split(",")) for x in rows}) == 1      # no half-written row
    assert not glob.glob(str(run / "**" / "*.tmp*"), recursive=True)


def test_resume_without_a_checkpoint_is_refused_or_starts(tmp_path):
    scene = os.path.join(EX, "example2_crack.toml")
    run = tmp_path / "run"
    r = fdem("run", scene, "--out", run, "--resume")           # nothing there yet: starts
    assert r.returncode == 0, r.stderr
    r = fdem("run", scene, "--out", run, "--resume")           # a run without checkpoints: nothing to resume from
    assert r.returncode == 2 and "no checkpoint" in r.stderr


def test_checkpoint_time_interval_and_keep(tmp_path):
    text = open(FRAGMENTING).read().replace("checkpoint_interval = 700", "checkpoint_time_interval = 5e-4\ncheckpoint_keep = 2")
    p = tmp_path / "t.toml"
    p.write_text(text)
    run = tmp_path / "run"
    assert fdem("run", p, "--out", run, "--steps", 2000).returncode == 0
    from fdem import checkpoint as ckpt
    kept = ckpt.list_checkpoints(str(run))
    assert len(kept) == 2
    times = [ckpt.read(k)[0]["time"] for k in kept]
    dt = json.loads((run / "summary.json").read_text())["dt"]
    # the newest two of the checkpoints at the first steps past 5e-4, 1e-3, 1.5e-3 s
    assert [int(np.floor(t / 5e-4 + 1e-9)) for t in times] == [2, 3] and all((t % 5e-4) < dt for t in times)


def test_a_closed_output_pipe_ends_quietly_with_sigpipes_code():
    """`fdem info SCENE | head`: the reader of stdout ends first. fdem says nothing and exits 141 (as a program a
    SIGPIPE stops), not a file error (4) with a message about an unnamed file, and not killed by SIGPIPE itself, which
    gmsh's initialisation had made the default (fdem.mesh sets it back to ignored)."""
    p = subprocess.Popen([sys.executable, "-m", "fdem.cli", "info", os.path.join(ROOT, "examples", "block_pull.toml")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    p.stdout.close()                 # before fdem writes anything
    err = p.stderr.read().decode()
    assert p.wait(timeout=300) == 141, err
    assert err == ""


def test_every_examples_resolved_scene_parses_to_itself():
    """A checkpoint stores the resolved scene and a resume parses it again and compares (fdem.checkpoint.check_scene):
    the resolution must be idempotent for every shipped scene. The effects a scene infers were once listed in the
    order found, which a permeable jointed scene's reparse put in another, so its runs could not be resumed."""
    import tomllib

    from fdem.scene import load_scene, parse_scene
    for path in sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml"))):
        sc = load_scene(path)
        again = parse_scene(tomllib.loads(sc.to_toml()), path)
        assert again.to_toml() == sc.to_toml(), path
