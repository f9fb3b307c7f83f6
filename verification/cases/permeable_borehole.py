"""A borehole pressurised in a permeable matrix: FDEM's pore-pressure front against the radial diffusion solution.

The scene of examples/permeable_borehole.toml (a = 0.1 m in a disc of 200 a, E = 1 GPa, nu = 0.3, alpha = 0.9,
M = 5 GPa, kappa = 4e-10 m^2/(Pa s); the wall held at p_w = 1 MPa and loaded by it from t = 0) with the mesh size h
within 6 a. Reference: the pore pressure of a borehole held at p_w in an infinite medium, Carslaw & Jaeger's
K0 solution inverted by Gaver-Stehfest (verification/analytical/poroelastic.py), exact for the poroelastic problem
because the displacement is irrotational (Detournay & Cheng 1988).
"""
import numpy as np

from . import example_scene, fdem_record, run_to_times

NAME = "permeable_borehole"
QUICK = False    # fails at T = 0.2 at every h (FDEM's waves, reflected by the coarsening far mesh): full report only
TITLE = "A borehole pressurised in a permeable matrix: the pore-pressure front"
A, P_W, E, NU, ALPHA, M, KAPPA = 0.1, 1e6, 1e9, 0.3, 0.9, 5e9, 4e-10
# the judged times, set before the case's first run; T = 0.2 fails by FDEM's reflected waves (4.75% at h = a/4)
TIMES_T = (0.2, 0.5, 1.0, 2.0)
ABOUT = ("A borehole a = 0.1 m whose wall is held at the pore pressure p_w = 1 MPa and loaded by it from t = 0, in a "
         "disc of 200 a (examples/permeable_borehole.toml): E = 1 GPa, nu = 0.3, alpha = 0.9, M = 5 GPa, "
         "k / mu = 4e-10 m^2/(Pa s), c = kappa M m_d / m_u = 0.499 m^2/s. Reference: the radial diffusion solution "
         "(Carslaw & Jaeger 1959, Sect. 13.3, inverted by Gaver-Stehfest), exact for this poroelastic problem in an "
         "infinite medium (Detournay & Cheng 1988). Quantity `p`: the largest error of the pore pressure at the "
         "vertices within 10 a, over p_w, at T = c t / a^2 = 0.2, 0.5, 1 and 2 (the front reaches about 7 a). FDEM is "
         "dynamic: at T = 0.2 (4 ms) its waves, reflected back where the scene's mesh coarsens beyond 6 a, have not "
         "decayed (damping c_d = 300 1/s), and the case fails there; the same borehole with inertia in one radial "
         "dimension (verification/analytical/poroelastic_dynamic.py) is within 0.37% of the quasi-static reference "
         "at T = 0.2 (docs/physics.md, 'What fails at T = 0.2'); `p_error_late` is the largest error over T = 0.5, 1 and 2, beside it, not judged. The rows "
         "`fdem local damping 0.2` run the same scene with Cundall's local damping alpha = 0.2 instead of the global "
         "one (model.local_damping), chosen after the failure from a sweep at h = a/4 (T = 0.2 erred by 4.75, 0.97 "
         "and 4.6% at alpha = 0.05, 0.2, 0.8: scripts/borehole_damping.py 4 --local 0.05 0.2 0.8 at commit "
         "060c756, AMD EPYC): not judged. The "
         "mesh is uniform at h within 6 a. The `dolfinx` rows solve the same Biot problem as a continuum "
         "(continuum_ref.poroelasticity.borehole: Taylor-Hood, BDF2 at 40 steps per decade, the quarter "
         "disc of 200 a), sampled along y = 0 within 10 a, judged at h = a/8 with the same 2%. The breakdown pressure's dependence on the pressurisation rate needs "
         "the fracture network to take up the well's fluid, which a permeable matrix does not yet have "
         "(docs/status.md).")
LOCAL_ALPHA = 0.2     # the `fdem local damping` rows (not judged): chosen from a sweep at h = a/4, after the failure
TOLERANCE = {"p": 0.02}
REASON = {"p": "P1 pressure with lumped storage, O(h^2): at T = 0.2 the profile's length sqrt(c t) = 0.45 a spans "
               "3.6 cells at h = a/8, where interpolating an erfc-like profile errs by about 0.5% and the lumping by "
               "as much again; "
               "the disc's finite size adds (a / R)^2-small uniform strain"}


CONTINUUM_REASON = ("dolfinx, Taylor-Hood P2-P1 on the quarter disc of 200 a, BDF2 at 40 steps per decade of T: "
                    "P1 pressure O(h^2) as FDEM's (without the lumping), and the step's error, below backward "
                    "Euler's first-order one, a relative step of 5.9% on |t dp/dt| <= p_w / 4, about 0.7% of p_w; "
                    "the same 2%")


def tasks(quick):
    ns = (2, 4) if quick else (2, 4, 8, 16)
    target = 4 if quick else 8
    out = [{"method": "fdem", "resolution": f"h = a/{n}", "h": A / n, "n": n, "target": n == target,
            "cost": (n / 4) ** 3} for n in ns]
    if not quick:
        # Cundall's local damping instead of the global one, alpha chosen after the case failed (twenty-fifth
        # session) from a sweep at h = a/4: T = 0.2 errs by 4.75, 0.97 and 4.6% at alpha = 0.05, 0.2, 0.8. Not judged.
        out += [{"method": "fdem local damping 0.2", "resolution": f"h = a/{n}", "h": A / n, "n": n,
                 "local_damping": LOCAL_ALPHA, "target": False, "cost": (n / 4) ** 3} for n in (2, 4, 8)]
    if not quick:
        # the continuum column (issue #27: FDEM beside dolfinx beside the series); set before its first run
        out += [{"method": "dolfinx", "resolution": f"h = a/{n}", "h": A / n, "n": n, "scheme": "bdf2",
                 "target": n == 8,
                 "cost": 0.5 * (n / 4) ** 2, **({"tolerance": {"p": 0.02}, "tolerance_reason": CONTINUUM_REASON}
                                                if n == 8 else {})} for n in (2, 4, 8, 16)]
    return out


def c_diffusion():
    from verification.analytical import poroelastic as pe
    return pe.terzaghi_parameters(E, NU, ALPHA, M, KAPPA, 1.0, 1.0)["c_v"]


def scene(n, local_damping=None):
    h = A / n
    damping = {} if local_damping is None else {"model.global_damping": 0.0, "model.local_damping": local_damping}
    return example_scene("permeable_borehole.toml", {
        **damping, "geometry.holes[0].mesh_size": h, "geometry.refine[0].mesh_size": h,
        "time.end_time": TIMES_T[-1] * A * A / c_diffusion(),
        "output.times": [], "output.interval": 10 ** 6, "output.probes": []})


def run(task):
    from verification.analytical import poroelastic as pe
    import fdem
    c = c_diffusion()
    if task["method"] == "dolfinx":
        from continuum_ref.poroelasticity import borehole
        r = borehole(a=A, R=200 * A, E=E, nu=NU, alpha=ALPHA, M=M, kappa=KAPPA, p_w=P_W, h_wall=task["h"],
                     times_T=TIMES_T, scheme=task["scheme"])
        errs = [float(np.nanmax(np.abs(p - pe.radial_diffusion_pressure(r["r"], t, A, c, P_W)))) / P_W
                for p, t in zip(r["p"], r["t"])]
        return {"error": {"p": max(errs)}, "p_error_late": max(errs[1:]), "wall_s": r["wall_s"],
                "steps": r["steps"], "elements": r["dofs"], "u_wall_initial": r["u_wall_initial"]}
    sim = fdem.Simulation(scene(task["n"], task.get("local_damping")))
    sim.monitors()           # the energy balance's reference state: the start
    mf = sim.effect("matrix_flow")
    r = np.linalg.norm(sim.mesh.points, axis=1)
    near = np.flatnonzero(mf.active & (r < 10 * A))
    samples, t_at = run_to_times(sim, [T * A * A / c for T in TIMES_T], lambda sim: mf.pore_p[near].copy())
    errs = [float(np.abs(p - pe.radial_diffusion_pressure(r[near], t, A, c, P_W)).max()) / P_W
            for p, t in zip(samples, t_at)]
    row = sim.monitors()
    return fdem_record(sim, {"p": max(errs)}, p_error_late=max(errs[1:]), matrix_mass_error=row["matrix_mass_error"],
                       energy_balance_error=row["energy_balance_error"], vertices_compared=int(len(near)))
