"""Shared by the continuum_ref tests: `python -m continuum_ref CASE` on 1 or more MPI ranks."""
import json
import os
import shutil
import subprocess
import sys

import pytest


@pytest.fixture
def continuum_cli():
    """run(case, out, h, ranks=1) -> result.json's dict; skips where ranks > 1 and there is no mpirun."""
    def run(case, out, h, ranks=1):
        cmd = [sys.executable, "-m", "continuum_ref", case, "--out", str(out), "--h", str(h)]
        # this process has initialised MPI (dolfinx); its OMPI_/PMIX_ variables would make mpirun think it is nested
        env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
        if ranks > 1:
            if shutil.which("mpirun") is None:
                pytest.skip("no mpirun on this machine")
            cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks)] + cmd
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env, stdin=subprocess.DEVNULL)
        assert r.returncode == 0, r.stderr[-2000:]
        return json.load(open(os.path.join(out, "result.json")))
    return run
