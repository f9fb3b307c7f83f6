"""KGD hydraulic fracture, viscosity-dominated (M-vertex): the FDEM half-length against Adachi & Detournay's
l(t) = 0.6152 (E' Q0^3 t^4 / mu')^(1/6); the inlet opening and pressure against their self-similar series
(verification/analytical/propagation.py), reported.

The scene is examples/kgd_viscosity.toml with the path mesh h. Errors are relative at t = 0.05 s (analytical
l = 0.82 m): `half_length` (tip at D = 1), `inlet_opening`, `inlet_pressure` (net pressure at the inlet: the fluid pressure less
the confining stress sigma_0 = 10 MPa that the scene sets so that the fluid lag, which the M-vertex leaves out, is
negligible).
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
TOLERANCE = {"half_length": 0.05}
REASON = {"half_length": "the issue's 5% on l for the M-vertex"}


def constants():
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    Kp = an.k_prime(an.toughness_from_GI(GI, Ep))
    return Ep, an.dimensionless_toughness(Kp, Ep, MU, Q0), an.cohesive_zone_length(Ep, GI, FT)


def tasks(quick):
    if quick:
        # CI: the coarsest mesh to t = 0.02 s (l = 0.42 m, about a minute), judged against the 5%
        return [{"method": "fdem", "resolution": "h = 4 cm on the path, to t = 0.02 s", "h": 0.04, "target": True,
                 "end_time": 0.02, "cost": 60.0}]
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
    return rec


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
        lm = an.kgd_m_half_length(tp, Ep, MU, Q0)
        xi = np.linspace(0.0, 0.999, 200)
        ax.plot(xi * lm, an.kgd_m_opening(xi, tp, Ep, MU, Q0), "k-", lw=1.5, label=f"M-vertex, t = {tp:.3g} s")
        for r in prof:
            x, w = np.asarray(r["profile"]["x"]), np.asarray(r["profile"]["w"])
            ax.plot(np.abs(x), w, ".", ms=2, label=r["resolution"])
        ax.set_xlabel("|x| along the fracture (m)")
        ax.set_ylabel("opening w (m)")
        ax.set_xlim(0.0, 1.3 * lm)
        ax.legend(fontsize=6)

    log_panels(fr, t, refs, "M-vertex", "KGD, viscosity-dominated: FDEM against the M-vertex solution", path,
               extra=profile)
