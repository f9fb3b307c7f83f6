"""A scene built in Python, no file: a 1 m square block with a pre-set crack in its middle, fluid injected into the
crack at a schedule (a rise, a plateau, a shut-in), run for 2 ms. The dict is validated as a scene file would be
(a wrong key raises fdem.SceneError naming it); the injected volume is the schedule's integral.

    .venv/bin/python examples/python/scene_in_python.py
"""
import fdem

Q0, t_on, t_shut = 2e-4, 2e-4, 1.2e-3          # m^2/s, s, s
scene = {
    "scene": {"name": "block_with_injection"},
    "geometry": {
        "mesh_size": 0.1,
        "rectangles": [{"name": "rock", "corner": [0.0, 0.0], "size": [1.0, 1.0], "material": "granite"}],
        "cracks": [{"name": "seed", "start": [0.4, 0.5], "end": [0.6, 0.5], "mesh_size": 0.03}],
    },
    "materials": {"granite": {"density": 2650.0, "youngs_modulus": 50e9, "poisson_ratio": 0.22,
                              "tensile_strength": 6e6, "cohesion": 20e6, "GI": 50.0, "GII": 250.0,
                              "damping_ratio": 0.3}},
    "fluid": {"viscosity": 1e-3, "initial_saturation": 1.0},
    "hydraulic_bc": [{"boundary": "seed", "type": "injection",
                      "schedule": [[0.0, 0.0], [t_on, Q0], [t_shut, Q0], [t_shut, 0.0]]}],
    "mechanical_bc": [{"boundary": "bottom", "type": "fixed"}],
    "time": {"dt": "auto", "end_time": 2e-3},
    "output": {"interval": 500, "pictures": False},
}
sim = fdem.Simulation(scene)
print(f"{sim.counts()['triangles']} triangles, effects {', '.join(sim.effect_names)}, dt = {sim.dt:.3e} s")
sim.run()
fl = sim.effect("fluid_flow")
expect = 0.5 * Q0 * t_on + Q0 * (t_shut - t_on)
print(f"injected {fl.injected:.6e} m^2 (the schedule's integral {expect:.6e}); the network holds {fl.stored():.6e} m^2 "
      f"(its initial fill plus the injection), "
      f"peak pressure {fl.p.max() / 1e6:.3f} MPa after {sim.step_count} steps")
assert abs(fl.injected / expect - 1) < 1e-9
