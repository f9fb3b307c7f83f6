"""continuum_ref.cohesive: the cohesive crack by influence coefficients (dolfinx) and Newton on the ligament."""
import math

import numpy as np
import pytest

from continuum_ref import ContinuumError
from continuum_ref.cohesive import cohesive_crack, cohesive_law, evans_marathe, softening_area


def test_evans_marathe_law_ends_and_energy():
    # z(0) = 1, z(1) = 0 and the area FDEM's joints use (docs/physics.md: 0.38631); the softening branch of the
    # law absorbs GI (trapezoidal quadrature on 200k points: 1e-6)
    assert evans_marathe(0.0) == pytest.approx(1.0, abs=1e-12)
    assert evans_marathe(1.0) == pytest.approx(0.0, abs=1e-12)
    assert softening_area() == pytest.approx(0.38631, abs=1e-5)
    ft, GI, w_peak = 3e6, 93.75, 1e-7
    w_res = w_peak + GI / (softening_area() * ft)
    w = np.linspace(w_peak, w_res, 200001)
    sig, _ = cohesive_law(w, ft, w_peak, w_res)
    assert np.sum(0.5 * (sig[1:] + sig[:-1]) * np.diff(w)) == pytest.approx(GI, rel=1e-6)
    # the derivative the Newton solver uses is the law's own (central differences of step 1e-6 w: 1e-3)
    wq = np.array([0.3, 0.9, 1.5, 40.0, 200.0, 700.0]) * w_peak
    _, d = cohesive_law(wq, ft, w_peak, w_res)
    s1, _ = cohesive_law(wq * (1 - 1e-6), ft, w_peak, w_res)
    s2, _ = cohesive_law(wq * (1 + 1e-6), ft, w_peak, w_res)
    assert np.allclose((s2 - s1) / (wq * 2e-6), d, rtol=1e-3)


def test_linear_volume_is_sneddons():
    # before the zone forms the crack is Sneddon's: V = 2 pi a0^2 p / E' (16 m fixed plate around a 0.88 m crack;
    # 0.5%: the plate's finite size and the P2 mesh, 0.2% measured)
    r = cohesive_crack(n_segments=40, n_steps=10, tip_opening_max=0.02)
    P = r["path"]
    Ep = 10e9 / (1 - 0.25 ** 2)
    assert P["volume"][1] / P["p"][1] == pytest.approx(2 * math.pi * 0.44 ** 2 / Ep, rel=5e-3)
    assert r["unloading"] == 0.0


def test_dugdale_zone_length_closed_form():
    # Dugdale's strip with the faces pressurised and the zone not: K = 0 at the zone's end c gives
    # a0 / c = sin(pi ft / (2 (p + ft))) (infinite plate). A free plate 40 a0 wide and segments of 5 mm: the
    # zone's end is read as the last open segment mid-point, so it lies up to one segment short of c; the plate's
    # finite size moves c by well under a segment. Checked to 1.2 segments over zones of 5 to 40 segments
    a0, ft, seg = 1.0, 1e6, 0.005
    r = cohesive_crack(a0=a0, E=10e9, nu=0.25, ft=ft, GI=100.0, width=40.0, outer="free", window=0.5,
                       n_segments=100, law="dugdale", tip_opening_max=0.6, n_steps=30)
    checked = 0
    for p, zone in zip(r["path"]["p"], r["path"]["zone_length"]):
        if zone < 5 * seg:
            continue
        c = a0 / math.sin(math.pi * ft / (2 * (p + ft)))
        assert abs(zone - (c - a0)) <= 1.2 * seg, (p, zone, c - a0)
        checked += 1
    assert checked >= 10 and max(r["path"]["zone_length"]) > 30 * seg


def test_dry_zone_lies_above_lefm_and_wet_below():
    # The same Griffith crack (a0 = 10 l_cz), the zone dry (pressure on the pre-set faces only) against the zone
    # pressurised: shielding raises the pressure at the tip's break above Griffith's p_c, the pressure inside the
    # zone lowers it (1.355 and 0.926 p_c with 160 segments, docs/continuum_ref.md); 80 segments reproduce both
    # to 0.1%, checked here to 1%
    dry = cohesive_crack(n_segments=80, n_steps=60, tip_opening_max=1.05)
    wet = cohesive_crack(n_segments=80, n_steps=60, tip_opening_max=1.05, zone_pressure=True)
    assert dry["p_at_tip_break"] / dry["p_lefm"] == pytest.approx(1.355, rel=0.01)
    assert wet["p_at_tip_break"] / wet["p_lefm"] == pytest.approx(0.926, rel=0.01)
    assert dry["unloading"] == 0.0 and wet["unloading"] == 0.0


def test_energy_balance_of_a_pressurised_zone():
    # With the zone pressurised, p acts on the whole crack, so the work it does, int p dV along the path, is the
    # elastic energy (p V - sum of t w over the zone) / 2 plus what the zone's tractions absorbed, int sigma dw
    # per unit length (both wings; one quarter holds one wing's half). Independent of how the path was found: it
    # checks the influence coefficients' reciprocity and the Newton solutions together; 0.5% (the trapezoidal
    # int p dV over 40 increments)
    r = cohesive_crack(n_segments=60, n_steps=40, tip_opening_max=1.3, zone_pressure=True)
    P = r["path"]
    work = float(np.sum(0.5 * (P["p"][1:] + P["p"][:-1]) * np.diff(P["volume"])))
    w = r["w_last"][1:]
    sig, _ = cohesive_law(w, 3e6, r["w_peak"], r["w_res"])
    ww = np.linspace(0.0, 1.0, 2001)[None, :] * w[:, None]
    s_path, _ = cohesive_law(ww, 3e6, r["w_peak"], r["w_res"])
    absorbed = 2.0 * r["segment"] * float(np.sum(np.sum(0.5 * (s_path[:, 1:] + s_path[:, :-1]) * np.diff(ww, axis=1), axis=1)))
    elastic = 0.5 * (P["p"][-1] * P["volume"][-1] - 2.0 * r["segment"] * float(np.sum(sig * w)))
    assert absorbed > 0.2 * work          # the zone took a real share: the check is not the elastic one alone
    assert work == pytest.approx(elastic + absorbed, rel=5e-3)


def test_bad_parameters_are_named():
    with pytest.raises(ContinuumError, match="outer"):
        cohesive_crack(outer="clamped")
    with pytest.raises(ContinuumError, match="window"):
        cohesive_crack(window=10.0)
    with pytest.raises(ContinuumError, match="law"):
        cohesive_crack(law="linear")
    with pytest.raises(ContinuumError, match="radius"):
        cohesive_crack(radius=0.5)


def test_command_line_writes_both_zones(tmp_path):
    # python -m continuum_ref cohesive-crack: result.json with the dry and the pressurised path; a bad --h is a
    # named error with exit status 2, not a traceback
    import json

    from continuum_ref.__main__ import main
    assert main(["cohesive-crack", "--out", str(tmp_path), "--h", "0.0087"]) == 0
    out = json.load(open(tmp_path / "result.json"))
    assert out["dry"]["p_at_tip_break"] > out["dry"]["p_lefm"] > out["pressurised"]["p_at_tip_break"]
    assert len(out["pressurised"]["path"]["volume"]) == len(out["pressurised"]["path"]["p"])
    assert main(["cohesive-crack", "--out", str(tmp_path), "--h", "-1"]) == 2
