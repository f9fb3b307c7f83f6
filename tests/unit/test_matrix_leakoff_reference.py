"""The reference of the kgd_permeable case (verification/analytical/matrix_leakoff.py), checked against computations
of its own parts that do not share its code: a Crank-Nicolson solution of the half-space's diffusion for a face's
leak-off, a different quadrature of the volume balance, and the limits (an impermeable rock, a vanishing diffusion
length)."""
import math

import numpy as np
import pytest

from verification.analytical import matrix_leakoff as ml
from verification.analytical.leakoff import kgd_k_leakoff
from verification.cases import kgd_permeable as kp


def _half_space_cn(P, t_end, c, S, depth, nz=1500, nt=3000):
    """Crank-Nicolson for p_t = c p_zz on 0 <= z <= depth (p = P(t) at z = 0, p = 0 at depth): the content S int p dz
    per unit area at t_end."""
    from scipy.linalg import solve_banded
    z = np.linspace(0.0, depth, nz + 1)
    dz = z[1] - z[0]
    dt = t_end / nt
    r = c * dt / dz ** 2
    n = nz - 1
    ab = np.zeros((3, n))
    ab[0, 1:] = -0.5 * r
    ab[1, :] = 1.0 + r
    ab[2, :-1] = -0.5 * r
    p = np.zeros(n)
    for k in range(nt):
        p0, p1 = P(k * dt), P((k + 1) * dt)
        rhs = (1.0 - r) * p
        rhs[1:] += 0.5 * r * p[:-1]
        rhs[:-1] += 0.5 * r * p[1:]
        rhs[0] += 0.5 * r * (p0 + p1)
        p = solve_banded((1, 1), ab, rhs)
    full = np.concatenate([[P(t_end)], p, [0.0]])
    return S * float(np.sum(0.5 * (full[1:] + full[:-1])) * dz)


def test_face_leakoff_is_carter_at_a_constant_pressure():
    kappa, c, P = 2e-9, 0.3, 1.5e6
    T = np.linspace(0.0, 0.02, 7) ** 1.3
    C_L = ml.carter_equivalent(P, kappa, c)
    assert ml.cumulative_face_leakoff(T[-1], T, np.full_like(T, P), kappa, c) == pytest.approx(
        2.0 * C_L * math.sqrt(T[-1]), rel=1e-12)


def test_face_leakoff_against_a_diffusion_solution():
    # a smooth face pressure from zero (no jump, so Crank-Nicolson converges at its order): the kernel's integral
    # against a direct solution of the half-space, S = kappa / c
    kappa, c, t_end = 1.25e-9, 0.2, 0.033

    def P(t):
        return 1e6 * math.sin(0.5 * math.pi * t / t_end) ** 2 * (1.0 + t / t_end)

    T = t_end * (np.arange(2001) / 2000.0)
    got = ml.cumulative_face_leakoff(t_end, T, [P(t) for t in T], kappa, c)
    want = _half_space_cn(P, t_end, c, kappa / c, depth=12.0 * math.sqrt(c * t_end))
    assert got == pytest.approx(want, rel=2e-4)
    # a factor of two in the storage or a lost sqrt(pi) would not pass
    assert abs(got / want - 1.0) < 0.01


def test_volume_balance_is_solved():
    # the marched l(t), P(t) put back into the balance, its leak-off integral by another quadrature
    # (tau = t - u^2 removes the kernel's singularity; the trapezoidal rule on a fine u grid)
    Ep, K_Ic = kp.constants()
    r = ml.kgd_k_matrix_leakoff([kp.T_END], Ep, K_Ic, kp.Q0, kp.A0, kp.KAPPA, kp.C_DIFF, steps=3000)
    T, L, P = r["grid"], r["grid_half_length"], r["grid_pressure"]
    for t in (0.004, 0.012, kp.T_END):
        u = np.linspace(0.0, math.sqrt(t), 40001)
        tau = t - u * u
        f = np.interp(tau, T, P * L)
        leaked = 4.0 * kp.KAPPA / math.sqrt(math.pi * kp.C_DIFF) * 2.0 * np.trapz(f, u)
        l, p = np.interp(t, T, L), np.interp(t, T, P)
        V = 2.0 * math.pi * p * l * l / Ep
        assert V + leaked == pytest.approx(kp.Q0 * t, rel=2e-4)


def test_impermeable_limit_is_the_storage_solution():
    Ep, K_Ic = kp.constants()
    t = np.array([0.008, 0.02, 0.033])
    dry = kgd_k_leakoff(t, Ep, K_Ic, kp.Q0, 0.0, kp.A0)
    tight = ml.kgd_k_matrix_leakoff(t, Ep, K_Ic, kp.Q0, kp.A0, 1e-22, kp.C_DIFF)
    np.testing.assert_allclose(tight["half_length"], dry["half_length"], rtol=1e-3)
    assert tight["t_breakdown"] == pytest.approx(dry["t_breakdown"], rel=2e-3)


def test_march_converges_in_its_steps():
    Ep, K_Ic = kp.constants()
    t = np.array([0.01, 0.033])
    a = ml.kgd_k_matrix_leakoff(t, Ep, K_Ic, kp.Q0, kp.A0, kp.KAPPA, kp.C_DIFF, steps=1000)["half_length"]
    b = ml.kgd_k_matrix_leakoff(t, Ep, K_Ic, kp.Q0, kp.A0, kp.KAPPA, kp.C_DIFF, steps=4000)["half_length"]
    np.testing.assert_allclose(a, b, rtol=2e-4)


def test_2d_tends_to_1d_as_the_diffusion_length_shrinks():
    # the same Carter-like strength kappa / sqrt(c) at a quarter of c: half the diffusion length, so the 2D
    # solution's excess leak-off (along the faces, ahead of the tip) about halves, and the grid converges
    Ep, K_Ic = kp.constants()
    t = np.array([kp.T_JUDGE, kp.T_END])
    gaps = []
    for scale in (1.0, 0.25):
        c, kappa = kp.C_DIFF * scale, kp.KAPPA * math.sqrt(scale)
        one = ml.kgd_k_matrix_leakoff(t, Ep, K_Ic, kp.Q0, kp.A0, kappa, c)["half_length"]
        two = ml.kgd_k_matrix_leakoff_2d(t, Ep, K_Ic, kp.Q0, kp.A0, kappa, c, 0.005 * math.sqrt(scale))["half_length"]
        gaps.append(two / one - 1.0)
    assert np.all(gaps[0] < 0) and np.all(gaps[1] < 0)      # the 2D matrix takes more
    assert np.all(np.abs(gaps[0]) < 0.015)
    assert np.all(np.abs(gaps[1]) < 0.7 * np.abs(gaps[0]))


def test_2d_grid_convergence():
    Ep, K_Ic = kp.constants()
    t = np.array([kp.T_JUDGE, kp.T_END])
    coarse = ml.kgd_k_matrix_leakoff_2d(t, Ep, K_Ic, kp.Q0, kp.A0, kp.KAPPA, kp.C_DIFF, 0.01)["half_length"]
    fine = ml.kgd_k_matrix_leakoff_2d(t, Ep, K_Ic, kp.Q0, kp.A0, kp.KAPPA, kp.C_DIFF, kp.DX_2D)["half_length"]
    # second order in dx: the 5 mm grid is then within a third of this gap of the limit
    assert np.all(np.abs(fine / coarse - 1.0) < 0.004)
