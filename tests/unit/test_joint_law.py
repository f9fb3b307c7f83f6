"""The joint kernel's constitutive law, end by end, against the law written here from its sources and nothing of the
code under test: the pre-peak curves f (2x - x^2) in tension and shear, Mohr-Coulomb strength under compression, the
mixed-mode damage D = sqrt(((o - o_p)+ / (o_r - o_p))^2 + ((|s| - s_p)+ / (s_r - s_p))^2) and Munjiza's softening
multiplier z(D) with a = 0.63, b = 1.8, c = 6 (Munjiza 2004, Sect. 7; Evans & Marathe 1968; docs/physics.md), the
residual opening and slip from GI and GII through the integral of z, computed here by quadrature. One joint of two
ends, turned by a generic angle, at generic parameters (no ratio of ft to c, of GI to GII, or tan phi that hides a
swap); each state is reached in one call from rest, so the kernel's history plays no part but where a test says so.

The tolerance, 1e-9 relative, is rounding: the kernel and these lines compute the same closed forms in a different
order (and the quadrature of z is good to 1e-12)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from fdem.kernels import joints

# Munjiza (2004) softening constants, written here, not read from the code under test
A, B, C = 0.63, 1.8, 6.0
PF, H = 4.0e10, 0.05                  # penalty Pa, the joint's initial length m (so k_n = pf / h)
FT, COH, TANPHI, GI, GII = 3.0e6, 5.0e6, 0.6, 30.0, 150.0
THETA = 0.7                           # the joint's direction, rad
K_N = PF / H
O_P = 2.0 * FT * H / PF               # peak opening
S_P = 2.0 * COH * H / PF              # peak slip without compression


def z_munjiza(D):
    if D >= 1.0:
        return 0.0
    return (1.0 - (A + B - 1.0) / (A + B) * math.exp(D * (A + C * B) / ((A + B) * (1.0 - A - B)))) * (
        A * (1.0 - D) + B * (1.0 - D) ** C)


Z_INT = quad(z_munjiza, 0.0, 1.0, epsabs=1e-14, epsrel=1e-13)[0]
D_OPEN = GI / (FT * Z_INT)            # o_r - o_p: the softening branch dissipates GI
D_SLIP = GII / (COH * Z_INT)          # s_r - s_p: it dissipates GII


def one_joint(o, s, damage=None, state=None):
    """The kernel on one joint whose B side sits at opening o and slip s (m, the same at both ends) from A:
    (damage (2,), the force on A's first node n0 (2,) N/m in the joint's own frame [along t, along n], broken)."""
    t = np.array([math.cos(THETA), math.sin(THETA)])
    n = np.array([t[1], -t[0]])       # A lies on the left of n0 -> n1 (counter-clockwise): n points out of A
    d = o * n + s * t                 # where B's nodes sit from A's: m0 faces n0, m1 faces n1
    x = np.array([[0.0, 0.0], H * t, d, H * t + d]) + np.array([1.3, -0.4])     # n0, n1, m0, m1, anywhere
    law = joints.material_law(PF, FT, COH, TANPHI, GI, GII)
    dmg = np.zeros((1, 2)) if damage is None else damage
    st = np.zeros((1, 2, 2)) if state is None else state
    slots = np.zeros((4, 2, 2))
    broken = np.zeros(1, bool)
    joints.joint_forces(x, np.array([[0, 1, 2, 3]]), np.array([H]), np.zeros(1, np.int64), law, np.zeros((0, 2)),
                        np.ones(1, bool), broken, dmg, st, np.zeros(1), np.zeros(1), np.zeros(1, bool), slots)
    f_n0 = slots[0, joints.SLOT_OF[0]]
    return dmg[0].copy(), np.array([f_n0 @ t, f_n0 @ n]), bool(broken[0])


def assert_force(f, sig, tau):
    """f is the force on n0 of tractions sig and tau, to rounding of the largest component (the turned frame mixes
    them)."""
    expected = expected_force_on_n0(sig, tau)
    np.testing.assert_allclose(f, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


def expected_force_on_n0(sig, tau):
    """The end's traction (sig along n, tau along t, as B pulls) over its half of the joint, L / 2: tension pulls A
    towards B (along +n), and a positive slip drags A along +t."""
    return np.array([0.5 * H * tau, 0.5 * H * sig])


def test_pre_peak_curves_in_tension_and_shear():
    x, y = 0.55, 0.35
    D, f, broken = one_joint(x * O_P, -y * S_P)
    assert D.tolist() == [0.0, 0.0] and not broken
    sig = FT * (2 * x - x * x)
    tau = -COH * (2 * y - y * y)      # the slip is negative: so is its traction
    assert_force(f, sig, tau)


def test_compression_is_linear_and_raises_the_shear_strength_by_mohr_coulomb():
    o = -0.8 * O_P
    fs = COH + K_N * abs(o) * TANPHI  # c + sigma_n tan(phi), sigma_n = k_n |o| in compression
    sp = 2.0 * fs * H / PF
    y = 0.6
    D, f, _ = one_joint(o, y * sp)
    assert D.tolist() == [0.0, 0.0]
    assert_force(f, K_N * o, fs * (2 * y - y * y))


@pytest.mark.parametrize("ro, rs, slip_sign", [(0.3, 0.4, 1.0), (0.45, 0.2, -1.0), (0.0, 0.7, -1.0),
                                               (0.62, 0.0, 1.0)])
def test_mixed_mode_damage_and_the_softening_multiplier(ro, rs, slip_sign):
    o = O_P + ro * D_OPEN
    s = slip_sign * (S_P + rs * D_SLIP)
    if ro == 0.0:
        o = 0.9 * O_P                 # below the peak opening: only the slip damages
    D_expected = math.sqrt(ro * ro + rs * rs)
    D, f, broken = one_joint(o, s)
    np.testing.assert_allclose(D, [D_expected, D_expected], rtol=1e-9)
    assert not broken
    z = z_munjiza(D_expected)
    x = o / O_P
    sig = FT * z if x >= 1.0 else FT * (2 * x - x * x) * z
    assert_force(f, sig, slip_sign * COH * z)


def test_shear_damage_under_compression_uses_the_raised_peak_slip():
    o = -0.5 * O_P
    fs = COH + K_N * abs(o) * TANPHI
    sp = 2.0 * fs * H / PF
    s = -(sp + 0.35 * D_SLIP)
    D, f, _ = one_joint(o, s)
    np.testing.assert_allclose(D, [0.35, 0.35], rtol=1e-9)
    assert_force(f, K_N * o, -fs * z_munjiza(0.35))


def test_damage_is_kept_on_unloading_and_the_joint_breaks_at_one():
    o = O_P + 0.5 * D_OPEN
    D, _, _ = one_joint(o, 0.0)
    st = np.zeros((1, 2, 2))
    st[0, :, 0] = o
    D2, f, broken = one_joint(0.5 * O_P, 0.0, damage=D[None, :].copy(), state=st)
    np.testing.assert_allclose(D2, [0.5, 0.5], rtol=1e-9)
    assert not broken
    assert_force(f, FT * 0.75 * z_munjiza(0.5), 0.0)
    D3, f3, broken3 = one_joint(O_P + 1.01 * D_OPEN, 0.0)
    assert D3.tolist() == [1.0, 1.0] and broken3 and f3.tolist() == [0.0, 0.0]


def test_the_integral_of_z_that_sets_the_residual_opening():
    assert joints.SOFTENING_INTEGRAL == pytest.approx(Z_INT, rel=1e-9)
