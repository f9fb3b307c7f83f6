"""continuum_ref.poroelasticity (Biot, Taylor-Hood P2-P1, BDF2 or backward Euler) against Terzaghi's closed form, computed
apart in verification/analytical/poroelastic.py, at generic parameters (nu = 0.3, alpha = 0.9: a wrong alpha, M or
Lame constant moves p0, c_v or the settlements)."""
import functools
import json
import os
import subprocess
import sys

import numpy as np
import pytest

dolfinx = pytest.importorskip("dolfinx")

from continuum_ref import ContinuumError  # noqa: E402
from continuum_ref.poroelasticity import terzaghi  # noqa: E402
from verification.analytical.poroelastic import terzaghi_parameters, terzaghi_pressure, terzaghi_settlement  # noqa: E402

PAR = dict(E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=1e-10, load=1e6)


def errors(r):
    """Largest |p - series| / load over the centre line and |s - series| / s_inf over the output times."""
    c = terzaghi_parameters(PAR["E"], PAR["nu"], PAR["alpha"], PAR["M"], PAR["kappa"], PAR["load"], 1.0)
    ep = max(np.abs(p - terzaghi_pressure(r["depth"], t, c["p0"], c["c_v"], 1.0)).max() for p, t in zip(r["p"], r["t"]))
    es = max(abs(s - terzaghi_settlement(t, c["s0"], c["s_inf"], c["c_v"], 1.0)) for s, t in zip(r["settlement"], r["t"]))
    return ep / PAR["load"], es / c["s_inf"], c


def test_the_undrained_start_is_the_closed_forms():
    """At t = 0+ the column is undrained: p0 = alpha M load / (m_d + alpha^2 M) everywhere and the settlement
    load H / m_u; both are exact in the finite-element space (uniform fields), so to rounding."""
    r = terzaghi(ny=8, steps_per_decade=5, times_T=(0.01,), **PAR)
    _, _, c = errors(r)
    assert np.allclose(r["p_initial"], c["p0"], rtol=1e-10)
    assert r["settlement_initial"] == pytest.approx(c["s0"], rel=1e-10)
    assert r["c_v"] == pytest.approx(c["c_v"], rel=1e-12)


def test_consolidation_within_one_percent_of_the_load():
    """Issue #27: within 1% of the load (pressure) at the target resolution; the settlement within 1% of its final
    value. Target: 32 cells over H, 40 steps per decade of T from 1e-4 to 1, chosen after a first sweep of 8-32
    cells with backward Euler (first order in dt: its error, not the mesh's, led at late times); BDF2 since."""
    ep, es, _ = errors(terzaghi(ny=32, steps_per_decade=40, **PAR))
    assert ep < 0.01 and es < 0.01, (ep, es)


@pytest.mark.parametrize("scheme, low, high", [("bdf2", 1.7, 2.3), ("euler", 0.8, 1.2)])
def test_each_scheme_converges_at_its_order_in_the_step(scheme, low, high):
    """The settlement's error at 10, 20 and 40 steps per decade (32 cells, where the step's error leads the
    settlement's): BDF2 second order (a wrong coefficient of its history makes it first order or inconsistent),
    backward Euler first order, fitted from log dt against log e."""
    e = [errors(terzaghi(ny=32, steps_per_decade=s, scheme=scheme, **PAR))[1] for s in (10, 20, 40)]
    order = np.polyfit(np.log([1 / 10, 1 / 20, 1 / 40]), np.log(e), 1)[0]
    print(scheme, "Terzaghi settlement errors", e, "observed order", order)
    assert low < order < high and e[2] < e[1] < e[0]


def test_bdf2_steps_are_exact_on_quadratics_and_refuse_a_jump():
    """The variable-step BDF2 as a backward-Euler step (continuum_ref.poroelasticity._bdf2): for y = t^2 (y' = 2 t),
    y_new - (c1 y_n - c2 y_{n-1}) = dt_eff y'(t_new) exactly at any step ratio below 1 + sqrt(2); a larger ratio
    (where the variable-step BDF2 loses zero-stability) is refused by name."""
    from continuum_ref.poroelasticity import _bdf2
    for t_nm1, t_n, t_new in ((0.0, 1.0, 2.0), (0.3, 1.0, 1.25), (1.0, 1.5, 2.6)):
        dt_eff, c1, c2 = _bdf2(t_new - t_n, t_n - t_nm1)
        assert t_new ** 2 - (c1 * t_n ** 2 - c2 * t_nm1 ** 2) == pytest.approx(dt_eff * 2 * t_new, rel=1e-13)
    assert _bdf2(0.5, None) == (0.5, 1.0, 0.0)
    with pytest.raises(ContinuumError, match="sqrt"):
        _bdf2(2.5, 1.0)


@pytest.mark.parametrize("kw, key", [({"kappa": 0.0}, "kappa"), ({"alpha": 1.5}, "alpha"), ({"nu": 0.5}, "poisson_ratio"),
                                     ({"ny": 1}, "ny"), ({"times_T": (0.0,)}, "times_T"), ({"scheme": "cn"}, "scheme")])
def test_bad_parameters_are_named(kw, key):
    with pytest.raises(ContinuumError, match=key):
        terzaghi(**kw)


def test_command_line_writes_the_result(tmp_path):
    r = subprocess.run([sys.executable, "-m", "continuum_ref", "terzaghi", "--out", str(tmp_path), "--h", "0.125"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    res = json.load(open(tmp_path / "result.json"))
    assert len(res["T"]) == 6 and len(res["p"][0]) == len(res["depth"]) and res["mpi_ranks"] == 1
    assert res["scheme"] == "bdf2"
    assert os.path.exists(tmp_path / "fields.xdmf")
    r = subprocess.run([sys.executable, "-m", "continuum_ref", "kirsch", "--out", str(tmp_path), "--scheme", "euler"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 2 and "--scheme" in r.stderr and "kirsch" in r.stderr and "Traceback" not in r.stderr


# --- Mandel's problem ----------------------------------------------------------------------------------------------
from continuum_ref.poroelasticity import mandel  # noqa: E402
from verification.analytical.poroelastic import (mandel_parameters, mandel_pressure,  # noqa: E402
                                                 mandel_top_displacement)

MPAR = dict(E=1e9, nu=0.3, alpha=0.9, M=5e9, kappa=1e-10, force=1e6)


def test_mandels_closed_form_has_its_limits():
    """The series, checked on itself: undrained at t = 0+ (p = p0 = F B (1 + nu_u) / (3 a) inside, U = -F (1 - nu_u)
    b / (2 G a)), the Mandel-Cryer rise above p0 at the centre, drained at late times (U -> -F (1 - nu) b / (2 G a))."""
    par = mandel_parameters(MPAR["E"], MPAR["nu"], MPAR["alpha"], MPAR["M"], MPAR["kappa"], MPAR["force"], 1.0)
    t = lambda T: T / par["c"]  # noqa: E731
    assert mandel_pressure(np.array([0.0, 0.5]), t(1e-8), par, 1.0, MPAR["nu"]) == pytest.approx(par["p0"], rel=1e-4)
    assert mandel_pressure(np.array([0.0]), t(0.05), par, 1.0, MPAR["nu"])[0] > 1.05 * par["p0"]
    u_drained = -MPAR["force"] * (1 - MPAR["nu"]) / (2 * par["G"])
    assert mandel_top_displacement(t(1e-8), par, 1.0, 1.0, MPAR["nu"], MPAR["force"]) == pytest.approx(
        mandel_top_displacement(0.0, par, 1.0, 1.0, MPAR["nu"], MPAR["force"]), rel=1e-3)
    assert mandel_top_displacement(t(10.0), par, 1.0, 1.0, MPAR["nu"], MPAR["force"]) == pytest.approx(u_drained, rel=1e-9)


def mandel_errors(r):
    par = mandel_parameters(MPAR["E"], MPAR["nu"], MPAR["alpha"], MPAR["M"], MPAR["kappa"], MPAR["force"], 1.0)
    ec = max(abs(pc - mandel_pressure(np.array([0.0]), t, par, 1.0, MPAR["nu"])[0]) for pc, t in zip(r["p_centre"], r["t"]))
    eu = max(abs(U / mandel_top_displacement(t, par, 1.0, 1.0, MPAR["nu"], MPAR["force"]) - 1)
             for U, t in zip(r["plate_u"], r["t"]))
    return ec / par["p0"], eu, par


def test_mandel_undrained_start_and_the_rigid_plate():
    """The undrained start is uniform p0 and the plate's undrained settlement, exact in the space (to rounding);
    the plate carries the prescribed force (the displacement U combines the two solves so that it does)."""
    r = mandel(nx=8, ny=8, steps_per_decade=5, times_T=(0.01,), **MPAR)
    _, _, par = mandel_errors(r)
    assert np.allclose(r["p_initial"][:-1], par["p0"], rtol=1e-9)
    assert r["plate_u_initial"] == pytest.approx(mandel_top_displacement(0.0, par, 1.0, 1.0, MPAR["nu"], MPAR["force"]),
                                                 rel=1e-9)
    assert r["c"] == pytest.approx(par["c"], rel=1e-12)


def test_mandel_within_two_percent_with_the_mandel_cryer_rise():
    """Issue #27: the centre's pore pressure over time (the rise above p0 included) and the plate's displacement
    within 2% (of p0; relative), BDF2 (backward Euler, first order in dt, led the error at late times in a first sweep
    of 8-32 cells), at the quick report's target: 16 x 16 cells and 40 steps per decade of T (the full report judges
    32 x 32 at 80 steps per decade; verification/cases/mandel.py)."""
    r = mandel(nx=16, ny=16, steps_per_decade=40, **MPAR)
    ec, eu, par = mandel_errors(r)
    assert ec < 0.02 and eu < 0.02, (ec, eu)
    assert max(r["p_centre"]) > 1.03 * par["p0"]          # the Mandel-Cryer effect, computed


@pytest.mark.parametrize("case", ["terzaghi", "mandel"])
def test_under_mpi_the_result_is_the_serial_one(case, tmp_path, continuum_cli):
    """`mpirun -n 2 python -m continuum_ref CASE` gives the serial result: the same linear systems solved by a
    direct solver on another partition, so to 1e-8 of the scale (the LU's rounding, compounded over the steps)."""
    out = {n: continuum_cli(case, tmp_path / f"np{n}", 0.125, ranks=n) for n in (1, 2)}
    assert out[2]["mpi_ranks"] == 2
    scale = np.abs(out[1]["p"]).max()
    assert np.abs(np.array(out[2]["p"]) - np.array(out[1]["p"])).max() < 1e-8 * scale
    key = "settlement" if case == "terzaghi" else "plate_u"
    assert out[2][key] == pytest.approx(out[1][key], rel=1e-8)


def test_the_borehole_front_and_its_undrained_wall():
    """continuum_ref.poroelasticity.borehole against the radial diffusion solution (Carslaw & Jaeger's K0 solution
    by Gaver-Stehfest, verification/analytical/poroelastic.py; exact for this problem in an infinite medium since the
    displacement is irrotational, Detournay & Cheng 1988), at h = a / 4 and generic parameters. At T = 1 and 2 the
    profile's length sqrt(c t) is a or more: P1 interpolation of its curvature errs by about h^2 / 8 |p''| ~ 0.8% of
    p_w, the step (BDF2 at 40 steps per decade) by no more than backward Euler's about as much (a relative step of
    5.9% on |t dp/dt| <= p_w / 4), so 2%. The undrained start is Lame's: p = 0 (the field is isochoric) and the wall moves out by p_w a / (2 mu),
    within 1%: the straight-sided wall (eight segments per quarter, sagitta 0.5% of a) and the disc's finite size,
    (a / R)^2 = 2.5e-5."""
    from continuum_ref.poroelasticity import borehole
    from verification.analytical.poroelastic import radial_diffusion_pressure
    E, nu, a, p_w = 1.3e9, 0.27, 0.1, 1e6
    r = borehole(a=a, E=E, nu=nu, alpha=0.8, M=4e9, kappa=4e-10, p_w=p_w, h_wall=a / 4, times_T=(1.0, 2.0))
    errs = [np.nanmax(np.abs(p - radial_diffusion_pressure(r["r"], t, a, r["c"], p_w))) / p_w
            for p, t in zip(r["p"], r["t"])]
    print("borehole errors", errs, "p_initial", np.nanmax(np.abs(r["p_initial"])) / p_w, "u_wall",
          r["u_wall_initial"] / (p_w * a * (1 + nu) / E) - 1)
    assert max(errs) < 0.02
    assert np.nanmax(np.abs(r["p_initial"])) < 0.01 * p_w
    assert r["u_wall_initial"] == pytest.approx(p_w * a * (1 + nu) / E, rel=0.01)


@functools.lru_cache(maxsize=None)
def _coarse_borehole():
    from continuum_ref.poroelasticity import borehole
    return borehole(a=0.1, E=1.3e9, nu=0.27, alpha=0.8, M=4e9, kappa=4e-10, p_w=1e6, h_wall=0.1 / 2,
                    times_T=(1.0, 2.0))


def test_the_borehole_front_at_h_a_over_2():
    """The first form of the borehole test, at h = a / 2: the profile sqrt(c t) is a wide at T = 1, two cells, where
    P1 interpolation of its curvature errs by about h^2 / 8 |p''| ~ 3% of p_w, so 3% at T = 1 and 2; the undrained
    p = 0 within 1%."""
    from verification.analytical.poroelastic import radial_diffusion_pressure
    r = _coarse_borehole()
    for p, t in zip(r["p"], r["t"]):
        assert np.nanmax(np.abs(p - radial_diffusion_pressure(r["r"], t, 0.1, r["c"], 1e6))) < 0.03 * 1e6
    assert np.nanmax(np.abs(r["p_initial"])) < 0.01 * 1e6


@pytest.mark.xfail(strict=True, reason="measured -2.9% at h = a / 2 against the 1% first stated (P2's error on the "
                                       "wall): the straight-sided wall, about four segments per quarter, is the "
                                       "likely cause; the h = a / 4 test above holds 1%")
def test_the_borehole_wall_at_h_a_over_2_within_one_percent():
    """The first form's wall check, kept as it failed: the undrained wall moves out by p_w a / (2 mu) within 1%."""
    r = _coarse_borehole()
    assert r["u_wall_initial"] == pytest.approx(1e6 * 0.1 * (1 + 0.27) / 1.3e9, rel=0.01)
