"""The size effect as the price of accuracy (issue #23, item 3): the Griffith crack by volume at a0 / l_cz = 5, 10,
20 and 40, FDEM judged against LEFM (Griffith's closed forms), with the same cohesive law in a continuum beside it
at each size (and at 80).

The size is set through the strength at fixed E, nu, GI and a0 = 0.44 m: l_cz = (pi/8) E' GI / ft^2, so
ft = (pi E' GI n / (8 a0))^(1/2) for a0 / l_cz = n. Griffith's p(V) and a(V) depend on E', GI and a0 only, so every
size has the same LEFM answer and the same end volume; only the cohesive zone shrinks. Every FDEM run resolves its
zone alike, h = l_cz / 5 on the path, so h = a0 / (5 n) and the report's observed order in h is the rate at which
each error falls with l_cz / a0. Cost grows as n^2 (n times the elements along the path, n times the steps).

The scene is griffith_volume's (examples/griffith_volume.toml: fluid of 1e-8 Pa s injected at 1.2e-2 m^2/s,
implicit fluid step, fluid entering softening joints, the fracture confined to y = 0) in its fixed 16 m plate, with
the path strips shortened to |x| <= 1.3 m (Griffith's a at the end is 0.91 m; a run whose damaged zone comes within 5 cm
of the strips' end fails). Errors as griffith_volume defines them, all against Griffith: `p_before` at V_c / 2,
`p_peak` against p_c, at the end `p_after`, `a_after` (the D = 1 tip), `a_energy` (a0 + dissipated / (2 GI)),
`energy` (GI x 2 (a - a0)); `a_damaged` (the D > 0 tip, the far end of the cohesive zone) beside them, not judged.
The FDEM rows also give their p and D = 1 tip against the continuum of the same size (`*_cohesive`): the code
verification, which griffith_volume judges at n = 10.
"""
import math

import numpy as np

from . import Resumable, fdem_record
from .griffith_volume import A0, GI, E, NU, Q0, SCENE, _median3, griffith_errors, volume_series
from .kgd_toughness import cohesive_reference, scene

NAME = "griffith_size_effect"
TITLE = "Griffith crack by volume at a0 / l_cz = 5 to 40: the LEFM error of p(V) and a(V) against the size, and its cost"
SIZES = (5, 10, 20, 40)
CONTINUUM_SIZES = (5, 10, 20, 40, 80)
TARGET_SIZE = 40
STRIP_HALF_LENGTH = 1.3
END_TIME = 0.024        # s: griffith_volume's end, V = Q0 t = 2.9e-4 m^2, Griffith's a = 0.91 m
# m: the fixed square plate, griffith_volume's, as the case was designed. LEFM's plate is infinite, and fixed edges
# stiffen the crack by about (a / W)^2: in the continuum of the same law at a0 = 20 l_cz the end pressure is +2.5%
# against Griffith in this plate and +0.6% in one three times as large. That was seen after the design, so the plate
# stays, and the `cohesive continuum, 48 m plate` rows stand beside the judged ones as a further reference.
PLATE = 16.0
WIDE_PLATE = 48.0
QUICK = False
ABOUT = ("The Griffith crack by volume of griffith_volume (a0 = 0.44 m, E = 10 GPa, nu = 0.25, GI = 93.75 J/m^2, the "
         "fixed 16 m plate, fluid of 1e-8 Pa s at 1.2e-2 m^2/s, implicit fluid step), at a0 / l_cz = 5, 10, 20 and 40 "
         "through the strength (ft = 2.12, 3.00, 4.24 and 6.00 MPa), every size at h = l_cz / 5 on the path, so that h "
         "is a0 / (5 n) and the observed order in h is the rate at which each error falls with l_cz / a0. Griffith's "
         "p(V) and a(V) do not depend on ft: every size has one LEFM answer. Judged against LEFM (Griffith): "
         "`p_before` (V_c / 2), `p_peak` (against p_c), `p_after`, `a_after` (the D = 1 tip), `a_energy` (a0 + "
         "dissipated / (2 GI)) and `energy` at the end volume 2.9e-4 m^2 (Griffith's a = 0.91 m); `a_damaged`, the "
         "D > 0 tip, is reported. The target is the largest size, 40, where a constant tip lag of about 2 l_cz "
         "(propagation.cohesive_tip_lag) is 2.4% of a; the report names the smallest size at which every quantity is "
         "within its tolerance. The `cohesive continuum` rows solve the same law at each size and at 80 "
         "(continuum_ref.cohesive, segments of l_cz / 10): the law's own LEFM error, which FDEM's should follow; FDEM's "
         "`*_cohesive` columns are its errors against them. The `cohesive continuum, 48 m plate` rows solve it in a plate three "
         "times as large, not judged: fixed edges stiffen the crack against LEFM's infinite plate by about (a / W)^2, "
         "which at 20 l_cz puts the 16 m plate's end pressure +2.5% above Griffith (+0.6% at 48 m). QUICK: none (the smallest FDEM size costs minutes; "
         "griffith_volume's quick run covers the same code).")
TOLERANCE = {"p_before": 0.03, "p_peak": 0.03, "p_after": 0.03, "a_after": 0.03, "a_energy": 0.03, "energy": 0.02}
_WHY = ("against Griffith (LEFM), at the target size a0 = 40 l_cz with h = l_cz / 5: the cohesive law's departure "
        "from LEFM falls as l_cz / a (a tip lag of about 2 l_cz is 2.4% of the end length; the peak's shortfall "
        "about 6% at 10 l_cz, so 1.5% at 40), and the mesh's error at l_cz / 5 is griffith_volume's, within 1%")
REASON = {q: "the issue's 3% on p(V) and a(V), " + _WHY for q in ("p_before", "p_peak", "p_after", "a_after")}
REASON["a_energy"] = "the issue's 3% on a(V), for the energy length, " + _WHY
REASON["energy"] = "the issue's 2% on the energy dissipated, GI x 2 da, " + _WHY


def plane_strain_modulus():
    from verification.analytical.propagation import plane_strain_modulus as f
    return f(E, NU)


def strength(n):
    """ft (Pa) at which a0 / l_cz = n."""
    return math.sqrt(math.pi * plane_strain_modulus() * GI * n / (8.0 * A0))


def zone_length(n):
    return A0 / n


def tasks(quick):
    if quick:
        return []
    out = [{"method": "cohesive continuum", "resolution": f"a0 = {n} l_cz, segments of l_cz / 10", "size": n,
            "h": zone_length(n) / 10, "target": False, "cost": 2.0 * n} for n in CONTINUUM_SIZES]
    out += [{"method": "cohesive continuum, 48 m plate", "resolution": f"a0 = {n} l_cz, segments of l_cz / 10",
             "size": n, "h": zone_length(n) / 10, "target": False, "cost": 2.0 * n, "width": WIDE_PLATE}
            for n in CONTINUUM_SIZES]
    out += [{"method": "fdem", "resolution": f"a0 = {n} l_cz, h = l_cz / 5 = {zone_length(n) / 5 * 1000:.3g} mm",
             "size": n, "h": zone_length(n) / 5, "target": n == TARGET_SIZE, "cost": 530.0 * (n / 10) ** 2}
            for n in SIZES]
    return out


def size_scene(task):
    """griffith_volume's scene at the task's size: ft of the path material, the path mesh h, the strips to
    |x| <= STRIP_HALF_LENGTH."""
    sc = scene(task["h"], end_time=END_TIME, path=SCENE)
    sc.data["materials"]["path"]["tensile_strength"] = strength(task["size"])
    for r in sc.data["geometry"]["rectangles"]:
        if r["name"] in ("path_top", "path_bottom"):
            r["corner"][0], r["size"][0] = -STRIP_HALF_LENGTH, 2.0 * STRIP_HALF_LENGTH
    return sc


def continuum(n, segments_per_l_cz=10, width=PLATE):
    """The same law in a continuum at size n in a fixed square plate of side `width` (m), to the end volume:
    (V, p, a_D=1, a_D>0, record)."""
    V, p, a, r = cohesive_reference(A0, width, Q0 * END_TIME, segments_per_l_cz, ft=strength(n))
    return V, p, a, a + r["path"]["zone_length"], r


def damaged_half_length(sim):
    """Half the extent along x of the joint ends on y = 0 with D > 0 (the far end of the cohesive zone), m."""
    m = sim.model
    damage = sim.effect("cohesion").damage
    x0 = m.node_x0
    ends = m.joint_nodes[:, :2]
    on = np.abs(x0[ends[:, 0], 1]) + np.abs(x0[ends[:, 1], 1]) < 1e-9
    hit = (damage > 0.0) & on[:, None]
    xs = x0[ends[hit], 0]
    return 0.5 * float(xs.max() - xs.min()) if xs.size else 0.0


def damaged_zone_recorder(key, strip_half_length, size_label):
    """An on_sample(sim, series) hook of the samplers (griffith_volume.volume_series, kgd_toughness.sample): appends
    damaged_half_length to series[key] and stops the run once the zone comes within 5 cm of the path strips' end
    (beyond it the strength is the rock's, not the size's)."""
    def on_sample(sim, series):
        series.setdefault(key, []).append(damaged_half_length(sim))
        if series[key][-1] > strip_half_length - 0.05:
            raise RuntimeError(f"{size_label}: the damaged zone reached x = {series[key][-1]:.3f} m, within 5 cm of "
                               f"the path strips' end ({strip_half_length} m): make the strips longer")
    return on_sample


def run(task):
    n = task["size"]
    Ep = plane_strain_modulus()
    if task["method"].startswith("cohesive continuum"):
        V, p, a, a_d, r = continuum(n, width=task.get("width", PLATE))
        g = griffith_errors({"V": V, "p": p, "a": a, "a_energy": a, "dissipated": np.zeros_like(V)}, Ep)
        err = {q: g[q] for q in ("p_before", "p_peak", "p_after", "a_after")}
        err["a_damaged"] = float(a_d[-1]) / _griffith_a(V[-1]) - 1.0
        return {"error": err, "wall_s": r["wall_s"], "steps": len(p), "elements": r["dofs"],
                "values": {"ft_MPa": strength(n) / 1e6, "l_cz_m": zone_length(n), "n_segments": r["n_segments"]}}
    from fdem.simulation import Simulation
    rs = Resumable(lambda: Simulation(size_scene(task)))      # the run at 40 takes over two hours
    sim = rs.sim
    fl = sim.effect("fluid_flow")
    series, wall = volume_series(sim, A0, damaged_zone_recorder("a_damaged", STRIP_HALF_LENGTH, f"a0 = {n} l_cz"),
                                 resumable=rs)
    err = griffith_errors(series, Ep)
    err["a_damaged"] = series["a_damaged"][-1] / _griffith_a(series["V"][-1]) - 1.0
    Vr, pr, ar, _, _ = continuum(n)
    V = np.asarray(series["V"])
    err["p_after_cohesive"] = float(np.median(series["p"][-3:])) / float(np.interp(V[-2], Vr, pr)) - 1.0
    err["p_peak_cohesive"] = float(_median3(series["p"]).max()) / float(np.max(pr)) - 1.0
    err["a_after_cohesive"] = series["a"][-1] / float(np.interp(V[-1], Vr, ar)) - 1.0
    rec = fdem_record(sim, err, series=series, values={"ft_MPa": strength(n) / 1e6, "l_cz_m": zone_length(n)},
                      mass_balance_error=float(fl.mass_balance()[1]),
                      damping_dissipated=float(sim.monitors().get("damping_dissipated", 0.0)))
    rec["wall_s"] = float(sim.stepping_s) if sim.stepping_s else wall
    return rec


def smallest_passing_size(runs):
    """A sentence naming, per method, the smallest size whose run has every judged quantity within tolerance."""
    out = []
    for method, per in (("fdem", 5), ("cohesive continuum", 10)):
        sizes = sorted((round(A0 / (r["h"] * per)), r) for r in runs if r["method"] == method and not r.get("failed"))
        ok = [(n, r) for n, r in sizes if all(q in r["error"] and abs(r["error"][q]) <= tol
                                              for q, tol in TOLERANCE.items() if q in r["error"] or method == "fdem")]
        ran = ", ".join(str(n) for n, _ in sizes) or "none"
        out.append(f"{method} (sizes run: {ran}): every judged quantity within tolerance "
                   + (f"from a0 / l_cz = {ok[0][0]}{run_cost(ok[0][1])}" if ok else "at none of them"))
    return "; ".join(out)


def run_cost(r):
    """' (its run: W s, N elements, S steps)' of a run record, what the smallest passing size costs."""
    parts = [f"{r['wall_s']:.0f} s" if r.get("wall_s") is not None else None,
             f"{r['elements']:,} elements" if r.get("elements") else None,
             f"{r['steps']:,} steps" if r.get("steps") else None]
    parts = [x for x in parts if x]
    return f" (its run: {', '.join(parts)})" if parts else ""


def _griffith_a(V):
    from verification.analytical import propagation as an
    return an.griffith_half_length(V, A0, plane_strain_modulus(), GI)


def size_panel(ax, runs, q, styles, size_of, tolerance, xlabel, ylabel):
    """One quantity's |error| against the size on log axes, a series per (method, style, label) of `styles` with
    the rate fitted over its sizes (size_of(run, method) gives a run's size), the tolerance drawn where there is one."""
    from matplotlib.ticker import NullLocator
    ticks, plotted = set(), 0
    for method, style, label in styles:
        sel = sorted([r for r in runs if r["method"] == method and q in r.get("error", {})], key=lambda r: -r["h"])
        n = np.array([size_of(r, method) for r in sel])
        ticks.update(round(float(x)) for x in n)
        e = np.array([abs(r["error"][q]) for r in sel])
        if not len(n):
            continue
        good = e > 0
        if good.sum() >= 2:
            label += f" (|e| ~ n^{np.polyfit(np.log(n[good]), np.log(e[good]), 1)[0]:.2f})"
        ax.loglog(n, e, style, label=label)
        plotted += 1
    if tolerance is not None:
        ax.axhline(tolerance, color="k", ls=":", lw=1)
    if ticks:                   # the sizes themselves, not log decades' minor labels
        ax.set_xticks(sorted(ticks), [str(t) for t in sorted(ticks)])
        ax.xaxis.set_minor_locator(NullLocator())
    ax.set_title(q, fontsize=9)
    ax.set_xlabel(xlabel, fontsize=8)
    ax.set_ylabel(ylabel, fontsize=8)
    if plotted:                 # below the axes, off the data
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)


def wrapped(sentence, width=150):
    import textwrap
    return "\n".join(textwrap.wrap(sentence, width))


def figure(runs, path):
    """Each quantity's |LEFM error| against the size a0 / l_cz, FDEM and the continuum, with the fitted rate."""
    import matplotlib.pyplot as plt
    quantities = ("p_peak", "p_after", "a_after", "a_energy", "energy", "a_damaged")
    styles = [(m, st, m) for m, st in (("fdem", "o-"), ("cohesive continuum", "s--"),
                                       ("cohesive continuum, 48 m plate", "^:"))]
    fig, axes = plt.subplots(2, 3, figsize=(13, 8.5))
    for q, ax in zip(quantities, axes.ravel()):
        # h = l_cz / 5 in FDEM, l_cz / 10 in the continuum
        size_panel(ax, runs, q, styles, lambda r, m: A0 / (r["h"] * (5 if m == "fdem" else 10)), TOLERANCE.get(q),
                   "a0 / l_cz", "|error| against Griffith")
    fig.suptitle("The size effect: the LEFM error of the cohesive crack against a0 / l_cz (h = l_cz / 5 in FDEM)\n"
                 + wrapped(smallest_passing_size(runs)), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
