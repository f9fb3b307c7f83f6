"""The stability suite: hard cases that must stay bounded and conserve fluid mass, or be caught by a guard.

Each case runs to completion with its monitors sampled every `interval` steps. A case passes when it ends
as expected: bounded, finite, energy balanced and fluid mass conserved, or (the 1.1 x dt cases) stopped
by the guard with a diagnostic that names the step and the entity.
"""
from __future__ import annotations

import math

import numpy as np

DESCRIPTION = {
    "dt_0.9_stable": "solid strip and fluid chain at 0.9 x their stable step estimates: bounded and finite",
    "dt_1.1_stable": "1.1 x the stable step: refused at set-up with the numbers; with the check off, the fluid chain "
                     "(whose Eq. 10 step is its exact FTCS limit) is stopped by the guard with a diagnostic",
    "stiffness_contrast_1000": "a jointed block of two materials whose Young's moduli differ x1000, pulled at one end",
    "tiny_aperture_instant_pressure": "ares = a0 = 1e-7 m crack, 1 MPa applied at once through the fluid coupling",
    "crack_closing": "a crack opened by 2 MPa at its mouth, then drained and squeezed by a sudden 5 MPa load: it closes "
                     "towards ares; fluid trapped near the tip is pressurised but stays bounded and mass is conserved",
    "fragmentation": "half the joints of a 2k-triangle block broken and the pieces shaken: busy contact",
    "long_run": "free vibration of an undamped strip for 1e5 steps (2e4 in --quick)",
}


def tasks(quick):
    return [(name, {"quick": quick, "cost": 3.0 if name in ("long_run", "fragmentation") else 1.0}) for name in DESCRIPTION]


def run(name, task):
    return globals()["_" + name.replace(".", "_")](task["quick"])


# -- helpers ---------------------------------------------------------------------------------------------------
def _total_energy(row):
    keys = ("kinetic_energy", "elastic_energy", "joint_work", "contact_energy", "friction_dissipated", "damping_dissipated")
    stored = sum(row.get(k, 0.0) for k in keys)
    return stored - row.get("external_work", 0.0), max(stored, abs(row.get("external_work", 0.0)))


def watch(sim, steps, interval=100, pressure_bound=None):
    """Step `sim` in chunks; returns the record of the suite's columns (guard errors are caught and named)."""
    from fdem.errors import NumericalError
    rows = [sim.monitors()]
    outcome = "completed"
    caught = None
    try:
        done = 0
        while done < steps:
            n = min(interval, steps - done)
            sim.run(steps=n)
            done += n
            rows.append(sim.monitors())
    except NumericalError as e:
        caught = str(e)
        outcome = f"caught by the guard: {caught[:160]}"
    e0, _ = _total_energy(rows[0]) if sim.solid else (0.0, 0.0)
    drift = None
    if sim.solid:
        scale = max(max(_total_energy(r)[1] for r in rows), 1e-300)
        drift = max(abs(_total_energy(r)[0] - e0) for r in rows) / scale
    state = [sim.node_x, sim.node_v] if sim.solid else []
    if sim.has("fluid_flow"):
        fl = sim.effect("fluid_flow")
        state += [fl.p, fl.s]
    nan_free = all(np.isfinite(a).all() for a in state)
    maxp = max((r.get("max_pressure", 0.0) for r in rows), default=0.0) if sim.has("fluid_flow") else None
    mass = max(abs(r.get("fluid_mass_error", 0.0)) for r in rows) if sim.has("fluid_flow") else None
    return {"outcome": outcome, "caught": caught, "max_pressure": maxp, "energy_drift": drift, "mass_balance_error": mass,
            "nan_free": bool(nan_free), "steps": sim.step_count, "dt": sim.dt, "dt_stable": sim.dt_stable,
            "wall_s": sim.stepping_s}


def _bounded(rec, drift=1e-2, mass=1e-9, pressure=None):
    ok = rec["caught"] is None and rec["nan_free"]
    if rec["energy_drift"] is not None:
        ok &= rec["energy_drift"] < drift
    if rec["mass_balance_error"] is not None:
        ok &= rec["mass_balance_error"] < mass
    if pressure is not None and rec["max_pressure"] is not None:
        ok &= rec["max_pressure"] <= pressure
    return bool(ok)


def strip_scene(safety=0.8, steps=100, dt=None, init_v=(0.2, 0.0)):
    from fdem.scene import parse_scene
    d = {"geometry": {"mesh_size": 0.025, "structured": True,
                      "rectangles": [{"name": "s", "corner": [0.0, 0.0], "size": [1.0, 0.05], "material": "rock"}]},
         "materials": {"rock": {"density": 2700.0, "youngs_modulus": 30e9, "poisson_ratio": 0.25, "pf": 300e9, "breakable": False}},
         "model": {"joints": "everywhere"},
         "mechanical_bc": [{"boundary": "left", "type": "fixed", "components": ["x"]}],
         "initial_velocity": [{"material": "rock", "value": list(init_v)}],
         "time": {"dt": dt if dt is not None else "auto", "safety": safety, "steps": steps, "check_dt": dt is None}}
    return parse_scene(d, "<stability strip>")


def chain_scene(dt=None, check=True):
    from fdem.scene import parse_scene
    return parse_scene({
        "geometry": {"mesh_size": 0.05, "structured": True,
                     "rectangles": [{"name": "band", "corner": [0.0, 0.0], "size": [1.0, 0.1], "material": "rock"}],
                     "cracks": [{"name": "crack", "start": [0.0, 0.05], "end": [1.0, 0.05]}]},
        "materials": {"rock": {"density": 2700.0, "youngs_modulus": 30e9, "poisson_ratio": 0.25}},
        "model": {"rigid": True},
        "fluid": {"a0": 3e-5, "ares": 3e-5, "amax": 3e-5, "aperture": "fixed", "initial_saturation": 1.0},
        "boundaries": [{"name": "inlet", "box": [-1e-6, 0.049, 1e-6, 0.051]}],
        "hydraulic_bc": [{"boundary": "inlet", "type": "pressure", "value": 9.5e6}],
        "time": {"dt": dt if dt is not None else "auto", "steps": 2000, "check_dt": check}}, "<stability chain>")


# -- the cases -------------------------------------------------------------------------------------------------
def _dt_0_9_stable(quick):
    import fdem
    dt_f = fdem.Simulation(chain_scene()).dt_stable
    fluid = watch(fdem.Simulation(chain_scene(dt=0.9 * dt_f, check=False)), 2000, 200)
    solid = watch(fdem.Simulation(strip_scene(safety=0.9)), 5000, 250)
    rec = dict(solid)
    rec.update(max_pressure=fluid["max_pressure"], mass_balance_error=fluid["mass_balance_error"],
               nan_free=solid["nan_free"] and fluid["nan_free"])
    rec["passed"] = _bounded(solid, drift=5e-3) and _bounded(fluid, pressure=9.5e6 * (1 + 1e-12))
    rec["outcome"] = (f"bounded: solid {solid['steps']} steps at 0.9 x {solid['dt_stable']:.3g} s, fluid {fluid['steps']} "
                      f"steps at 0.9 x {dt_f:.3g} s" if rec["passed"] else f"solid: {solid['outcome']}; fluid: {fluid['outcome']}")
    return rec


def _dt_1_1_stable(quick):
    import fdem
    from fdem.errors import SceneError
    probe = fdem.Simulation(chain_scene())
    refused = None
    try:
        fdem.Simulation(chain_scene(dt=1.1 * probe.dt_stable, check=True))
    except SceneError as e:
        refused = str(e)
    rec = watch(fdem.Simulation(chain_scene(dt=1.1 * probe.dt_stable, check=False)), 2000, 50)
    named = rec["caught"] is not None and "step" in rec["caught"] and "node" in rec["caught"]
    rec["refused_at_setup"] = refused
    rec["passed"] = bool(refused) and named
    rec["outcome"] = (("refused at set-up; " if refused else "NOT refused at set-up; ") +
                      (rec["outcome"] if rec["caught"] else "NOT caught by the guard"))
    rec["max_pressure"] = None   # the guard stops before a bound is meaningful
    return rec


def _stiffness_contrast_1000(quick):
    import fdem
    from fdem.scene import parse_scene
    scene = parse_scene({
        "geometry": {"mesh_size": 0.04,
                     "rectangles": [{"name": "hard", "corner": [0.0, 0.0], "size": [0.5, 0.4], "material": "hard"},
                                    {"name": "soft", "corner": [0.5, 0.0], "size": [0.5, 0.4], "material": "soft"}]},
        "materials": {"hard": {"density": 2700.0, "youngs_modulus": 30e9, "poisson_ratio": 0.25, "breakable": False},
                      "soft": {"density": 2700.0, "youngs_modulus": 30e6, "poisson_ratio": 0.25, "breakable": False}},
        "mechanical_bc": [{"boundary": "hard.left", "type": "fixed"},
                          {"boundary": "soft.right", "type": "velocity", "value": [0.01, 0.0], "components": ["x"]}],
        "time": {"dt": "auto", "safety": 0.8, "steps": 100}}, "<contrast>")
    sim = fdem.Simulation(scene)
    rec = watch(sim, 2000 if quick else 10000, 200)
    rec["passed"] = _bounded(rec, drift=1e-2)
    rec["outcome"] = (f"bounded over {rec['steps']} steps; the stable step is set by the stiff side "
                      f"({sim.dt_reason})" if rec["passed"] else rec["outcome"])
    return rec


def _pressurised_crack_scene(a, p, steps, extra_bc=(), load=None, drained=False):
    from fdem.scene import parse_scene
    d = {"geometry": {"mesh_size": 0.1, "rectangles": [{"name": "plate", "corner": [0.0, 0.0], "size": [1.0, 1.0], "material": "rock"}],
                      "cracks": [{"name": "crack", "start": [0.0 if drained else 0.3, 0.5], "end": [0.7, 0.5], "mesh_size": 0.025}]},
         "materials": {"rock": {"density": 2500.0, "youngs_modulus": 10e9, "poisson_ratio": 0.25, "breakable": False,
                                "damping_ratio": 0.2}},
         "model": {"joints": "nowhere"},
         "fluid": {"a0": a, "ares": a if not drained else 1e-6, "amax": 1e-3, "initial_saturation": 1.0},
         "mechanical_bc": [{"boundary": "bottom", "type": "fixed"}] + list(extra_bc),
         "time": {"dt": "auto", "steps": steps}}
    if drained:
        d["boundaries"] = [{"name": "mouth", "box": [-1e-6, 0.49, 1e-6, 0.51]}]
        d["hydraulic_bc"] = [{"boundary": "mouth", "type": "pressure", "value": p}]
    else:
        d["hydraulic_bc"] = [{"boundary": "crack", "type": "pressure", "value": p}]
    if load is not None:
        d["mechanical_bc"].append({"boundary": "top", "type": "traction", "value": [0.0, -load]})
    return parse_scene(d, "<crack>")


def _tiny_aperture_instant_pressure(quick):
    import fdem
    sim = fdem.Simulation(_pressurised_crack_scene(1e-7, 1e6, 100))
    rec = watch(sim, 1000 if quick else 4000, 100)
    fl = sim.effect("fluid_flow")
    rec["passed"] = _bounded(rec, drift=2e-2, pressure=1e6 * (1 + 1e-9)) and bool(fl.crack_aperture.min() >= 1e-7 * (1 - 1e-12))
    rec["outcome"] = (f"bounded; crack opened to {fl.crack_aperture.max():.3g} m, p <= 1 MPa" if rec["passed"] else rec["outcome"])
    return rec


def _crack_closing(quick):
    """Phase 1: the mouth held at 2 MPa opens the crack; phase 2: the mouth drained to 0 and 5 MPa pressed on
    the top at once, so that the crack closes back to ares and squeezes its fluid out."""
    import fdem
    sim = fdem.Simulation(_pressurised_crack_scene(1e-6, 2e6, 100, load=5e6, drained=True))
    loads, fl = sim.effect("loads"), sim.effect("fluid_flow")
    full = loads.traction.copy()
    loads.traction[:] = 0.0
    n = 1500 if quick else 6000
    first = watch(sim, n, 100)
    opened = float(fl.crack_aperture.max())
    for bc, _ in fl.bc:
        bc["value"] = 0.0
    loads.traction[:] = full
    rec = watch(sim, n, 100)
    closed = float(fl.crack_aperture.max())
    rec["max_pressure"] = max(first["max_pressure"], rec["max_pressure"])
    rec["mass_balance_error"] = max(first["mass_balance_error"], rec["mass_balance_error"])
    rec["energy_drift"] = max(first["energy_drift"], rec["energy_drift"])
    rec["passed"] = (_bounded(first, drift=2e-2, pressure=2e6 * (1 + 1e-9)) and _bounded(rec, drift=2e-2, pressure=sim.pressure_limit)
                     and closed < 0.5 * opened and opened > 1e-5)
    at_ares = float((fl.crack_aperture <= 1e-6 * (1 + 1e-9)).mean())
    rec["outcome"] = (f"bounded; opened to {opened:.3g} m, then the widest aperture fell to {closed:.3g} m and {at_ares:.0%} of "
                      f"the crack closed to ares = 1e-6 m; trapped fluid peaked at {rec['max_pressure']:.3g} Pa, "
                      f"{fl.boundary_out:.3g} m^2 squeezed out" if rec["passed"] else rec["outcome"] + f" (opened {opened:.3g} m, closed {closed:.3g} m)")
    return rec


def _fragmentation(quick):
    import fdem
    from fdem.bench import block_scene
    sim = fdem.Simulation(block_scene(0.024))
    rng = np.random.default_rng(0)
    coh = sim.effect("cohesion")
    js = np.flatnonzero(rng.random(sim.model.n_joints) < 0.5)
    coh.break_joints(sim, js)
    sim.node_v[:] = rng.normal(0.0, 0.05, sim.node_v.shape)
    rec = watch(sim, 500 if quick else 3000, 100)
    co = sim.effect("contact")
    rec["passed"] = _bounded(rec, drift=5e-2)
    rec["outcome"] = (f"bounded; {len(co.pairs)} candidate contact pairs at the end, {int(co.active.sum())} active triangles"
                      if rec["passed"] else rec["outcome"])
    return rec


def _long_run(quick):
    import fdem
    n = 20000 if quick else 100000
    sim = fdem.Simulation(strip_scene(safety=0.5, steps=n))
    rec = watch(sim, n, 2000)
    rec["passed"] = _bounded(rec, drift=5e-3)
    rec["outcome"] = f"bounded over {rec['steps']} steps" if rec["passed"] else rec["outcome"]
    return rec
