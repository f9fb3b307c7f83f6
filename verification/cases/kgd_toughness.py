"""KGD hydraulic fracture, toughness-dominated (K-vertex): the FDEM half-length, inlet opening and inlet pressure
against the closed forms of Spence & Sharp / Garagash (verification/analytical/propagation.py).

The scene is examples/kgd_toughness.toml with the path mesh size h (a strip h thick on each side of y = 0 is the
only breakable material). Errors are relative, at the end time t = 0.033 s, where the analytical l is 1 m
(23 l_cz): `half_length` with the tip where D reaches 1 (the issue's definition), `energy_length`
= a0 + (energy dissipated in fracture) / (2 GI), the LEFM-equivalent length that counts the cohesive zone,
`inlet_opening` and `inlet_pressure` (the net pressure: no in-situ stress), these two as the median of the last
three samples (end_errors).
"""
import os

import numpy as np

from . import fdem_record

NAME = "kgd_toughness"
TITLE = "KGD, toughness-dominated: half-length, inlet opening and pressure against the K-vertex"
E, NU, GI, FT, Q0, MU, A0 = 10e9, 0.25, 93.75, 3e6, 1e-2, 2.8e-6, 0.3
T_END = 0.033
ABOUT = ("Plane strain KGD from a seed of half-length a0 = 0.3 m in a fixed 16 m square: E = 10 GPa, nu = 0.25, "
         "K_Ic = 1 MPa m^0.5 (GI = 93.75 J/m^2), ft = 3 MPa, water of viscosity 2.8e-6 Pa s (dimensionless toughness "
         "3.99), Q0 = 1e-2 m^2/s, implicit fluid step, fluid entering joints once they soften. "
         "The fracture is confined to y = 0 (a breakable strip h thick each side). Errors at t = 0.033 s "
         "(analytical l = 1 m); `half_length` takes the tip where D = 1, `energy_length` is a0 + dissipated / (2 GI). "
         "The `damping/2` row halves the viscous damping (0.1 -> 0.05 of critical); the `mu/10` and `mu/100` rows "
         "lower the viscosity (dimensionless toughness 7.1 and 12.6). docs/propagation.md.")
TOLERANCE = {"half_length": 0.05, "energy_length": 0.05, "inlet_opening": 0.05, "inlet_pressure": 0.05}
REASON = {"half_length": "the issue's 5% (the level GEOS and PyFrac reach) for l >= 10 l_cz; the tip at D = 1 lags the "
                         "LEFM-equivalent tip by part of the cohesive zone, which ft = 3 MPa makes 0.1-0.15 m long here",
          "energy_length": "the issue's 5%, for the tip that counts the cohesive zone by its dissipated energy",
          "inlet_opening": "the issue's 5%", "inlet_pressure": "the issue's 5%"}
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "kgd_toughness.toml")


def constants(mu=MU):
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    K_Ic = an.toughness_from_GI(GI, Ep)
    Kp = an.k_prime(K_Ic)
    return Ep, Kp, an.dimensionless_toughness(Kp, Ep, mu, Q0), an.cohesive_zone_length(Ep, GI, FT)


QUICK_REASON = ("CI regression bounds for this coarse, short run: about 1.5 x the largest errors it has given "
                "(docs/propagation.md); at 3 cm the fracture grows in bursts, and the time of the last burst before "
                "the end moves l by 10% and p by 35% under rounding-level changes (measured: the mesh numbering); "
                "the issue's 5% is judged on the full report's target")
# l, energy length, w(0), p of the h = 3 cm run: -0.118, +0.062, -0.050, +0.160 with gmsh's triangle numbering,
# -0.209, -0.030, +0.085, +0.510 with the RCM numbering (fifth session); x 1.5 of the larger
QUICK_BOUNDS = {"half_length": 0.31, "energy_length": 0.09, "inlet_opening": 0.13, "inlet_pressure": 0.77}


def tasks(quick):
    if quick:
        # CI: the middle mesh (about 3 min here); a shorter run would stop just after breakdown
        return [{"method": "fdem", "resolution": "h = 3 cm on the path", "h": 0.03, "target": True,
                 "damping": 0.1, "cost": 200.0, "tolerance": QUICK_BOUNDS,
                 "tolerance_reason": QUICK_REASON}]
    # the target is the h <= 0.01 m along the path
    out = [{"method": "fdem", "resolution": f"h = {h * 100:g} cm on the path", "h": h, "target": h == 0.01,
            "damping": 0.1, "cost": 300.0 * (0.02 / h) ** 2} for h in (0.06, 0.0375, 0.03, 0.02, 0.01)]
    out.append({"method": "fdem damping/2", "resolution": "h = 2 cm on the path", "h": 0.02, "target": False,
                "damping": 0.05, "cost": 300.0})
    # lower viscosities (the issue allows mu <= 2.8e-6 Pa s): how much of the inlet pressure's excess is viscous
    for mu, label in ((2.8e-7, "mu/10"), (2.8e-8, "mu/100")):
        out.append({"method": f"fdem {label}", "resolution": "h = 2 cm on the path", "h": 0.02, "target": False,
                    "damping": 0.1, "viscosity": mu, "cost": 250.0})
    # the D = 1 tip lags by a fixed length (about 2 l_cz): a long run, to l = 2.5 m in a plate twice as large, at
    # the lower viscosity, shows what is left of each error at 57 l_cz (not a target: one mesh)
    out.append({"method": "fdem mu/10 to l = 2.5 m", "resolution": "h = 2 cm on the path, 32 m plate, 6 m path",
                "h": 0.02, "target": False, "damping": 0.1, "viscosity": 2.8e-7, "end_time": LONG_END, "scale": 2.0,
                "path_scale": 2.0, "cost": 1300.0})
    return out


LONG_END = 0.13       # s: the K-vertex l is 2.5 m


def scene(h, damping=0.1, end_time=T_END, path=SCENE, viscosity=None):
    """The scene file at `path` with the path mesh (and strip thickness) h, the damping ratio, the end time
    (None: the file's) and the fluid viscosity (None: the file's)."""
    from fdem.scene import load_scene
    sc = load_scene(path)
    if viscosity is not None:
        sc.data["fluid"]["viscosity"] = viscosity
    g = sc.data["geometry"]
    for r in g["rectangles"]:
        if r["name"] == "path_top":
            r["size"][1], r["mesh_size"] = h, h
        elif r["name"] == "path_bottom":
            r["corner"][1], r["size"][1], r["mesh_size"] = -h, h, h
    for m in sc.data["materials"].values():
        m["damping_ratio"] = damping
    if end_time is not None:
        sc.data["time"]["end_time"] = end_time
        sc.data["time"]["steps"] = None
    sc.data["output"]["pictures"] = False
    return sc


def scale_domain(sc, scale, path_scale):
    """Multiply the plate ("rock") and the far-field mesh size of scene sc by scale, and the length of the path
    strips by path_scale (the seed and the path mesh unchanged): for long runs whose crack outgrows the plate."""
    g = sc.data["geometry"]
    g["mesh_size"] *= scale
    for r in g["rectangles"]:
        if r["name"] == "rock":
            r["corner"] = [c * scale for c in r["corner"]]
            r["size"] = [c * scale for c in r["size"]]
        else:
            r["corner"][0] *= path_scale
            r["size"][0] *= path_scale
    return sc


def sample(sim, a0, GI_, samples=60):
    """Step sim to its end, recording the fracture measures at `samples` times, denser early (log axes)."""
    n = sim.n_steps
    series = {"t": [], "half_length": [], "energy_length": [], "inlet_opening": [], "inlet_pressure": []}
    done = 0
    for k in range(1, samples + 1):
        target = int(round(n * (k / samples) ** 1.5))
        if target <= done:
            continue
        sim.run(steps=target - done)
        done = target
        row = sim.monitors()
        series["t"].append(sim.time)
        series["half_length"].append(row["fracture_half_length"])
        series["energy_length"].append(a0 + row["fracture_dissipated"] / (2.0 * GI_))
        series["inlet_opening"].append(row["inlet_opening"])
        series["inlet_pressure"].append(row["inlet_pressure"])
    return series


def end_errors(series, reference):
    """Relative errors at the end of a run's series: the lengths (monotone) at the last sample, the inlet opening
    and pressure as the median of the last three samples against the reference at the middle one (a sample taken
    just as a joint breaks at the tip carries a spike of a few percent). reference(q, t) gives the closed form."""
    t = series["t"]
    err = {}
    for q in ("half_length", "energy_length"):
        err[q] = series[q][-1] / reference(q, t[-1]) - 1.0
    for q in ("inlet_opening", "inlet_pressure"):
        err[q] = float(np.median(series[q][-3:])) / reference(q, t[-2]) - 1.0
    return err


def tip_lag(energy_length, half_length):
    """Mean of (energy length - D = 1 half-length) over the last third of the samples, m: how far the D = 1 tip
    lags the length the dissipated energy says the crack has (analytical estimate: propagation.cohesive_tip_lag)."""
    n = len(half_length)
    return float(np.mean(np.subtract(energy_length, half_length)[-max(n // 3, 1):])) if n else float("nan")


def lag_constants(sim):
    """(E', GI, ft) of the breakable path material of a propagation scene."""
    from verification.analytical.propagation import plane_strain_modulus
    m = sim.scene["materials"]["path"]
    return plane_strain_modulus(m["youngs_modulus"], m["poisson_ratio"]), m["GI"], m["tensile_strength"]


def kgd_record(sim, err, series, K_dimless, l_cz, regime):
    """fdem_record plus what every KGD run reports: toughness, regime, fluid scheme, energies, mass balance."""
    fl = sim.effect("fluid_flow")
    row = sim.monitors()
    from verification.analytical.propagation import cohesive_tip_lag
    values = {"dimensionless_toughness": K_dimless, "tip_lag_m": tip_lag(series["energy_length"], series["half_length"]),
              "tip_lag_estimate_m": cohesive_tip_lag(*lag_constants(sim))}
    rec = fdem_record(sim, err, series=series, values=values, l_cz=l_cz, regime=regime,
                      fluid_scheme=sim.fluid_scheme, active_set_passes_max=fl.active_set_iterations,
                      coupling_limited_nodes_max=fl.limited_nodes, mass_balance_error=float(fl.mass_balance()[1]),
                      damping_dissipated=float(row.get("damping_dissipated", 0.0)),
                      fracture_dissipated=float(row["fracture_dissipated"]), external_work=float(sim.work_external))
    rec["note"] = (f"dimensionless toughness {K_dimless:.3g}: the reference assumes the {regime}; l_cz = {l_cz:.3g} m; "
                   f"fluid {sim.fluid_scheme}, at most {fl.active_set_iterations} active-set passes per step")
    return rec


def k_vertex(q, t):
    """The K-vertex closed form of quantity q (a series name) at time t."""
    from verification.analytical import propagation as an
    Ep, Kp, _, _ = constants()
    if q in ("half_length", "energy_length"):
        return an.kgd_k_half_length(t, Ep, Kp, Q0)
    return {"inlet_opening": an.kgd_k_inlet_opening, "inlet_pressure": an.kgd_k_net_pressure}[q](t, Ep, Kp, Q0)


def run(task):
    from fdem.simulation import Simulation
    Ep, Kp, K_dimless, l_cz = constants(task.get("viscosity", MU))
    sc = scene(task["h"], task["damping"], task.get("end_time", T_END), viscosity=task.get("viscosity"))
    if task.get("scale"):
        scale_domain(sc, task["scale"], task["path_scale"])
    sim = Simulation(sc)
    series = sample(sim, A0, GI)
    err = end_errors(series, k_vertex)
    return kgd_record(sim, err, series, K_dimless, l_cz, "K-vertex (toughness-dominated, K >= 4)")


def log_panels(runs, t, refs, label, title, path, energy_length=False, extra=None):
    """l(t), w(0, t) and p(t) of each run on log axes against the reference curves refs = [(quantity, values at t,
    axis label)], written to path; extra(ax), if given, draws a fourth panel."""
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4 if extra else 3, figsize=(17 if extra else 13, 4))
    if extra:
        extra(axes[3])
    for ax, (q, ref, lab) in zip(axes, refs):
        ax.loglog(t, ref, "k-", lw=1.5, label=label)
        for r in runs:
            s = r["series"]
            ok = np.asarray(s[q]) > 0
            ax.loglog(np.asarray(s["t"])[ok], np.asarray(s[q])[ok], ".-", ms=3, lw=0.8,
                      label=f"{r['method']}, {r['resolution']}")
            if q == "half_length" and energy_length:
                ax.loglog(s["t"], s["energy_length"], ":", lw=0.8, label=f"energy length, {r['resolution']}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(lab)
    axes[0].legend(fontsize=6)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def figure(runs, path):
    from verification.analytical import propagation as an
    Ep, Kp, _, _ = constants()
    fr = [r for r in runs if r.get("series")]
    if not fr:
        return
    t = np.geomspace(1e-3, max(max(r["series"]["t"]) for r in fr), 100)
    refs = (("half_length", an.kgd_k_half_length(t, Ep, Kp, Q0), "half-length l (m)"),
            ("inlet_opening", an.kgd_k_inlet_opening(t, Ep, Kp, Q0), "inlet opening w(0) (m)"),
            ("inlet_pressure", an.kgd_k_net_pressure(t, Ep, Kp, Q0), "inlet net pressure p (Pa)"))
    log_panels(fr, t, refs, "K-vertex", "KGD, toughness-dominated: FDEM against the K-vertex solution", path,
               energy_length=True)
