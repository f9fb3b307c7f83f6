"""A Griffith crack driven by the injected fluid volume: FDEM p(V), a(V) and the dissipated energy against the
same cohesive law in a continuum (continuum_ref.cohesive) and the closed forms (verification/analytical/propagation.py),
before and after the crack starts to grow.

The scene is examples/griffith_volume.toml (a0 = 0.44 m = 10 l_cz, negligible viscosity so that the pressure is
uniform) with the path mesh h. Errors are relative: `p_before` at V = V_c / 2, `p_peak` the largest inlet
pressure (running median of three samples) against the continuum's peak, and at the end (V = Q0 t = 2.9e-4 m^2,
analytical a = 0.91 m) `p_after` (median of the last three samples), `a_after` (tip at D = 1), all four against the
cohesive continuum (and against Griffith as `*_griffith`, the peak against p_c = (E' GI / (pi a0))^(1/2)),
`a_energy` (a0 + dissipated / (2 GI)) and `energy` (dissipated energy against GI x 2 (a(V) - a0)) against Griffith.
"""
import os
import time

import numpy as np

from . import fdem_record
from .kgd_toughness import (constants, E, NU, GI, FT, cohesive_reference, lag_constants, scale_domain, scene,
                            step_sampling, tip_lag)

NAME = "griffith_volume"
TITLE = "Griffith crack by volume: p(V), a(V) and GI x 2 da"
A0, Q0 = 0.44, 1.2e-2
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "griffith_volume.toml")
ABOUT = ("Pre-set crack of half-length a0 = 0.44 m (10 l_cz) in a fixed 16 m square of the KGD rock (E = 10 GPa, "
         "nu = 0.25, GI = 93.75 J/m^2, ft = 3 MPa), fluid of viscosity 1e-8 Pa s injected at its centre at 1.2e-2 m^2/s "
         "(pressure uniform to 0.2%; the crack grows at about 1/40 of the Rayleigh speed), implicit fluid step, fluid entering "
         "softening joints, the fracture confined to y = 0. p(V) and a(V) (the D = 1 tip) are judged against the same "
         "cohesive law in a continuum (`cohesive continuum` rows: continuum_ref.cohesive, the zone pressurised, "
         "the same plate), the energy length and the energy against Griffith: E' V / (2 pi a0^2) before "
         "V_c = (4 pi GI a0^3 / E')^(1/2), (2 E' GI^2 / (pi V))^(1/3) and (E' V^2 / (4 pi GI))^(1/3) after; the "
         "`*_griffith` columns give p and a against Griffith too. At a0 = 10 l_cz the law itself puts the peak 6% "
         "below p_c and the D = 1 tip 9% behind a(V) (docs/propagation.md).")
TOLERANCE = {"p_before": 0.03, "p_peak": 0.03, "p_after": 0.03, "a_after": 0.03, "a_energy": 0.03, "energy": 0.02}
REASON = {q: ("the issue's 3% on p(V) and a(V), judged against the same cohesive law in a continuum "
              "(continuum_ref.cohesive, the zone pressurised as FDEM's `enter_joints = \"softening\"` does): at "
              "a0 = 10 l_cz the law itself puts the peak 6% below Griffith's p_c and the D = 1 tip 9% behind "
              "Griffith's a(V), which the `*_griffith` columns show; h <= l_cz / 5") for q in
          ("p_before", "p_peak", "p_after", "a_after")}
REASON["a_energy"] = "the issue's 3% on a(V), for the energy length against Griffith's closed form (no law enters it)"
REASON["energy"] = "the issue's 2% on the energy dissipated, GI x 2 da, against Griffith's closed form"


QUICK_REASON = ("the issue's 3% / 2%, as in the full report (the continuum for p and the D = 1 tip, to this run's "
                "volume; Griffith for the energy length and energy), at the coarse mesh: it gave +0.7, +1.9, +0.4, "
                "-1.9, -0.3, -1.0% when set (eighth session)")
QUICK_BOUNDS = dict(TOLERANCE)


def tasks(quick):
    if quick:
        # CI: the coarsest mesh to t = 0.014 s (past the peak, a = 0.6 m), judged against regression bounds
        return [{"method": "fdem", "resolution": "h = 2.2 cm on the path, to t = 0.014 s", "h": 0.022, "target": True,
                 "end_time": 0.014, "cost": 80.0, "tolerance": QUICK_BOUNDS, "tolerance_reason": QUICK_REASON}]
    # the finest is the resolved cohesive zone, h <= l_cz / 5 = 8.8 mm (a0 / h = 50: a vertex at the centre)
    out = [{"method": "cohesive continuum", "resolution": f"segments of l_cz / {n}", "h": _l_cz() / n, "target": False,
            "segments_per_l_cz": n} for n in (5, 10, 20)]
    out += [{"method": "fdem", "resolution": f"h = {h * 100:.3g} cm on the path", "h": h, "target": h == 0.0088,
            "cost": 100.0 * (0.022 / h) ** 2} for h in (0.44 / 15, 0.022, 0.0147, 0.011, 0.0088)]
    # the D = 1 tip lags by a fixed length (about 2 l_cz): a long run, to a = 2.5 m in a plate three times as
    # large, shows its relative error falling as that length over a (not a target: one mesh, the coarsest)
    out.append({"method": "fdem to a = 2.5 m", "resolution": "h = 2.2 cm on the path, 48 m plate, 6 m path", "h": 0.022,
                "target": False, "end_time": LONG_END, "scale": 3.0, "path_scale": 2.0, "cost": 1500.0})
    # a seed twice as long (a0 = 20 l_cz): the cohesive peak's shortfall below p_c should shrink (not a target)
    out.append({"method": "fdem a0 = 20 l_cz", "resolution": "h = 1.47 cm on the path, 32 m plate, 6 m path",
                "h": 0.0147, "target": False, "a0": 0.88, "end_time": 0.069, "scale": 2.0, "path_scale": 2.0,
                "cost": 1500.0})
    return out


LONG_END = 0.109      # s: V = Q0 t = 1.31e-3 m^2, where the Griffith a(V) is 2.5 m


def scaled_scene(task):
    """The scene of the task: its path mesh and end time; task["scale"] multiplies the plate and the far-field mesh
    size, task["path_scale"] the length of the path strips (the seed and the path mesh unchanged)."""
    sc = scene(task["h"], end_time=task.get("end_time"), path=SCENE)
    if task.get("scale"):
        scale_domain(sc, task["scale"], task["path_scale"])
    if task.get("a0"):
        (seed,) = sc.data["geometry"]["cracks"]
        seed["start"], seed["end"] = [-task["a0"], 0.0], [task["a0"], 0.0]
    return sc


def _l_cz():
    return constants()[3]


T_END = 0.024          # s: the scene's end time (V = Q0 t = 2.9e-4 m^2)


def reference_geometry(task):
    """(a0, plate side, end volume) of a task's scene, the arguments of its cohesive_reference."""
    return task.get("a0", A0), 16.0 * (task.get("scale") or 1.0), Q0 * task.get("end_time", T_END)


def cohesive_errors(series, reference, a0=A0):
    """Relative errors of a run's series against the cohesive continuum's path (V, p, a), defined as
    griffith_errors defines them against the closed forms (the peak: largest median of three against the
    path's largest p)."""
    Vr, pr, ar = reference[:3]
    V = np.asarray(series["V"])
    from verification.analytical import propagation as an
    Vc = an.griffith_critical_volume(a0, an.plane_strain_modulus(E, NU), GI)
    return {"p_before": float(np.interp(0.5 * Vc, V, series["p"])) / float(np.interp(0.5 * Vc, Vr, pr)) - 1.0,
            "p_peak": float(_median3(series["p"]).max()) / float(np.max(pr)) - 1.0,
            "p_after": float(np.median(series["p"][-3:])) / float(np.interp(V[-2], Vr, pr)) - 1.0,
            "a_after": series["a"][-1] / float(np.interp(V[-1], Vr, ar)) - 1.0}


def judged_errors(series, Ep, a0, width, V_end):
    """The case's errors: p and the D = 1 tip against the cohesive continuum, the energy length and the energy
    against Griffith; the closed-form errors of p and a beside them (`*_griffith`)."""
    g = griffith_errors(series, Ep, a0)
    ref = cohesive_reference(a0, width, V_end)
    c = cohesive_errors(series, ref, a0)
    err = dict(c, a_energy=g["a_energy"], energy=g["energy"])
    err.update({f"{q}_griffith": g[q] for q in ("p_before", "p_peak", "p_after", "a_after")})
    return err


def _median3(x):
    """Running median of three samples (the ends: of two): a sampled pressure carries spikes of a few percent
    for a sample or two after a joint breaks and fluid enters it, which a largest or last sample would pick."""
    x = np.asarray(x, dtype=float)
    return np.array([np.median(x[max(0, i - 1):i + 2]) for i in range(len(x))])


def griffith_errors(series, Ep, a0=A0):
    """Relative errors of a run's series {V, p, a, a_energy, dissipated} against the Griffith closed forms:
    p(V_c / 2), the peak (largest running median of three samples) against p_c, and at the end the pressure (median
    of the last three samples, against the closed form at the middle one), a (D = 1 tip), the energy length and
    the dissipated energy."""
    from verification.analytical import propagation as an
    V = np.asarray(series["V"])
    Vc = an.griffith_critical_volume(a0, Ep, GI)
    pc = an.griffith_pressure(Vc, a0, Ep, GI)
    a_end = an.griffith_half_length(V[-1], a0, Ep, GI)
    p_half = float(np.interp(0.5 * Vc, V, series["p"]))
    return {"p_before": p_half / an.griffith_pressure(0.5 * Vc, a0, Ep, GI) - 1.0,
            "p_peak": float(_median3(series["p"]).max()) / pc - 1.0,
            "p_after": float(np.median(series["p"][-3:])) / an.griffith_pressure(V[-2], a0, Ep, GI) - 1.0,
            "a_after": series["a"][-1] / a_end - 1.0,
            "a_energy": series["a_energy"][-1] / a_end - 1.0,
            "energy": series["dissipated"][-1] / (GI * 2.0 * (a_end - a0)) - 1.0}


def volume_series(sim, a0, on_sample=None, samples=120, resumable=None):
    """Step sim to its end in `samples` even blocks, recording {V, p, a (D = 1), a_energy, dissipated} after each;
    on_sample(sim, series), if given, adds to the series (and may raise to stop the run); a Resumable's run (sim is
    its .sim) is checkpointed with its series and goes on from them. Returns (series, wall s of this process)."""
    fl = sim.effect("fluid_flow")
    series = {"V": [], "p": [], "a": [], "a_energy": [], "dissipated": []}
    if resumable is not None and resumable.state:
        series = resumable.state["series"]

    def record(row):
        series["V"].append(fl.injected)
        series["p"].append(row["inlet_pressure"])
        series["a"].append(row["fracture_half_length"])
        series["a_energy"].append(a0 + row["fracture_dissipated"] / (2.0 * GI))
        series["dissipated"].append(row["fracture_dissipated"])
        if on_sample is not None:
            on_sample(sim, series)

    t0 = time.perf_counter()
    step_sampling(sim, record, samples, resumable, series, power=1.0)
    return series, time.perf_counter() - t0


def run(task):
    from fdem.simulation import Simulation
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    if task["method"] == "cohesive continuum":
        V, p, a, r = cohesive_reference(*reference_geometry(task), task["segments_per_l_cz"])
        g = griffith_errors({"V": V, "p": p, "a": a, "a_energy": a, "dissipated": np.zeros_like(V)}, Ep)
        return {"error": {f"{q}_griffith": g[q] for q in ("p_before", "p_peak", "p_after", "a_after")},
                "wall_s": r["wall_s"], "steps": len(p), "elements": r["dofs"],
                "cohesive_path": {"V": V.tolist(), "p": p.tolist(), "a": a.tolist()},
                "values": {"zone_at_tip_break_m": r["zone_length_at_tip_break"], "n_segments": r["n_segments"]}}
    a0 = task.get("a0", A0)      # the seed half-length of this task (m)
    sim = Simulation(scaled_scene(task))
    fl = sim.effect("fluid_flow")
    series, wall = volume_series(sim, a0)
    err = judged_errors(series, Ep, *reference_geometry(task))
    V = np.asarray(series["V"])
    Vc = an.griffith_critical_volume(a0, Ep, GI)
    pc = an.griffith_pressure(Vc, a0, Ep, GI)
    grown = [i for i, v in enumerate(V) if v > Vc]
    values = {"tip_lag_m": tip_lag([series["a_energy"][i] for i in grown], [series["a"][i] for i in grown]),
              "tip_lag_estimate_m": an.cohesive_tip_lag(*lag_constants(sim)), "a0_m": a0}
    rec = fdem_record(sim, err, series=series, values=values, V_c=Vc, p_c=pc, l_cz=an.cohesive_zone_length(Ep, GI, FT),
                      mass_balance_error=float(fl.mass_balance()[1]),
                      damping_dissipated=float(sim.monitors().get("damping_dissipated", 0.0)))
    rec["wall_s"] = float(sim.stepping_s) if sim.stepping_s else wall
    return rec


def figure(runs, path):
    import matplotlib.pyplot as plt
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    # the mesh sweep of the standard seed and plate (the long runs have their own plates: report.md's table)
    fr = [r for r in runs if r.get("series") and r["method"] == "fdem"]
    if not fr:
        return
    V = np.linspace(1e-7, max(max(r["series"]["V"]) for r in fr), 300)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax1.plot(V, [an.griffith_pressure(v, A0, Ep, GI) for v in V], "k-", lw=1.5, label="Griffith (LEFM)")
    ax2.plot(V, [an.griffith_half_length(v, A0, Ep, GI) for v in V], "k-", lw=1.5, label="Griffith (LEFM)")
    ref = [r for r in runs if r.get("cohesive_path") and r["resolution"].endswith("l_cz / 10")]
    for r in ref:
        c = r["cohesive_path"]
        ax1.plot(c["V"], c["p"], "k--", lw=1.5, label="the same law in a continuum")
        ax2.plot(c["V"], c["a"], "k--", lw=1.5, label="the same law in a continuum, D = 1 tip")
    for r in fr:
        s = r["series"]
        ax1.plot(s["V"], s["p"], ".-", ms=3, lw=0.8, label=f"FDEM, {r['resolution']}")
        ax2.plot(s["V"], s["a"], ".-", ms=3, lw=0.8, label=f"FDEM D = 1 tip, {r['resolution']}")
    ax1.set_xlabel("injected volume V (m^2)")
    ax1.set_ylabel("inlet pressure p (Pa)")
    ax2.set_xlabel("injected volume V (m^2)")
    ax2.set_ylabel("half-length a (m)")
    ax1.set_xlim(0, V[-1])
    ax2.set_xlim(0, V[-1])
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    fig.suptitle("Griffith crack by volume: FDEM against the same cohesive law in a continuum and against LEFM")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
