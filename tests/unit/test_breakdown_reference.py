"""verification/analytical/breakdown.py against the wall's effective hoop stress summed here term by term (Kirsch's
far field, Lame's wall pressure, the pore pressure's poroelastic hoop stress, Terzaghi's + p), at generic values."""
import pytest

from verification.analytical import breakdown as bd

SH, SHH, T, P0, ALPHA, NU = 4e6, 6.5e6, 2.5e6, 1.2e6, 0.8, 0.22


def _effective_hoop(P, penetrating):
    """Tension positive: -(3 sigma_h - sigma_H) at the wall's critical point, +P from the wall's load, and, where the
    fluid enters, -2 eta (P - p0) from the pore pressure and + P from Terzaghi; else + p0."""
    eta = ALPHA * (1 - 2 * NU) / (2 * (1 - NU))
    total = -(3 * SH - SHH) + P - (2 * eta * (P - P0) if penetrating else 0.0)
    return total + (P if penetrating else P0)


def test_hubbert_willis_reaches_the_strength_at_the_wall():
    P = bd.hubbert_willis(SH, SHH, T, P0)
    assert _effective_hoop(P, False) == pytest.approx(T, rel=1e-12)


def test_haimson_fairhurst_reaches_the_strength_at_the_wall():
    P = bd.haimson_fairhurst(SH, SHH, T, ALPHA, NU, P0)
    assert _effective_hoop(P, True) == pytest.approx(T, rel=1e-12)
    assert P < bd.hubbert_willis(SH, SHH, T, P0)          # the penetrating wall breaks lower


def test_eta():
    assert bd.poroelastic_stress_coefficient(ALPHA, NU) == pytest.approx(0.8 * 0.56 / 1.56, rel=1e-12)


# --- the pressurisation rate: verification/analytical/breakdown.py's Laplace-domain fields and the flaw criterion ---
RA, RC, RATE, RT = 0.07, 3.1, 2.3e9, 2e-4       # generic: sqrt(c t) = 0.025 m, a third of the radius
SIG_ISO = -4.4e6     # Pa, the isotropic far-field total stress (tension positive): 4.4 MPa compressive


def _radial_diffusion_by_lines(r_out, t_end, a, c, rate, n_r=1500, n_t=1500, held=0.0):
    """Pore pressure and moment at r_out by Crank-Nicolson on p_t = c (p_rr + p_r / r), written in u = ln r (an even
    grid in u, fine at the wall), from p = 0, wall p = rate t, p = 0 at R = a + 20 sqrt(c t_end); independent of the
    Laplace transforms it checks. The moment m = (1 / r^2) int_a^r p rho drho by the trapezoidal rule."""
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu
    R = a + 20.0 * np.sqrt(c * t_end)
    u = np.linspace(np.log(a), np.log(R), n_r)
    du, dt = u[1] - u[0], t_end / n_t
    r = np.exp(u)
    k = c * np.exp(-2.0 * u[1:-1]) / du ** 2          # p_t = c e^{-2u} p_uu at the interior nodes
    L = sp.diags([k, -2.0 * k, k], [0, 1, 2], shape=(n_r - 2, n_r)).tocsr()
    Li = L[:, 1:-1]
    I = sp.identity(n_r - 2, format="csc")
    lhs = splu((I - 0.5 * dt * Li).tocsc())
    rhs_op = (I + 0.5 * dt * Li).tocsr()
    p = np.zeros(n_r)
    for step in range(n_t):
        t0, t1 = step * dt, (step + 1) * dt
        b = rhs_op @ p[1:-1]
        b[0] += 0.5 * dt * k[0] * (2.0 * held + rate * t0 + rate * t1)   # the wall's value, at both ends of the step
        p[1:-1] = lhs.solve(b)
        p[0] = held + rate * t1
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] * r[1:] + p[:-1] * r[:-1]) * np.diff(r))])
    return np.interp(r_out, r, p), np.interp(r_out, r, cum) / np.asarray(r_out) ** 2


def test_the_ramp_fields_are_the_diffusion_solution():
    """p and m of a ramped wall against Crank-Nicolson in ln r (1e-3 of the wall's pressure: CN's O(dt^2 + du^2) is
    about 1e-6 here and Gaver-Stehfest's 14 terms some 1e-5 of a smooth transform; linear interpolation between the
    grid's nodes adds (du r)^2 p'' / 8, below 1e-5)."""
    import numpy as np
    r = RA + np.array([0.0, 0.003, 0.01, 0.025, 0.05, 0.1])
    p, m = bd.ramp_pore_fields(r, RT, RA, RC, RATE)
    p_fd, m_fd = _radial_diffusion_by_lines(r, RT, RA, RC, RATE)
    P = RATE * RT
    assert p[0] == pytest.approx(P, rel=1e-4)            # the wall holds the ramp's value
    assert np.max(np.abs(p - p_fd)) < 1e-3 * P
    assert np.max(np.abs(m - m_fd)) < 1e-3 * P
    assert p[-1] < 0.05 * P                              # four penetration lengths out, nearly undisturbed


def test_a_point_criterion_has_no_rate_effect():
    """A flaw of 1 um: Haimson & Fairhurst at every rate (D&C 1992), for breakdowns 1e-5 to 1e-1 s after the start
    (1e-3: the pore pressure's deficit along a flaw of length l under a ramp, P l / sqrt(pi c t), is below 1e-4 of P
    here, and the mean of a^2 / r^2 over it differs from 1 by l / a ~ 1e-5)."""
    hf = bd.haimson_fairhurst(-SIG_ISO, -SIG_ISO, T, ALPHA, NU)
    for t_b in (1e-5, 1e-3, 1e-1):
        Pb = bd.rate_breakdown_pressure(hf / t_b, RA, RC, 1e-6, -SIG_ISO, T, ALPHA, NU)
        assert Pb == pytest.approx(hf, rel=1e-3)


@pytest.mark.parametrize("length", [RA / 8, RA / 3])
def test_the_flaw_breaks_between_its_dry_and_wet_levels_lower_when_slower(length):
    """Over a flaw of length l: fast ramps (the pore pressure's reach sqrt(c t) a hundredth of l) break within 2% of
    the dry flaw's level (averaged Hubbert & Willis; what the thin wet layer adds is about sqrt(c t) / l of the pore
    pressure's effect, 1%), slow ones (reach 30 l) within 3% above the wet flaw's level (p = P along it: the deficit
    of a ramp's pore pressure along the flaw, P l / sqrt(pi c t), about 2% at reach 30, lowers the mean tension by
    (1 - 2 eta) times that); in between the breakdown pressure falls as the rate falls."""
    fast, slow = bd.averaged_limits(RA, length, -SIG_ISO, T, ALPHA, NU)
    levels = []
    for reach in (0.01, 0.1, 0.3, 1.0, 3.0, 30.0):      # sqrt(c t_b) / l, t_b found from the answer below
        t_b = (reach * length) ** 2 / RC
        # the rate at which P reaches a level between the two limits at t_b: the breakdown is then near t_b
        rate = 0.5 * (fast + slow) / t_b
        levels.append(bd.rate_breakdown_pressure(rate, RA, RC, length, -SIG_ISO, T, ALPHA, NU))
    assert levels[0] == pytest.approx(fast, rel=0.02)
    assert slow <= levels[-1] <= 1.03 * slow
    assert all(x > y for x, y in zip(levels, levels[1:]))


def test_a_step_and_a_ramp_are_the_diffusion_solution():
    """The wall held at step + rate t from t = 0 (the borehole_breakdown case's pressure, the in-situ part held from
    the start): p and m against Crank-Nicolson, whose first steps ring at the jump (damped by t_end: 2e-3 of the
    wall's pressure)."""
    import numpy as np
    r = RA + np.array([0.0, 0.003, 0.01, 0.025, 0.05])
    step = 0.6 * RATE * RT
    p, m = bd.ramp_pore_fields(r, RT, RA, RC, RATE, step=step)
    p_fd, m_fd = _radial_diffusion_by_lines(r, RT, RA, RC, RATE, n_t=3000, held=step)
    P = step + RATE * RT
    assert p[0] == pytest.approx(P, rel=1e-4)
    assert np.max(np.abs(p - p_fd)) < 2e-3 * P
    assert np.max(np.abs(m - m_fd)) < 2e-3 * P
    # the step's share is not the ramp's: without it the fields are off by far more than the bound
    p0, _ = bd.ramp_pore_fields(r, RT, RA, RC, RATE)
    assert np.max(np.abs(p0 - p_fd)) > 0.1 * P
    # the breakdown of a flaw under the step and the ramp lies between the flaw's two limits
    length = 0.02
    fast, slow = bd.averaged_limits(RA, length, -SIG_ISO, 2e6, ALPHA, NU)
    Pb = bd.rate_breakdown_pressure(RATE, RA, RC, length, -SIG_ISO, 2e6, ALPHA, NU, step=2e6)
    assert min(fast, slow) < Pb < max(fast, slow)
