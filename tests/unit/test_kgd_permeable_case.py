"""The kgd_permeable case: its scene holds the parameters its module and its text state, and the numbers its text
gives about the reference (the stored fraction, the diffusion length, the 2D solution's difference from the 1D one,
the breakdown time, the length at which the transition is judged) are what the reference computes."""
import math

import numpy as np
import pytest

from verification.cases import kgd_permeable as kp


def test_the_scene_is_the_module_s():
    from fdem.scene import load_scene
    sc = load_scene(kp.SCENE)
    d = sc.data
    assert d["fluid"]["leak_off"] == 0.0 and d["fluid"]["viscosity"] == kp.MU
    (bc,) = [b for b in d["hydraulic_bc"] if b["type"] == "injection"]
    assert bc["rate"] == kp.Q0
    for name in ("rock", "path"):
        m = d["materials"][name]
        assert (m["permeability"], m["biot_coefficient"], m["biot_modulus"]) == (kp.K_PERM, 0.0, kp.M_BIOT)
        assert (m["youngs_modulus"], m["poisson_ratio"], m["GI"]) == (kp.E, kp.NU, kp.GI)
    assert d["time"]["end_time"] == kp.T_END
    assert kp.C_DIFF == pytest.approx(0.2)
    # every path size divides the seed (0.6 m) evenly, so that the injection point is a mesh vertex
    for h in kp.PATH_SIZES:
        assert abs(2 * kp.A0 / h - round(2 * kp.A0 / h)) < 1e-9


def test_the_text_s_numbers_are_the_reference_s():
    t = np.array([kp.T_JUDGE, kp.T_END])
    one = kp.reference(t)
    two = kp.reference_2d(t)
    assert "8.1 cm" in kp.ABOUT and f"{100 * math.sqrt(kp.C_DIFF * kp.T_END):.1f} cm" == "8.1 cm"
    stored = one["volume"][-1] / (kp.Q0 * kp.T_END)
    assert "29%" in kp.ABOUT and f"{100 * stored:.0f}%" == "29%"
    gap = two["half_length"] / one["half_length"] - 1.0
    assert "0.9% more at t = 0.01 s and 0.27% at the end" in kp.ABOUT
    assert f"{-100 * gap[0]:.1f}%" == "0.9%" and f"{-100 * gap[1]:.2f}%" == "0.27%"
    assert f"{1e3 * one['t_breakdown']:.1f}" == "5.4" and "5.4 ms" in open(kp.__file__).read()
    assert f"{one['half_length'][0]:.2f}" == "0.47" and "0.47 m" in kp.REASON["transition"]
    # the front's quantisation in the reasons: h / l at the target and at T_JUDGE (l as the text rounds it)
    assert f"{100 * 0.02 / one['half_length'][-1]:.1f}%" == "1.6%" and "1.6%" in kp.REASON["half_length"]
    assert f"{100 * 0.02 / 0.47:.1f}%" == "4.3%" and "4.3% at l = 0.47 m" in kp.REASON["transition"]
    assert f"{100 * 0.04 / 0.47:.1f}%" == "8.5%" and "8.5% at 0.47 m" in kp.QUICK_REASON
    assert f"{100 * 0.04 / one['half_length'][-1]:.1f}%" == "3.2%" and "3.2% of l at the end" in kp.QUICK_REASON


def test_propagation_md_quotes_the_same_numbers():
    import os
    text = open(os.path.join(os.path.dirname(kp.__file__), "..", "..", "docs", "propagation.md")).read()
    section = text[text.index("## KGD in a permeable matrix"):text.index("## Not done")]
    for phrase in ("29% of the\n  fluid stored at the end", "`sqrt(c t)` is 8.1 cm at the end",
                   "the 2D solution leaks 0.9% more than the 1D one at\n  t = 0.01 s and 0.27% at the end",
                   "h / l\n  = 1.6% at 2 cm at the end, 4.3% at t = 0.01 s", "1.2% at the end",
                   "Hence 5% at the end and 7%"):
        assert phrase in section, phrase
    assert (kp.TOLERANCE["half_length"], kp.TOLERANCE["transition"]) == (0.05, 0.07)
    assert f"bound {kp.QUICK_BOUNDS['half_length']:.3f}" in section
