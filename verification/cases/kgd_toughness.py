"""KGD hydraulic fracture, toughness-dominated (K-vertex): the FDEM half-length, inlet opening and inlet pressure
against the same cohesive law in a continuum (continuum_ref.cohesive, inviscid) and the closed forms of Spence &
Sharp / Garagash (verification/analytical/propagation.py).

The scene is examples/kgd_toughness.toml with the path mesh size h (a strip h thick on each side of y = 0 is the
only breakable material). Errors are relative, at the end time t = 0.033 s, where the analytical l is 1 m
(23 l_cz): `half_length` with the tip where D reaches 1 (the issue's definition), `energy_length`
= a0 + (energy dissipated in fracture) / (2 GI), the LEFM-equivalent length that counts the cohesive zone,
`inlet_opening` and `inlet_pressure` (the net pressure: no in-situ stress), these two as the median of the last
three samples (end_errors).
"""
import functools
import math
import os

import numpy as np

from . import fdem_record

NAME = "kgd_toughness"
# Full report only (nineteenth session). Its CI run at 3 cm grows in bursts whose timing moves l by 10% and p by 35%
# under rounding-level changes, so its bounds could only be set from the errors it gave (1.5 x): a physics bug passed
# them (issue #23), and 3 minutes of CI bought nothing. KGD stays in CI through kgd_leakoff (toughness-dominated,
# with leak-off) and kgd_viscosity, each with bounds from reasons.
QUICK = False
TITLE = "KGD, toughness-dominated: half-length, inlet opening and pressure against the K-vertex"
E, NU, GI, FT, Q0, MU, A0 = 10e9, 0.25, 93.75, 3e6, 1e-2, 2.8e-6, 0.3
T_END = 0.033
ABOUT = ("Plane strain KGD from a seed of half-length a0 = 0.3 m in a fixed 16 m square: E = 10 GPa, nu = 0.25, "
         "K_Ic = 1 MPa m^0.5 (GI = 93.75 J/m^2), ft = 3 MPa, water of viscosity 2.8e-6 Pa s (dimensionless toughness "
         "3.99), Q0 = 1e-2 m^2/s, implicit fluid step, fluid entering joints once they soften. "
         "The fracture is confined to y = 0 (a breakable strip h thick each side). Errors at t = 0.033 s "
         "(analytical l = 1 m); `half_length` takes the tip where D = 1, `energy_length` is a0 + dissipated / (2 GI). "
         "The `damping/2` row halves the viscous damping (0.1 -> 0.05 of critical); the `mu/10` and `mu/100` rows "
         "lower the viscosity (dimensionless toughness 7.1 and 12.6). l, w(0) and p are judged against the same cohesive "
         "law in a continuum (`cohesive continuum` row: continuum_ref.cohesive, inviscid, the zone pressurised), the "
         "K-vertex errors beside them (`*_kvertex`): the law alone puts the D = 1 tip 8.6% behind the K-vertex at "
         "l = 1 m. The target is the issue's h = 1 cm at mu = 2.8e-7 Pa s (K = 7.1, within the issue's mu <= 2.8e-6), "
         "the regime of the inviscid reference; at 2.8e-6 (K = 3.99) the viscous pressure drop adds about 2% to p "
         "(the mu/10 row against the base row at 2 cm). docs/propagation.md.")
TOLERANCE = {"half_length": 0.05, "energy_length": 0.05, "inlet_opening": 0.05, "inlet_pressure": 0.05}
_COHESIVE = ("against the same cohesive law in a continuum (continuum_ref.cohesive: inviscid, the zone pressurised "
             "as the scene's `enter_joints = \"softening\"` does, V = Q0 t), because the law itself puts the D = 1 tip "
             "8.6% behind the K-vertex's l at l = 1 m (23 l_cz) and the pressure 3.0% above it, which the `*_kvertex` "
             "columns show; the reference leaves out the small viscous drop of K = 4")
REASON = {"half_length": "the issue's 5% (the level GEOS and PyFrac reach) for l >= 10 l_cz, " + _COHESIVE,
          "energy_length": "the issue's 5% against the K-vertex, for the tip that counts the cohesive zone by its "
                           "dissipated energy (no law enters it)",
          "inlet_opening": "the issue's 5%, " + _COHESIVE, "inlet_pressure": "the issue's 5%, " + _COHESIVE}
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "kgd_toughness.toml")


def constants(mu=MU):
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    K_Ic = an.toughness_from_GI(GI, Ep)
    Kp = an.k_prime(K_Ic)
    return Ep, Kp, an.dimensionless_toughness(Kp, Ep, mu, Q0), an.cohesive_zone_length(Ep, GI, FT)




def tasks(quick):
    # the target is the h <= 0.01 m along the path
    out = [{"method": "fdem", "resolution": f"h = {h * 100:g} cm on the path", "h": h, "target": False,
            "damping": 0.1, "cost": 300.0 * (0.02 / h) ** 2} for h in (0.06, 0.0375, 0.03, 0.02, 0.01)]
    out.append({"method": "cohesive continuum", "resolution": "segments of l_cz / 10", "h": constants()[3] / 10,
                "target": False})
    out.append({"method": "fdem damping/2", "resolution": "h = 2 cm on the path", "h": 0.02, "target": False,
                "damping": 0.05, "cost": 300.0})
    # lower viscosities (the issue allows mu <= 2.8e-6 Pa s): how much of the inlet pressure's excess is viscous
    for mu, label in ((2.8e-7, "mu/10"), (2.8e-8, "mu/100")):
        out.append({"method": f"fdem {label}", "resolution": "h = 2 cm on the path", "h": 0.02, "target": False,
                    "damping": 0.1, "viscosity": mu, "cost": 250.0})
    # the target: the h = 1 cm at mu = 2.8e-7 Pa s (within its mu <= 2.8e-6; dimensionless toughness 7.1),
    # so that the inviscid reference is the run's regime (at 2.8e-6 the viscous drop adds about 2% to p)
    out.append({"method": "fdem mu/10", "resolution": "h = 1 cm on the path", "h": 0.01, "target": True,
                "damping": 0.1, "viscosity": 2.8e-7, "cost": 800.0})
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


def sample_steps(n_steps, samples, power=1.5):
    """The step counts (samples,) at which a run of n_steps is sampled: n (k / samples)^power, k = 1 ... samples,
    denser early for power > 1 (log axes), even for power = 1."""
    if power == 1.0:    # n k / samples exactly, as the even blocks of griffith_volume always were
        return [int(round(n_steps * k / samples)) for k in range(1, samples + 1)]
    return [int(round(n_steps * (k / samples) ** power)) for k in range(1, samples + 1)]


def step_sampling(sim, record, samples=60, resumable=None, series=None, power=1.5):
    """Step sim to its end, calling record(sim.monitors()) at the steps of sample_steps(sim.n_steps, samples, power);
    with a Resumable (verification.cases), `series` is checkpointed with the run after each sample, and a resumed
    run goes on from its step (the samples at or before it are in the series it saved)."""
    done = sim.step_count
    for target in sample_steps(sim.n_steps, samples, power):
        if target <= done:
            continue
        sim.run(steps=target - done)
        done = target
        record(sim.monitors())
        if resumable is not None:
            resumable.save_if_due({"series": series})


def sample(sim, a0, GI_, samples=60, on_sample=None, resumable=None):
    """Step sim to its end, recording the fracture measures at `samples` times, denser early (log axes);
    on_sample(sim, series), if given, adds to the series after each sample (and may raise to stop the run); a
    Resumable's run (sim is its .sim) goes on from its saved series."""
    series = {"t": [], "half_length": [], "energy_length": [], "inlet_opening": [], "inlet_pressure": []}
    if resumable is not None and resumable.state:
        series = resumable.state["series"]

    def record(row):
        series["t"].append(row["time"])
        series["half_length"].append(row["fracture_half_length"])
        series["energy_length"].append(a0 + row["fracture_dissipated"] / (2.0 * GI_))
        series["inlet_opening"].append(row["inlet_opening"])
        series["inlet_pressure"].append(row["inlet_pressure"])
        if on_sample is not None:
            on_sample(sim, series)

    step_sampling(sim, record, samples, resumable, series)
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


@functools.lru_cache(maxsize=None)
def cohesive_reference(a0, width, V_end, segments_per_l_cz=10, ft=FT):
    """The same cohesive law in a continuum (continuum_ref.cohesive), inviscid: a seed crack of half-length a0 in
    a fixed square plate of side `width`, under a uniform pressure that also fills the softening zone (the scenes'
    `enter_joints = "softening"`), followed under tip-opening control until its volume passes V_end (m^2); with no
    viscosity the injected volume is the crack's, so V = Q0 t. Returns (V, p, a) along the path (a: a0 + the
    advance of the D = 1 tip) and the record (its path also holds the inlet opening, "w_centre", and the zone's
    length, "zone_length"). ft: the law's strength (Pa), the scenes' by default."""
    from continuum_ref.cohesive import cohesive_crack, softening_area
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    l_cz = an.cohesive_zone_length(Ep, GI, ft)
    a_end, p_end = an.griffith_half_length(V_end, a0, Ep, GI), an.griffith_pressure(V_end, a0, Ep, GI)
    window = 1.5 * (a_end - a0) + 8 * l_cz
    w_res = GI / (softening_area() * ft)
    w_end = 4 * p_end / Ep * math.sqrt(a_end ** 2 - a0 ** 2)    # Griffith's opening at x = a0 at the end
    r = cohesive_crack(a0=a0, E=E, nu=NU, ft=ft, GI=GI, width=width, outer="fixed", window=window,
                       n_segments=int(math.ceil(window / l_cz * segments_per_l_cz)), zone_pressure=True,
                       tip_opening_max=3.0 * w_end / w_res, n_steps=600, stop_volume=1.02 * V_end)
    P = r["path"]
    if P["volume"][-1] < V_end:
        raise RuntimeError(f"the cohesive reference stopped at V = {P['volume'][-1]:.4g} m^2 < {V_end:.4g}")
    return P["volume"], P["p"], a0 + P["advance"], r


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
    if task["method"] == "cohesive continuum":
        V, p, a, r = cohesive_reference(A0, 16.0, Q0 * T_END)
        series = {"t": (V / Q0).tolist(), "half_length": a.tolist(), "inlet_opening": r["path"]["w_centre"].tolist(),
                  "inlet_pressure": p.tolist(), "energy_length": a.tolist()}
        keep = (V > 0.1 * Q0 * T_END) & (V <= Q0 * T_END)    # to the end time, the growing part (log axes)
        series = {q: list(np.asarray(v)[keep]) for q, v in series.items()}
        kv = end_errors(series, k_vertex)
        return {"error": {f"{q}_kvertex": kv[q] for q in ("half_length", "inlet_opening", "inlet_pressure")},
                "wall_s": r["wall_s"], "steps": len(p), "elements": r["dofs"], "series": series}
    sc = scene(task["h"], task["damping"], task.get("end_time", T_END), viscosity=task.get("viscosity"))
    if task.get("scale"):
        scale_domain(sc, task["scale"], task["path_scale"])
    sim = Simulation(sc)
    series = sample(sim, A0, GI)
    err = judged_errors(series, task)
    return kgd_record(sim, err, series, K_dimless, l_cz, "K-vertex (toughness-dominated, K >= 4)")


def judged_errors(series, task):
    """The case's errors at the end of a run: l, w(0) and p against the same cohesive law in a continuum (inviscid,
    the zone pressurised: cohesive_reference), the energy length against the K-vertex; the K-vertex errors of the
    three beside them (`*_kvertex`)."""
    V, p, a, r = cohesive_reference(A0, 16.0 * (task.get("scale") or 1.0), Q0 * task.get("end_time", T_END))
    wc = r["path"]["w_centre"]
    curves = {"half_length": a, "inlet_opening": wc, "inlet_pressure": p}

    def reference(q, t):
        return float(np.interp(Q0 * t, V, curves[q])) if q in curves else k_vertex(q, t)

    err = end_errors(series, reference)
    kv = end_errors(series, k_vertex)
    err.update({f"{q}_kvertex": kv[q] for q in curves})
    return err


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
            style = dict(color="k", ls="--", lw=1.8, zorder=10) if r["method"] == "cohesive continuum" else dict(marker=".", ms=3, lw=0.8)
            ax.loglog(np.asarray(s["t"])[ok], np.asarray(s[q])[ok], label=f"{r['method']}, {r['resolution']}", **style)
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
    # the reference, the two finest meshes at the scene's viscosity, the target and the long run
    keep = {("cohesive continuum", "segments of l_cz / 10"), ("fdem", "h = 2 cm on the path"), ("fdem", "h = 1 cm on the path"),
            ("fdem mu/10", "h = 1 cm on the path"), ("fdem mu/10 to l = 2.5 m", "h = 2 cm on the path, 32 m plate, 6 m path")}
    fr = [r for r in runs if r.get("series") and (r["method"], r["resolution"]) in keep]
    fr = fr or [r for r in runs if r.get("series")]        # the quick run has none of them
    if not fr:
        return
    t = np.geomspace(1e-3, max(max(r["series"]["t"]) for r in fr), 100)
    refs = (("half_length", an.kgd_k_half_length(t, Ep, Kp, Q0), "half-length l (m)"),
            ("inlet_opening", an.kgd_k_inlet_opening(t, Ep, Kp, Q0), "inlet opening w(0) (m)"),
            ("inlet_pressure", an.kgd_k_net_pressure(t, Ep, Kp, Q0), "inlet net pressure p (Pa)"))
    log_panels(fr, t, refs, "K-vertex", "KGD, toughness-dominated: FDEM against the same cohesive law in a continuum "
               "(dashed) and the K-vertex", path)
