"""Terzaghi's consolidation: FDEM's permeable matrix, continuum_ref's Taylor-Hood Biot solver and the series.

The column of examples/terzaghi.toml (H = 1 m, E = 1 GPa, nu = 0.3, alpha = 0.9, M = 5 GPa, kappa = 1e-9 m^2/(Pa s),
a 1 MPa load on the drained top from t = 0) at ny = 8 ... 64 cells over its height. FDEM steps it explicitly (the
matrix by backward Euler at the solid's step) with a global damping that settles the sudden load's waves; continuum_ref
solves the quasi-static equations (undrained first, then BDF2 at steps growing geometrically; backward Euler beside it).
Both are read at T = c_v t / H^2 = 0.02, 0.05, 0.1, 0.2, 0.5 and 1.
"""
import numpy as np

from . import example_scene, fdem_record, run_to_times

NAME = "terzaghi"
QUICK = False    # full report only; tests/verification/test_terzaghi.py runs FDEM's coarse target in pytest
TITLE = "Terzaghi's consolidation: pore pressure and settlement of a loaded column"
H, E, NU, ALPHA, M, KAPPA, LOAD = 1.0, 1e9, 0.3, 0.9, 5e9, 1e-9, 1e6
TIMES_T = (0.02, 0.05, 0.1, 0.2, 0.5, 1.0)
ABOUT = ("A laterally confined column H = 1 m on a rigid impermeable base, a load sigma = 1 MPa on its drained top "
         "from t = 0 (examples/terzaghi.toml): E = 1 GPa, nu = 0.3, alpha = 0.9, M = 5 GPa, k / mu = 1e-9 m^2/(Pa s), "
         "so p0 = alpha M sigma / m_u = 0.834 MPa and c_v = 1.247 m^2/s. Reference: Terzaghi's series "
         "(verification/analytical/poroelastic.py). Quantities, each the largest over T = c_v t / H^2 = 0.02, 0.05, "
         "0.1, 0.2, 0.5, 1: `p` the pore pressure along the column's side (FDEM: its vertices; continuum_ref: the "
         "centre line at 4 points per cell) against the series, over the load; `settlement` of the top against the "
         "series, over the final settlement sigma H / m_d. FDEM is dynamic: T = 0.02 is 16 ms, about 7 periods of "
         "the column's first undrained mode, which the damping c = 2500 1/s has settled by then; the damping leaves "
         "a floor of about c_v rho c / m_u = 1.2e-3 in both quantities (the force -c m v of the slow settlement), "
         "below which FDEM's error cannot fall as h does. continuum_ref is judged at 20 steps per decade of T with "
         "BDF2 (second order in the step); `continuum dt refined`, 20 steps per decade at ny = 8 doubling with ny, "
         "stands beside it, and `continuum backward Euler` at 20 steps per decade, not judged: the scheme judged "
         "until the twenty-fifth session, whose first-order error, 1.5% of the load at every ny, failed the case "
         "(docs/continuum_ref.md).")
TOLERANCE = {"p": 0.01, "settlement": 0.01}
REASON = {"p": "issue #27: within 1% of the load at the target resolution; P1 pressure with lumped storage is "
               "O(h^2), and at T = 0.02 the drained layer 2 sqrt(c_v t) = 0.28 H spans 9 cells at ny = 32",
          "settlement": "1% of the final settlement, the same bound as the pressure's: the settlement is the "
                        "integral of the strain, which is the load less the pressure over m_d"}


def tasks(quick):
    ns = (8, 16) if quick else (8, 16, 32, 64)
    target = 16 if quick else 32
    out = [{"method": "fdem", "resolution": f"ny = {n}", "h": H / n, "n": n, "target": n == target,
            "cost": (n / 16) ** 2} for n in ns]
    # the continuum's target is the one set before its first run, 20 steps per decade of T at ny = 32. Backward
    # Euler failed it by its O(dt) error (1.5% of the load at every ny); BDF2 solves the same steps since the
    # twenty-fifth session, and backward Euler stays beside it, not judged. The step refined with the cells (20 per
    # decade at ny = 8, doubling with ny) is a second reference beside it, not judged.
    for method, scheme, judged, per_decade in (("continuum", "bdf2", True, lambda n: 20),
                                               ("continuum dt refined", "bdf2", False, lambda n: 20 * n // 8),
                                               ("continuum backward Euler", "euler", False, lambda n: 20)):
        out += [{"method": method, "resolution": f"ny = {n}, {per_decade(n)} steps per decade", "h": H / n, "n": n,
                 "steps_per_decade": per_decade(n), "scheme": scheme, "target": judged and n == target} for n in ns]
    return out


def parameters():
    from verification.analytical import poroelastic as pe
    return pe.terzaghi_parameters(E, NU, ALPHA, M, KAPPA, LOAD, H)


def errors(depths, p_at_T, settlements, times):
    """The largest pressure error over the load and settlement error over s_inf, over the times (s)."""
    from verification.analytical import poroelastic as pe
    par = parameters()
    ep, es = 0.0, 0.0
    for t, p, s in zip(times, p_at_T, settlements):
        pa = pe.terzaghi_pressure(depths, t, par["p0"], par["c_v"], H)
        ep = max(ep, float(np.abs(np.asarray(p) - pa).max()) / LOAD)
        sa = pe.terzaghi_settlement(t, par["s0"], par["s_inf"], par["c_v"], H)
        es = max(es, abs(s - sa) / par["s_inf"])
    return ep, es


def scene(n):
    return example_scene("terzaghi.toml", {
        "geometry.grid": [2, n], "geometry.mesh_size": H / n,
        "geometry.rectangles": [{"name": "column", "corner": [0.0, 0.0], "size": [2.0 * H / n, H], "material": "rock"}],
        "time.end_time": TIMES_T[-1] * H * H / parameters()["c_v"],
        "output.times": [], "output.interval": 10 ** 6, "output.probes": []})


def run(task):
    par = parameters()
    times = [T * H * H / par["c_v"] for T in TIMES_T]
    if task["method"].startswith("continuum"):
        from continuum_ref.poroelasticity import terzaghi
        r = terzaghi(height=H, width=2.0 * H / task["n"], E=E, nu=NU, alpha=ALPHA, M=M, kappa=KAPPA, load=LOAD,
                     ny=task["n"], nx=2, times_T=TIMES_T, steps_per_decade=task["steps_per_decade"],
                     scheme=task["scheme"])
        ep, es = errors(np.asarray(r["depth"]), r["p"], r["settlement"], r["t"])
        return {"error": {"p": ep, "settlement": es}, "wall_s": r["wall_s"], "steps": r["steps"],
                "elements": r["dofs"]}
    import fdem
    sim = fdem.Simulation(scene(task["n"]))
    sim.monitors()           # the energy balance's reference state: the start
    mf = sim.effect("matrix_flow")
    pts = sim.mesh.points
    side = np.flatnonzero(np.isclose(pts[:, 0], 0.0))
    depth = H - pts[side, 1]
    top = np.flatnonzero(np.isclose(sim.model.node_x0[:, 1], H))
    samples, t_at = run_to_times(sim, times, lambda sim: (
        mf.pore_p[side].copy(), -float((sim.node_x[top, 1] - sim.model.node_x0[top, 1]).mean())))
    p_at, s_at = [s[0] for s in samples], [s[1] for s in samples]
    ep, es = errors(depth, p_at, s_at, t_at)
    row = sim.monitors()
    return fdem_record(sim, {"p": ep, "settlement": es}, matrix_mass_error=row["matrix_mass_error"],
                       energy_balance_error=row["energy_balance_error"])
