"""The reference loop of `fdem bench`: the intact block's whole step as one serial Numba function, steps included.

It is what a hand-written code for this one scene would do: one loop over the triangles that sets each node's force,
one over the joints that adds theirs straight into it (serial, so no slots and no gather), one over the nodes for the
central-difference update, and the loop over steps inside the compiled function (no Python between kernels or
steps). The per-element arithmetic is fdem's own (the same inlined helpers: the CST stress, Munjiza's joint law with
its softening check and its work), so the ratio fdem / reference measures what fdem's step costs beyond that
arithmetic (threads and their launches, the joints' slots and their gather, the Python between kernels, the
guards), which is what issue #26 item 3 asks to bound. `reproduces_step` checks that it computes the same step.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..kernels.elastic import _triangle_corner_forces
from ..kernels.joints import LAW_C, LAW_FT, LAW_HALF_INV_C, LAW_HALF_INV_FT, LAW_INV_DOPEN, LAW_INV_DSLIP, \
    LAW_INV_PF, LAW_PF, LAW_TANPHI, _joint_end


@njit(cache=True, fastmath={"contract", "arcp"})
def reference_run(nsteps, dt, node_x, node_v, node_f, node_mass, node_fixed, node_vfix, tri_nodes, tri_Dinv0, tri_lam,
                  tri_mu, tri_visc, tri_sigma0, tri_stress, tri_visc_power, joint_nodes, joint_h, joint_material,
                  material_law, joint_damage, joint_state, joint_work, joint_soft_work):
    """Advance nsteps steps of dt s in place: node_x, node_v (nn,2) m, m/s; joint damage (nj,2), state (nj,2,2) m and
    work (nj,) J/m as joints.joint_forces updates them. Returns (external work J/m, the last step's sum of squared
    speeds m2/s2, the number of joints that broke). Every joint must be breakable and without an in-situ offset (the
    bench block), and no node may carry an external force."""
    work = 0.0
    speed2 = 0.0
    nbroke = 0
    inv_dt = 1.0 / dt
    for _ in range(nsteps):
        for t in range(tri_nodes.shape[0]):
            f1x, f1y, f2x, f2y = _triangle_corner_forces(t, node_x, node_v, tri_nodes, tri_Dinv0, tri_lam, tri_mu,
                                                         tri_visc, tri_sigma0, tri_stress, tri_visc_power)
            i0, i1, i2 = tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]
            node_f[i1, 0] = f1x
            node_f[i1, 1] = f1y
            node_f[i2, 0] = f2x
            node_f[i2, 1] = f2y
            node_f[i0, 0] = -(f1x + f2x)
            node_f[i0, 1] = -(f1y + f2y)
        for j in range(joint_nodes.shape[0]):
            if joint_damage[j, 0] >= 1.0 and joint_damage[j, 1] >= 1.0:
                continue
            n0, n1, m0, m1 = joint_nodes[j, 0], joint_nodes[j, 1], joint_nodes[j, 2], joint_nodes[j, 3]
            tx = 0.5 * (node_x[n1, 0] + node_x[m1, 0] - node_x[n0, 0] - node_x[m0, 0])
            ty = 0.5 * (node_x[n1, 1] + node_x[m1, 1] - node_x[n0, 1] - node_x[m0, 1])
            L = np.sqrt(tx * tx + ty * ty)
            inv_L = 1.0 / L
            law = joint_material[j]
            h = joint_h[j]
            k_n = material_law[law, LAW_PF] / h
            ft = material_law[law, LAW_FT]
            c = material_law[law, LAW_C]
            h_inv_pf = h * material_law[law, LAW_INV_PF]
            op = 2.0 * ft * h_inv_pf
            inv_op = k_n * material_law[law, LAW_HALF_INV_FT]
            sp_t = 2.0 * c * h_inv_pf
            inv_sp_t = k_n * material_law[law, LAW_HALF_INV_C]
            tanphi = material_law[law, LAW_TANPHI]
            inv_dopen = material_law[law, LAW_INV_DOPEN]
            inv_dslip = material_law[law, LAW_INV_DSLIP]
            o0, s0, D0, sig0, tau0, dw0 = _joint_end(
                node_x[m0, 0] - node_x[n0, 0], node_x[m0, 1] - node_x[n0, 1], tx, ty, inv_L, L, 0.0, 0.0,
                joint_damage[j, 0], joint_state[j, 0, 0], joint_state[j, 0, 1], True, k_n, ft, c, tanphi, h_inv_pf, op,
                inv_op, sp_t, inv_sp_t, inv_dopen, inv_dslip)
            o1, s1, D1, sig1, tau1, dw1 = _joint_end(
                node_x[m1, 0] - node_x[n1, 0], node_x[m1, 1] - node_x[n1, 1], tx, ty, inv_L, L, 0.0, 0.0,
                joint_damage[j, 1], joint_state[j, 1, 0], joint_state[j, 1, 1], True, k_n, ft, c, tanphi, h_inv_pf, op,
                inv_op, sp_t, inv_sp_t, inv_dopen, inv_dslip)
            joint_work[j] += dw0 + dw1
            joint_soft_work[j] += (dw0 if D0 > 0.0 else 0.0) + (dw1 if D1 > 0.0 else 0.0)
            joint_damage[j, 0] = D0
            joint_damage[j, 1] = D1
            joint_state[j, 0, 0] = o0
            joint_state[j, 0, 1] = s0
            joint_state[j, 1, 0] = o1
            joint_state[j, 1, 1] = s1
            if D0 >= 1.0 and D1 >= 1.0:
                nbroke += 1
                continue
            fx0, fy0 = 0.5 * (sig0 * ty + tau0 * tx), 0.5 * (tau0 * ty - sig0 * tx)
            fx1, fy1 = 0.5 * (sig1 * ty + tau1 * tx), 0.5 * (tau1 * ty - sig1 * tx)
            node_f[n0, 0] += fx0
            node_f[n0, 1] += fy0
            node_f[m0, 0] -= fx0
            node_f[m0, 1] -= fy0
            node_f[n1, 0] += fx1
            node_f[n1, 1] += fy1
            node_f[m1, 0] -= fx1
            node_f[m1, 1] -= fy1
        w = 0.0
        speed2 = 0.0
        for i in range(node_x.shape[0]):
            m = node_mass[i]
            inv_m = 1.0 / m
            for d in range(2):
                f = node_f[i, d]
                v_old = node_v[i, d]
                if node_fixed[i, d]:
                    v_new = node_vfix[i, d]
                    w += (m * (v_new - v_old) * inv_dt - f) * 0.5 * (v_old + v_new)
                else:
                    v_new = v_old + dt * f * inv_m
                node_v[i, d] = v_new
                node_x[i, d] += dt * v_new
                speed2 += v_new * v_new
        work += dt * w
    return work, speed2, nbroke


def reference_arrays(sim):
    """The arguments of reference_run after (nsteps, dt), as fresh copies of sim's state: the reference steps its own
    arrays and leaves sim as it was. sim must be the bench's intact block (elasticity, cohesion, idle contact)."""
    el, coh, m = sim.effect("elasticity"), sim.effect("cohesion"), sim.model
    if sorted(sim.enabled) != ["cohesion", "contact", "elasticity", "loads"] or coh.offset_in_kernel.shape[0] \
            or not m.joint_breakable.all() or coh.broken.any() or sim.damping_c != 0.0 or (el.visc != 0.0).any():
        raise ValueError("the reference loop is written for the bench's intact block only")
    return (sim.node_x.copy(), sim.node_v.copy(), np.zeros_like(sim.node_f), m.node_mass, sim.node_fixed,
            sim.node_vfix.copy(), m.tri_nodes, m.tri_Dinv0, el.lam, el.mu, el.visc, el.sigma0, el.stress.copy(),
            el.visc_power.copy(), coh.nodes, coh.h, coh.joint_law, coh.law, coh.damage.copy(), coh.state.copy(),
            coh.work.copy(), coh.soft_work.copy())
