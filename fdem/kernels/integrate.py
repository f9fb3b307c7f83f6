"""Explicit central-difference integration with lumped masses, prescribed velocities, mass and local damping."""
import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True)
def central_difference(node_x, node_v, node_f, node_joint_force, node_fext, node_mass, node_fixed, node_vfix, dt,
                       damping_c, local_alpha):
    """Advance v (to t+dt/2) and x (to t+dt), (nn,2); node_fixed (nn,2) holds v = node_vfix there; force -c m v and
    Cundall's local damping -local_alpha |f| sign(v) per free component (v at t-dt/2; 0: off).

    The total force is node_f (internal forces gathered so far) + the node's two joint slots node_joint_force
    (nn,2,2) (an empty array where there are no joints) + node_fext (the external part; an empty array where no
    effect writes one); it is left in node_f.
    Returns the work (J/m) done in this step by the external forces and by the reactions at held components,
    f . (x_{n+1} - x_{n-1}) / 2, the work dissipated by the two dampings, (c m v_mid + alpha |f| sign(v)) . v_mid
    dt, and the sum over nodes
    of the squared new speed (m2/s2): not finite if any velocity is not, and at least the largest squared speed,
    so that the guard needs find_bad_node only when it exceeds the bound.
    """
    a = 0.5 * damping_c * dt
    c_old = (1.0 - a) / (1.0 + a)
    c_f = dt / (1.0 + a)
    inv_dt = 1.0 / dt
    work = 0.0
    damped = 0.0
    damped_local = 0.0
    speed2 = 0.0
    joints = node_joint_force.shape[0] > 0
    external = node_fext.shape[0] > 0      # not read where nothing writes it: 16 bytes a node less to move
    # flat views indexed by unsigned integers, as the joint kernel: constant strides, no negative-index test
    x, v, f_in, fj = node_x.reshape(-1), node_v.reshape(-1), node_f.reshape(-1), node_joint_force.reshape(-1)
    fx, held, vfix = node_fext.reshape(-1), node_fixed.reshape(-1), node_vfix.reshape(-1)
    # whether either damping is on, decided once: their sums and Cundall's force cost a sixth of an undamped update
    damped_any = damping_c != 0.0 or local_alpha > 0.0
    local = local_alpha > 0.0
    for i in prange(node_x.shape[0]):
        u = np.uint64(i)
        m = node_mass[i]
        inv_m = 1.0 / m
        w = 0.0
        dmp = 0.0
        dmp_local = 0.0
        s2 = 0.0
        for d in range(2):
            k = np.uint64(2) * u + np.uint64(d)
            fe = fx[k] if external else 0.0
            f = f_in[k] + fe
            if joints:
                f += fj[np.uint64(4) * u + np.uint64(d)] + fj[np.uint64(4) * u + np.uint64(2 + d)]
            f_in[k] = f
            v_old = v[k]
            f_local = 0.0
            if held[k]:
                v_new = vfix[k]
                fe += m * (v_new - v_old) * inv_dt - f    # the reaction works too
            else:
                # Cundall (1987): opposes the motion by a fraction of the unbalanced force, so it stills
                # oscillations and leaves a steady motion (whose force is small) nearly free
                if local:
                    f_local = local_alpha * abs(f) * (1.0 if v_old > 0.0 else (-1.0 if v_old < 0.0 else 0.0))
                v_new = c_old * v_old + c_f * (f - f_local) * inv_m
            v_mid = 0.5 * (v_old + v_new)
            w += fe * v_mid
            if damped_any and not held[k]:
                dmp += v_mid * v_mid
                dmp_local += f_local * v_mid
            v[k] = v_new
            x[k] += dt * v_new
            s2 += v_new * v_new
        work += w
        damped += m * dmp
        damped_local += dmp_local
        speed2 += s2
    return dt * work, damping_c * dt * damped + dt * damped_local, speed2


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


@njit(inline="always")
def add_face_pressure(node_x, a, b, p_a, p_b, node_f):
    """Add to node_f the consistent nodal forces of a pressure varying linearly from p_a (Pa, at node a) to p_b (at
    b) on the face a-b (counter-clockwise on its triangle), compression positive, acting along -n with n the outward
    normal: node a gets (2 p_a + p_b) L / 6, node b (p_a + 2 p_b) L / 6 (Eq. 11 made consistent)."""
    dx = node_x[b, 0] - node_x[a, 0]
    dy = node_x[b, 1] - node_x[a, 1]
    # outward normal times length: (dy, -dx)
    wa = (2.0 * p_a + p_b) / 6.0
    wb = (p_a + 2.0 * p_b) / 6.0
    node_f[a, 0] -= wa * dy
    node_f[a, 1] += wa * dx
    node_f[b, 0] -= wb * dy
    node_f[b, 1] += wb * dx


@njit(cache=True)
def face_pressure_forces(node_x, face_nodes, face_p0, face_p1, node_f):
    """Add the consistent nodal forces of a linearly distributed pressure on faces (k,2) (CCW node pairs of a
    triangle), face_p0 / face_p1 (k,) Pa at their first and second node (add_face_pressure). Serial: faces of one
    triangle share corner nodes."""
    for k in range(face_nodes.shape[0]):
        add_face_pressure(node_x, face_nodes[k, 0], face_nodes[k, 1], face_p0[k], face_p1[k], node_f)
