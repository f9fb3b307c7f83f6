"""KGD hydraulic fracture, viscosity-dominated (M-vertex): the FDEM half-length against Adachi & Detournay's
l(t) = 0.6152 (E' Q0^3 t^4 / mu')^(1/6); the inlet opening and pressure against their self-similar series
(verification/analytical/propagation.py), reported.

The scene is examples/kgd_viscosity.toml with the path mesh h. Errors are relative at t = 0.05 s (analytical
l = 0.82 m): `half_length` (tip at D = 1), `inlet_opening`, `inlet_pressure` (net pressure at the inlet: the fluid pressure less
the confining stress sigma_0 = 10 MPa that the scene sets so that the fluid lag, which the M-vertex leaves out, is
negligible), and `profile`, the opening profile w(x)/w(0) at x / l = 0.1 ... 0.8 against the M-vertex's from the
project's own solver of the similarity equations (verification/analytical/m_vertex.py), the largest relative error.
l there is the M-vertex l(t), not FDEM's D = 1 tip: the M-vertex opening closes at l, FDEM's closes at the end of its
cohesive zone, ahead of the D = 1 tip by up to l_cz (5% of l here, which at x / l = 0.8 moves w / w(0) by 15%), so
the profiles are compared at the same x and t. `profile_tip` (x / l = 0.9) and `profile_d1` (x / l with FDEM's
D = 1 half-length) are reported beside it.
"""
import os

import numpy as np

from .kgd_toughness import E, NU, Q0, end_errors, kgd_record, log_panels, sample, scene

NAME = "kgd_viscosity"
TITLE = "KGD, viscosity-dominated: half-length against the M-vertex, inlet opening and pressure reported"
GI, FT, MU, A0, T_END = 0.9375, 0.3e6, 1e-3, 0.12, 0.05
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "kgd_viscosity.toml")
ABOUT = ("The KGD rock with K_Ic = 0.1 MPa m^0.5 (GI = 0.9375 J/m^2) and ft = 0.3 MPa (l_cz = 0.044 m, resolved), "
         "water of 1e-3 Pa s at Q0 = 1e-2 m^2/s (dimensionless toughness 0.09), a seed of half-length 0.12 m, a "
         "confining stress of 10 MPa (the M-vertex has no fluid lag; the pressures are net of it), implicit fluid "
         "step, fluid entering softening joints, fracture confined to y = 0. Errors at t = 0.05 s against the "
         "M-vertex (zero toughness, no lag): l(t) is judged; w(0, t) and p(0, t) from the self-similar series are "
         "reported. docs/propagation.md.")
TOLERANCE = {"half_length": 0.05, "profile": 0.02}
REASON = {"half_length": "the issue's 5% on l for the M-vertex",
          "profile": ("the issue's 2% on w(x)/w(0) for x/l <= 0.8, against the M-vertex of the project's similarity "
                      "solver (itself within 0.5% of Adachi & Detournay's series, tests/unit/test_m_vertex.py), x/l with "
                      "the M-vertex l(t); at x/l = 0.9 the cohesive zone (l_cz = 5% of l) and the tip element bend the "
                      "profile, which is reported (`profile_tip`), not judged")}
QUICK_REASON = ("the issue's 5% on l at the coarse mesh; the profile is judged at the target mesh only: at h = 4 cm "
                "and l = 0.42 m the opening's end is known to an element, 10% of l, which moves w/w(0) at x/l = 0.8 by "
                "about 30%")
PROFILE_XI = tuple(k / 10.0 for k in range(1, 9))


def constants():
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    Kp = an.k_prime(an.toughness_from_GI(GI, Ep))
    return Ep, an.dimensionless_toughness(Kp, Ep, MU, Q0), an.cohesive_zone_length(Ep, GI, FT)


def tasks(quick):
    if quick:
        # CI: the coarsest mesh to t = 0.02 s (l = 0.42 m, about a minute), judged against the 5%
        return [{"method": "fdem", "resolution": "h = 4 cm on the path, to t = 0.02 s", "h": 0.04, "target": True,
                 "end_time": 0.02, "cost": 60.0, "tolerance": {"half_length": TOLERANCE["half_length"]},
                 "tolerance_reason": QUICK_REASON}]
    return [{"method": "fdem", "resolution": f"h = {h * 100:g} cm on the path", "h": h, "target": h == 0.02,
             "cost": 400.0 * (0.02 / h) ** 2} for h in (0.04, 0.03, 0.025, 0.02)]


def m_vertex(q, t):
    """The M-vertex closed form of quantity q (a series name) at time t."""
    from verification.analytical import propagation as an
    Ep, _, _ = constants()
    f = {"half_length": an.kgd_m_half_length, "energy_length": an.kgd_m_half_length,
         "inlet_opening": an.kgd_m_inlet_opening, "inlet_pressure": an.kgd_m_inlet_pressure}[q]
    return f(t, Ep, MU, Q0)


def run(task):
    from fdem.simulation import Simulation
    _, K_dimless, l_cz = constants()
    sim = Simulation(scene(task["h"], end_time=task.get("end_time", T_END), path=SCENE))
    series = sample(sim, A0, GI)
    sigma0 = -sim.scene["in_situ_stress"]["syy"]      # the confining stress the crack opens against
    series["inlet_pressure"] = [p - sigma0 for p in series["inlet_pressure"]]
    err = end_errors(series, m_vertex)
    del err["energy_length"]       # no energy length for the M-vertex: its dissipation is viscous
    rec = kgd_record(sim, err, series, K_dimless, l_cz, "M-vertex (viscosity-dominated, K <= 1)")
    rec["profile"] = opening_profile(sim)
    rec["error"].update(profile_errors(rec["profile"], series["half_length"][-1]))
    return rec


def profile_errors(profile, half_length_d1):
    """The profile's relative errors against the M-vertex (module docstring): {"profile" (x/l = 0.1 ... 0.8, the
    signed error of largest size), "profile_tip" (x/l = 0.9), "profile_d1" (0.1 ... 0.8, l = FDEM's D = 1 tip)}.
    FDEM's w(x) is the mean of its two wings, each interpolated linearly between joint midpoints in |x|; w(0) is
    taken at the midpoint nearest the inlet, x0, and the reference's ratio at x0 / l with it."""
    from verification.analytical import m_vertex as mv
    Ep, _, _ = constants()
    x, w = np.asarray(profile["x"]), np.asarray(profile["w"])
    wings = [(np.abs(x[m]), w[m]) for m in (x > 0, x < 0)]
    wings = [(xs[np.argsort(xs)], ws[np.argsort(xs)]) for xs, ws in wings]
    x0 = max(xs[0] for xs, _ in wings)

    def fdem_w(at):
        return np.mean([np.interp(at, xs, ws) for xs, ws in wings], axis=0)

    def worst(xi, l):
        ratio = fdem_w(xi * l) / fdem_w(x0)
        ref = mv.opening_ratio(xi) / mv.opening_ratio(np.array([x0 / l]))[0]
        e = ratio / ref - 1.0
        return float(e[np.argmax(np.abs(e))])

    xi = np.array(PROFILE_XI)
    l_ref = mv.half_length(profile["t"], Ep, MU, Q0)
    return {"profile": worst(xi, l_ref), "profile_tip": worst(np.array([0.9]), l_ref),
            "profile_d1": worst(xi, half_length_d1)}


def opening_profile(sim):
    """The opening along the fracture plane at the end of the run: {"t", "x" (m), "w" (m)}, from the mean normal
    gap of every joint on y = 0 (closed joints give about zero)."""
    from fdem.kernels.joints import joint_openings
    m = sim.model
    un, _ = joint_openings(sim.node_x, m.joint_nodes)
    x0 = m.node_x0
    mid = 0.5 * (x0[m.joint_nodes[:, 0]] + x0[m.joint_nodes[:, 1]])
    on = np.flatnonzero(np.abs(mid[:, 1]) < 1e-9)
    order = on[np.argsort(mid[on, 0])]
    return {"t": float(sim.time), "x": mid[order, 0].tolist(), "w": np.maximum(un[order], 0.0).tolist()}


def figure(runs, path):
    from verification.analytical import propagation as an
    Ep, _, _ = constants()
    fr = [r for r in runs if r.get("series")]
    if not fr:
        return
    t = np.geomspace(1e-3, T_END, 100)
    refs = (("half_length", [an.kgd_m_half_length(x, Ep, MU, Q0) for x in t], "half-length l (m)"),
            ("inlet_opening", [an.kgd_m_inlet_opening(x, Ep, MU, Q0) for x in t], "inlet opening w(0) (m)"),
            ("inlet_pressure", [an.kgd_m_inlet_pressure(x, Ep, MU, Q0) for x in t], "inlet net pressure p (Pa)"))
    def profile(ax):
        prof = [r for r in fr if r.get("profile")]
        if not prof:
            return
        tp = prof[0]["profile"]["t"]
        from verification.analytical import m_vertex as mv
        lm = mv.half_length(tp, Ep, MU, Q0)
        xi = np.linspace(0.0, 0.999, 200)
        ax.plot(xi * lm, mv.opening(xi, tp, Ep, MU, Q0), "k-", lw=1.5,
                label=f"M-vertex (similarity solver), t = {tp:.3g} s")
        for q in PROFILE_XI:
            ax.axvline(q * lm, color="0.85", lw=0.5, zorder=0)
        for r in prof:
            x, w = np.asarray(r["profile"]["x"]), np.asarray(r["profile"]["w"])
            ax.plot(np.abs(x), w, ".", ms=2, label=r["resolution"])
        ax.set_xlabel("|x| along the fracture (m)")
        ax.set_ylabel("opening w (m)")
        ax.set_xlim(0.0, 1.3 * lm)
        ax.legend(fontsize=6)

    log_panels(fr, t, refs, "M-vertex", "KGD, viscosity-dominated: FDEM against the M-vertex solution", path,
               extra=profile)
