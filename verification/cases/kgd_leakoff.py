"""KGD with Carter leak-off: the FDEM half-length against the leak-off vertex l = Q0 t^(1/2) / (pi C') and against
the toughness-dominated storage-to-leak-off transition, the project's own solution of the volume balance
(verification/analytical/leakoff.py, independent of fdem).

The scene is examples/kgd_leakoff.toml with the path mesh size h. The judged length is the leaking half-length,
half the length of the crack elements wetted so far (`leaking_length`): in the leak-off regime it is what the volume
balance sets, since nearly all the injected fluid has left through the faces wetted so far (the D = 1 tip and the
energy length, which answer the fracture-mechanics question, are reported beside it).
"""
import math
import os

import numpy as np

from . import fdem_record

NAME = "kgd_leakoff"
TITLE = "KGD with Carter leak-off: the half-length against the leak-off vertex and the storage-to-leak-off transition"
E, NU, GI, FT, A0 = 10e9, 0.25, 93.75, 3e6, 0.3
Q0, C_L, MU = 0.5, 0.0145, 2.8e-9
T_END = 0.033
T_JUDGE = 0.01      # s: from here the transition is judged (l about 1.7 a0, past the breakdown at 5 ms)
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "kgd_leakoff.toml")
ABOUT = ("Plane strain KGD from a seed of half-length a0 = 0.3 m in a fixed 16 m square (the `kgd_toughness` rock: "
         "E = 10 GPa, nu = 0.25, K_Ic = 1 MPa m^0.5, ft = 3 MPa), the fracture confined to the plane y = 0 (a weak "
         "plane: `broken = false` cracks), Q0 = 0.5 m^2/s into both wings, Carter leak-off C_L = 0.0145 m/s^0.5 from "
         "every wetted crack face, water of viscosity 2.8e-9 Pa s (dimensionless toughness 8.4), implicit fluid step, "
         "fluid entering joints once they soften. By t = 0.033 s the crack holds about 2% of what was injected: the "
         "leak-off vertex l = Q0 t^(1/2) / (pi C'), C' = 2 C_L, is 1.0 m there, and the toughness-dominated "
         "transition (the project's own solution of Q0 t = V(l) + leaked, LEFM's volume and Carter's law from the "
         "times the tip passed, the seed wetted from t = 0: verification/analytical/leakoff.py) lies 1.9% below it. "
         "Judged: the leaking half-length (half the length of the crack elements wetted so far) at the end against "
         "the transition (`half_length`) and the vertex (`half_length_vertex`), the largest error against the "
         "transition from t = 0.01 s on (`transition`), and the largest fluid mass-balance error of the samples "
         "(`mass_balance`). Beside them, unjudged: the D = 1 tip (`d1_half_length`), the energy length and the inlet "
         "pressure against the transition's. The `mid-transition` rows (Q0 = 0.05 m^2/s, C_L = 0.001 m/s^0.5) end mid-way "
         "between the storage and the leak-off regimes (24% of the fluid still stored, l = 1.1 m), judged at h = 1 cm "
         "against their own transition solution. docs/propagation.md.")
_FRONT = ("the leaking front is known to one element (it moves by whole crack elements of length h: h / l = 1% at the "
          "target h = 1 cm and l = 1 m)")
_STORE = ("the crack stores about 2% of the injected fluid, and the FDEM crack's volume (its cohesive zone, its "
          "bursts) may differ from LEFM's by up to half of it, about 1% of l")
TOLERANCE = {"half_length": 0.03, "half_length_vertex": 0.05, "transition": 0.04, "mass_balance": 1e-9}
REASON = {"half_length": f"against the transition at t = 0.033 s: {_FRONT}, and {_STORE}; 3% holds both with room",
          "half_length_vertex": "the issue's 5% against the leak-off vertex; the transition itself lies 1.9% below it "
                                "(the 2% still stored), computed before any run",
          "transition": f"the largest error against the transition for t >= 0.01 s: {_FRONT.replace('1% at', '2% at')} "
                        f"at l >= 0.52 m, and {_STORE}",
          "mass_balance": "injected = stored + outflow + leaked holds to rounding (issue #27: 1e-9 at every output)"}
QUICK_REASON = ("CI bounds for the coarse mesh h = 6 cm: the target's bounds plus the front's quantisation, one "
                "element in l (6 cm in l = 1 m at the end, 11.5% in l = 0.52 m at t = 0.01 s); chosen from h, not "
                "from the errors seen")
QUICK_BOUNDS = {"half_length": 0.03 + 0.06, "half_length_vertex": 0.05 + 0.06, "transition": 0.04 + 0.115,
                "mass_balance": 1e-9}


MID = {"q0": 0.05, "leak_off": 1e-3}     # a tenth of the rate and 1/14.5 of the leak-off: l = 1.1 m, 24% stored
_MID_STORE = ("the crack stores about 25% of the injected fluid, and the FDEM crack's volume may differ from LEFM's by "
              "up to 10% of it (the K-vertex case's 5% on w(0) with its tip lag), about 2.5% of l")
MID_TOLERANCE = {"half_length": 0.04, "transition": 0.05, "mass_balance": 1e-9}
MID_REASON = ("mid-way between the regimes (Q0 = 0.05 m^2/s, C_L = 0.001 m/s^0.5), against its own transition solution, "
              f"which the vertex does not describe (not judged against it): {_FRONT}, 2% at l >= 0.57 m for "
              f"`transition`, and {_MID_STORE}")


def tasks(quick):
    if quick:
        return [{"method": "fdem", "resolution": "h = 6 cm on the path", "h": 0.06, "target": True, "cost": 120.0,
                 "tolerance": QUICK_BOUNDS, "tolerance_reason": QUICK_REASON}]
    # path sizes that divide the seed (0.6 m) into an even count, so that its centre, the injection point, is a vertex
    out = [{"method": "fdem", "resolution": f"h = {h * 100:g} cm on the path", "h": h, "target": h == 0.01,
            "cost": 300.0 * (0.02 / h) ** 2} for h in (0.06, 0.0375, 0.03, 0.02, 0.01)]
    for h in (0.02, 0.01):
        out.append({"method": "fdem mid-transition", "resolution": f"h = {h * 100:g} cm on the path", "h": h,
                    "target": h == 0.01, "cost": 300.0 * (0.02 / h) ** 2, **MID,
                    **({"tolerance": MID_TOLERANCE, "tolerance_reason": MID_REASON} if h == 0.01 else {})})
    return out


def constants():
    """(E', K_Ic) of the path material."""
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    return Ep, an.toughness_from_GI(GI, Ep)


def reference(t, leak_off=C_L, q0=Q0):
    """The transition solution (verification/analytical/leakoff.py) at the times t (s)."""
    from verification.analytical.leakoff import kgd_k_leakoff
    Ep, K_Ic = constants()
    return kgd_k_leakoff(np.asarray(t, dtype=float), Ep, K_Ic, q0, leak_off, A0)


def scene(h, leak_off=C_L, q0=Q0):
    """examples/kgd_leakoff.toml with the path mesh h (m), the leak-off coefficient (m/s^0.5) and the rate (m^2/s)."""
    from . import kgd_toughness
    sc = kgd_toughness.scene(h, path=SCENE)
    sc.data["fluid"]["leak_off"] = leak_off
    (bc,) = [b for b in sc.data["hydraulic_bc"] if b["type"] == "injection"]
    bc["rate"] = q0
    return sc


def sample(sim, samples=60, resumable=None):
    """Step sim to its end, recording the lengths, the inlet pressure and the fluid volumes at `samples` times, denser
    early (a Resumable's run, sim its .sim, goes on from its saved series)."""
    return sample_rows(sim, ("leaking_length", "fracture_half_length", "fracture_dissipated", "inlet_pressure",
                             "fluid_injected", "fluid_stored", "fluid_leaked", "fluid_leak_owed", "fluid_mass_error"),
                       samples, resumable)


def sample_rows(sim, keys, samples=60, resumable=None):
    """Step sim to its end, recording the monitors' `keys` and the time at `samples` steps, denser early: a dict
    of lists. With a Resumable (verification.cases; sim its .sim) the series is checkpointed with the run, and a
    resumed run goes on from the series it saved."""
    from .kgd_toughness import step_sampling
    series = {"t": [], **{k: [] for k in keys}}
    if resumable is not None and resumable.state:
        series = resumable.state["series"]

    def record(row):
        series["t"].append(row["time"])
        for q in keys:
            series[q].append(float(row[q]))

    step_sampling(sim, record, samples, resumable, series)
    return series


def errors(series, leak_off=C_L, q0=Q0):
    """The judged and reported errors of a run's series against the transition solution and the vertex."""
    from verification.analytical.leakoff import leakoff_vertex_half_length
    t = np.asarray(series["t"])
    ref = reference(t, leak_off, q0)
    l_w = 0.5 * np.asarray(series["leaking_length"])
    late = t >= T_JUDGE
    energy_length = A0 + np.asarray(series["fracture_dissipated"]) / (2.0 * GI)
    return {"half_length": l_w[-1] / ref["half_length"][-1] - 1.0,
            "half_length_vertex": l_w[-1] / leakoff_vertex_half_length(t[-1], q0, leak_off) - 1.0,
            "transition": float(np.max(np.abs(l_w[late] / ref["half_length"][late] - 1.0))) if late.any() else math.nan,
            "mass_balance": float(np.max(np.abs(series["fluid_mass_error"]))),
            "d1_half_length": series["fracture_half_length"][-1] / ref["half_length"][-1] - 1.0,
            "energy_length": energy_length[-1] / ref["half_length"][-1] - 1.0,
            "inlet_pressure": float(np.median(series["inlet_pressure"][-3:])) / ref["net_pressure"][-2] - 1.0}


def run(task):
    from fdem.simulation import Simulation
    from . import Resumable
    leak_off, q0 = task.get("leak_off", C_L), task.get("q0", Q0)
    rs = Resumable(lambda: Simulation(scene(task["h"], leak_off, q0)))     # its 1 cm run takes some 40 min of a core
    sim = rs.sim
    series = sample(sim, resumable=rs)
    fl = sim.effect("fluid_flow")
    stored_fraction = series["fluid_stored"][-1] / series["fluid_injected"][-1]
    ref_fraction = float(reference([T_END], leak_off, q0)["volume"][0] / (q0 * T_END))
    rec = fdem_record(sim, errors(series, leak_off, q0), series=series, leak_off=leak_off, q0=q0,
                      values={"stored_fraction_end": stored_fraction, "reference_stored_fraction_end": ref_fraction},
                      fluid_scheme=sim.fluid_scheme, active_set_passes_max=fl.active_set_iterations)
    rec["note"] = (f"Q0 = {q0:g} m^2/s, C_L = {leak_off:g} m/s^0.5, fluid {sim.fluid_scheme}; at the end the crack "
                   f"stores {100 * stored_fraction:.1f}% of the injected fluid, the transition solution "
                   f"{100 * ref_fraction:.1f}%")
    return rec


def figure(runs, path):
    """The leaking half-length and the D = 1 tip of each run against the transition, the vertex and the storage
    K-vertex; the stored fraction beside it."""
    import matplotlib.pyplot as plt
    from verification.analytical import propagation as an
    from verification.analytical.leakoff import leakoff_vertex_half_length
    # at most about six series a panel (issue #23): the coarsest mesh and the two finest of each scene
    shown = ("h = 6 cm on the path", "h = 2 cm on the path", "h = 1 cm on the path")
    fr = [r for r in runs if r.get("series") and r["resolution"] in shown] or [r for r in runs if r.get("series")]
    if not fr:
        return
    Ep, K_Ic = constants()
    t = np.geomspace(2e-3, T_END, 120)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    ax = axes[0]
    for leak_off, q0, style in ((C_L, Q0, "k-"), (MID["leak_off"], MID["q0"], "k-.")):
        ax.loglog(t, reference(t, leak_off, q0)["half_length"], style, lw=1.6,
                  label=f"transition, Q0 = {q0:g}, C_L = {leak_off:g} (leakoff.py)")
        ax.loglog(t, leakoff_vertex_half_length(t, q0, leak_off), "k:", lw=0.8)
        ax.loglog(t, an.kgd_k_half_length(t, Ep, an.k_prime(K_Ic), q0), color="0.6", ls="--", lw=0.8)
    ax.plot([], [], "k:", lw=0.8, label="leak-off vertices Q0 t^1/2 / (pi C')")
    ax.plot([], [], color="0.6", ls="--", lw=0.8, label="K-vertices, no leak-off")
    for r in fr:
        s = r["series"]
        line, = ax.loglog(s["t"], 0.5 * np.asarray(s["leaking_length"]), marker=".", ms=3, lw=0.8,
                          label=f"{r['method']}, {r['resolution']}: leaking")
        ax.loglog(s["t"], np.maximum(s["fracture_half_length"], 1e-3), color=line.get_color(), lw=0.6, ls="--")
    time_panel(ax, (0.2, 3.0), "half-length (m); dashed colour: the D = 1 tip", T_END, loc="upper left")
    ax = axes[1]
    for leak_off, q0, style in ((C_L, Q0, "k-"), (MID["leak_off"], MID["q0"], "k-.")):
        ref = reference(t, leak_off, q0)
        ax.semilogx(t, ref["volume"] / (q0 * t), style, lw=1.6, label=f"transition, Q0 = {q0:g}, C_L = {leak_off:g}")
    stored_panel(ax, fr, (0.0, 0.5), "stored / injected", T_END)
    fig.suptitle("KGD with Carter leak-off: FDEM against the storage-to-leak-off transition")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def time_panel(ax, ylim, ylabel, t_end, loc="best"):
    """The axes of a panel over time (a log axis from 1 ms to the end), its limits, labels and legend."""
    import matplotlib.pyplot as plt
    ax.set_ylim(*ylim)
    ax.set_xlim(1e-3, 1.1 * t_end)
    ax.xaxis.set_minor_formatter(plt.NullFormatter())
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=6, loc=loc)


def stored_panel(ax, runs, ylim, ylabel, t_end):
    """Each run's stored / injected fluid over time, on a panel of time_panel's axes."""
    for r in runs:
        s = r["series"]
        ax.semilogx(s["t"], np.asarray(s["fluid_stored"]) / np.maximum(s["fluid_injected"], 1e-300), marker=".",
                    ms=3, lw=0.8, label=f"{r['method']}, {r['resolution']}")
    time_panel(ax, ylim, ylabel, t_end)
