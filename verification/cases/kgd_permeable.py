"""KGD in a permeable matrix: a hydraulic fracture that grows while its fluid leaves into the rock by the rock's own
Darcy flow (issue #27), against the project's own solution of LEFM's volume balance with the matrix's diffusion from
every wetted face (verification/analytical/matrix_leakoff.py, independent of fdem).

The scene is examples/kgd_permeable.toml with the path mesh size h. The judged length is the wetted half-length,
half the length of the crack elements that hold fluid (`wetted_length`): it is the length whose faces exchange with
the matrix, and the one the volume balance sets (the D = 1 tip and the energy length, which answer the
fracture-mechanics question, are reported beside it, as in kgd_leakoff).
"""
import functools
import math
import os

import numpy as np

from . import fdem_record

NAME = "kgd_permeable"
TITLE = "KGD in a permeable matrix: the half-length against LEFM with the matrix's diffusion from the faces"
E, NU, GI, A0 = 10e9, 0.25, 93.75, 0.3
Q0, MU, K_PERM, M_BIOT = 0.05, 2.8e-9, 3.5e-18, 1.6e8
KAPPA = K_PERM / MU             # m^2/(Pa s)
C_DIFF = KAPPA * M_BIOT         # m^2/s
T_END = 0.033
T_JUDGE = 0.01                  # s: from here the transition is judged (l about 0.47 m, past the breakdown at 5.4 ms)
DX_2D = 0.005                   # m: the 2D reference's grid (within 0.1% of dx = 2.5 mm: tests)
SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "kgd_permeable.toml")
ABOUT = ("Plane strain KGD from a seed of half-length a0 = 0.3 m in a fixed 16 m square (the kgd_leakoff rock: "
         "E = 10 GPa, nu = 0.25, K_Ic = 1 MPa m^0.5, ft = 3 MPa; the fracture confined to y = 0 by a weak plane), "
         "Q0 = 0.05 m^2/s into both wings, no Carter law: the rock is a permeable matrix (examples/kgd_permeable.toml: "
         "kappa = k / mu = 1.25e-9 m^2/(Pa s), Biot modulus M = 160 MPa, so c = kappa M = 0.2 m^2/s and the diffusion "
         "length sqrt(c t) is 8.1 cm at the end; Biot coefficient 0, a rigid porous matrix), and the wetted crack "
         "faces exchange with it (docs/physics.md, \"The fracture network and the matrix\"). By t = 0.033 s the "
         "crack holds 29% of what was injected, the matrix the rest: mid-way between the storage and the leak-off "
         "regimes. Reference: the project's own solution (verification/analytical/matrix_leakoff.py): LEFM's volume "
         "and uniform net pressure, and the matrix's diffusion from every face from the time it was wetted, in 2D "
         "by finite volumes (grid 5 mm, judged) and in 1D by Duhamel's principle (beside it: the 2D leaks 0.9% "
         "more at t = 0.01 s and 0.27% at the end). Judged: the wetted half-length at the end (`half_length`), "
         "the largest error against the reference from t = 0.01 s on (`transition`), and the largest error of "
         "the network's and the matrix's mass balances (`mass_balance`). Beside them, unjudged: the same against the "
         "1D solution (`*_1d`), the D = 1 tip, the energy length, the inlet pressure against the reference's net "
         "pressure, and the fraction of the injected fluid that the matrix took (`leaked_fraction`, the difference "
         "from the reference's). docs/propagation.md.")
_FRONT = ("the wetted front is known to one element (it moves by whole crack elements of length h: h / l = 1.6% at "
          "the target h = 2 cm and l = 1.26 m)")
_STORE = ("the crack stores about 29% of the injected fluid, and the FDEM crack's volume at its wetted length may "
          "fall short of LEFM's by 1.5 times the wetted zone ahead of the energy length (about l_cz = 4.4 cm, so 5% "
          "of V), which moves l by about 1.5%")
_MATRIX = ("the matrix's exchange: the skin (a tenth of the face's altitude, 1.7 mm at 2 cm) lowers the flux by "
           "about its ratio to sqrt(pi c t), 1.2% at the end, and l moves by about 0.85 of a leak-off error")
TOLERANCE = {"half_length": 0.05, "transition": 0.07, "mass_balance": 1e-9}
REASON = {"half_length": f"{_FRONT}; {_STORE}; {_MATRIX}: about 4% in all, 5% with room",
          "transition": f"the largest error for t >= 0.01 s: {_FRONT.replace('1.6% at', '4.3% at l = 0.47 m, 1.6% at')}; "
                        f"{_STORE}; {_MATRIX}: about 6.8%, 7%",
          "mass_balance": "injected = stored + outflow + taken by the matrix, and the matrix's own content = its "
                          "inflow, hold to rounding (issue #27: 1e-9 at every output)"}
QUICK_REASON = ("CI bounds for the coarse mesh h = 6 cm: the target's bounds plus the front's quantisation there, "
                "one element (4 cm more than at 2 cm: 3.2% of l at the end, 8.5% at 0.47 m), plus the matrix's "
                "coarse resolution of the diffusion layer (sqrt(c t) = 1.35 h at the end: up to 10% of the leaked "
                "volume, 8.5% of l); chosen from h, not from the errors seen")
QUICK_BOUNDS = {"half_length": 0.05 + 0.032 + 0.085, "transition": 0.07 + 0.085 + 0.085, "mass_balance": 1e-9}
PATH_SIZES = (0.06, 0.0375, 0.03, 0.02, 0.01)   # m: each divides the seed (0.6 m) evenly, so the injection is a vertex;
# the target is 2 cm (sqrt(c t) = 4 h at the end), 1 cm a further size beside it


# the quick run's known failure (docs/verification.md, "Known failures"): judged and reported FAILED, not counted by
# the exit status while it fails (strict: CI fails once it passes)
QUICK_KNOWN = {"transition": (
    "measured at 4d6b2fd (AMD EPYC, the quick task alone): 0.291 at t = 0.0105 s, the wetted front at 0.63 m against "
    "the reference's 0.49 m (2.3 elements ahead): the wet cohesive zone leaves the seed from 1.3 ms while LEFM holds "
    "the seed to 5.4 ms (a0 = 7 l_cz: the size effect, docs/propagation.md), as at the target (h = 2 cm: 0.182 "
    "against 0.07, at t = 0.011 s). Before 4d6b2fd the matrix counted the gaps of the joints that joined the network "
    "twice (8.4% of the injected fluid at 6 cm), which held the front back: 0.223 then")}


def tasks(quick):
    if quick:
        return [{"method": "fdem", "resolution": "h = 6 cm on the path", "h": 0.06, "target": True, "cost": 150.0,
                 "tolerance": QUICK_BOUNDS, "tolerance_reason": QUICK_REASON, "known_failures": QUICK_KNOWN}]
    return [{"method": "fdem", "resolution": f"h = {h * 100:g} cm on the path", "h": h, "target": h == 0.02,
             "cost": 400.0 * (0.02 / h) ** 3} for h in PATH_SIZES]


def constants():
    """(E', K_Ic) of the path material."""
    from verification.analytical import propagation as an
    Ep = an.plane_strain_modulus(E, NU)
    return Ep, an.toughness_from_GI(GI, Ep)


def reference(t):
    """The 1D solution (verification/analytical/matrix_leakoff.py) at the times t (s)."""
    from verification.analytical.matrix_leakoff import kgd_k_matrix_leakoff
    Ep, K_Ic = constants()
    return kgd_k_matrix_leakoff(np.asarray(t, dtype=float), Ep, K_Ic, Q0, A0, KAPPA, C_DIFF)


@functools.lru_cache(maxsize=1)
def _reference_2d():
    from verification.analytical.matrix_leakoff import kgd_k_matrix_leakoff_2d
    Ep, K_Ic = constants()
    t = np.linspace(0.0, T_END, 661)
    r = kgd_k_matrix_leakoff_2d(t, Ep, K_Ic, Q0, A0, KAPPA, C_DIFF, DX_2D)
    return t, r["half_length"], r["net_pressure"], r["leaked"]


def reference_2d(t):
    """The 2D solution at the times t (s): {"half_length", "net_pressure", "leaked"} interpolated from a fine table."""
    T, L, P, LK = _reference_2d()
    t = np.asarray(t, dtype=float)
    return {"half_length": np.interp(t, T, L), "net_pressure": np.interp(t, T, P), "leaked": np.interp(t, T, LK)}


def scene(h):
    """examples/kgd_permeable.toml with the path mesh size h (m) and no pictures."""
    from fdem.scene import load_scene
    sc = load_scene(SCENE)
    for r in sc.data["geometry"]["rectangles"]:
        if r["name"].startswith("path"):
            r["mesh_size"] = h
    sc.data["output"]["pictures"] = False
    return sc


KEYS = ("wetted_length", "fracture_half_length", "fracture_dissipated", "inlet_pressure", "fluid_injected",
        "fluid_stored", "matrix_from_network", "matrix_fluid_stored", "matrix_exchange_owed", "fluid_mass_error",
        "matrix_mass_error")


def sample(sim, samples=60, resumable=None):
    """Step sim to its end, recording KEYS at `samples` times, denser early (a Resumable's run, sim its .sim, goes on
    from its saved series)."""
    from .kgd_leakoff import sample_rows
    return sample_rows(sim, KEYS, samples, resumable)


def errors(series):
    """The judged and reported errors of a run's series against the 2D reference and the 1D solution."""
    t = np.asarray(series["t"])
    l_w = 0.5 * np.asarray(series["wetted_length"])
    late = t >= T_JUDGE
    out = {}
    ref2 = reference_2d(t)
    for suffix, ref in (("", ref2), ("_1d", reference(t))):
        out["half_length" + suffix] = l_w[-1] / ref["half_length"][-1] - 1.0
        out["transition" + suffix] = float(np.max(np.abs(l_w[late] / ref["half_length"][late] - 1.0))) \
            if late.any() else math.nan
    energy_length = A0 + np.asarray(series["fracture_dissipated"]) / (2.0 * GI)
    injected = np.maximum(np.asarray(series["fluid_injected"]), 1e-300)
    out.update({
        "mass_balance": float(max(np.max(np.abs(series["fluid_mass_error"])),
                                  np.max(np.abs(series["matrix_mass_error"])))),
        "d1_half_length": series["fracture_half_length"][-1] / ref2["half_length"][-1] - 1.0,
        "energy_length": energy_length[-1] / ref2["half_length"][-1] - 1.0,
        "inlet_pressure": float(np.median(series["inlet_pressure"][-3:])) / ref2["net_pressure"][-2] - 1.0,
        "leaked_fraction": float(series["matrix_from_network"][-1] / injected[-1]
                                 - ref2["leaked"][-1] / (Q0 * t[-1]))})
    return out


def run(task):
    from fdem.simulation import Simulation
    from . import Resumable
    rs = Resumable(lambda: Simulation(scene(task["h"])))     # its 1 cm run takes some 80 min of a core
    sim = rs.sim
    series = sample(sim, resumable=rs)
    stored = series["fluid_stored"][-1] / series["fluid_injected"][-1]
    ref = reference([T_END])
    ref_stored = float(ref["volume"][0] / (Q0 * T_END))
    rec = fdem_record(sim, errors(series), series=series, fluid_scheme=sim.fluid_scheme,
                      values={"stored_fraction_end": stored, "reference_stored_fraction_end": ref_stored})
    rec["note"] = (f"at the end the crack stores {100 * stored:.1f}% of the injected fluid, the reference "
                   f"{100 * ref_stored:.1f}%; the matrix took {100 * series['matrix_from_network'][-1] / series['fluid_injected'][-1]:.1f}%")
    return rec


def figure(runs, path):
    """The wetted half-length and the D = 1 tip of each run against the 2D and 1D references, the Carter-free
    K-vertex and the leak-off vertex of the final pressure's Carter coefficient; the stored fraction beside it."""
    import matplotlib.pyplot as plt
    from verification.analytical import propagation as an
    from .kgd_leakoff import stored_panel, time_panel
    fr = [r for r in runs if r.get("series")]
    if not fr:
        return
    Ep, K_Ic = constants()
    t = np.geomspace(2e-3, T_END, 120)
    ref, ref2 = reference(t), reference_2d(t)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    ax = axes[0]
    ax.loglog(t, ref2["half_length"], "k-", lw=1.6, label="reference, 2D diffusion (matrix_leakoff.py)")
    ax.loglog(t, ref["half_length"], "k:", lw=1.0, label="1D diffusion (Duhamel)")
    ax.loglog(t, an.kgd_k_half_length(t, Ep, an.k_prime(K_Ic), Q0), color="0.6", ls="--", lw=0.8,
              label="K-vertex, impermeable rock")
    for r in fr:
        s = r["series"]
        line, = ax.loglog(s["t"], 0.5 * np.asarray(s["wetted_length"]), marker=".", ms=3, lw=0.8,
                          label=f"{r['method']}, {r['resolution']}: wetted")
        ax.loglog(s["t"], np.maximum(s["fracture_half_length"], 1e-3), color=line.get_color(), lw=0.6, ls="--")
    time_panel(ax, (0.2, 3.0), "half-length (m); dashed colour: the D = 1 tip", T_END, loc="upper left")
    ax = axes[1]
    ax.semilogx(t, ref["volume"] / (Q0 * t), "k:", lw=1.0, label="1D diffusion")
    ax.semilogx(t, 1.0 - ref2["leaked"] / (Q0 * t), "k-", lw=1.6, label="reference, 2D diffusion")
    stored_panel(ax, fr, (0.0, 0.6), "stored in the crack / injected", T_END)
    fig.suptitle("KGD in a permeable matrix: FDEM against LEFM with the matrix's diffusion")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
