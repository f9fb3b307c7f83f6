"""fdem bench --cold (fdem/bench/cold.py): the compile seconds per kernel group, each compile's exclusive time."""
import os

import pytest

from fdem.bench import cold

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_groups_are_the_kernel_modules_and_outside_fdem_is_none():
    assert cold.group_of("fdem.kernels.contact") == "contact"
    assert cold.group_of("fdem.effects") == "effects"
    assert cold.group_of("numpy.linalg") is None and cold.group_of(None) is None


def test_exclusive_times_subtract_the_nested_compiles_and_charge_outside_ones_to_their_caller():
    ev = [(0.0, "start", "fdem.kernels.fluid"),          # fluid compiles 0-10 s, of which
          (1.0, "start", "numpy.core"),                  # 1-3 s a numpy helper (charged to fluid)
          (3.0, "end", "numpy.core"),
          (4.0, "start", "fdem.kernels.network"),        # 4-9 s a network kernel it calls
          (9.0, "end", "fdem.kernels.network"),
          (10.0, "end", "fdem.kernels.fluid"),
          (11.0, "start", "numba.np"), (11.5, "end", "numba.np")]      # nobody's: outside fdem
    g = cold.exclusive_by_group(ev)
    assert g["fluid"] == [1, pytest.approx(5.0)]        # 10 - 5 (network) - 2 (numpy), + the numpy 2
    assert g["network"] == [1, pytest.approx(5.0)]
    assert g["(outside fdem)"] == [0, pytest.approx(0.5)]
    assert sum(v[1] for v in g.values()) == pytest.approx(10.5)     # every second once


def test_by_function_each_function_has_its_specialisations_together():
    ev = [(0.0, "start", "fdem.kernels.contact", "pair_forces"),
          (1.0, "start", "fdem.kernels.contact", "_normal_rows"),
          (4.0, "end", "fdem.kernels.contact", "_normal_rows"),
          (5.0, "end", "fdem.kernels.contact", "pair_forces"),
          (6.0, "start", "fdem.kernels.contact", "_normal_rows"),      # a second specialisation
          (8.0, "end", "fdem.kernels.contact", "_normal_rows")]
    f = cold.exclusive_by_function(ev)
    assert f == {"contact.pair_forces": [1, pytest.approx(2.0)], "contact._normal_rows": [2, pytest.approx(5.0)]}
    assert cold.exclusive_by_group(ev) == {"contact": [3, pytest.approx(7.0)]}


def test_a_cold_run_of_a_dry_fluid_scene_reports_its_groups():
    rec = cold.cold(os.path.join(ROOT, "examples", "example2_crack.toml"), threads=1)
    assert rec["compile_s"] > 0.5 and rec["first_step_s"] > rec["built_s"] > 0
    assert "fluid" in rec["groups"] and "contact" not in rec["groups"]    # a scene without contact compiles none of it
    assert rec["compile_s"] == pytest.approx(sum(v["seconds"] for v in rec["groups"].values()))
    assert rec["compile_s"] < rec["first_step_s"]
    assert cold.report_lines(rec)[0].startswith(rec["scene"])
    assert 0 < len(rec["functions"]) <= cold.TOP_FUNCTIONS and all(f.split(".")[0] in rec["groups"] for f in rec["functions"])
