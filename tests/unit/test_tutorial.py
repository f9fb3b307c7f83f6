"""docs/tutorial.md, followed word for word: its files written as shown, its commands run in order in an empty
folder, and the pictures it shows made."""
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def blocks(text):
    """(kind, file name or None, body) of each fenced block of the page, in order."""
    return [(m.group(1), m.group(2), m.group(3)) for m in
            re.finditer(r"```(\w+)(?: file=(\S+))?\n(.*?)```", text, flags=re.S)]


def test_the_tutorial_runs_word_for_word(tmp_path):
    text = open(os.path.join(ROOT, "docs", "tutorial.md")).read()
    env = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ["PATH"])
    ran = []
    for kind, name, body in blocks(text):
        if name:
            (tmp_path / name).write_text(body)
        elif kind == "bash":
            for cmd in [c for c in body.splitlines() if c.strip()]:
                r = subprocess.run(cmd, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
                assert r.returncode == 0, f"{cmd}\n{r.stdout}\n{r.stderr}"
                ran.append((cmd, r.stdout))
    assert [c for c, _ in ran] == ["python make_mesh.py", "fdem info injection.toml",
                                   "fdem run injection.toml --out runs/injection", "python plot_history.py"]
    assert "joints broke" in ran[-1][1] and not ran[-1][1].startswith("completed: 0 joints")
    # the pictures the page shows, made by the page's own commands
    for shown, made in (("img/tutorial_pressure.png", "runs/injection/pressure.png"),
                        ("img/tutorial_history.png", "injection_history.png")):
        assert f"]({shown})" in text and (tmp_path / made).stat().st_size > 10000
    # what the page says the run shows: the pressure climbs, peaks and falls as the notch widens; the first joints
    # beyond the tips break "at about 2 ms" (read as 1.5-2.5 ms); after the shut-in at 4 ms the pressure "holds"
    # (impermeable rock: within 2% to the end)
    import numpy as np
    import fdem
    run = fdem.load_run(tmp_path / "runs" / "injection")
    h, t_ms = run.history, run.time * 1e3
    assert "first joints beyond the tips break at about 2 ms" in " ".join(text.split())
    assert 1.5 <= t_ms[np.argmax(h["broken_joints"] > 0)] <= 2.5
    p = h["max_pressure"]
    assert t_ms[np.argmax(p)] < 2.0 and p[-1] < 0.6 * p.max()
    shut = np.searchsorted(t_ms, 4.0)
    assert abs(p[-1] - p[shut]) <= 0.02 * p[shut]
