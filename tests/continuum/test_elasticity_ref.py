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
