"""The M-vertex similarity solver (verification/analytical/m_vertex.py) against what is known without it.

- Its Cauchy-integral elasticity against two closed pairs: Griffith's ellipse 4 sqrt(1 - xi^2) under the uniform
  pressure 1, and Adachi & Detournay's W** under 2 - pi |xi|; and the inlet pressure of each Gegenbauer term
  against their closed form P*_j(0) (a Beta function, written in propagation.py). Tolerance 1e-9: quadrature to
  1e-12, the closed forms exact.
- The closed-form integral of W** against adaptive quadrature (1e-10).
- The solution against Adachi & Detournay's published gamma = 0.61524 (to 1e-3) and their 7-term series
  (propagation.kgd_m_opening) for w(x)/w(0) at x/l = 0.1 ... 0.8 (to 5e-3): the solver is the reference for a 2%
  judgement of FDEM's profile, so it must be good to a quarter of that; gamma's 1e-3 is the truncation of the two
  series (neither carries the M tip's non-analytic correction terms), which the published 5 figures outrun.
- Deliberate errors it must see: the lubrication's 2/3 (the tip's speed term) as 1/2 moves gamma by more than 1%.
"""
import math
import warnings

import numpy as np
import pytest
from scipy import integrate

from verification.analytical import m_vertex as mv
from verification.analytical import propagation as an


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        yield


@pytest.mark.parametrize("xi", [0.0, 0.35, 0.9])
def test_the_cauchy_integral_gives_griffiths_uniform_pressure(xi):
    # Omega = 4 sqrt(1 - s^2): Omega' = (1 - s^2)^(-1/2) (-4 s)
    pi = mv.hilbert(lambda s: -4.0 * s, xi, a=-0.5) / (4.0 * math.pi)
    assert abs(pi - 1.0) < 1e-9


@pytest.mark.parametrize("xi", [0.05, 0.4, 0.85])
def test_the_cauchy_integral_of_w_star_star_is_two_less_pi_xi(xi):
    pi = mv.hilbert(lambda s: float(mv.source_term_slope(s)), xi, a=0.0) / (4.0 * math.pi)
    assert abs(pi - (2.0 - math.pi * xi)) < 1e-9
    assert abs(mv.source_term_pressure(xi) - (2.0 - math.pi * xi)) < 1e-15


def test_each_gegenbauer_terms_inlet_pressure_is_adachi_and_detournays_beta_function():
    from scipy.special import beta
    a = 2.0 / 3.0
    for j in range(1, 7):
        if j == 1:
            closed = a / (2.0 * math.pi) * beta(0.5, a)
        else:
            closed = -0.5 * (2 * a - 1) * (2 * j - 1) / (4.0 * math.pi * (j - 1 + a)) * beta(0.5 - j, a + j)
        assert abs(mv.tip_term_pressure(j, 0.0)[0] - closed) < 1e-9, j


def test_the_closed_integral_of_w_star_star_is_the_quadratures():
    for x in (0.0, 0.2, 0.6, 0.97):
        num, _ = integrate.quad(lambda s: float(mv.source_term(s)), x, 1.0, epsabs=1e-13, limit=200)
        assert abs(mv.source_term_integral(x)[0] - num) < 1e-10


def test_the_tip_terms_integral_is_the_quadratures():
    for j in (1, 3):
        for x in (0.0, 0.5, 0.9):
            num, _ = integrate.quad(lambda s: float(mv.tip_term(j, s)), x, 1.0, epsabs=1e-13, limit=200)
            assert abs(mv.tip_term_integral(j, x)[0] - num) < 1e-10


def test_the_solution_is_adachi_and_detournays():
    sol = mv.solve()
    assert sol["residual"] < 1e-3
    assert abs(sol["gamma"] / an.M_VERTEX_GAMMA - 1.0) < 1e-3, sol["gamma"]
    xi = np.arange(1, 9) / 10.0
    published = an.kgd_m_opening(xi, 1.0, 1.0, 1.0 / 12.0, 1.0) / an.kgd_m_inlet_opening(1.0, 1.0, 1.0 / 12.0, 1.0)
    assert np.abs(mv.opening_ratio(xi) / published - 1.0).max() < 5e-3
    # the profile falls, and ends at the M tip's (1 - xi)^(2/3)
    r = mv.opening_ratio(np.array([0.99, 0.999]))
    assert 0 < r[1] < r[0] < 0.2
    assert abs(math.log(r[0] / r[1]) / math.log(10.0) - 2.0 / 3.0) < 0.05


def test_a_wrong_tip_speed_term_moves_gamma(monkeypatch):
    right = mv.solve()["gamma"]
    mv.solve.cache_clear()
    monkeypatch.setattr(mv, "SPEED_TERM", 0.5)
    try:
        wrong = mv.solve()["gamma"]
    finally:
        mv.solve.cache_clear()
    assert abs(wrong / right - 1.0) > 1e-2


def test_the_convergence_figures_in_the_docs_are_the_solvers():
    import os
    import re
    text = open(os.path.join(os.path.dirname(__file__), "..", "..", "docs", "propagation.md")).read()
    m = re.search(r"with 4,\s+6, 8 and 10 terms gamma is ([\d.]+), ([\d.]+), ([\d.]+) and ([\d.]+), and the ratio at "
                  r"x/l = 0.8 lies ([\d.]+)%, ([\d.]+)%,\s+([\d.]+)% and ([\d.]+)% above", text)
    assert m, "the sentence on the solver's convergence is gone from docs/propagation.md"
    xi = np.array([0.8])
    published = an.kgd_m_opening(xi, 1.0, 1.0, 1.0 / 12.0, 1.0) / an.kgd_m_inlet_opening(1.0, 1.0, 1.0 / 12.0, 1.0)
    for k, n in enumerate((4, 6, 8, 10)):
        assert f"{mv.solve(n_terms=n)['gamma']:.5f}" == m.group(1 + k)
        assert f"{100 * (mv.opening_ratio(xi, n_terms=n)[0] / published[0] - 1):.2f}" == m.group(5 + k)
