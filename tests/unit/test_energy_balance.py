"""The energy monitor (history.csv's energy_balance_error): the external work equals the change of kinetic, strain,
pre-stress, joint, contact and dissipated energy since the start. Under an in-situ stress the rock also stores the
work done against the pre-stress, sum A0 sigma0 : E (prestress_work), which the balance once left out (it read 0.4
to 0.9 in every confined run). The first row is the reference state, so it reads 0."""
import numpy as np
import pytest

import fdem


def confined_injection(sxx=-4e6, syy=-2e6, steps=2500):
    """A 2 m granite block on rollers under an in-situ stress, a 0.4 m notch filled at the closing stress and fed
    at 0.03 m^2/s (the tutorial's problem, meshed from the scene)."""
    return {
        "scene": {"name": "confined"},
        "geometry": {"mesh_size": 0.15, "rectangles": [{"name": "rock", "corner": [0, 0], "size": [2, 2], "material": "granite"}],
                     "cracks": [{"name": "notch", "start": [0.8, 1.0], "end": [1.2, 1.0], "mesh_size": 0.04}]},
        "materials": {"granite": {"density": 2650.0, "youngs_modulus": 20e9, "poisson_ratio": 0.22, "damping_ratio": 0.2,
                                  "tensile_strength": 2e6, "cohesion": 10e6, "GI": 20.0, "GII": 100.0}},
        "in_situ_stress": {"sxx": sxx, "syy": syy},
        "mechanical_bc": [{"boundary": "left", "type": "fixed", "components": ["x"]},
                          {"boundary": "right", "type": "fixed", "components": ["x"]},
                          {"boundary": "bottom", "type": "fixed", "components": ["y"]},
                          {"boundary": "top", "type": "fixed", "components": ["y"]}],
        "fluid": {"initial_saturation": 1.0, "initial_pressure": -syy, "a0": 1e-5, "ares": 1e-6},
        "hydraulic_bc": [{"boundary": "notch", "type": "injection", "rate": 3e-2}],
        "time": {"dt": "auto", "steps": steps},
        "output": {"interval": 250, "pictures": False},
    }


def history(scene):
    sim = fdem.Simulation(scene)
    rows = [sim.monitors()]
    for _ in range(scene["time"]["steps"] // 250):
        sim.run(steps=250)
        rows.append(sim.monitors())
    return rows


def test_a_confined_pressurised_run_balances_its_energy():
    """Within 1e-4 at the end of the run: the pre-stress's work is taken to first order in the strain (a constant
    Cauchy pre-stress has no exact potential), an error of the order of the strain, 1e-4 here; the first row is 0
    exactly. Without prestress_work in the balance this run reads about 0.4."""
    rows = history(confined_injection())
    assert rows[0]["energy_balance_error"] == 0.0
    last = rows[-1]
    assert last["external_work"] > 10.0 and last["prestress_work"] > 0.1 * last["external_work"]
    assert abs(last["energy_balance_error"]) < 1e-4, last["energy_balance_error"]


def test_the_largest_error_of_the_rows_is_kept_for_the_summary():
    """Simulation.energy_balance_largest (summary.json's `energy_balance`) is the largest energy_balance_error of the
    monitored rows, with its step."""
    scene = confined_injection(steps=750)
    sim = fdem.Simulation(scene)
    rows = [sim.monitors()]
    for _ in range(3):
        sim.run(steps=250)
        rows.append(sim.monitors())
    worst = max(rows, key=lambda r: abs(r["energy_balance_error"]))
    assert sim.energy_balance_largest == worst["energy_balance_error"] != 0.0
    assert sim.energy_balance_largest_step == worst["step"]
    from fdem.output import run_summary
    assert run_summary(sim, "completed", "")["energy_balance"] == {"largest_error": worst["energy_balance_error"],
                                                                  "at_step": worst["step"]}


def test_an_unstressed_run_has_no_prestress_term_and_its_first_row_is_zero():
    rows = history(confined_injection(sxx=0.0, syy=0.0))
    assert "prestress_work" not in rows[-1]
    assert rows[0]["energy_balance_error"] == 0.0


def test_an_unstressed_run_balances_within_1e_4():
    """FAILED when first run (2026-12-19) at 3.1e-4, kept as a strict expected failure until the causes were found
    (twenty-fifth session), both first order in dt (halving dt halved the error): the strain energy was taken at
    x_(n+1) and the joints' work at x_n beside the kinetic energy and the work of t_(n+1/2) (1.06e-4 left once
    brought to the half step); and the viscous dissipation was counted as P(v_(n-1/2)) dt while the viscous force
    works on the step's mean velocity, which differ by O(1) in the modes that flip sign every step. Both mended, it
    reads about 2e-7."""
    rows = history(confined_injection(sxx=0.0, syy=0.0))
    assert abs(rows[-1]["energy_balance_error"]) < 1e-4, rows[-1]["energy_balance_error"]


def test_an_unstressed_run_without_viscous_damping_balances_within_1e_4():
    """The fracturing run of the test above without Munjiza's viscous damping: within 1e-4 (it reads about 1e-5).
    Before the energies were brought to the half step (Simulation.monitors, each effect's half_step_energy) it read
    3e-4, first order in dt: the strain energy of x_(n+1) and the joints' work to x_n beside the kinetic energy and
    the work of t_(n+1/2)."""
    scene = confined_injection(sxx=0.0, syy=0.0)
    scene["materials"]["granite"]["damping_ratio"] = 0.0
    rows = history(scene)
    assert rows[-1]["broken_joints"] > 0 and rows[-1]["joint_work"] > 0.1 * rows[-1]["external_work"]
    assert abs(rows[-1]["energy_balance_error"]) < 1e-4, rows[-1]["energy_balance_error"]


def test_the_reference_is_the_state_before_the_first_step_when_the_first_row_comes_later():
    """A run monitored only after some steps (a verification case's samples, the API) balances against the state
    before its first step, not against its first monitored row: the same error as a run monitored from step 0
    (the reference at the first row read 1.0 there, every work before it counted as an imbalance)."""
    scene = confined_injection(steps=500)
    late = fdem.Simulation(scene)
    late.run(steps=500)
    row = late.monitors()
    early = history(scene)[-1]
    assert row["energy_balance_error"] == pytest.approx(early["energy_balance_error"], rel=1e-9, abs=1e-15)
    assert abs(row["energy_balance_error"]) < 1e-4
    assert late.energy_balance_largest == row["energy_balance_error"] or abs(late.energy_balance_largest) < 1e-4
