"""The size effect of KGD in the toughness-dominated regime (issue #23, items 2 to 4): kgd_toughness's scene at its
own viscosity, 2.8e-6 Pa s (dimensionless toughness K = 3.99), at l / l_cz = 5, 10, 20, 40 and 80 at the end,
FDEM judged at 40 (80 a further size, reported, where the D = 1 tip's 1/n lag should come within the tolerance)
against LEFM: the K-vertex with its first-order viscous correction
(verification/analytical/kgd_large_toughness.py), the inviscid K-vertex and the same cohesive law in a continuum at
each size (and at 80) beside it.

The size is set through the strength at fixed E, nu, GI, mu and Q0: l_cz = (pi/8) E' GI / ft^2, so
ft = (pi E' GI n / (8 l_K))^(1/2) for l_K / l_cz = n, l_K = 1.00 m the K-vertex half-length at the end time
0.033 s. LEFM's answer does not depend on ft, so every size has the same reference; only the cohesive zone shrinks.
Every FDEM run resolves its zone alike, h <= l_cz / 5 on the path: the largest h that also puts a mesh vertex at the
injection point (path_h: 0.94 to 0.99 of l_cz / 5), so the observed order in h is close to the rate at which each
error falls with l_cz / l; the figure plots against the size itself. Cost grows as n^2.

Errors at the end time, as kgd_toughness measures them (end_errors: the lengths at the last sample, the inlet opening
and pressure as the median of the last three): `half_length` (the D = 1 tip), `energy_length` (a0 + dissipated /
(2 GI)), `inlet_opening`, `inlet_pressure`, all against the corrected K-vertex; `damaged_length` (the D > 0 tip, the
far end of the cohesive zone) beside them; `*_kvertex` against the inviscid K-vertex; `*_cohesive` against the
continuum of the same size.
"""
import math

import numpy as np

from . import Resumable
from .griffith_size_effect import damaged_zone_recorder, run_cost, size_panel, wrapped
from .kgd_toughness import (A0, GI, MU, Q0, T_END, E, NU, cohesive_reference, end_errors, k_vertex, kgd_record,
                            sample, scene)

NAME = "kgd_size_effect"
TITLE = "KGD, toughness-dominated, at l / l_cz = 5 to 40: the LEFM error of l, w(0) and p against the size, and its cost"
SIZES = (5, 10, 20, 40, 80)
CONTINUUM_SIZES = (5, 10, 20, 40, 80)
TARGET_SIZE = 40          # judged here (fixed before the runs); 80 is the further size the sweep goes to, not judged
PATH_HALF_LENGTH = 1.5    # m: the scene's strips; a run whose damaged zone comes within 5 cm of their end fails
PLATE = 16.0
QUICK = False
TOLERANCE = {"half_length": 0.05, "energy_length": 0.05, "inlet_opening": 0.05, "inlet_pressure": 0.05}
_WHY = ("against LEFM (the K-vertex with its first-order viscous correction at K = 3.99, kgd_large_toughness), at the "
        "target size l = 40 l_cz with h <= l_cz / 5: the cohesive law's departure from LEFM falls as l_cz / l")
REASON = {"half_length": "the issue's 5% on l, " + _WHY + "; a tip lag of about 2 l_cz (propagation.cohesive_tip_lag) "
                         "is 5% at 40, so the D = 1 tip is predicted at the bound",
          "energy_length": "the issue's 5% on l, for the length that counts the cohesive zone by its dissipated "
                           "energy, " + _WHY,
          "inlet_opening": "the issue's 5% on w(0), " + _WHY,
          "inlet_pressure": "the issue's 5% on p, " + _WHY + "; the viscous correction is +3.8% on p, so the "
                            "inviscid K-vertex alone would use most of the bound"}


def constants():
    """(E', K_Ic, K', the dimensionless toughness K) of the scene."""
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    K_Ic = an.toughness_from_GI(GI, Ep)
    Kp = an.k_prime(K_Ic)
    return Ep, K_Ic, Kp, an.dimensionless_toughness(Kp, Ep, MU, Q0)


def nominal_length():
    """l_K: the K-vertex half-length at the end time, m (1.00 m)."""
    from verification.analytical import propagation as an
    Ep, _, Kp, _ = constants()
    return an.kgd_k_half_length(T_END, Ep, Kp, Q0)


def strength(n):
    """ft (Pa) at which l_K / l_cz = n."""
    Ep = constants()[0]
    return math.sqrt(math.pi * Ep * GI * n / (8.0 * nominal_length()))


def zone_length(n):
    return nominal_length() / n


def path_h(n):
    """The path mesh size at size n: the largest h <= l_cz / 5 that divides the seed's half-length a0 into whole
    segments, so that the injection point x = 0 is a mesh vertex (the scene's `well` box must hold one; l_cz / 5
    itself leaves an odd number of segments on the seed at some sizes)."""
    return A0 / math.ceil(A0 / (zone_length(n) / 5.0) - 1e-9)


def size_of(run):
    """A run's size l_K / l_cz, from the zone length it records."""
    return nominal_length() / run["values"]["l_cz_m"]


def reference(q, t):
    """The corrected K-vertex's quantity q (a series name) at time t."""
    from verification.analytical.kgd_large_toughness import solution
    Ep, K_Ic, _, _ = constants()
    s = solution(t, Ep, K_Ic, MU, Q0)
    return s["half_length"] if q in ("half_length", "energy_length", "damaged_length") else s[q]


ABOUT = ("kgd_toughness's scene (a0 = 0.3 m, E = 10 GPa, nu = 0.25, GI = 93.75 J/m^2, water of 2.8e-6 Pa s at "
         "Q0 = 1e-2 m^2/s, the fixed 16 m plate, implicit fluid step, fluid entering softening joints) at its own "
         "viscosity: dimensionless toughness K = 3.99. At l_K / l_cz = 5, 10, 20, 40 and 80 through the strength (ft = "
         + ", ".join(f"{strength(n) / 1e6:.2f}" for n in SIZES) + " MPa), l_K = 1.00 m the K-vertex half-length at "
         "the end time 0.033 s, every size at h <= l_cz / 5 on the path (the largest h that puts a mesh vertex at "
         "the injection point: 0.94-0.99 l_cz / 5), so that the observed order in h is close to the rate at which "
         "each error falls with l_cz / l. Judged against LEFM: the K-vertex with its first-order viscous "
         "correction (verification/analytical/kgd_large_toughness.py: l -1.1%, w(0) +1.5%, p +3.8% against the "
         "inviscid K-vertex at K = 3.99), at the target size 40 (80, a further size the sweep goes to, is reported, "
         "not judged): `half_length` (the D = 1 tip), `energy_length` "
         "(a0 + dissipated / (2 GI)), `inlet_opening`, `inlet_pressure`; `damaged_length`, the D > 0 tip, is "
         "reported, and so are the errors against the inviscid K-vertex (`*_kvertex`) and against the continuum of "
         "the same size (`*_cohesive`). The `cohesive continuum` rows solve the same law, inviscid, at each size and "
         "at 80 (continuum_ref.cohesive, segments of l_cz / 10); their errors are against the inviscid K-vertex, "
         "their own LEFM limit. QUICK: none (kgd_leakoff and kgd_viscosity keep KGD in CI).")


def tasks(quick):
    if quick:
        return []
    out = [{"method": "cohesive continuum", "resolution": f"l_K = {n} l_cz, segments of l_cz / 10", "size": n,
            "h": zone_length(n) / 10, "target": False, "cost": 2.0 * n} for n in CONTINUUM_SIZES]
    out += [{"method": "fdem", "resolution": f"l_K = {n} l_cz, h = {path_h(n) * 1000:.3g} mm (l_cz / 5 = "
                                               f"{zone_length(n) / 5 * 1000:.3g} mm)",
             "size": n, "h": path_h(n), "target": n == TARGET_SIZE, "cost": 800.0 * (n / 20) ** 2}
            for n in SIZES]
    return out


def size_scene(task):
    """kgd_toughness's scene at the task's size: ft of the path material and the path mesh h (the scene's own
    viscosity, end time and strips)."""
    sc = scene(task["h"])
    sc.data["materials"]["path"]["tensile_strength"] = strength(task["size"])
    return sc


def continuum(n):
    """The same law in a continuum, inviscid, at size n in the scene's plate, to the end volume: (V, p, a, record)."""
    return cohesive_reference(A0, PLATE, Q0 * T_END, 10, ft=strength(n))


def run(task):
    n = task["size"]
    Ep, _, Kp, K_dimless = constants()
    if task["method"] == "cohesive continuum":
        V, p, a, r = continuum(n)
        keep = (V > 0.1 * Q0 * T_END) & (V <= Q0 * T_END)
        series = {"t": (V / Q0)[keep].tolist(), "half_length": a[keep].tolist(), "energy_length": a[keep].tolist(),
                  "inlet_opening": r["path"]["w_centre"][keep].tolist(), "inlet_pressure": p[keep].tolist()}
        err = end_errors(series, k_vertex)
        del err["energy_length"]               # the continuum's D = 1 tip is its only length
        err["damaged_length"] = (series["half_length"][-1] + float(r["path"]["zone_length"][keep][-1])) \
            / k_vertex("half_length", series["t"][-1]) - 1.0
        return {"error": err, "wall_s": r["wall_s"], "steps": len(p), "elements": r["dofs"], "series": series,
                "values": {"ft_MPa": strength(n) / 1e6, "l_cz_m": zone_length(n), "n_segments": r["n_segments"]}}
    from fdem.simulation import Simulation
    rs = Resumable(lambda: Simulation(size_scene(task)))      # the run at 40 takes over an hour
    sim = rs.sim
    series = sample(sim, A0, GI, on_sample=damaged_zone_recorder("damaged_length", PATH_HALF_LENGTH, f"l_K = {n} l_cz"),
                    resumable=rs)
    err = end_errors(series, reference)
    t = series["t"]
    err["damaged_length"] = series["damaged_length"][-1] / reference("half_length", t[-1]) - 1.0
    kv = end_errors(series, k_vertex)
    err.update({f"{q}_kvertex": kv[q] for q in ("half_length", "energy_length", "inlet_opening", "inlet_pressure")})
    V, p, a, r = continuum(n)
    curves = {"half_length": a, "inlet_opening": r["path"]["w_centre"], "inlet_pressure": p}
    coh = end_errors(series, lambda q, tq: float(np.interp(Q0 * tq, V, curves.get(q, a))))
    err.update({f"{q}_cohesive": coh[q] for q in curves})
    rec = kgd_record(sim, err, series, K_dimless, zone_length(n), "K-vertex with its first-order viscous correction")
    rec["values"].update({"ft_MPa": strength(n) / 1e6, "l_cz_m": zone_length(n)})
    return rec


def smallest_passing_size(runs):
    """A sentence naming, for FDEM, the smallest size whose run has every judged quantity within tolerance."""
    sizes = sorted((round(size_of(r)), r) for r in runs if r["method"] == "fdem" and not r.get("failed"))
    ok = [(n, r) for n, r in sizes if all(q in r["error"] and abs(r["error"][q]) <= tol
                                          for q, tol in TOLERANCE.items())]
    ran = ", ".join(str(n) for n, _ in sizes) or "none"
    return (f"fdem (sizes run: {ran}): every judged quantity within tolerance "
            + (f"from l_K / l_cz = {ok[0][0]}{run_cost(ok[0][1])}" if ok else "at none of them"))


def figure(runs, path):
    """Each quantity's |LEFM error| against the size l_K / l_cz, FDEM and the continuum, with the fitted rate."""
    import matplotlib.pyplot as plt
    quantities = ("half_length", "energy_length", "inlet_opening", "inlet_pressure", "damaged_length")
    styles = [("fdem", "o-", "fdem, against the corrected K-vertex"),
              ("cohesive continuum", "s--", "cohesive continuum, against the K-vertex")]
    fig, axes = plt.subplots(2, 3, figsize=(13, 8.5))
    for q, ax in zip(quantities, axes.ravel()):
        size_panel(ax, [r for r in runs if not r.get("failed")], q, styles, lambda r, m: size_of(r),
                   TOLERANCE.get(q), "l_K / l_cz", "|error| against LEFM")
    axes.ravel()[-1].axis("off")
    fig.suptitle("KGD-K size effect: the LEFM error against l_K / l_cz (h <= l_cz / 5 in FDEM)\n"
                 + wrapped(smallest_passing_size(runs)), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
