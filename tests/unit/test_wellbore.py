"""A 'wellbore' hydraulic condition (docs/physics.md, Wellbore): the borehole is one fluid-filled volume whose
pressure every crack on its wall draws from and which loads its wall. Checked against what follows from the
definition, computed here independently of the code: a closed well and network end at p = Kw V_in / V_total; the
well's pressure on its wall moves the rock exactly as a mechanical pressure of the same value does; fluid leaves the
well into a perforation only while the well's pressure is above the crack's."""
import numpy as np
import pytest

import fdem


def closed_well(scheme="explicit", well_volume=None, end_time=0.02, radius=0.1):
    """A rigid 2 m block, a well of radius r with two dead-end perforations of 0.4 m (a = 1e-4 m), 1e-6 m^2/s
    injected for 10 ms and then shut in; mu = 1e-2 Pa s keeps the explicit fluid step affordable (its diffusion time
    along a perforation, 12 mu L^2 / (Kw a^2), is then 1.1 ms)."""
    hyd = {"boundary": "well", "type": "wellbore", "schedule": [[0.0, 1e-6], [0.01, 1e-6], [0.01, 0.0]]}
    if well_volume is not None:
        hyd["well_volume"] = well_volume
    return {
        "scene": {"name": "closed_well"},
        "geometry": {"mesh_size": 0.1, "rectangles": [{"name": "rock", "corner": [0, 0], "size": [2, 2], "material": "rock"}],
                     "holes": [{"name": "well", "center": [1.0, 1.0], "radius": radius, "mesh_size": 0.03}],
                     "cracks": [{"name": "perf_e", "start": [1.0 + radius, 1.0], "end": [1.5, 1.0], "mesh_size": 0.03},
                                {"name": "perf_w", "start": [1.0 - radius, 1.0], "end": [0.5, 1.0], "mesh_size": 0.03}]},
        "model": {"rigid": True},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": 1e10, "poisson_ratio": 0.3}},
        "fluid": {"aperture": "fixed", "a0": 1e-4, "initial_saturation": 1.0, "scheme": scheme, "bulk_modulus": 1.7e9,
                  "viscosity": 1e-2},
        "hydraulic_bc": [hyd],
        "time": {"dt": 1e-4 if scheme == "implicit" else "auto", "end_time": end_time},
        "output": {"interval": 100000, "pictures": False},
    }


@pytest.mark.parametrize("scheme, well_volume", [("explicit", None), ("implicit", 0.05)])
def test_a_closed_well_ends_at_the_pressure_of_its_compressed_fluid(scheme, well_volume):
    """Nothing leaves: the injected 1e-8 m^2 compresses the well's fluid and the perforations' alike, so at rest
    p = Kw * 1e-8 / (V_well + sum a L), with V_well = pi r^2 by default (the mass balance is exact, and 10 ms of
    shut-in is nine of the perforations' diffusion times, exp(-9 pi^2 / 4) ~ 1e-10 of the start left: the tolerance 1e-6
    is the rest it has not reached, with a margin)."""
    sim = fdem.Simulation(closed_well(scheme, well_volume))
    sim.run()
    fl = sim.effect("fluid_flow")
    v_well = np.pi * 0.1 ** 2 if well_volume is None else well_volume
    v_cracks = 1e-4 * 0.4 * 2          # two perforations of 0.4 m at a = 1e-4 m
    expected = 1.7e9 * 1e-8 / (v_well + v_cracks)
    assert fl.injected == pytest.approx(1e-8, rel=1e-12)
    n = fl.well_node[0]
    assert fl.p[n] == pytest.approx(expected, rel=1e-6)
    net = fl.net_nodes
    assert np.allclose(fl.p[net], expected, rtol=1e-6)     # the perforations at the well's pressure
    assert abs(fl.mass_balance()[1]) < 1e-12


def test_while_injecting_the_well_is_above_its_perforations():
    """During injection the fluid flows from the well into the cracks: the well's pressure is the largest, and
    falls along each perforation towards its dead end."""
    sim = fdem.Simulation(closed_well(end_time=0.002))
    sim.run()
    fl = sim.effect("fluid_flow")
    n = fl.well_node[0]
    others = fl.net_nodes[fl.net_nodes != n]
    assert fl.p[n] > fl.p[others].max() > 0.0
    x = sim.mesh.points[fl.vertex[others], 0]
    far = others[np.argmax(np.abs(x - 1.0))]
    assert fl.p[far] == pytest.approx(fl.p[others].min(), rel=1e-12)   # the two dead ends are mirror images


def loaded_hole(well):
    """A deformable square with a hole at 2 MPa: by a mechanical pressure, or by a wellbore held at 2 MPa (no
    perforation, so the well's fluid is shut in at its initial pressure)."""
    scene = {
        "scene": {"name": "loaded_hole"},
        "geometry": {"mesh_size": 0.2, "rectangles": [{"name": "rock", "corner": [0, 0], "size": [2, 2], "material": "rock"}],
                     "holes": [{"name": "well", "center": [1.0, 1.0], "radius": 0.2, "mesh_size": 0.06}]},
        "model": {"joints": "nowhere"},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": 1e10, "poisson_ratio": 0.21, "damping_ratio": 0.3}},
        "mechanical_bc": [{"boundary": side, "type": "fixed"} for side in ("left", "right", "bottom", "top")],
        "time": {"dt": "auto", "steps": 300},
        "output": {"interval": 100000, "pictures": False},
    }
    if well:
        scene["fluid"] = {"aperture": "fixed", "initial_saturation": 1.0}
        scene["hydraulic_bc"] = [{"boundary": "well", "type": "wellbore", "value": 2e6}]
    else:
        scene["mechanical_bc"].append({"boundary": "well", "type": "pressure", "value": [2e6]})
    return scene


def test_the_wells_pressure_loads_its_wall_as_a_mechanical_pressure_does():
    a, b = fdem.Simulation(loaded_hole(False)), fdem.Simulation(loaded_hole(True))
    assert "coupling" in b.effect_names
    a.run()
    b.run()
    ua, ub = a.node_x - a.model.node_x0, b.node_x - b.model.node_x0
    scale = np.abs(ua).max()
    assert scale > 1e-6                          # the wall has moved
    assert np.abs(ub - ua).max() < 1e-9 * scale  # the same loads, summed in another order
    assert b.effect("fluid_flow").p[b.effect("fluid_flow").well_node[0]] == 2e6
