"""The permeable rock matrix's coupling to the triangles (Biot 1941; Wang 2000, Theory of Linear Poroelasticity, Ch. 4;
Zienkiewicz et al., Computational Geomechanics, Ch. 3): pore pressure p on the mesh vertices (linear in a triangle),
total stress sigma = sigma_CST - alpha (p - p0) I on each triangle, and the fluid content's part alpha eps_v.

Both halves come from the one coupling term alpha (p - p0) dA/dt of each triangle, with the triangle's mean pore
pressure and its current area A (so rigid rotations change nothing): the force on a corner is alpha (p_mean - p0)
dA/dx_i, and the content a vertex gains is alpha dA / 3 of each of its triangles. The two are each other's
transpose, so the coupling neither makes nor loses energy (docs/physics.md, "Permeable matrix").
"""
from numba import njit


@njit(inline="always")
def _area(node_x, i0, i1, i2):
    return 0.5 * ((node_x[i1, 0] - node_x[i0, 0]) * (node_x[i2, 1] - node_x[i0, 1])
                  - (node_x[i2, 0] - node_x[i0, 0]) * (node_x[i1, 1] - node_x[i0, 1]))


@njit(cache=True)
def vertex_volume_change(node_x, tri_nodes, tri_vertices, tri_area0, tri_alpha, vertex_dA):
    """vertex_dA (nv,) m^2 per m, zeroed here: alpha (A - A0) / 3 of every triangle at each of its vertices, the
    fluid content its volume change makes room for; A the current area from node_x (nn, 2) m, A0 = tri_area0 (nt,)
    m^2, tri_alpha (nt,) the Biot coefficient; tri_nodes and tri_vertices (nt, 3)."""
    for v in range(vertex_dA.shape[0]):
        vertex_dA[v] = 0.0
    for t in range(tri_nodes.shape[0]):
        if tri_alpha[t] == 0.0:
            continue
        third = tri_alpha[t] * (_area(node_x, tri_nodes[t, 0], tri_nodes[t, 1], tri_nodes[t, 2]) - tri_area0[t]) / 3.0
        for k in range(3):
            vertex_dA[tri_vertices[t, k]] += third


@njit(cache=True)
def pore_pressure_forces(node_x, tri_nodes, tri_vertices, tri_alpha, pore_p, pore_p0, node_f):
    """Add to node_f (nn, 2) N/m the forces alpha (p_mean - p0) dA/dx_i of each triangle's pore pressure on its
    corners: p_mean the mean of its vertices' pore_p (nv,) Pa, p0 the initial pore pressure (Pa), tri_alpha (nt,) the
    Biot coefficient. dA/dx of corner 0 is (y1 - y2, x2 - x1) / 2, and cyclically: outward, so a pressure pushes the
    triangle open."""
    for t in range(tri_nodes.shape[0]):
        dp = (pore_p[tri_vertices[t, 0]] + pore_p[tri_vertices[t, 1]] + pore_p[tri_vertices[t, 2]]) / 3.0 - pore_p0
        s = 0.5 * tri_alpha[t] * dp
        if s == 0.0:
            continue
        for k in range(3):
            i = tri_nodes[t, k]
            j = tri_nodes[t, (k + 1) % 3]
            m = tri_nodes[t, (k + 2) % 3]
            node_f[i, 0] += s * (node_x[j, 1] - node_x[m, 1])
            node_f[i, 1] += s * (node_x[m, 0] - node_x[j, 0])
