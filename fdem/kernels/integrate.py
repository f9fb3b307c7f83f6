"""Explicit central-difference integration with lumped masses, prescribed velocities and mass damping."""
import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True)
def central_difference(node_x, node_v, node_f, node_fext, node_mass, node_fixed, node_vfix, dt, damping_c):
    """Advance v (to t+dt/2) and x (to t+dt), (nn,2); node_fixed (nn,2) holds v = node_vfix there; force -c m v.

    node_f is the total force, node_fext its external part. Returns the work (J/m) done in this step by the
    external forces and by the reactions at held components, f . (x_{n+1} - x_{n-1}) / 2, and the work
    dissipated by the mass damping, c m v_mid^2 dt.
    """
    a = 0.5 * damping_c * dt
    work = 0.0
    damped = 0.0
    for i in prange(node_x.shape[0]):
        m = node_mass[i]
        inv_m = 1.0 / m
        w = 0.0
        for d in range(2):
            v_old = node_v[i, d]
            if node_fixed[i, d]:
                v_new = node_vfix[i, d]
                reaction = m * (v_new - v_old) / dt - node_f[i, d]
                w += 0.5 * dt * (node_fext[i, d] + reaction) * (v_old + v_new)
            else:
                v_new = ((1.0 - a) * v_old + dt * node_f[i, d] * inv_m) / (1.0 + a)
                w += 0.5 * dt * node_fext[i, d] * (v_old + v_new)
                damped += damping_c * m * dt * (0.5 * (v_old + v_new)) ** 2
            node_v[i, d] = v_new
            node_x[i, d] += dt * v_new
        work += w
    return work, damped


@njit(cache=True)
def kinetic_energy(node_v, node_mass):
    """Kinetic energy (J per m of thickness)."""
    e = 0.0
    for i in range(node_v.shape[0]):
        e += 0.5 * node_mass[i] * (node_v[i, 0] ** 2 + node_v[i, 1] ** 2)
    return e


@njit(cache=True)
def find_bad_node(node_x, node_v, vmax):
    """Index of the first node whose position or velocity is not finite or whose speed exceeds vmax, else -1."""
    for i in range(node_x.shape[0]):
        for d in range(2):
            if not np.isfinite(node_x[i, d]) or not np.isfinite(node_v[i, d]):
                return i
        if node_v[i, 0] ** 2 + node_v[i, 1] ** 2 > vmax * vmax:
            return i
    return -1


@njit(cache=True)
def face_pressure_forces(node_x, face_nodes, face_p0, face_p1, node_f):
    """Add consistent nodal forces of a linearly distributed pressure on faces (k,2) (CCW node pairs of a triangle).

    Pressure p (Pa, compression positive) acts along -n, n the outward normal; node a gets (2 p_a + p_b) L / 6,
    node b (p_a + 2 p_b) L / 6 (Eq. 11 made consistent). Serial: faces of one triangle share corner nodes.
    """
    for k in range(face_nodes.shape[0]):
        a, b = face_nodes[k, 0], face_nodes[k, 1]
        dx = node_x[b, 0] - node_x[a, 0]
        dy = node_x[b, 1] - node_x[a, 1]
        # outward normal times length: (dy, -dx)
        pa, pb = face_p0[k], face_p1[k]
        wa = (2.0 * pa + pb) / 6.0
        wb = (pa + 2.0 * pb) / 6.0
        node_f[a, 0] -= wa * dy
        node_f[a, 1] += wa * dx
        node_f[b, 0] -= wb * dy
        node_f[b, 1] += wb * dx


@njit(cache=True)
def face_traction_power(node_v, face_nodes, face_p0, face_p1, node_x):
    """Power (W/m) of the face pressure forces at the current velocities."""
    pw = 0.0
    for k in range(face_nodes.shape[0]):
        a, b = face_nodes[k, 0], face_nodes[k, 1]
        dx = node_x[b, 0] - node_x[a, 0]
        dy = node_x[b, 1] - node_x[a, 1]
        pa, pb = face_p0[k], face_p1[k]
        wa = (2.0 * pa + pb) / 6.0
        wb = (pa + 2.0 * pb) / 6.0
        pw += -wa * dy * node_v[a, 0] + wa * dx * node_v[a, 1] - wb * dy * node_v[b, 0] + wb * dx * node_v[b, 1]
    return pw
