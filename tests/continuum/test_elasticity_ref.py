"""continuum_ref elasticity: the pressurised borehole (Lame), the borehole under far-field stress (Kirsch) and
Sneddon's pressurised crack (opening, K_I by the J-integral, volume)."""
import numpy as np
import pytest

pytest.importorskip("dolfinx")

from continuum_ref import ContinuumError  # noqa: E402
from continuum_ref.elasticity import kirsch, sneddon  # noqa: E402
from verification.analytical import kirsch_stresses, sneddon_opening  # noqa: E402

A = 0.1


@pytest.mark.parametrize("p,sxx,syy", [(1e6, 0.0, 0.0), (0.0, -1e6, 0.0), (2e6, -3e6, -1e6)],
                         ids=["lame", "kirsch-uniaxial", "combined"])
def test_borehole_stresses(p, sxx, syy):
    """Hoop stress at the wall within 2% of its largest magnitude on the two axes; sigma_rr and sigma_tt
    along both rays for r >= 2a within 1% (the issue's bounds). P2 elements, h = a/16 at the wall (-0.2% measured there; -1.8% at a/8), plate 20a
    (its finite size shifts the far field by about (a/10a)^2 = 1%: the ray check is relative to the wall stress)."""
    r = kirsch(radius=A, pressure=p, sxx=sxx, syy=syy)
    scale = max(abs(p), abs(sxx), abs(syy)) * 3
    for ax, th in (("x_axis", 0.0), ("y_axis", np.pi / 2)):
        d = r[ax]
        srr, stt = kirsch_stresses(d["r"], th, A, p, sxx, syy)
        assert abs(d["stt"][0] - stt[0]) < 0.02 * scale, (ax, d["stt"][0], stt[0])
        far = d["r"] >= 2 * A
        assert np.abs(d["srr"][far] - srr[far]).max() < 0.01 * scale
        assert np.abs(d["stt"][far] - stt[far]).max() < 0.01 * scale


def test_bad_parameters_are_named():
    with pytest.raises(ContinuumError, match="nu"):
        kirsch(nu=0.5)
    with pytest.raises(ContinuumError, match="radius"):
        kirsch(radius=-1.0)


def test_sneddon_K_I_by_J_integral_opening_and_volume():
    """K_I = p sqrt(pi c) within 1% (the issue's bound), the centre opening and the crack volume
    pi c^2 p (1 - nu^2) 2 / E within 1%. P2 elements, h = c/40 at the crack, plate 40c: measured +0.2%,
    +0.1% and -0.1%; the plate's finite size (sec(pi c / W) ~ 1.003) is what remains at this size."""
    import math
    c, p, E, nu = 0.1, 1e6, 10e9, 0.25
    r = sneddon(c=c, pressure=p, E=E, nu=nu, h_tip=c / 40)
    assert r["K_I"] == pytest.approx(p * math.sqrt(math.pi * c), rel=0.01)
    assert r["w_centre"] == pytest.approx(float(sneddon_opening(0.0, c, p, E, nu)), rel=0.01)
    assert r["volume"] == pytest.approx(2 * math.pi * c * c * p * (1 - nu * nu) / E, rel=0.01)
    inner = r["x"] < 0.9 * c
    w = sneddon_opening(r["x"][inner], c, p, E, nu)
    assert np.abs(r["w"][inner] / w - 1).max() < 0.01


def test_sneddon_bad_parameters_are_named():
    with pytest.raises(ContinuumError, match="size_factor"):
        sneddon(size_factor=1.0)
    with pytest.raises(ContinuumError, match="E"):
        sneddon(E=-1.0)


def test_notched_borehole_tends_to_sneddon_as_the_borehole_shrinks():
    """Two radial cracks from a borehole of radius a << c (tip-to-tip 2c): K_I -> p sqrt(pi c). At a = c/100 in a
    40c plate, within 1% (measured -0.4% at h = c/40; -1.4% at a = c/40, the borehole's own effect). Both tips
    agree to 0.1% (the two are mirror images)."""
    import math
    from continuum_ref.elasticity import notched_borehole
    c = 0.02
    r = notched_borehole(radius=c / 100, crack_length=c * 0.99, width=40 * c, E=10e9, nu=0.25, pressure=1e6)
    assert r["K_I"] == pytest.approx(1e6 * math.sqrt(math.pi * c), rel=0.01)
    k1, k2 = r["K_I_tips"]
    assert k1 == pytest.approx(k2, rel=1e-3)
    assert r["initiation_pressure"](2 * r["K_I_over_p"]) == pytest.approx(2.0)
    # the face-jump estimate: its K_I within 3% of the J-integral's (measured -2.2%; the jumps are sampled 2-8
    # elements behind the tip and extrapolated), and no mode II on a symmetric, pressurised crack
    for kj, kJ, mix in zip(r["K_I_from_jumps_tips"], r["K_I_tips"], r["K_II_over_K_I_tips"]):
        assert kj == pytest.approx(kJ, rel=0.03)
        assert abs(mix) < 0.005


def test_notched_borehole_loads_the_wall_and_the_faces_linearly():
    """K_I(wall and faces) = K_I(wall) + K_I(faces) (linearity, to 1e-5: K = sqrt(J E') is linear only while mode II is nil; measured 2e-6), and the wall's share is a real load:
    with the wall alone K_I > 0, a fifth or more of the total on Example 4's geometry (measured 22%). Until the
    seventh session the wall was never loaded (its arcs were told from the cracks by their centre of mass, which
    lies inside the circle), so K_I / p came out 22% low; this test fails on that."""
    from continuum_ref.elasticity import notched_borehole
    kw = dict(radius=0.01, crack_length=0.02, width=0.2, h_tip=0.02 / 20)
    both = notched_borehole(**kw)["K_I"]
    wall = notched_borehole(crack_pressure=False, **kw)["K_I"]
    faces = notched_borehole(wall_pressure=False, **kw)["K_I"]
    assert wall + faces == pytest.approx(both, rel=1e-5)
    assert wall > 0.2 * both
    with pytest.raises(ContinuumError, match="wall_pressure"):
        notched_borehole(crack_pressure=False, wall_pressure=False)


def test_notched_borehole_at_an_angle_is_a_well_posed_problem():
    """Cracks at 30 degrees: the three far pins hold a node each (they once held none there, the outer edges being
    coarse, and the singular system's rigid rotation, whatever the LU made of it, entered K_I: MUMPS and PETSc's own
    LU then differed by 3e-4). Two LU packages give the same K_I and T to 1e-9, as two solves of one regular system
    do (rounding times the condition number)."""
    from petsc4py import PETSc

    import continuum_ref._dolfinx as dx
    from continuum_ref.elasticity import notched_borehole
    if not PETSc.Sys.hasExternalPackage("mumps"):
        pytest.skip("PETSc without MUMPS: one LU package only")
    kw = dict(angle_deg=30.0, h_tip=0.02 / 20, pressure=1e6)
    runs = {}
    for factor in ("mumps", "petsc"):
        real = dx.LinearSolver.__init__
        dx.LinearSolver.__init__ = lambda self, a, bcs, V, f=None, _r=real, _p=factor: _r(self, a, bcs, V, _p)
        try:
            runs[factor] = notched_borehole(**kw)
        finally:
            dx.LinearSolver.__init__ = real
    for key in ("K_I_tips", "T_eff_tips"):
        assert runs["mumps"][key] == pytest.approx(runs["petsc"][key], rel=1e-9), key


def test_kfouri_auxiliary_field_and_what_its_interaction_integral_measures():
    """The auxiliary field of `t_stress`: Hooke's law on its gradient gives Kfouri's closed-form stresses (1e-12),
    and the contour integral of its interaction with a uniform state sigma_0 around the tip, times E' / f, is
    sigma_0,11 - sigma_0,22: 1 for a crack-parallel stress, -1 for a crack-normal one, 0 for an isotropic one
    (1e-6; trapezoidal rule on 20,001 points of a circle). The last is why a face pressure enters T_eff."""
    import math
    from continuum_ref.elasticity import kfouri_gradient
    E, nu, f = 10e9, 0.25, 1.0
    mu, lam = E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))

    def hooke(G):
        eps = 0.5 * (G + G.T)
        return lam * np.trace(eps) * np.eye(2) + 2 * mu * eps, eps

    for th in (0.3, 1.2, 2.5, -2.0):
        r = 0.7
        s, _ = hooke(np.array(kfouri_gradient(r * math.cos(th), r * math.sin(th), E, nu, f)))
        c, sn = math.cos(th), math.sin(th)
        ref = -f / (math.pi * r) * np.array([[c ** 3, c * c * sn], [c * c * sn, c * sn * sn]])
        assert np.allclose(s, ref, rtol=0, atol=1e-12 * abs(ref).max())

    def contour(s0):
        e0 = (s0 - lam / (2 * (lam + mu)) * np.trace(s0) * np.eye(2)) / (2 * mu)    # plane strain, grad u0 = e0
        th = np.linspace(-math.pi, math.pi, 20001)
        val = []
        for t in th:
            G = np.array(kfouri_gradient(math.cos(t), math.sin(t), E, nu, f))
            s, eps = hooke(G)
            n = np.array([math.cos(t), math.sin(t)])
            val.append(np.sum(s0 * eps) * n[0] - (s @ n) @ e0[:, 0] - (s0 @ n) @ G[:, 0])
        return E / (1 - nu ** 2) * np.trapz(val, th) / f
    assert contour(np.diag([1.0, 0.0])) == pytest.approx(1.0, abs=1e-6)
    assert contour(np.diag([0.0, 1.0])) == pytest.approx(-1.0, abs=1e-6)
    assert abs(contour(-np.eye(2))) < 1e-6


def test_t_stress_of_a_pressurised_crack():
    """A pressurised Griffith crack (the notched borehole with a hole of c/100): the near-tip constant stresses
    are sigma_xx = sigma_yy = -p (Westergaard), so T = -p and the T of the equivalent free-faced crack T_eff = 0.
    Within 2% of p (measured 0.3-0.5%; the hole's own effect is of order (a/c)^2). A formula that lost the
    sigma_22 term or its sign would give T_eff = -p or +p."""
    from continuum_ref.elasticity import notched_borehole
    c = 0.02
    r = notched_borehole(radius=c / 100, crack_length=c * 0.99, width=40 * c, E=10e9, nu=0.25, pressure=1e6, h_tip=c / 40)
    for T, T_eff in zip(r["T_stress_tips"], r["T_eff_tips"]):
        assert T == pytest.approx(-1e6, abs=0.02e6)
        assert abs(T_eff) < 0.02e6


def test_kink_angle_of_the_maximum_hoop_stress_criterion():
    """Erdogan & Sih: no kink in mode I, -70.53 deg in pure mode II (K_II > 0), antisymmetric in K_II."""
    from continuum_ref.elasticity import kink_angle_deg
    assert kink_angle_deg(0.0) == 0.0
    assert kink_angle_deg(1e9) == pytest.approx(-70.53, abs=0.01)
    assert kink_angle_deg(-0.1) == pytest.approx(-kink_angle_deg(0.1))
    assert kink_angle_deg(0.1) == pytest.approx(-11.0, abs=0.3)


def test_notched_borehole_bad_geometry_is_named():
    from continuum_ref.elasticity import notched_borehole
    with pytest.raises(ContinuumError, match="crack_length"):
        notched_borehole(radius=0.01, crack_length=0.2, width=0.2)
    with pytest.raises(ContinuumError, match="radius"):
        notched_borehole(radius=0.0)
