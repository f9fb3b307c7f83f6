"""Munjiza's viscous damping in the triangle kernel against its definition written here: at rest shape (no elastic
stress), a velocity field of uniform gradient L gives the Cauchy stress eta D with D = (L + L^T) / 2 (Munjiza 2004,
Sect. 4), the corner forces f_a = -A sigma grad N_a with grad N_a from the triangle's own corners (solved here), and
the forces take power -A eta D : D from the motion (damping dissipates, whatever the sign of the shear). One
triangle, generic shape, generic L (shear and stretch, not symmetric), generic eta, lambda and mu.

The tolerance, 1e-12 relative, is rounding: the kernel and these lines evaluate the same closed forms; and beside it
the elastic stress of the rest shape, which is F = D D0^-1 in floating point, I to within a few eps, so up to some
10 eps (lambda + 2 mu) Pa (ABS, and its forces ABS times the triangle's perimeter)."""
import numpy as np
import pytest

from fdem.kernels import elastic

X = np.array([[0.11, -0.03], [0.52, 0.08], [0.27, 0.46]])          # the corners, m
L = np.array([[0.31, 1.13], [-0.47, -0.72]])                          # the velocity gradient, 1/s
ETA, LAM, MU = 3.7e5, 1.9e9, 1.3e9                                   # Pa s, Pa, Pa
ABS = 10.0 * np.finfo(float).eps * (LAM + 2.0 * MU)


def shape_gradients(x):
    """grad N_a (3, 2) of the linear triangle with corners x (3, 2): N_a(x_b) = delta_ab."""
    A = np.column_stack([np.ones(3), x])
    coef = np.linalg.solve(A, np.eye(3))          # column a: (alpha, beta_x, beta_y) of N_a
    return coef[1:, :].T


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_the_viscous_stress_is_eta_D_and_its_forces_dissipate(sign):
    Lg = sign * L
    v = (Lg @ (X - X.mean(axis=0)).T).T + np.array([0.2, -0.1])    # a rigid drift adds nothing
    D0 = np.column_stack([X[1] - X[0], X[2] - X[0]])
    Dinv0 = np.linalg.inv(D0)[None, :, :]
    tri_nodes = np.array([[0, 1, 2]])
    node_f, stress = np.zeros((3, 2)), np.zeros((1, 3))
    power, rate = np.zeros(1), np.zeros((1, 3))
    area = 0.5 * abs(np.linalg.det(D0))
    elastic.triangle_forces(X.copy(), v, tri_nodes, Dinv0, np.array([area]), np.array([LAM]), np.array([MU]),
                            np.array([ETA]), np.zeros((1, 3)), node_f, stress, power, rate)
    D = 0.5 * (Lg + Lg.T)
    assert stress[0] == pytest.approx([ETA * D[0, 0], ETA * D[1, 1], ETA * D[0, 1]], rel=1e-12, abs=ABS)
    grad = shape_gradients(X)
    sigma = ETA * D
    assert node_f == pytest.approx(-area * grad @ sigma, rel=1e-12, abs=ABS * 2.0)
    work_rate = float(np.sum(node_f * v))
    assert work_rate == pytest.approx(-area * ETA * np.sum(D * D), rel=1e-12, abs=ABS * 2.0 * np.abs(v).sum())
    assert work_rate < 0.0
