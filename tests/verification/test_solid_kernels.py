"""Solid kernels against exact results: patch test, rigid rotation, joint fracture energy."""
import math

import numpy as np
import pytest

from fdem.kernels.joints import SOFTENING_INTEGRAL
from fdem.kernels import elastic, joints
from verification.cases.joint_energy import OneJoint, drive_joint


def small_mesh():
    # a 3x3-vertex patch of 8 triangles, every triangle with its own nodes
    xs = np.array([0.0, 0.45, 1.0])
    ys = np.array([0.0, 0.55, 1.0])
    X, Y = np.meshgrid(xs, ys)
    P = np.column_stack([X.ravel(), Y.ravel()])
    P[4] += [0.03, -0.02]   # an irregular interior vertex
    tris = []
    for j in range(2):
        for i in range(2):
            a, b, c, d = j * 3 + i, j * 3 + i + 1, (j + 1) * 3 + i + 1, (j + 1) * 3 + i
            tris += [(a, b, c), (a, c, d)]
    tris = np.array(tris)
    node_vertex = tris.ravel()
    X0 = P[node_vertex]
    tri_nodes = np.arange(3 * len(tris)).reshape(-1, 3)
    p = X0[tri_nodes]
    D = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]], axis=2)
    area = 0.5 * np.abs(np.linalg.det(D))
    return X0, node_vertex, tri_nodes, np.linalg.inv(D), area


def forces_and_stress(x, X0, tri_nodes, Dinv, area, E=30e9, nu=0.25, plane_stress=False):
    lam, mu = elastic.lame_parameters(E, nu, plane_stress)
    nt = len(tri_nodes)
    f = np.zeros_like(x)
    s = np.zeros((nt, 3))
    elastic.triangle_forces(x, np.zeros_like(x), tri_nodes, Dinv, area, np.full(nt, lam), np.full(nt, mu),
                            np.zeros(nt), np.zeros((nt, 3)), f, s, np.zeros(nt), np.zeros((nt, 3)))
    return f, s, lam, mu


@pytest.mark.parametrize("plane_stress", [False, True])
def test_patch_uniform_strain_gives_exact_uniform_stress(plane_stress):
    """Uniform F: every triangle returns sigma = F S F^T / J exactly (1e-10 relative), interior nodes balance."""
    X0, vert, tn, Dinv, area = small_mesh()
    F = np.array([[1.0 + 2e-4, 0.7e-4], [-0.3e-4, 1.0 - 1e-4]])
    x = X0 @ F.T
    f, s, lam, mu = forces_and_stress(x, X0, tn, Dinv, area, plane_stress=plane_stress)
    Eg = 0.5 * (F.T @ F - np.eye(2))
    S = lam * np.trace(Eg) * np.eye(2) + 2 * mu * Eg
    sig = F @ S @ F.T / np.linalg.det(F)
    expect = np.array([sig[0, 0], sig[1, 1], sig[0, 1]])
    scale = np.abs(expect).max()
    assert np.abs(s - expect).max() / scale < 1e-10
    # small strain: Hooke's law to first order in the strain (2e-4 relative)
    eps = 0.5 * (F + F.T) - np.eye(2)
    hooke = lam * np.trace(eps) * np.eye(2) + 2 * mu * eps
    assert np.abs(np.array([hooke[0, 0], hooke[1, 1], hooke[0, 1]]) - expect).max() / scale < 1e-3
    # the interior vertex 4 is in equilibrium under a uniform stress
    fi = f[vert == 4].sum(axis=0)
    assert np.abs(fi).max() / (scale * 0.5) < 1e-10


def test_continuous_mesh_corner_forces_gather_to_the_fdem_sums():
    """Shared-node (model.continuous) forces, written per corner and gathered through the CSR index, equal the
    FDEM forces summed over each vertex's duplicates (1e-12 relative), and balance at the interior vertex."""
    from fdem.model import csr_from_pairs
    X0, vert, tn, Dinv, area = small_mesh()
    F = np.array([[1.0 + 2e-4, 0.7e-4], [-0.3e-4, 1.0 - 1e-4]])
    rng = np.random.default_rng(3)
    P = np.zeros((9, 2))
    P[vert] = X0
    shared = vert.reshape(-1, 3)
    xp = P @ F.T + 1e-5 * rng.standard_normal(P.shape)   # a non-uniform deformation
    f, s, lam, mu = forces_and_stress(xp[vert], X0, tn, Dinv, area)
    nt = len(shared)
    corner = np.zeros((3 * nt, 2))
    s2 = np.zeros((nt, 3))
    elastic.triangle_corner_forces(xp, np.zeros_like(xp), shared, Dinv, np.full(nt, lam), np.full(nt, mu),
                                   np.zeros(nt), np.zeros((nt, 3)), corner, s2, np.zeros(nt),
                                   np.zeros((nt, 3)))
    ptr, slot = csr_from_pairs(shared.ravel(), 9)
    fv = np.zeros((9, 2))
    joints.gather_slots(ptr, slot, corner, fv)
    expect = np.zeros((9, 2))
    np.add.at(expect, vert, f)
    assert np.abs(fv - expect).max() / np.abs(expect).max() < 1e-12
    assert np.array_equal(s2, s)
    x = P @ F.T
    elastic.triangle_corner_forces(x, np.zeros_like(x), shared, Dinv, np.full(nt, lam), np.full(nt, mu),
                                   np.zeros(nt), np.zeros((nt, 3)), corner, s2, np.zeros(nt),
                                   np.zeros((nt, 3)))
    fv[:] = 0.0
    joints.gather_slots(ptr, slot, corner, fv)
    assert np.abs(fv[4]).max() / np.abs(fv).max() < 1e-10


def test_rigid_rotation_by_90_degrees_gives_no_stress():
    """Objectivity: x = R X + c with R a 90 degree rotation gives zero stress (1e-9 relative to E)."""
    X0, vert, tn, Dinv, area = small_mesh()
    th = math.pi / 2
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    x = X0 @ R.T + np.array([3.0, -1.0])
    f, s, lam, mu = forces_and_stress(x, X0, tn, Dinv, area)
    assert np.abs(s).max() / 30e9 < 1e-9
    assert np.abs(f).max() / 30e9 < 1e-9


_drive_joint = drive_joint   # the verification case's driver (verification/cases/joint_energy.py)


def test_single_joint_pulled_apart_dissipates_GI_L():
    """Pure mode I: the softening work equals GI L within 2% (the issue's bound; here ~0.1% from the step)."""
    W, soft, broken, _ = _drive_joint([0.0, -1.0], 1e-4, 20000)
    assert broken
    assert soft == pytest.approx(10.0 * 0.1, rel=0.02)
    # the driver also paid the pre-peak penalty energy (2/3) ft o_p L, which is elastic and released at breakage
    op = 2 * 1e6 * 0.1 / 1e10
    assert W == pytest.approx(10.0 * 0.1 + 2 / 3 * 1e6 * op * 0.1, rel=0.02)


def test_single_joint_sheared_dissipates_GII_L():
    """Pure mode II (no normal stress): the softening work equals GII L within 2%."""
    W, soft, broken, _ = _drive_joint([1.0, 0.0], 2e-4, 40000)
    assert broken
    assert soft == pytest.approx(40.0 * 0.1, rel=0.02)


def test_joint_damage_is_irreversible():
    """Unloading after partial softening keeps the damage: reloading follows the weakened curve."""
    ft, pf = 1e6, 1e10
    op = 2 * ft * 0.1 / pf
    dopen = 10.0 / (SOFTENING_INTEGRAL * ft)
    joint = OneJoint(0.1, ft, 2e6, pf, GI=10.0, GII=SOFTENING_INTEGRAL * 2e6)
    joint.x[2:, 1] = -(op + 0.3 * dopen)
    joint.step()
    d1 = joint.damage.copy()
    assert 0.25 < d1[0, 0] < 0.35
    joint.x[2:, 1] = -0.5 * op
    joint.step()
    assert np.array_equal(joint.damage, d1)
    sig = joint.tractions()[0, 0]
    assert sig < ft * (2 * 0.5 - 0.25) * 0.999   # below the undamaged curve at the same opening


@pytest.mark.parametrize("plane_stress", [False, True])
def test_patch_at_a_generic_poisson_ratio_against_hookes_law_from_E_and_nu(plane_stress):
    """Issue #23: at nu = 0.25, lambda = mu in plane strain, so a swap of lambda and mu passes the test above. Here
    nu = 0.31 and the expected stress is Hooke's law written from E and nu alone (no helper of the code under test):
    plane strain sxx = E / ((1 + nu)(1 - 2 nu)) ((1 - nu) exx + nu eyy), plane stress sxx = E / (1 - nu^2)
    (exx + nu eyy), sxy = E / (1 + nu) exy; small strains (1e-6), so the finite-strain terms are 1e-6 of it."""
    E, nu = 42e9, 0.31
    X0, vert, tn, Dinv, area = small_mesh()
    exx, eyy, exy = 1.0e-6, -0.4e-6, 0.25e-6
    F = np.array([[1.0 + exx, exy], [exy, 1.0 + eyy]])
    x = X0 @ F.T
    _, s, _, _ = forces_and_stress(x, X0, tn, Dinv, area, E=E, nu=nu, plane_stress=plane_stress)
    if plane_stress:
        c = E / (1 - nu ** 2)
        expect = np.array([c * (exx + nu * eyy), c * (eyy + nu * exx), E / (1 + nu) * exy])
    else:
        c = E / ((1 + nu) * (1 - 2 * nu))
        expect = np.array([c * ((1 - nu) * exx + nu * eyy), c * ((1 - nu) * eyy + nu * exx), E / (1 + nu) * exy])
    scale = np.abs(expect).max()
    assert np.abs(s - expect).max() / scale < 1e-5
