"""A long report task that is interrupted resumes from its checkpoint (verification.cases.Resumable): the resumed
run's samples are bit for bit those of a run that was never interrupted, its stepping time and its task's wall time
carry on, and a checkpoint of another commit or a dirty tree is not taken."""
import numpy as np
import pytest

from verification import cases
from verification.cases import kgd_toughness as k


class Interrupted(Exception):
    """The end of a session, as the sampler sees it."""


def _sampled(folder, stop_after=None):
    """kgd_toughness's sampler on a coarse, short run, its task folder `folder`: (the Resumable, the series, or None
    when on_sample interrupted it after `stop_after` samples)."""
    from fdem.simulation import Simulation
    cases.set_task_folder(folder)
    rs = cases.Resumable(lambda: Simulation(k.scene(0.05, end_time=1e-4)))
    seen = []

    def stop(sim, series):
        seen.append(sim.step_count)
        if stop_after is not None and len(seen) >= stop_after:
            raise Interrupted("the session ended")

    try:
        return rs, k.sample(rs.sim, k.A0, k.GI, samples=6, on_sample=stop, resumable=rs)
    except Interrupted:
        return rs, None
    finally:
        cases.set_task_folder(None)


CLEAN = {"commit": "c0ffee" * 6 + "0000", "dirty": False, "machine": "CPU A, 2 cores"}


def test_an_interrupted_run_resumes_bit_for_bit(tmp_path, monkeypatch):
    monkeypatch.setattr(cases, "CHECKPOINT_S", 0.0)        # a checkpoint at every sample
    monkeypatch.setattr(cases.Resumable, "_here", staticmethod(lambda: dict(CLEAN)))
    _, whole = _sampled(None)                               # no folder: nothing saved, never interrupted
    folder = str(tmp_path / "task")
    assert _sampled(folder, stop_after=3)[1] is None
    rs, resumed = _sampled(folder)
    assert rs.resumed and rs.sim.step_count == rs.sim.n_steps
    assert resumed.keys() == whole.keys()
    for q in whole:
        assert np.array_equal(np.asarray(resumed[q]), np.asarray(whole[q])), q
    assert rs.sim.stepping_s > 0 and cases.resumed_wall_s() == 0.0     # reset with the folder


def test_a_checkpoint_of_another_commit_tree_or_machine_is_not_taken(tmp_path, monkeypatch):
    from fdem.bench import block_scene
    from fdem.simulation import Simulation
    build = lambda: Simulation(block_scene(0.25))
    monkeypatch.setattr(cases.Resumable, "_here", staticmethod(lambda: dict(CLEAN)))
    folder = str(tmp_path / "task")
    cases.set_task_folder(folder)
    rs = cases.Resumable(build)
    rs.sim.run(steps=3)
    rs.save_if_due({"series": {"x": [1.0]}}, force=True)
    for now in (dict(CLEAN, commit="0" * 40), dict(CLEAN, dirty=True), dict(CLEAN, machine="CPU B"), CLEAN):
        monkeypatch.setattr(cases.Resumable, "_here", staticmethod(lambda: dict(now)))
        rs = cases.Resumable(build)
        assert rs.resumed == (now is CLEAN) and rs.sim.step_count == (3 if now is CLEAN else 0), now
    assert rs.state == {"series": {"x": [1.0]}}
    cases.set_task_folder(None)


def test_execute_carries_the_earlier_wall_time_and_removes_the_folder(tmp_path, monkeypatch):
    import os
    import types

    from verification import report
    folder = tmp_path / "t"
    folder.mkdir()

    def run(task):
        cases._task["previous_s"] = 100.0               # as Resumable sets it when it resumes
        return {"error": {"q": 0.0}}
    monkeypatch.setattr(report.catalogue, "load", lambda name: types.SimpleNamespace(run=run))
    _, _, _, rec = report.execute("case", "fake", {"h": 1.0}, str(folder))
    assert rec["failed"] is None and rec["task_wall_s"] >= 100.0 and rec["resumed_after_s"] == 100.0
    assert not os.path.exists(folder)


def test_a_permeable_kgd_resumes_bit_for_bit(tmp_path, monkeypatch):
    """kgd_permeable's run (fracture network, permeable matrix, pore pressure in the joints, the joints' hand-over to
    the network) through its Resumable, interrupted after 3 of 6 samples and resumed: every sampled quantity the same
    bits as the uninterrupted run's, joints broken on the way."""
    from fdem.simulation import Simulation
    from verification.cases import kgd_permeable as kp
    monkeypatch.setattr(cases, "CHECKPOINT_S", 0.0)
    monkeypatch.setattr(cases.Resumable, "_here", staticmethod(lambda: dict(CLEAN)))

    def build():
        sc = kp.scene(0.06)
        sc.data["time"]["end_time"] = 0.25 * kp.T_END
        return Simulation(sc)

    def sampled(folder, stop_after=None):
        cases.set_task_folder(folder)
        rs = cases.Resumable(build)
        count = [0]
        real = rs.save_if_due

        def save_then_stop(state, force=False):
            real(state, force)
            count[0] += 1
            if stop_after is not None and count[0] >= stop_after:
                raise Interrupted("the session ended")
        rs.save_if_due = save_then_stop
        try:
            return rs, kp.sample(rs.sim, samples=6, resumable=rs)
        except Interrupted:
            return rs, None
        finally:
            cases.set_task_folder(None)

    _, whole = sampled(None)
    folder = str(tmp_path / "task")
    assert sampled(folder, stop_after=3)[1] is None
    rs, resumed = sampled(folder)
    assert rs.resumed and rs.sim.step_count == rs.sim.n_steps
    assert int(rs.sim.effect("cohesion").broken.sum()) > 0
    for q in whole:
        assert np.array_equal(np.asarray(resumed[q]), np.asarray(whole[q])), q
