"""The fracture flow's laws, kernel by kernel, against Yan et al. (2016) written here and nothing of the code under
test: the cubic law with the upstream saturation weight fs = s^2 (3 - 2 s) (Eqs. 2-5) and gravity's head, the node's
pressure from the fluid's bulk modulus p = Kw (V_fluid - V) / V and, below full, its saturation s = V_fluid / V (Eqs.
7, 9), the explicit step's limit min V / (Kw sum k) (Eq. 10), the hydraulic aperture a0 + u_n bounded to [ares,
amax] (Fig. 5), and the implicit step's flows, which must carry the same head as the explicit ones. Generic numbers
everywhere: no unit ratio, no saturation shared by both ends of a crack, no level crack where gravity is in play.

The tolerance, 1e-12 relative, is rounding: the kernels and these lines evaluate the same closed forms."""
import math

import numpy as np
import pytest

from fdem.kernels import fluid

MU, RHO_G = 1.3e-3, 9810.0 * 1.02            # Pa s; rho g of a brine, Pa/m
KW = 2.1e9                                  # fluid bulk modulus, Pa
REL = 1e-12


def fs(s):
    """Eq. 5, the saturation weight, s clipped to [0, 1]."""
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


def head(p, y):
    return p + RHO_G * y


@pytest.mark.parametrize("s", [0.0, 0.17, 0.42, 0.81, 1.0, 1.3, -0.2])
def test_the_saturation_weight_is_eq_5(s):
    assert fluid.saturation_weight(s) == pytest.approx(fs(s), rel=REL, abs=1e-300)


@pytest.mark.parametrize("p_i, p_j, y_i, y_j", [(3.1e5, 1.2e5, 0.0, 0.0),       # downhill in pressure, level
                                                (1.0e5, 1.0e5, 2.3, 0.4),       # equal pressures: gravity alone
                                                (1.0e5, 1.3e5, 0.7, 4.9)])      # the flow runs from j to i
def test_the_cubic_law_flow_takes_the_upstream_nodes_weight_and_gravitys_head(p_i, p_j, y_i, y_j):
    a, L, s_i, s_j = 2.7e-4, 0.31, 0.63, 0.28
    k = a ** 3 / (12.0 * MU * L)
    dh = head(p_i, y_i) - head(p_j, y_j)
    up = s_i if dh > 0 else s_j
    q = fluid.cubic_law_flow(a, L, MU, p_i, p_j, y_i, y_j, RHO_G, s_i, s_j)
    assert q == pytest.approx(k * dh * fs(up), rel=REL)
    # the direction is the head's: the higher node (or the one at the higher pressure) feeds the other
    assert np.sign(q) == np.sign(dh)


def test_the_explicit_step_limit_is_eq_10():
    """Two nodes of one network and one outside it: min over the network of V / (Kw sum k)."""
    V = np.array([3.0e-5, 1.1e-5, 1.0e-9])
    ksum = np.array([2.0e-9, 4.5e-9, 1.0])
    in_net = np.array([True, True, False])
    Kw = np.array([KW, 0.6 * KW, KW])
    expect = min(V[0] / (Kw[0] * ksum[0]), V[1] / (Kw[1] * ksum[1]))
    assert fluid.stable_step(V, ksum, in_net, Kw) == pytest.approx(expect, rel=REL)


def test_a_full_node_takes_its_pressure_from_the_bulk_modulus():
    """Eq. 7 integrated: the fluid it holds, V0 (1 + p0 / Kw) + Q dt, squeezed into its new volume V."""
    V0, V, p0, Q, dt = 2.0e-5, 1.93e-5, 4.0e5, 3.1e-6, 1.0e-4
    held = V0 * (1.0 + p0 / KW) + Q * dt
    e, supply, p, s = fluid.node_update(V0 * p0 / KW, Q, dt, V, V0, 0, 0.0, KW)
    assert p == pytest.approx(KW * (held - V) / V, rel=1e-9)
    assert s == 1.0 and supply == 0.0 and e == pytest.approx(held - V, rel=1e-9)


def test_a_node_short_of_fluid_has_no_pressure_and_the_saturation_of_its_fluid():
    """Eq. 9: a node that holds less than its volume has p = 0 and s = (fluid it holds) / V."""
    V0, V, Q, dt = 2.0e-5, 2.4e-5, 1.7e-6, 1.0e-3
    s0 = 0.37                                       # it held s0 V0 at the previous step
    held = s0 * V0 + Q * dt
    e, supply, p, s = fluid.node_update((s0 - 1.0) * V0, Q, dt, V, V0, 0, 0.0, KW)
    assert held < V and p == 0.0
    assert s == pytest.approx(held / V, rel=1e-9)


def test_a_held_node_holds_its_pressure_and_reports_what_it_supplied():
    V0, V, p_bc, Q, dt = 2.0e-5, 2.2e-5, 7.5e5, -4.0e-6, 1.0e-4
    e_old = V0 * p_bc / KW
    e, supply, p, s = fluid.node_update(e_old, Q, dt, V, V0, 1, p_bc, KW)
    assert p == pytest.approx(p_bc, rel=1e-9) and s == 1.0
    # what the boundary put in is what the node holds beyond what flowed in
    assert supply == pytest.approx(V * p_bc / KW - (e_old + Q * dt - (V - V0)), rel=1e-9)


@pytest.mark.parametrize("gap", [-3.0e-3, 1.0e-5, 4.2e-4, 7.0e-3])
def test_the_hydraulic_aperture_is_a0_plus_the_normal_opening_bounded(gap):
    """Fig. 5: a = a0 + u_n within [ares, amax]; u_n measured here from the geometry of one joint turned by 0.4 rad,
    its faces parallel and gap apart (negative: overlapping)."""
    a0, ares, amax = 3.0e-5, 1.0e-6, 2.0e-3
    th = 0.4
    t = np.array([math.cos(th), math.sin(th)])
    n = np.array([t[1], -t[0]])                      # the side of face m, where the joint opens
    L = 0.23
    x = np.array([[0.1, 0.2], [0.1, 0.2] + L * t, [0.1, 0.2] + gap * n, [0.1, 0.2] + L * t + gap * n])
    joint_nodes = np.array([[0, 1, 2, 3]])
    ap = np.zeros(2)
    fluid.mechanical_apertures(x, joint_nodes, np.array([0, 1]), np.array([0, -1]), a0, ares, amax, ap)
    assert ap[0] == pytest.approx(min(max(a0 + gap, ares), amax), rel=1e-9)
    assert ap[1] == a0                               # a crack on no joint: zero opening


def test_the_implicit_flows_carry_the_head_as_the_explicit_ones_do():
    """Three nodes in a line, tilted: each crack's implicit flow w (h_i - h_j) with h = p + rho g y, the same head
    as the cubic law of the explicit step, and the nodes' inflows summing to zero."""
    f0, f1 = np.array([0, 1]), np.array([1, 2])
    w = np.array([2.0e-9, 3.5e-9])
    y = np.array([0.0, 1.7, 2.2])
    p = np.array([2.0e5, 1.1e5, 1.0e5])
    q, Q = np.zeros(2), np.zeros(3)
    fluid.implicit_flows(np.array([0, 1]), np.array([0, 1, 2]), f0, f1, w, y, RHO_G, p, q, Q)
    h = head(p, y)
    assert q == pytest.approx(w * (h[f0] - h[f1]), rel=REL)
    assert Q == pytest.approx([-q[0], q[0] - q[1], q[1]], rel=REL)
    # and the explicit law agrees on the direction and size at full saturation
    qe = fluid.cubic_law_flow(2.0e-4, 0.5, MU, p[0], p[1], y[0], y[1], RHO_G, 1.0, 1.0)
    assert qe == pytest.approx((2.0e-4) ** 3 / (12 * MU * 0.5) * (h[0] - h[1]), rel=REL)
