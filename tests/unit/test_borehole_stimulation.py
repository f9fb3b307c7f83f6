"""The real-world example (examples/borehole_stimulation.toml, docs/borehole-stimulation.md): the scene runs, its
well is one fluid node that conserves the injected volume, and every number its page quotes is the one
docs/data/borehole_stimulation.json records, from a run of the scene as it is now."""
import hashlib
import json
import os

import numpy as np
import pytest

import fdem

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENE = os.path.join(ROOT, "examples", "borehole_stimulation.toml")
DATA = os.path.join(ROOT, "docs", "data", "borehole_stimulation.json")
PAGE = os.path.join(ROOT, "docs", "borehole-stimulation.md")


def test_the_scene_runs_with_its_well_as_one_fluid_node():
    sim = fdem.Simulation(fdem.load_scene(SCENE))
    assert {"elasticity", "cohesion", "contact", "fluid_flow", "coupling", "loads"} <= set(sim.effect_names)
    fl = sim.effect("fluid_flow")
    wall = np.unique(sim.edges_named("well"))
    assert len(wall) > 20 and set(fl.vertex_to_fluid[wall]) == {fl.well_node[0]}
    assert fl.well_volume[0] == pytest.approx(np.pi * 0.1 ** 2)
    assert fl.p[fl.well_node[0]] == 4e6                   # starts full at S_hmin
    sim.run(steps=60)
    stored, err = fl.mass_balance()
    assert fl.injected > 0 and abs(err) < 1e-9
    assert fl.p[fl.well_node[0]] > 4e6                    # the well pressurises as it is pumped


def test_the_recorded_run_is_of_this_scene_and_names_where_it_came_from():
    res = json.load(open(DATA))
    assert res["scene_sha256"] == hashlib.sha256(open(SCENE, "rb").read()).hexdigest(), \
        "the scene changed since its page's run: rerun scripts/borehole_stimulation.py"
    assert len(res["commit"]) == 40 and res["machine"] and res["command"].startswith("python scripts/borehole_stimulation.py")
    assert res["fluid_mass_error"] < 1e-9


# every number of the page, as the page writes it: (key of the JSON, format)
QUOTED = [("triangles", "{:,}"), ("steps", "{:,}"), ("wall_s", "{:.0f} s"), ("breakdown_time_ms", "{:.2f} ms"),
          ("breakdown_well_pressure_MPa", "{:.2f} MPa"), ("peak_well_pressure_MPa", "{:.2f} MPa"),
          ("peak_time_ms", "{:.2f} ms"), ("shut_in_well_pressure_MPa", "{:.2f} MPa"),
          ("end_well_pressure_MPa", "{:.2f} MPa"), ("broken_joints", "{} joints"), ("fracture_length_m", "{:.2f} m"),
          ("wetted_length_m", "{:.2f} m"), ("east_wing_direction_deg", "{:.1f} deg"),
          ("west_wing_direction_deg", "{:.1f} deg"), ("natural_fractures", "{} natural fractures")]


def test_the_page_quotes_the_recorded_numbers():
    res, text = json.load(open(DATA)), open(PAGE).read()
    for key, fmt in QUOTED:
        assert fmt.format(res[key]) in text, (key, fmt.format(res[key]))
    for name, t_ms in res["natural_fractures_joined"].items():
        assert f"{name} at {t_ms:.2f} ms" in text, name
    assert res["commit"][:7] in text and res["machine"] in text
    assert not res["dirty"], "the recorded run was made from uncommitted changes: commit, then rerun the script"
    # the numbers the page derives from the record
    turn = 45.0 - 0.5 * (abs(res["east_wing_direction_deg"]) + abs(res["west_wing_direction_deg"]))
    assert f"about {turn:.0f} deg towards S_Hmax" in text
    assert f"The other {res['natural_fractures'] - len(res['natural_fractures_joined'])} stay dry" in text
    assert f"{res['dt_s'] * 1e6:.2f} microseconds" in text
    assert res["fluid_mass_error"] < 1e-14 and "below 1e-14" in text
