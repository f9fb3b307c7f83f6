"""P-wave speed in a laterally confined strip with joints on every edge (pf/E = 1 ... 1000):
the speed of the half-amplitude point of a step front against c_p = sqrt((lambda + 2 mu)/rho)."""
import math

import numpy as np

from . import fdem_record

NAME = "wave_speed"
TITLE = "P-wave speed and the joints' artificial compliance"
ABOUT = ("A 2 m x 0.05 m strip (E = 30 GPa, nu = 0.25, rho = 2700, plane strain), top and bottom held in y, the left "
         "end driven at 0.1 m/s: a uniaxial-strain step wave. The speed is timed between x = 0.5 m and 1.5 m at half "
         "the step amplitude. `fdem` has unbreakable joints on every internal edge with pf = 1000 E; "
         "`fdem pf/E = r` (r = 1, 10, 100) shows the artificial compliance of the joints (speed below c_p sqrt(pf/(E + pf)) for one "
         "joint in series per cell). `CST without joints` is the same mesh with `model.continuous = true`: the "
         "triangles share their nodes, a plain finite-element lattice, which isolates the CST's own dispersion. The "
         "error is the measured speed over c_p minus one.")
TOLERANCE = {"c_p": 0.02}
REASON = {"c_p": "the issue's 2%: the front of a CST lattice disperses, and the half-amplitude point moves at c_p up to "
                 "O(h) dispersion; pf = 1000 E adds about 0.05% of compliance"}
E, NU, RHO = 30e9, 0.25, 2700.0


def tasks(quick):
    hs = (0.05, 0.025, 0.0125) if quick else (0.05, 0.025, 0.0125, 0.00625)
    out = [{"method": "fdem", "resolution": f"h = {h} m", "h": h, "joints": True, "pf_over_E": 1000.0,
             "target": h == 0.025} for h in hs]
    out += [{"method": "CST without joints", "resolution": f"h = {h} m", "h": h, "joints": False, "pf_over_E": 1000.0,
             "target": h == 0.025} for h in hs]
    if not quick:
        out += [{"method": f"fdem pf/E = {r:g}", "resolution": "h = 0.025 m", "h": None, "joints": True, "pf_over_E": r,
                 "target": False} for r in (1.0, 10.0, 100.0)]
    return out


def strip(pf_over_E, plane="strain", steps=100, v0=0.1, damping=0.0, velocity_bc=True, init_v=None, safety=0.8,
          h=0.025, joints=True, length=2.0):
    from fdem.scene import parse_scene
    d = {
        "geometry": {"mesh_size": h, "structured": True,
                     "rectangles": [{"name": "s", "corner": [0.0, 0.0], "size": [length, 0.05], "material": "rock"}]},
        "materials": {"rock": {"density": RHO, "youngs_modulus": E, "poisson_ratio": NU, "pf": pf_over_E * E,
                               "breakable": False, "damping_ratio": damping}},
        "model": {"plane": plane, "joints": "nowhere", "continuous": not joints},
        "mechanical_bc": [{"boundary": "top", "type": "fixed", "components": ["y"]},
                          {"boundary": "bottom", "type": "fixed", "components": ["y"]}],
        "time": {"dt": "auto", "safety": safety, "steps": steps},
    }
    if velocity_bc:
        d["mechanical_bc"].append({"boundary": "left", "type": "velocity", "value": [v0, 0.0], "components": ["x"]})
    else:
        d["mechanical_bc"].append({"boundary": "left", "type": "fixed", "components": ["x"]})
    if init_v is not None:
        d["initial_velocity"] = [{"material": "rock", "value": init_v}]
    return parse_scene(d, "<strip>")


def front_time(sim, x_probe, v0, t_max):
    """Time at which the mean x-velocity of the nodes at x_probe first reaches v0/2 (linear interpolation)."""
    nodes = np.flatnonzero(np.abs(sim.model.node_x0[:, 0] - x_probe) < 1e-9)
    prev_t, prev_v = sim.time, 0.0
    while sim.time < t_max:
        sim.step()
        v = sim.node_v[nodes, 0].mean()
        if v >= 0.5 * v0:
            return prev_t + (0.5 * v0 - prev_v) / (v - prev_v) * (sim.time - prev_t)
        prev_t, prev_v = sim.time, v
    raise RuntimeError(f"the front never reached x = {x_probe} m")


def measured_speed(pf_over_E, plane="strain", h=0.025, joints=True):
    """(speed m/s, the simulation) of the step front between x = 0.5 and 1.5 m."""
    import fdem
    from verification.analytical import p_wave_speed
    sim = fdem.Simulation(strip(pf_over_E, plane, h=h, joints=joints))
    import time
    c = p_wave_speed(E, NU, RHO, plane)
    t_start = time.perf_counter()
    t1 = front_time(sim, 0.5, 0.1, 8.0 / c)
    t2 = front_time(sim, 1.5, 0.1, 8.0 / c)
    sim.stepping_s = time.perf_counter() - t_start     # front_time steps by itself, outside run()
    return 1.0 / (t2 - t1), sim


def run(task):
    from verification.analytical import p_wave_speed
    c = p_wave_speed(E, NU, RHO)
    h = task["h"] or 0.025
    v, sim = measured_speed(task["pf_over_E"], h=h, joints=task["joints"])
    key = "c_p" if task["h"] else "c_p_jointed"
    bound = c * math.sqrt(task["pf_over_E"] / (1 + task["pf_over_E"])) if task["joints"] else c
    return fdem_record(sim, {key: v / c - 1.0}, speed=v, c_p=c, series_bound=bound)
