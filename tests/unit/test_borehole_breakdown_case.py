"""The borehole_breakdown case loads its wall as its references assume: the wall's mechanical pressure and, in the
penetrating run, the pore pressure held at the wall are the same pressure P(t) at every time, and the onset is read
as that P (Hubbert & Willis and Haimson & Fairhurst are formulas in the wall's whole pressure). Until the
twenty-sixth session the pore pressure rose from 0 while the mechanical pressure rose from the in-situ 5 MPa, and
the reading was P_END t / RAMP: this test fails on that set-up."""
import numpy as np
import pytest

from verification.cases import borehole_breakdown as bb


def _at(schedule, t):
    s = np.asarray(schedule, dtype=float)
    return float(np.interp(t, s[:, 0], s[:, 1]))


@pytest.mark.parametrize("penetrating", [False, True])
def test_the_wall_s_mechanical_and_pore_pressures_are_the_reading(penetrating):
    sc = bb.scene(bb.A / 2, penetrating)
    mech = [b for b in sc.data["mechanical_bc"] if b["boundary"] == "bore"]
    hyd = [b for b in sc.data["hydraulic_bc"] if b["boundary"] == "bore"]
    assert len(hyd) == (1 if penetrating else 0)
    for t in np.linspace(0.0, bb.RAMP, 7):
        total = sum(_at(b["schedule"], t) if b.get("schedule") else b["value"][0] for b in mech)
        assert total == pytest.approx(bb.wall_pressure(t), rel=1e-12)
        if penetrating:
            assert _at(hyd[0]["schedule"], t) == pytest.approx(total, rel=1e-12)
    assert bb.wall_pressure(0.0) == pytest.approx(-bb.SIG) and bb.wall_pressure(bb.RAMP) == pytest.approx(bb.P_END)
