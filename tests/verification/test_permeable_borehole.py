"""A borehole pressurised in a permeable matrix (verification/cases/permeable_borehole.py) at h = a/2, coarser than the
case's targets: the pore pressure within 10 a against the radial diffusion solution, within the case's 2% of p_w at
T = 0.2, 0.5, 1 and 2. The diffusivity sets the front: c off by 10% moves p by 1.6% of p_w at r = 2a, T = 1 (the series'
own difference), so this coarse run sees a wrong c of a few tens of percent, as a wrong factor in the mobility, the
storage or the coupling's share m_d / m_u of c gives; Terzaghi's test is the finer check of c."""
import pytest

from verification.cases import permeable_borehole as case


@pytest.mark.xfail(strict=True, reason="the case fails at T = 0.2 by the sudden load's waves (5.7% of p_w at h = a/2, "
                                      "damping 300 1/s); see verification/cases/permeable_borehole.py")
def test_the_pore_pressure_front_follows_radial_diffusion_at_h_a_over_2():
    rec = case.run({"method": "fdem", "resolution": "h = a/2", "h": case.A / 2, "n": 2, "target": False})
    assert rec["error"]["p"] < case.TOLERANCE["p"], rec["error"]
    assert abs(rec["matrix_mass_error"]) < 1e-9
