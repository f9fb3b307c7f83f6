"""Breakdown of a borehole in a permeable rock: a penetrating wall breaks lower than a non-penetrating one, by the
factor of Haimson & Fairhurst to Hubbert & Willis (verification/analytical/breakdown.py).

A borehole of radius a = 0.1 m in a disc of 40 a (fixed rim, drained at p0 = 0), isotropic in-situ total stress
-5 MPa, breakable joints (ft = 2 MPa) everywhere. The wall's pressure P rises from the in-situ 5 MPa to 14 MPa in
5 ms (1.8 GPa/s): a mechanical pressure on the wall always, and, in the penetrating run, the same pore pressure held
at the wall. Each task runs both on one mesh and reads the wall pressure at which the first joint starts to soften
(damage > 0).
"""
import math

import numpy as np

from . import fdem_record

NAME = "borehole_breakdown"
TITLE = "Borehole breakdown in a permeable rock: penetrating against non-penetrating wall"
A, R_OVER_A, E, NU, ALPHA, M, FT, SIG, K = 0.1, 40.0, 10e9, 0.3, 0.9, 5e9, 2e6, -5e6, 2e-12
RAMP, P_END = 5e-3, 14e6
ABOUT = ("A borehole a = 0.1 m in a disc of 40 a (rim fixed and drained at p0 = 0), E = 10 GPa, nu = 0.3, alpha = 0.9, "
         "M = 5 GPa, k = 2e-12 m^2 (c = 7.7 m^2/s, a^2/c = 1.3 ms), isotropic in-situ total stress 5 MPa compressive, "
         "breakable joints with ft = 2 MPa; the wall pressure rises from the in-situ 5 MPa to 14 MPa in 5 ms (3.8 "
         "a^2/c, and above 20 h^2/c at every mesh). The `non-penetrating` run loads the wall mechanically only; the "
         "`penetrating` run also holds the pore pressure at the wall at the same pressure (until the twenty-sixth "
         "session it rose from 0 while the mechanical pressure rose from 5 MPa, and the onset was read as "
         "14 MPa t / 5 ms, neither the wall's pressure: docs/physics.md). Breakdown is read as the wall pressure at which the first joint starts to "
         "soften. Hubbert & Willis: P = 2 sigma + T = 12 MPa; Haimson & Fairhurst: (2 sigma + T) / (2 - 2 eta) = 8.08 "
         "MPa (eta = 0.257). Judged: their ratio, `hf_over_hw`, against 1 / (2 - 2 eta) = 0.673, because on one mesh "
         "both runs share the wall's discretisation factor (the first joint's end-point traction and the triangles' "
         "averaged hoop stress, 0.85 of the continuum at a/8), which the ratio cancels; the two levels against their "
         "formulas are reported beside it (`hubbert_willis`, `haimson_fairhurst`, not judged). The pressurisation "
         "rate's own effect (Detournay & Cheng 1992) is not judged here: at a point criterion there is none, and "
         "FDEM's length for it is the element (docs/physics.md).")
TOLERANCE = {"hf_over_hw": 0.03}
REASON = {"hf_over_hw": "the pore pressure over the wall's first element is averaged (the triangles' mean and the "
                        "joint's ends), which lowers what the wall sees by about h / (a ln(r_front / a)): about 1% at "
                        "h = a/16, where the front r_front is near 3 a; 3% for that and the finite ramp"}
QUICK_BOUNDS = {"hf_over_hw": 0.10}
QUICK_REASON = ("CI bound at h = a/4: the target's 3% plus the averaging of the pore pressure over the wall element, "
                "h / (a ln(r_front / a)), about 7% at a/4")


def tasks(quick):
    if quick:
        return [{"method": "fdem", "resolution": "h = a/4", "h": A / 4, "target": True, "tolerance": QUICK_BOUNDS,
                 "tolerance_reason": QUICK_REASON, "cost": 20.0}]
    return [{"method": "fdem", "resolution": f"h = a/{n}", "h": A / n, "target": n == 16, "cost": 30.0 * (n / 8) ** 3}
            for n in (4, 8, 16)]


def references():
    from verification.analytical import breakdown as bd
    hw = bd.hubbert_willis(-SIG, -SIG, FT)
    hf = bd.haimson_fairhurst(-SIG, -SIG, FT, ALPHA, NU)
    return hw, hf


def scene(h, penetrating):
    from fdem.scene import parse_scene
    R = R_OVER_A * A
    rim = [[R * math.cos(2 * math.pi * k / 48), R * math.sin(2 * math.pi * k / 48)] for k in range(48)]
    # the penetrating wall holds the pore pressure at the wall's pressure, in-situ part included, at every time
    wall = [[0.0, -SIG], [RAMP, P_END]]
    return parse_scene({
        "geometry": {"mesh_size": R / 8, "grading": 0.3, "polygons": [{"name": "disc", "material": "rock", "points": rim}],
                     "holes": [{"name": "bore", "center": [0.0, 0.0], "radius": A, "mesh_size": h}],
                     "refine": [{"name": "near", "center": [0.0, 0.0], "radius": 3 * A, "mesh_size": h}]},
        "model": {"global_damping": 3000.0},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": E, "poisson_ratio": NU, "tensile_strength": FT,
                               "cohesion": 10e6, "GI": 50.0, "GII": 500.0, "pf": 10 * E, "permeability": K,
                               "biot_coefficient": ALPHA, "biot_modulus": M}},
        "fluid": {"viscosity": 1e-3},
        "in_situ_stress": {"sxx": SIG, "syy": SIG},
        # the in-situ pressure on the wall holds the pre-stress; the schedule adds the wall's pressure P on top
        "mechanical_bc": [{"boundary": "outer", "type": "fixed"},
                          {"boundary": "bore", "type": "pressure", "value": [-SIG]},
                          {"boundary": "bore", "type": "pressure", "schedule": [[0.0, 0.0], [RAMP, P_END + SIG]]}],
        "hydraulic_bc": [{"boundary": "outer", "type": "pressure", "value": 0.0}]
                        + ([{"boundary": "bore", "type": "pressure", "schedule": wall}] if penetrating else []),
        "time": {"end_time": RAMP}, "output": {"interval": 10 ** 9, "pictures": False}}, "<borehole breakdown>")


def wall_pressure(t):
    """The wall's whole pressure at t (Pa): the in-situ -SIG held from the start, ramped to P_END at RAMP."""
    return -SIG + (P_END + SIG) * min(t / RAMP, 1.0)


def onset(sim):
    """(wall pressure Pa when the first joint starts to soften, that joint's distance from the centre m), or None."""
    co = sim.effect("cohesion")
    while sim.time < RAMP - 1e-15:
        sim.run(steps=20)
        d = co.damage.max(axis=1)
        if (d > 0).any():
            j = int(np.argmax(d))
            xy = sim.model.node_x0[sim.model.joint_nodes[j, :2]].mean(axis=0)
            return wall_pressure(sim.time), float(np.hypot(*xy))
    return None


def run(task):
    import fdem
    hw, hf = references()
    out, sims = {}, []
    for penetrating in (False, True):
        sim = fdem.Simulation(scene(task["h"], penetrating))
        r = onset(sim)
        if r is None:
            raise RuntimeError(f"{'penetrating' if penetrating else 'non-penetrating'}: no joint softened by "
                               f"P = {P_END / 1e6:g} MPa")
        out[penetrating] = r
        sims.append(sim)
    (p_imp, r_imp), (p_pen, r_pen) = out[False], out[True]
    rec = fdem_record(sims[1], {"hf_over_hw": (p_pen / p_imp) / (hf / hw) - 1.0})
    rec["wall_s"] = float(sims[0].stepping_s + sims[1].stepping_s)
    rec["steps"] = int(sims[0].step_count + sims[1].step_count)
    rec["values"] = {"p_non_penetrating": p_imp, "p_penetrating": p_pen, "hubbert_willis": p_imp / hw - 1.0,
                     "haimson_fairhurst": p_pen / hf - 1.0, "onset_radius_over_a": [r_imp / A, r_pen / A]}
    return rec
