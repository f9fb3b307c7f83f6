"""The dynamic borehole reference (verification/analytical/poroelastic_dynamic.py) against what is known of it:
without inertia it is the radial diffusion solution (exact for the quasi-static problem), dry and at rest it is
Lame's disc, and its sudden load travels at the P-wave speed. At nu = 0.3, alpha = 0.9 (not special values)."""
import numpy as np

from verification.analytical import poroelastic as pe
from verification.analytical import poroelastic_dynamic as pd

A, P_W, E, NU, ALPHA, M, KAPPA = 0.1, 1e6, 1e9, 0.3, 0.9, 5e9, 4e-10


def test_without_inertia_it_is_the_radial_diffusion_solution():
    """rho = 0: the coupled quasi-static problem, whose pore pressure diffuses alone with c = kappa M m_d / m_u
    (Detournay & Cheng 1988). Within 2e-3 of p_w: the disc's held rim (R = 200 a) adds a uniform strain of order
    (a / R)^2 times the expansion near the well, and backward Euler's first-order step (1e-6 s against t >= 4 ms)."""
    c = pe.terzaghi_parameters(E, NU, ALPHA, M, KAPPA, 1.0, 1.0)["c_v"]
    T = np.array([0.2, 1.0])
    r = pd.borehole_dynamic(A, 200 * A, E, NU, ALPHA, M, KAPPA, 0.0, 0.0, P_W, T * A * A / c, h_near=2e-3,
                            r_near=1.0, dt=1e-6)
    near = r["r"] <= 10 * A
    for p, t in zip(r["p"], r["t"]):
        ref = pe.radial_diffusion_pressure(r["r"][near], t, A, c, P_W)
        assert np.abs(p[near] - ref).max() < 2e-3 * P_W
        assert np.abs(p[near] - ref).max() > 0.0           # computed, not copied


def test_dry_and_at_rest_it_is_lames_disc_with_a_held_rim():
    """alpha = 0, heavily damped to rest: u = A r + B / r with sigma_rr(a) = -p_w and u(R) = 0, within 5e-4 of the
    wall's displacement (linear elements on 4 mm, second order: 2e-4 at 2 mm)."""
    R = 1.0
    r = pd.borehole_dynamic(A, R, E, NU, 0.0, M, KAPPA, 2000.0, 3000.0, P_W, [0.05], h_near=4e-3, r_near=0.5,
                            dt=2e-6)
    lame = pd.lame_fixed_rim(r["r"], A, R, E, NU, P_W)
    assert np.abs(r["u"][-1] - lame).max() < 5e-4 * lame[0]


def test_the_sudden_load_travels_at_the_p_wave_speed():
    """Dry and undamped, the wall's load reaches r = 5 a at (5 a - a) / c_p, c_p = sqrt((lam + 2 mu) / rho): still
    at rest at 0.8 of that time, moving at 1.2 of it."""
    lam, mu = E * NU / ((1 + NU) * (1 - 2 * NU)), E / (2 * (1 + NU))
    c_p = np.sqrt((lam + 2 * mu) / 2000.0)
    t_arrive = 4 * A / c_p
    r = pd.borehole_dynamic(A, 2.0, E, NU, 0.0, M, KAPPA, 2000.0, 0.0, P_W, [0.8 * t_arrive, 1.2 * t_arrive],
                            h_near=1e-3, r_near=1.0)
    at = np.argmin(np.abs(r["r"] - 5 * A))
    u_wall = P_W * A / (2 * mu)
    assert abs(r["u"][0][at]) < 1e-3 * u_wall
    assert abs(r["u"][1][at]) > 1e-2 * u_wall
