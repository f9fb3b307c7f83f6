"""`fdem bench`: the records the issue asks for, the lines of its targets, and a clear error for a bad --repeat.
(Timings are never asserted: they are measured by the bench, not tested.)"""
import json
import subprocess
import sys

from fdem.bench import targets
from fdem.bench.reference import ReferenceUnavailable, library

try:
    library()
    HAVE_CC = True
except ReferenceUnavailable:
    HAVE_CC = False

KEYS = {"scene", "triangles", "joints", "threads", "steps", "wall_s", "ns_per_element_step", "ns_per_triangle_step",
        "kernels", "jit_s", "peak_rss_mb", "fragmenting", "runs", "ns_per_element_step_runs", "family",
        "ns_per_element_step_median", "kernels_median", "commit", "machine"}
PARTS = {"triangles", "joints", "contact", "node_update", "matrix", "fluid", "coupling", "network"}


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
        assert set(x["kernels"]) == PARTS and x["family"] == "solid"
        assert x["runs"] == 2 and x["ns_per_element_step"] == min(x["ns_per_element_step_runs"])
        # the intact block on one thread is timed beside the reference loop, block for block, and only it (where a C
        # compiler builds the reference: the bench says so otherwise)
        assert ("over_reference_median" in x) == (HAVE_CC and x["scene"] == "block_2k" and x["threads"] == 1)
        # the intact block's two-thread record carries the paired measurement too (with two threads to have)
        assert ("speedup_paired_median" in x) == (x["threads"] >= 2 and x["scene"] == "block_2k")
        # the permeable block's matrix is timed on its own, and only there
        assert (x["kernels"]["matrix"] > 0) == (x["scene"] == "block_10k_permeable")
    assert "fastest of 2 runs" in r.stdout
    assert ("block_2k: fdem / reference loop on one thread" in r.stdout) == HAVE_CC
    assert HAVE_CC or "no reference loop: no C compiler" in r.stderr


def test_target_lines_come_from_the_records():
    rec = lambda scene, t, ns: {"scene": scene, "threads": t, "ns_per_element_step": ns}
    lines = targets([rec("block_10k", 1, 30.0), rec("block_10k_fragmenting", 1, 87.0), rec("block_10k", 2, 15.0),
                     rec("block_10k_fragmenting", 2, 60.0), rec("block_2k", 1, 33.0)])
    assert "fragmenting / intact 10k on 1 thread(s): 2.90x (target <= 3)" in lines
    assert "fragmenting / intact 10k on 2 thread(s): 4.00x (target <= 3)" in lines
    assert "block_10k: 2.00x faster on 2 threads (target >= 1.8)" in lines
    assert any(line.startswith("intact 2k-40k on 1 thread(s): 30.0-33.0") for line in lines)
    lines = targets([rec("block_10k", 1, 30.0), dict(rec("block_10k", 2, 20.0), speedup_paired=[1.5, 1.7, 1.9],
                                                     speedup_paired_median=1.7, ceiling_paired=[1.9, 2.0, 1.95],
                                                     ceiling_paired_median=1.95, stream_paired=[1.2, 1.6, 1.7],
                                                     stream_paired_median=1.6)])
    assert "block_10k: 1.50x faster on 2 threads (target >= 1.8)" in lines
    assert "block_10k: 1.70x faster on 2 threads in paired blocks, median of 3 pairs (in the same pairs a " \
        "compute-bound loop 1.95x, a memory-bound one 1.60x; target >= 1.8)" in lines
    lines = targets([rec("block_10k", 1, 30.0), rec("block_10k_permeable", 1, 75.0), rec("block_2k", 1, 33.0)])
    assert "permeable / impermeable 10k on 1 thread(s): 2.50x (the matrix effect's cost)" in lines
    assert any(line.startswith("intact 2k-40k on 1 thread(s): 30.0-33.0") for line in lines)   # not the permeable one
    # medians where there are several runs, the fastest beside; the coupled scenes against their dry twins
    lines = targets([dict(rec("block_2k", 1, 30.0), ns_per_element_step_median=33.0, over_reference=1.05,
                          over_reference_median=1.1), rec("block_10k", 1, 31.0),
                     dict(rec("network_3k_dry", 1, 60.0), base_scene="network_3k", variant="dry"),
                     dict(rec("network_3k_explicit", 1, 84.0), base_scene="network_3k", variant="explicit",
                          fluid_substeps_per_step=3.0)])
    assert "block_2k: fdem / reference loop on one thread 1.10 (fastest runs 1.05; target <= 1.15)" in lines
    assert any(line.startswith("intact 2k-40k on 1 thread(s): 31.0-33.0") for line in lines)
    assert "network_3k_explicit / network_3k_dry on 1 thread(s): 1.40x (3.0 fluid sub-steps per step; target <= 1.5)" \
        in lines


def test_bad_repeat_is_refused():
    r = subprocess.run([sys.executable, "-m", "fdem.cli", "bench", "--repeat", "0"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and "--repeat 0" in r.stderr and "Traceback" not in r.stderr


def test_paired_blocks_record_every_pair():
    import numba
    from fdem.bench import PAIRS, time_threads_paired
    threads = min(2, numba.config.NUMBA_NUM_THREADS)
    p = time_threads_paired("block_2k", 0.1, 10, threads=threads)
    assert p["threads"] == threads and p["steps_per_block"] == 2
    assert len(p["speedup_pairs"]) == len(p["ceiling_pairs"]) == len(p["stream_pairs"]) == PAIRS
    assert all(x > 0 for x in p["speedup_pairs"] + p["ceiling_pairs"] + p["stream_pairs"])
    assert min(p["speedup_pairs"]) <= p["speedup_median"] <= max(p["speedup_pairs"])
    assert numba.get_num_threads() == numba.config.NUMBA_NUM_THREADS      # left as it found it
