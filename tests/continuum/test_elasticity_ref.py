"""continuum_ref elasticity: the pressurised borehole (Lame) and the borehole under far-field stress (Kirsch)."""
import numpy as np
import pytest

pytest.importorskip("dolfinx")

from continuum_ref import ContinuumError  # noqa: E402
from continuum_ref.elasticity import kirsch  # noqa: E402
from verification.analytical import kirsch_stresses  # noqa: E402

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
