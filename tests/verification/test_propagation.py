"""Propagation machinery (issue #7): the closed forms against each other, the fracture measures of history.csv,
fluid entering softening joints, and the coupling limiter's bound."""
import math

import numpy as np
import pytest

import fdem
from fdem import fracture
from fdem.kernels import joints
from tests.verification.test_coupled_fluid import injected_crack
from verification.analytical import propagation as an

E, NU, GI = 10e9, 0.25, 93.75


def test_kgd_toughness_vertex_is_griffith_at_constant_rate():
    """Two independent closed forms: the K-vertex l(t), p(t) equal Griffith's a(V), p(V) at V = Q0 t past V_c
    (within 1e-4: the published 6-digit constants), and Griffith's p(V) peaks at sqrt(E' GI / (pi a0))."""
    Ep = an.plane_strain_modulus(E, NU)
    Kp = an.k_prime(an.toughness_from_GI(GI, Ep))
    Q0 = 1e-2
    for t in (0.01, 0.033, 1.0):
        V = Q0 * t
        assert an.kgd_k_half_length(t, Ep, Kp, Q0) == pytest.approx(an.griffith_half_length(V, 1e-6, Ep, GI), rel=1e-4)
        assert an.kgd_k_net_pressure(t, Ep, Kp, Q0) == pytest.approx(an.griffith_pressure(V, 1e-6, Ep, GI), rel=1e-3)
    a0 = 0.3
    Vc = an.griffith_critical_volume(a0, Ep, GI)
    pc = math.sqrt(Ep * GI / (math.pi * a0))
    assert an.griffith_pressure(Vc * (1 - 1e-9), a0, Ep, GI) == pytest.approx(pc, rel=1e-6)
    assert an.griffith_pressure(Vc * (1 + 1e-9), a0, Ep, GI) == pytest.approx(pc, rel=1e-6)
    assert an.dimensionless_toughness(Kp, Ep, 2.8e-6, Q0) == pytest.approx(3.99, abs=0.01)


@pytest.fixture(scope="module")
def injected():
    sim = fdem.Simulation(injected_crack(0))
    sim.run(steps=300)
    return sim


def test_fracture_measures_of_a_preset_crack(injected):
    """The pre-set crack runs from x = 0.35 to 0.65 with the injection at 0.5: half-length 0.15 m exactly; the
    inlet opening is the gap between the facing nodes at the inlet vertex, computed here from their y directly."""
    sim = injected
    m = fracture.measures(sim)
    assert m["fracture_half_length"] == pytest.approx(0.15, abs=1e-9)
    fl = sim.effect("fluid_flow")
    inlet = fracture.inlet_fluid_nodes(sim)
    assert m["inlet_pressure"] == pytest.approx(float(fl.p[inlet].mean()), rel=1e-12)
    v = fl.vertex[inlet[0]]
    mo = sim.model
    gaps = []
    for jn in mo.joint_nodes[mo.joint_preset]:
        a = [n for n in jn[:2] if mo.node_vertex[n] == v]
        b = [n for n in jn[2:] if mo.node_vertex[n] == v]
        if a and b:      # the crack is horizontal: its normal gap is the difference in y of the facing nodes
            gaps.append(abs(sim.node_x[b[0], 1] - sim.node_x[a[0], 1]))
    assert len(gaps) == 2
    gap = float(np.mean(gaps))
    assert m["inlet_opening"] > 0
    # 2%: the measure projects the gap on each joint's current normal, this check takes the y-difference alone
    # (the faces' slope and relative slip make the two differ by 1% here)
    assert m["inlet_opening"] == pytest.approx(gap, rel=2e-2)
    assert "fracture_half_length" in sim.monitors()


def test_coupling_limiter_holds_the_fluid_spring_within_the_solid_step(injected):
    """Kw_node = min(Kw, m V / (dt^2 l^2)) on every network node (the bound of docs/physics.md), and the run stayed
    within mass balance."""
    sim = injected
    fl = sim.effect("fluid_flow")
    n = fl.net_nodes
    ell = np.zeros(len(fl.p))
    c = fl.net_cracks
    np.add.at(ell, fl.crack_f0[c], 0.5 * fl.crack_length[c])
    np.add.at(ell, fl.crack_f1[c], 0.5 * fl.crack_length[c])
    bound = fl._min_node_mass[n] * fl.V[n] / (sim.dt ** 2 * ell[n] ** 2)
    assert np.all(fl.Kw_node[n] <= np.minimum(fl.Kw, bound) * (1 + 1e-12))
    assert abs(fl.mass_balance()[1]) < 1e-9


def softening_scene(enter):
    sc = injected_crack(0)
    sc.data["materials"]["rock"].update(breakable=True, tensile_strength=0.05e6, GI=1.0)
    sc.data["model"]["joints"] = "everywhere"
    sc.data["fluid"]["enter_joints"] = enter
    sc.data["fluid"]["scheme"] = "implicit"
    sc.data["hydraulic_bc"][0]["rate"] = 2e-3
    return sc


@pytest.mark.parametrize("enter", ["broken", "softening"])
def test_fluid_enters_joints_when_the_scene_says(enter):
    """'broken': every crack element on a joint of the network is broken (D = 1); 'softening': joints past their
    peak (0 < D < 1) join the network too, and carry fluid pressure while they still hold cohesive traction."""
    sim = fdem.Simulation(softening_scene(enter))
    sim.run(steps=500)
    fl, co = sim.effect("fluid_flow"), sim.effect("cohesion")
    j = fl.crack_joint[fl.crack_in_network & (fl.crack_joint >= 0)]
    D = co.damage[j].max(axis=1)
    softening = (D > 0) & ~co.broken[j]
    assert ((co.damage.max(axis=1) > 0) & ~co.broken).any()      # some joints are softening in both runs
    if enter == "broken":
        assert co.broken[j].all()
    else:
        assert softening.any()
    assert abs(fl.mass_balance()[1]) < 1e-9


def test_m_vertex_series_holds_the_injected_volume():
    """The M-vertex opening series integrates to the injected volume: 2 l int_0^1 w dxi = Q0 t (0.5%: the series
    is truncated at 7 terms and the trapezoid rule meets the tip's w ~ (1 - xi)^(2/3))."""
    Ep, mu, Q0 = an.plane_strain_modulus(E, NU), 1e-3, 1e-2
    for t in (0.01, 0.05):
        xi = np.linspace(0.0, 1.0 - 1e-9, 20001)
        w = an.kgd_m_opening(xi, t, Ep, mu, Q0)
        volume = 2.0 * an.kgd_m_half_length(t, Ep, mu, Q0) * np.trapz(w, xi)
        assert volume == pytest.approx(Q0 * t, rel=5e-3)
        assert an.kgd_m_inlet_opening(t, Ep, mu, Q0) == pytest.approx(w[0], rel=1e-12)
        assert an.kgd_m_inlet_pressure(t, Ep, mu, Q0) > 0


def test_cohesive_tip_lag_is_where_the_lefm_opening_reaches_the_softening_opening():
    """The closed form equals the root of (K'/E') r^(1/2) = GI / (z_mean ft) with K' from GI (1e-12 relative),
    uses the kernel's own z integral, and is about 1.7 l_cz whatever the material."""
    Ep, GI, ft = an.plane_strain_modulus(10e9, 0.25), 93.75, 3e6
    z = joints.softening_integral()
    Kp = an.k_prime(an.toughness_from_GI(GI, Ep))
    r = (GI / (z * ft) * Ep / Kp) ** 2
    assert an.cohesive_tip_lag(Ep, GI, ft, z) == pytest.approx(r, rel=1e-12)
    for E_, G_, f_ in ((10e9, 93.75, 3e6), (30e9, 10.0, 5e6), (10e9, 0.9375, 0.3e6)):
        E2 = an.plane_strain_modulus(E_, 0.25)
        ratio = an.cohesive_tip_lag(E2, G_, f_) / an.cohesive_zone_length(E2, G_, f_)
        assert ratio == pytest.approx(1.68, abs=0.01)
