"""Terzaghi's consolidation by FDEM's permeable matrix against the series (verification/cases/terzaghi.py, the
case's coarse target ny = 16): pore pressure within 1% of the load and settlement within 1% of the final settlement,
the largest over T = 0.02 ... 1 (tolerances and their reasons: the case's TOLERANCE and REASON). The parameters are
generic (nu = 0.3, alpha = 0.9), so a wrong mobility, storage, Biot coefficient or sign moves c_v or p0 past them."""
from verification.cases import terzaghi


def test_terzaghi_pressure_and_settlement_at_ny_16():
    task = next(t for t in terzaghi.tasks(quick=True) if t["method"] == "fdem" and t["target"])
    rec = terzaghi.run(task)
    for q, tol in terzaghi.TOLERANCE.items():
        assert rec["error"][q] < tol, (q, rec["error"][q])
    assert abs(rec["matrix_mass_error"]) < 1e-9
