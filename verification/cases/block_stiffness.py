"""Artificial compliance of the joints: the elastic modulus of a jointed block against the continuum value.

A 1.0 m x 0.5 m block (E = 30 GPa, nu = 0.25, plane strain), joints on every internal edge with penalty pf,
on rollers at the left and bottom edges, pulled by a uniform traction sigma on the right edge and solved to
equilibrium. Uniaxial stress in plane strain: the right edge moves u = sigma L (1 - nu^2) / E; the measured
modulus is E_eff = sigma L (1 - nu^2) / u, and the artificial compliance is E / E_eff - 1.
"""
import numpy as np

from . import fdem_record

NAME = "block_stiffness"
TITLE = "Jointed block: artificial compliance against pf/E"
ABOUT = ("A 1.0 m x 0.5 m block with unbreakable joints on every internal edge (mean edge about 0.05 m), "
         "on rollers, pulled by 1 MPa at the right edge, solved to equilibrium by dynamic relaxation. "
         "`compliance` = E / E_eff - 1 against pf/E = 1, 10, 100 and 1000 (the `h` column holds E/pf), and "
         "against the mesh size at pf/E = 100. Each joint adds an opening of order sigma h / pf over a cell of size h, "
         "so the compliance is about 1.7 E / pf whatever the mesh (0.0167, 0.0171, 0.0178 at h = 0.1, 0.05, 0.025 m).")
TOLERANCE = {"compliance": 0.01}
REASON = {"compliance": "at pf/E = 1000 the joints' compliance should be of order E/pf = 0.1%; 1% leaves room for the "
                        "equilibrium tolerance"}
E, NU, SIG = 30e9, 0.25, 1e6


def tasks(quick):
    out = [{"method": "fdem pf/E", "resolution": f"pf/E = {r:g}, h = 0.05 m", "h": 1.0 / r, "pf_over_E": r,
            "mesh": 0.05, "target": r == 1000} for r in (1.0, 10.0, 100.0, 1000.0)]
    if not quick:
        out += [{"method": "fdem mesh, pf/E = 100", "resolution": f"h = {h} m", "h": h, "pf_over_E": 100.0, "mesh": h,
                 "target": False} for h in (0.1, 0.05, 0.025)]
    return out


def block_scene(pf_over_E, h):
    from fdem.scene import parse_scene
    return parse_scene({
        "geometry": {"mesh_size": h, "rectangles": [{"name": "block", "corner": [0.0, 0.0], "size": [1.0, 0.5], "material": "rock"}]},
        "materials": {"rock": {"density": 2700.0, "youngs_modulus": E, "poisson_ratio": NU, "pf": pf_over_E * E, "breakable": False}},
        "model": {"joints": "nowhere"},
        "mechanical_bc": [{"boundary": "left", "type": "fixed", "components": ["x"]},
                          {"boundary": "bottom", "type": "fixed", "components": ["y"]},
                          {"boundary": "right", "type": "traction", "value": [SIG, 0.0]}],
        "time": {"mode": "quasi_static", "steps": 400000, "equilibrium_tol": 1e-5}}, "<block stiffness>")


def run(task):
    import fdem
    sim = fdem.Simulation(block_scene(task["pf_over_E"], task["mesh"]))
    sim.run()
    if not sim.stop_reason.startswith("equilibrium"):
        raise RuntimeError(f"no equilibrium within {sim.step_count} steps ({sim.stop_reason})")
    m = sim.model
    right = np.abs(m.node_x0[:, 0] - 1.0) < 1e-9
    u = float((sim.node_x - m.node_x0)[right, 0].mean())
    E_eff = SIG * 1.0 * (1 - NU ** 2) / u
    return fdem_record(sim, {"compliance": E / E_eff - 1.0}, values={"E_eff_GPa": E_eff / 1e9, "pf_over_E": task["pf_over_E"]})
