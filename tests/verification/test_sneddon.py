"""Sneddon's pressurised line crack, by the solid alone (face pressure) and through the fluid coupling path.

A crack of half-length c = 0.1 m in a 20c x 20c plate, uniform p = 1 MPa on its faces, plane strain,
h = c/20 along the crack, pf = 1000 E (so the joints' artificial compliance, about E/pf, is 0.1%),
solved to equilibrium by dynamic relaxation (time.mode = "quasi_static"); the scene is the verification
case's (verification/cases/sneddon.py). Sneddon: w(x) = 4 p (1 - nu^2) / E sqrt(c^2 - x^2).
Tolerance 5% at the centre (the issues' bound); measured -3.2% at c/20 (-5.6% at c/10, -2.1% at c/40:
docs/verification/report.md), the CST under-estimate of a singular field converging at about O(h^0.8).
"""
import numpy as np
import pytest

import fdem
from verification.analytical import sneddon_opening
from verification.cases.sneddon import C, E, NU, P, crack_openings, sneddon_scene


@pytest.mark.parametrize("fluid", [False, True], ids=["face-pressure", "fluid-coupling"])
def test_sneddon_opening_at_h_c_over_20(fluid):
    sim = fdem.Simulation(sneddon_scene(C / 20, fluid))
    sim.run()
    assert sim.stop_reason.startswith("equilibrium")
    x, un, _ = crack_openings(sim)
    w = sneddon_opening(x, C, P, E, NU)
    i = np.argmin(np.abs(x))
    assert abs(un[i] / w[i] - 1.0) < 0.05, un[i] / w[i] - 1.0
    # the whole profile follows the ellipse (looser near the tips, where the field is singular)
    inner = w > 0.5 * w.max()
    assert np.abs(un[inner] / w[inner] - 1).max() < 0.10   # measured 8.4% where w = w_max / 2
