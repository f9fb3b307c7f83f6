"""Mandel's problem: FDEM's permeable matrix with a rigid plate, continuum_ref's Taylor-Hood Biot solver, the series.

The quarter specimen of examples/mandel.toml (a = b = 1 m, E = 1 GPa, nu = 0.3, alpha = 0.9, M = 5 GPa, kappa = 1e-9
m^2/(Pa s), a plate pressing with F = 1 MN per m from t = 0, the side x = a drained) at n x n cells. FDEM steps it
explicitly with a `plate` condition (the plate's nodes move as one); continuum_ref solves the quasi-static equations
with the plate's displacement as an unknown and its force prescribed. Both are read at T = c t / a^2 = 0.02 ... 1.
"""
import numpy as np

from . import example_scene, fdem_record, run_to_times

NAME = "mandel"
TITLE = "Mandel's problem: the Mandel-Cryer rise of the centre's pore pressure and the plate's settlement"
A, B, E, NU, ALPHA, M, KAPPA, FORCE = 1.0, 1.0, 1e9, 0.3, 0.9, 5e9, 1e-9, 1e6
TIMES_T = (0.02, 0.05, 0.07, 0.1, 0.2, 0.5, 1.0)
ABOUT = ("A specimen 2a x 2b between rigid, frictionless, impermeable plates pressed with 2F from t = 0, its sides "
         "free and drained; the quarter a = b = 1 m is modelled (examples/mandel.toml): E = 1 GPa, nu = 0.3, "
         "alpha = 0.9, M = 5 GPa, k / mu = 1e-9 m^2/(Pa s), F = 1 MN per m, so the undrained pressure is "
         "p0 = F B (1 + nu_u) / (3a) = 0.449 MPa and c = 1.247 m^2/s. Reference: Mandel's series (Abousleiman et "
         "al. 1996; verification/analytical/poroelastic.py). Quantities, each the largest over T = c t / a^2 = 0.02, "
         "0.05, 0.07, 0.1, 0.2, 0.5, 1: `p_centre` the pore pressure at the centre against the series, over p0 "
         "(it rises to 1.058 p0 at T = 0.05, the Mandel-Cryer effect, then falls to 0.18 p0 at T = 1); `plate_u` the "
         "plate's displacement against the series, over its drained value F (1 - nu) b / (2 G a). FDEM is dynamic, "
         "with the damping of the Terzaghi case (which leaves a floor of about 1e-3); its plate is a `plate` "
         "condition. continuum_ref (BDF2) refines its time step with its cells (20 steps per decade of T at n = 8, "
         "doubling with n), as in the Terzaghi case.")
TOLERANCE = {"p_centre": 0.02, "plate_u": 0.02}
REASON = {"p_centre": "issue #27: within 2% at the target resolution; the Mandel-Cryer rise is 5.8% of p0, so a "
                      "model without the coupling's volumetric effect on the drained side fails it",
          "plate_u": "issue #27: within 2%, over the drained settlement; the undrained-to-drained change is 23% of it"}


def tasks(quick):
    ns = (8, 16) if quick else (8, 16, 32, 64)
    target = 16 if quick else 32
    out = [{"method": "fdem", "resolution": f"n = {n}", "h": A / n, "n": n, "target": n == target,
            "cost": (n / 16) ** 3} for n in ns]
    cont = ns if quick else (8, 16, 32)
    out += [{"method": "continuum", "resolution": f"n = {n}, {20 * n // 8} steps per decade", "h": A / n, "n": n,
             "steps_per_decade": 20 * n // 8, "scheme": "bdf2", "target": n == target, "cost": (n / 16) ** 3}
            for n in cont]
    return out


def parameters():
    from verification.analytical import poroelastic as pe
    return pe.mandel_parameters(E, NU, ALPHA, M, KAPPA, FORCE, A)


def errors(p_centre, plate_u, times):
    """The largest centre-pressure error over p0 and plate-displacement error over the drained one."""
    from verification.analytical import poroelastic as pe
    par = parameters()
    u_inf = FORCE * (1.0 - NU) * B / (2.0 * par["G"] * A)
    ep = max(abs(p - pe.mandel_pressure([0.0], t, par, A, NU)[0]) for p, t in zip(p_centre, times)) / par["p0"]
    eu = max(abs(u - pe.mandel_top_displacement(t, par, A, B, NU, FORCE)) for u, t in zip(plate_u, times)) / u_inf
    return float(ep), float(eu)


def scene(n):
    return example_scene("mandel.toml", {
        "geometry.grid": [n, n], "geometry.mesh_size": A / n,
        "time.end_time": TIMES_T[-1] * A * A / parameters()["c"],
        "output.times": [], "output.interval": 10 ** 6, "output.probes": []})


def run(task):
    par = parameters()
    times = [T * A * A / par["c"] for T in TIMES_T]
    if task["method"] == "continuum":
        from continuum_ref.poroelasticity import mandel
        r = mandel(a=A, b=B, E=E, nu=NU, alpha=ALPHA, M=M, kappa=KAPPA, force=FORCE, nx=task["n"], ny=task["n"],
                   times_T=TIMES_T, steps_per_decade=task["steps_per_decade"], scheme=task["scheme"])
        ep, eu = errors(r["p_centre"], r["plate_u"], r["t"])
        peak = max(r["p_centre"]) / par["p0"]
        return {"error": {"p_centre": ep, "plate_u": eu}, "wall_s": r["wall_s"], "steps": r["steps"],
                "elements": r["dofs"], "cryer_peak_over_p0": float(peak)}
    import fdem
    sim = fdem.Simulation(scene(task["n"]))
    sim.monitors()           # the energy balance's reference state: the start
    mf = sim.effect("matrix_flow")
    centre = int(np.argmin(np.linalg.norm(sim.mesh.points, axis=1)))
    top = np.flatnonzero(np.isclose(sim.model.node_x0[:, 1], B))
    samples, t_at = run_to_times(sim, times, lambda sim: (
        float(mf.pore_p[centre]), float((sim.node_x[top, 1] - sim.model.node_x0[top, 1]).mean())))
    p_at, u_at = [s[0] for s in samples], [s[1] for s in samples]
    ep, eu = errors(p_at, u_at, t_at)
    row = sim.monitors()
    return fdem_record(sim, {"p_centre": ep, "plate_u": eu}, matrix_mass_error=row["matrix_mass_error"],
                       energy_balance_error=row["energy_balance_error"], cryer_peak_over_p0=max(p_at) / par["p0"])
