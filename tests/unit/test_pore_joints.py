"""The pore pressure inside the breakable joints of a permeable matrix (docs/physics.md, "Pore pressure in the joints").

Unit: the push p_k dV_k/dx of fdem.kernels.poro.joint_pore_forces against central differences of the gap areas of
joint_gap_volumes, computed apart (a shoelace in numpy here), and its sum (an internal force pair: zero).

Physics, against a reference that does not use the pore code: a bond in a porous rock fails on the Terzaghi
effective traction sigma + p, so for the joints a pore pressure p is a total tension p. A free block drained on its
whole boundary, whose pore pressure rises slowly and uniformly, has zero total stress; its joints must start to
soften (damage > 0) at the pore pressure at which the same block, impermeable, starts to soften under a boundary
tension p. The onset is not at ft itself: on this irregular mesh the end-point tractions of the joints under a
uniform stress spread over 0.87-1.15 of it (an FDEM discretisation error: the joints' openings, p h / pf, are not
compatible around an irregular vertex), so both onsets lie near 0.91 ft; the mechanical run checks that too, apart.
Confined by a total pressure -sigma0 on its boundary with an initial pore pressure p0, the onset is at p0 plus the
tension increment that softens the impermeable block pre-stressed at the effective sigma0 + p0. alpha = 0.7, so that a
push with alpha p instead of p (or none) moves the onset by 30% (or removes it). Tolerance 1% of the onset: the
pore pressure at the joint lags the boundary's by the ramp rate times the diffusion time L^2 / (8 c), about 0.1%,
the damped block follows the ramp quasi-statically in both runs (lag about 0.1%), and the onset is read every 20
steps (0.1% of the ramp). Mass balance to 1e-9 as everywhere, and the energy balance within 1e-3 at the onset.
"""
import numpy as np
import pytest

import fdem
from fdem.kernels import poro

FT, ALPHA = 1e6, 0.7


def _area(q):
    x, y = q[:, 0], q[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _gaps(x):
    """The two end gaps of one joint with nodes x = [n0, n1, m0, m1] (4, 2), by the shoelace in numpy."""
    n0, n1, m0, m1 = x
    a, b = 0.5 * (n0 + n1), 0.5 * (m0 + m1)
    return np.array([_area(np.array([n0, m0, b, a])), _area(np.array([a, b, m1, n1]))])


def test_the_push_is_the_gradient_of_the_gaps_and_sums_to_zero():
    rng = np.random.default_rng(7)
    for _ in range(20):
        n0, n1 = rng.normal(size=2), rng.normal(size=2)
        x = np.array([n0, n1, n0 + 0.05 * rng.normal(size=2), n1 + 0.05 * rng.normal(size=2)])
        p = rng.uniform(0.5, 2.0, size=2)
        joint_nodes = np.array([[0, 1, 2, 3]])
        joints = np.array([0])
        gap = np.zeros((1, 2))
        poro.joint_gap_volumes(x, joint_nodes, joints, gap)
        assert gap[0] == pytest.approx(_gaps(x), rel=1e-12, abs=1e-15)
        f = np.zeros((4, 2))
        poro.joint_pore_forces(x, joint_nodes, joints, np.array([[0, 1]]), p - 0.25, 0.25, f)
        eps = 1e-7
        for i in range(4):
            for d in range(2):
                xp, xm = x.copy(), x.copy()
                xp[i, d] += eps
                xm[i, d] -= eps
                fd = p @ (_gaps(xp) - _gaps(xm)) / (2 * eps)
                assert f[i, d] == pytest.approx(fd, rel=1e-6, abs=1e-9)
        assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).max()


def test_a_thin_open_gap_is_pushed_apart_by_p_over_half_the_length_at_each_node():
    L, o, p = 0.3, 1e-6, 2e6
    x = np.array([[0.0, 0.0], [L, 0.0], [0.0, -o], [L, -o]])      # A above its edge n0 -> n1, B below, open by o
    f = np.zeros((4, 2))
    poro.joint_pore_forces(x, np.array([[0, 1, 2, 3]]), np.array([0]), np.array([[0, 1]]), np.array([p, p]), 0.0, f)
    assert f[:2, 1] == pytest.approx([p * L / 2] * 2, rel=1e-5)      # A's face pushed up, into A
    assert f[2:, 1] == pytest.approx([-p * L / 2] * 2, rel=1e-5)     # B's face down, into B


def _block(sig0=0.0, p0=0.0, p_end=2e6, hold=0.005, ramp=0.05):
    return {
        "geometry": {"mesh_size": 0.04, "rectangles": [{"name": "rock", "corner": [0.0, 0.0], "size": [0.2, 0.2],
                                                        "material": "rock"}]},
        "model": {"global_damping": 2000.0},
        "materials": {"rock": {"density": 2500.0, "youngs_modulus": 10e9, "poisson_ratio": 0.3, "tensile_strength": FT,
                               "cohesion": 5e6, "GI": 20.0, "GII": 100.0, "pf": 1e12, "permeability": 1e-11,
                               "biot_coefficient": ALPHA, "biot_modulus": 5e9}},
        "fluid": {"viscosity": 1e-3},
        "in_situ_stress": {"sxx": sig0, "syy": sig0, "pore_pressure": p0},
        "mechanical_bc": [{"boundary": "all", "type": "pressure", "value": [-sig0]}] if sig0 else [],
        "hydraulic_bc": [{"boundary": "all", "type": "pressure",
                          "schedule": [[0.0, p0], [hold, p0], [hold + ramp, p_end]]}],
        "time": {"end_time": hold + ramp}, "output": {"interval": 10 ** 9, "pictures": False}}


def _onset(scene, field="pore"):
    """(the driving pressure when the first joint softens: the pore pressure at that joint's vertices (mean), or the
    boundary tension of a mechanical run; the largest kinetic energy before the ramp starts)."""
    sim = fdem.Simulation(scene)
    co = sim.effect("cohesion")
    mf = sim.effect("matrix_flow") if field == "pore" else None
    if mf is not None:
        assert mf.joint_in_matrix.sum() == sim.model.n_joints > 0
    bc = scene["hydraulic_bc"][0] if field == "pore" else scene["mechanical_bc"][-1]
    hold = bc["schedule"][1][0]
    ke_hold = 0.0
    while sim.time < scene["time"]["end_time"]:
        sim.run(steps=20)
        row = sim.monitors()
        if mf is not None:
            assert abs(row["matrix_mass_error"]) < 1e-9
        if sim.time < hold:
            ke_hold = max(ke_hold, row["kinetic_energy"])
        d = co.damage.max(axis=1)
        if (d > 0).any():
            if mf is not None:
                j = int(np.argmax(d))
                # the push and the gaps' content are a transposed pair: the energy balances to the staggered step's
                # own O(dt) error (docs/physics.md); a push whose work the content did not count would leave the
                # gaps' share of the pore energy out (2-4% in these blocks)
                assert abs(row["energy_balance_error"]) < 1e-3, row["energy_balance_error"]
                return float(mf.pore_p[mf.joint_vertex[j]].mean()), ke_hold
            (t0, v0), (t1, v1) = bc["schedule"][1], bc["schedule"][2]
            return -(v0 + (v1 - v0) * (sim.time - t0) / (t1 - t0)), ke_hold
    return None, ke_hold


def _impermeable(scene, sig_eff, tension):
    """The same block without pore fluid, pre-stressed at the effective sig_eff and pulled by a boundary tension
    that rises from 0 to `tension` (Pa) over the same ramp, on top of the pressure -sig_eff that holds the pre-stress."""
    s = {k: v for k, v in scene.items() if k not in ("hydraulic_bc", "fluid")}
    s["materials"] = {"rock": {k: v for k, v in scene["materials"]["rock"].items()
                               if k not in ("permeability", "biot_coefficient", "biot_modulus")}}
    s["in_situ_stress"] = {"sxx": sig_eff, "syy": sig_eff}
    (_, _), (t0, _), (t1, _) = scene["hydraulic_bc"][0]["schedule"]
    s["mechanical_bc"] = ([{"boundary": "all", "type": "pressure", "value": [-sig_eff]}] if sig_eff else []) + \
        [{"boundary": "all", "type": "pressure", "schedule": [[0.0, 0.0], [t0, 0.0], [t1, -tension]]}]
    return s


def test_a_free_drained_block_softens_where_the_same_block_does_under_a_tension_p():
    scene = _block()
    p, _ = _onset(scene)
    assert p is not None, "no joint softened: the strength does not see the pore pressure"
    p_mech, _ = _onset(_impermeable(scene, 0.0, 2e6), field="mechanical")
    assert 0.85 < p_mech / FT <= 1.0, p_mech / FT           # the joints' end-point spread, apart from the pore code
    assert p / p_mech == pytest.approx(1.0, abs=0.01), (p / FT, p_mech / FT)


def test_a_confined_block_softens_at_p0_plus_the_effective_increment_and_starts_at_rest():
    sig0, p0 = -3e6, 1e6
    scene = _block(sig0=sig0, p0=p0, p_end=6e6)
    p, ke_hold = _onset(scene)
    assert p is not None
    dp_mech, ke_mech = _onset(_impermeable(scene, sig0 + p0, 5e6), field="mechanical")
    assert 0.85 < dp_mech / (FT - sig0 - p0) <= 1.0, dp_mech / (FT - sig0 - p0)
    assert (p - p0) / dp_mech == pytest.approx(1.0, abs=0.01), ((p - p0) / 1e6, dp_mech / 1e6)
    # at rest while p is held at p0: the joints' in-situ offsets carry sigma0 . n + p0 (without p0 in them the
    # joints jump open by p0 / k_n at the start and ring) as the impermeable block's carry its in-situ stress
    assert ke_hold <= 1e-12 + 10 * ke_mech, (ke_hold, ke_mech)
