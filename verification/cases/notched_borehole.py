"""The notched borehole: the FDEM initiation pressure of a borehole with two radial pre-set cracks against the
same cohesive law in a continuum (continuum_ref.cohesive: dolfinx influence coefficients, Newton on the ligament),
with LEFM (continuum_ref's K_I(p) by the J-integral, p_i = K_Ic / (K_I / p)) beside it.

The geometry is Example 4's scaled x10 (borehole radius 0.1 m, cracks 0.2 m, a free 2 m square). Pressure rises on
the borehole wall and on the pre-set crack faces only (a dry scene: the faces are loaded directly, so only the
solid runs), so the cohesive zone ahead of each tip carries no pressure. Its full length when the tip breaks is
40 mm, a fifth of the crack, and it shields the tip: the cohesive continuum breaks the tip at 1.21 p_LEFM and
advances it by 8 mm at 1.24 p_LEFM. LEFM is therefore not the reference at this scale (it was until the eighth
session, and the case failed by +16-31%); the same law in a continuum is.
"""
import functools
import math

import numpy as np

from . import fdem_record

NAME = "notched_borehole"
TITLE = "Notched borehole: FDEM initiation pressure against the same cohesive law in a continuum, and LEFM"
ABOUT = ("Borehole radius 0.1 m with two 0.2 m radial pre-set cracks at 0 deg in a free 2 m x 2 m plaster section "
         "(E = 4 GPa, nu = 0.3, ft = 0.3 MPa, GI = 1 J/m^2, so K_Ic = sqrt(GI E') = 66.3 kPa m^0.5 and "
         "l_cz = 19 mm). The pressure on the wall and the crack faces rises slowly (to twice the LEFM value over "
         "20 P-wave transits of the section; 60 transits change the result by 0.6%); the FDEM initiation pressure is "
         "the pressure when the first joint beyond a pre-set tip breaks, i.e. when the crack has advanced by one "
         "joint (h). `p_init` is its relative difference from the cohesive continuum's pressure at the same advance "
         "(continuum_ref.cohesive: the FDEM joint law on the ligament of a dolfinx quarter model, the zone dry as "
         "FDEM's is, segments of l_cz / 20); `p_init_vs_lefm` from LEFM's K_Ic / (K_I/p), K_I/p = 1.083 m^0.5 from "
         "continuum_ref.elasticity.notched_borehole at h = L/80. The unloaded cohesive zone (40 mm at the tip's "
         "break, a fifth of the crack) shields the tip: the continuum needs 1.24 p_LEFM to advance 8 mm, which is "
         "why FDEM sat 16-31% above LEFM (docs/verification.md). The target row puts a row of mesh edges along the "
         "path (strips of width h) and stiff joints (pf/E = 100, artificial compliance 1.7%), so that FDEM solves "
         "the continuum's problem; the other rows measure the two discretisation effects apart: pf/E = 10 lowers "
         "p_init by about 7% (G = K^2 / E' of a body 17% softer), an unstructured mesh's zigzag path raises it by "
         "about 10%. `continuum` rows give the K_I/p convergence of the LEFM reference, `cohesive continuum` rows the "
         "segment convergence of the cohesive one.")
TOLERANCE = {"p_init": 0.03, "K_I_over_p": 0.01, "p_cohesive": 0.005}
REASON = {"p_init": "against the same law in a continuum: the remaining FDEM effects of the target row are the "
                    "joints' compliance at pf/E = 100 (1.7%, about -0.8% in p) and a zone resolved by five joints; 3% "
                    "as the issue's propagation targets",
          "K_I_over_p": "the continuum_ref issue's 1% on K_I; against the finest dolfinx mesh (h = L/160)",
          "p_cohesive": "the cohesive reference's own segment convergence, against 320 segments: well below the 3% it judges"}
QUICK_REASON = ("the unstructured mesh with the scenes' default pf/E = 10 carries the two effects the full report "
                "measures apart, about -7% (joint compliance) and +10% (zigzag path); 10% bounds their sum")
QUICK_BOUNDS = {"p_init": 0.10}
E, NU, RHO, FT, GI = 4e9, 0.3, 1100.0, 0.3e6, 1.0
R, L, W = 0.1, 0.2, 2.0
TRANSITS = 20       # P-wave transits of the section over which p rises to twice the LEFM value


def K_Ic():
    return math.sqrt(GI * E / (1 - NU ** 2))


def tasks(quick):
    # the continuum and cohesive tasks each solve their references too (K_I / p at L/160 or L/80, 320 segments):
    # some 40 s each here, so that they are not left to the end of a run
    coh = [{"method": "cohesive continuum", "resolution": f"{n} segments", "h": 8 * _l_cz() / n, "n_segments": n,
            "target": n == 160, "cost": 40.0} for n in (80, 160)]
    if quick:
        # the continuum's K_I / p (seconds) is judged in CI too: a judged quantity no target run gives is a failure
        return [{"method": "fdem", "resolution": "h = 8 mm at the crack", "h": 0.008, "target": True,
                 "cost": 60.0, "tolerance": QUICK_BOUNDS, "tolerance_reason": QUICK_REASON},
                {"method": "continuum", "resolution": f"h = L/{40}", "h": L / 40, "n": 40, "target": True, "cost": 40.0},
                ] + coh
    out = [{"method": "fdem", "resolution": f"h = {h * 1e3:g} mm at the crack", "h": h, "target": False,
            "cost": 60.0 * (0.008 / h) ** 3} for h in (0.008, 0.007, 0.006, 0.005)]
    out += [{"method": "fdem, mesh line on the path", "resolution": f"h = {h * 1e3:g} mm at the crack", "h": h,
             "target": False, "path_line": True, "cost": 60.0 * (0.008 / h) ** 3} for h in (0.008, 0.005)]
    out += [{"method": "fdem, mesh line on the path, pf/E = 100", "resolution": f"h = {h * 1e3:g} mm at the crack", "h": h,
             "target": h == 0.008, "path_line": True, "pf_ratio": 100.0, "cost": 300.0 * (0.008 / h) ** 3}
            for h in (0.008, 0.006)]
    out += [{"method": "continuum", "resolution": f"h = L/{n}", "h": L / n, "n": n, "target": n == 40, "cost": 40.0}
            for n in (20, 40, 80)]
    return out + coh + [{"method": "cohesive continuum", "resolution": "320 segments", "h": 8 * _l_cz() / 320,
                         "n_segments": 320, "target": False, "cost": 40.0}]


def _l_cz():
    return math.pi / 8 * E / (1 - NU ** 2) * GI / FT ** 2


@functools.lru_cache(maxsize=None)
def cohesive_reference(advance, n_segments=None):
    """The cohesive continuum (continuum_ref.cohesive) of this scene: the pressure (Pa) at which the crack has
    advanced by `advance` (m) beyond a pre-set tip, and its record."""
    from continuum_ref.cohesive import cohesive_crack
    r = cohesive_crack(a0=R + L, radius=R, wall_pressure=True, E=E, nu=NU, ft=FT, GI=GI, width=W, outer="free",
                       n_segments=n_segments)
    adv, p = r["path"]["advance"], r["path"]["p"]
    i = np.flatnonzero(adv >= advance - 1e-12)
    if not len(i):
        raise RuntimeError(f"the cohesive reference did not advance {advance} m (tip opening control too short)")
    return float(p[i[0]]), r


def reference_K_over_p(n=160):
    from continuum_ref.elasticity import notched_borehole
    return notched_borehole(radius=R, crack_length=L, angle_deg=0.0, E=E, nu=NU, width=W, h_tip=L / n)


def scene(h, pressure_rate=None, path_line=False, pf_ratio=10.0):
    """The scene at crack mesh size h (m); path_line: strips of width h along the crack line from each tip to
    0.8 of the way to the edge, so that a row of mesh edges lies on the path; pf_ratio: pf / E (and pn / E)."""
    from fdem.scene import parse_scene
    c = W / 2
    bc = [{"boundary": name, "type": "pressure", "value": [0.0], "pressure_rate": pressure_rate or 0.0}
          for name in ("borehole", "crack_a", "crack_b")]
    rects = [{"name": "specimen", "corner": [0.0, 0.0], "size": [W, W], "material": "plaster"}]
    if path_line:
        tip, run = R + L, 0.8 * (c - R - L)
        for side, x0 in (("a", c + tip), ("b", c - tip - run)):
            rects += [{"name": f"path_{side}_top", "corner": [x0, c], "size": [run, h], "material": "plaster", "mesh_size": h},
                      {"name": f"path_{side}_bottom", "corner": [x0, c - h], "size": [run, h], "material": "plaster",
                       "mesh_size": h}]
    return parse_scene({
        "scene": {"name": "notched_borehole"},
        "geometry": {"mesh_size": W / 12, "grading": 0.12,
                     "rectangles": rects,
                     "holes": [{"name": "borehole", "center": [c, c], "radius": R, "mesh_size": 2 * h}],
                     "cracks": [{"name": "crack_a", "start": [c + R, c], "end": [c + R + L, c], "mesh_size": h},
                                {"name": "crack_b", "start": [c - R, c], "end": [c - R - L, c], "mesh_size": h}]},
        "materials": {"plaster": {"density": RHO, "youngs_modulus": E, "poisson_ratio": NU, "damping_ratio": 0.5,
                                  "tensile_strength": FT, "cohesion": 1e6, "friction_angle": 32.0,
                                  "fracture_friction_angle": 32.0, "GI": GI, "GII": 10.0, "pn": pf_ratio * E, "pt": 1e9,
                                  "pf": pf_ratio * E}},
        "mechanical_bc": bc,
        "time": {"dt": "auto", "safety": 0.5, "steps": 1},
        "output": {"pictures": False}}, "<notched borehole>")


def run(task):
    if task["method"] == "cohesive continuum":
        p, r = cohesive_reference(0.008, task["n_segments"])
        p_fine, _ = cohesive_reference(0.008, 320)
        p_lefm = K_Ic() / reference_K_over_p(80)["K_I_over_p"]
        return {"error": {"p_cohesive": p / p_fine - 1}, "wall_s": r["wall_s"], "steps": len(r["path"]["p"]),
                "elements": r["dofs"], "values": {"p_advance_8mm_over_p_lefm": p / p_lefm,
                                                  "p_tip_break_over_p_lefm": r["p_at_tip_break"] / p_lefm,
                                                  "zone_at_tip_break_m": r["zone_length_at_tip_break"]}}
    if task["method"] == "continuum":
        r = reference_K_over_p(task["n"])
        ref = reference_K_over_p(160)
        return {"error": {"K_I_over_p": r["K_I_over_p"] / ref["K_I_over_p"] - 1}, "wall_s": r["wall_s"], "steps": 1,
                "elements": r["dofs"], "values": {"K_I_over_p": r["K_I_over_p"]}}
    import fdem
    ref = reference_K_over_p(80)
    p_lefm = K_Ic() / ref["K_I_over_p"]
    opts = {"path_line": task.get("path_line", False), "pf_ratio": task.get("pf_ratio", 10.0)}
    probe = fdem.Simulation(scene(task["h"], **opts))
    transit = W / float(probe.effect("elasticity").p_wave.max())
    steps = int(math.ceil(TRANSITS * transit / probe.dt))
    rate = 2 * p_lefm / steps           # Pa per step, at the probe's dt (the same scene's dt)
    sim = fdem.Simulation(scene(task["h"], rate / probe.dt, **opts))
    coh = sim.effect("cohesion")
    p_init = None
    while sim.step_count < steps:
        sim.run(steps=min(200, steps - sim.step_count))
        new = coh.broken & ~sim.model.joint_preset
        if new.any():
            p_init = rate * sim.step_count
            break
    if p_init is None:
        raise RuntimeError(f"no joint broke up to p = {2 * p_lefm:.4g} Pa (twice the LEFM initiation pressure)")
    p_coh, _ = cohesive_reference(task["h"])
    return fdem_record(sim, {"p_init": p_init / p_coh - 1, "p_init_vs_lefm": p_init / p_lefm - 1},
                       values={"p_init_Pa": p_init, "p_cohesive_Pa": p_coh, "p_lefm_Pa": p_lefm, "K_I_over_p": ref["K_I_over_p"],
                               "l_cz_over_h": (math.pi / 8) * E / (1 - NU ** 2) * GI / FT ** 2 / task["h"]})
