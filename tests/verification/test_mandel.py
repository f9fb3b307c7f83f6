"""Mandel's problem by FDEM's permeable matrix and a `plate` condition against the series (verification/cases/mandel.py,
at n = 8, coarser than the case's targets): the centre's pore pressure within 2% of p0 and the plate's displacement
within 2% of its drained value at every T = 0.02 ... 1 (the case's TOLERANCE and REASON), and the Mandel-Cryer
rise above p0, which the series puts at 5.8% at T = 0.05: at least half of it must be there. A uniform traction in
place of the rigid plate stays within these bounds at n = 8 (checked once by hand, with the plate's forces switched
off), so the plate's rigidity is tested in tests/unit/test_matrix_flow.py instead."""
from verification.cases import mandel


def test_mandel_centre_pressure_rises_then_falls_and_the_plate_settles_at_n_8():
    rec = mandel.run({"method": "fdem", "resolution": "n = 8", "h": mandel.A / 8, "n": 8, "target": False})
    for q, tol in mandel.TOLERANCE.items():
        assert rec["error"][q] < tol, (q, rec["error"][q])
    assert rec["cryer_peak_over_p0"] > 1.029, rec["cryer_peak_over_p0"]
    assert abs(rec["matrix_mass_error"]) < 1e-9
