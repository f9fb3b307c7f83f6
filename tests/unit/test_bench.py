"""`fdem bench`: the records the issue asks for, the lines of its targets, and a clear error for a bad --repeat.
(Timings are never asserted: they are measured by the bench, not tested.)"""
import json
import subprocess
import sys

from fdem.bench import targets

KEYS = {"scene", "triangles", "joints", "threads", "steps", "wall_s", "ns_per_element_step", "ns_per_triangle_step",
        "kernels", "jit_s", "peak_rss_mb", "fragmenting", "runs", "ns_per_element_step_runs"}


def test_quick_bench_writes_the_records(tmp_path):
    out = tmp_path / "bench.json"
    r = subprocess.run([sys.executable, "-m", "fdem.cli", "bench", "--quick", "--repeat", "2", "--json", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    records = json.loads(out.read_text())
    assert {(x["scene"], x["fragmenting"]) for x in records} == {("block_2k", False), ("block_10k_fragmenting", True),
                                                                 ("block_10k_permeable", False)}
    for x in records:
        assert KEYS <= set(x)
        assert set(x["kernels"]) == {"triangles", "joints", "contact", "node_update", "matrix"}
        assert x["runs"] == 2 and x["ns_per_element_step"] == min(x["ns_per_element_step_runs"])
        # the permeable block's matrix is timed on its own, and only there
        assert (x["kernels"]["matrix"] > 0) == (x["scene"] == "block_10k_permeable")
    assert "fastest of 2 runs" in r.stdout


def test_target_lines_come_from_the_records():
    rec = lambda scene, t, ns: {"scene": scene, "threads": t, "ns_per_element_step": ns}
    lines = targets([rec("block_10k", 1, 30.0), rec("block_10k_fragmenting", 1, 87.0), rec("block_10k", 2, 15.0),
                     rec("block_10k_fragmenting", 2, 60.0), rec("block_2k", 1, 33.0)])
    assert "fragmenting / intact 10k on 1 thread(s): 2.90x (target <= 3)" in lines
    assert "fragmenting / intact 10k on 2 thread(s): 4.00x (target <= 3)" in lines
    assert "block_10k: 2.00x faster on 2 threads (target >= 1.7)" in lines
    assert any(line.startswith("intact 2k-40k on 1 thread(s): 30.0-33.0") for line in lines)
    lines = targets([rec("block_10k", 1, 30.0), rec("block_10k_permeable", 1, 75.0), rec("block_2k", 1, 33.0)])
    assert "permeable / impermeable 10k on 1 thread(s): 2.50x (the matrix effect's cost)" in lines
    assert any(line.startswith("intact 2k-40k on 1 thread(s): 30.0-33.0") for line in lines)   # not the permeable one


def test_bad_repeat_is_refused():
    r = subprocess.run([sys.executable, "-m", "fdem.cli", "bench", "--repeat", "0"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and "--repeat 0" in r.stderr and "Traceback" not in r.stderr
