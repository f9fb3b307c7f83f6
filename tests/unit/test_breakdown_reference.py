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
