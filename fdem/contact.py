"""The contact effect: which triangles can touch, the broad phase, pair forces and their scatter to the nodes.

Contact is active only where it can occur: triangles with a vertex on a pre-set crack or a broken
joint, and the outer boundary triangles when the scene holds more than one body. Pairs bonded by an
intact joint never enter it. The broad phase is a Verlet list: boxes grown by a margin, rebuilt only
when some node has moved half the margin since the last build, or when joints break; in between the
same pairs, their slip, parameters and scratch arrays are reused (pairs that do not touch give zero force).
"""
from __future__ import annotations

import numba
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from . import warmup
from .effects import Effect, _material_array
from .kernels import contact as ck
from .model import csr_from_pairs


def fan_labels(tri_vertices, tri_neighbors, tri_bonded):
    """(nt, 3) int64: a label for each triangle corner, equal for two corners when they sit on the same mesh vertex
    and the triangles are joined around it by a chain of intact joints (tri_bonded (nt, 3): the neighbour across
    local edge k, tri_neighbors (nt, 3), is bonded). Two triangles that share only a vertex and have the same label
    there belong, near it, to one unbroken piece: they can overlap only by the joints' penalty slack, so they are
    not a contact pair (docs/physics.md). scipy.sparse.csgraph on the 3 nt corners; linear in the mesh size."""
    nt = len(tri_vertices)
    t, k = np.nonzero(tri_bonded & (tri_neighbors > np.arange(nt)[:, None]))   # each bonded edge once
    u = tri_neighbors[t, k]
    rows, cols = [], []
    for end in (k, (k + 1) % 3):                 # local edge k runs from corner k to corner k + 1
        v = tri_vertices[t, end]
        corner_u = np.argmax(tri_vertices[u] == v[:, None], axis=1)
        rows.append(3 * t + end)
        cols.append(3 * u + corner_u)
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    g = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(3 * nt, 3 * nt))
    return connected_components(g, directed=False)[1].reshape(nt, 3).astype(np.int64)


class PairScratch:
    """The work arrays of the pair kernels for a list of n_pairs pairs among n_triangles (fdem.kernels.contact):
    chunks of the list for the parallel passes, the candidate indices, their coordinate and result rows."""

    def __init__(self, n_pairs, n_triangles, n_nodes, n_chunks=None, node_parts=None):
        n_chunks = n_chunks or 4 * numba.get_num_threads()
        # the scatter's ranges of nodes, one per thread, and the pairs each must read (all, until scatter_ranges)
        self.node_lo = np.linspace(0, n_nodes, (node_parts or numba.get_num_threads()) + 1).astype(np.int64)
        self.part_pairs = np.zeros((len(self.node_lo) - 1, 2), dtype=np.int64)
        self.part_pairs[:, 1] = n_pairs
        # every node and triangle, until scatter_ranges lists the pairs'
        self.pair_nodes = np.arange(n_nodes, dtype=np.int64)
        self.pair_tris = np.arange(n_triangles, dtype=np.int64)
        self.tri_box = np.zeros((n_triangles, 4))
        self.tri_xy = np.zeros((n_triangles, 6))
        self.chunk_lo = np.linspace(0, n_pairs, n_chunks + 1).astype(np.int64)
        self.chunk_n = np.zeros(n_chunks, dtype=np.int64)
        self.cand = np.zeros(n_pairs, dtype=np.int64)
        self.edge_x = np.zeros((n_chunks, ck.EDGE_W * ck.TILE))      # each chunk's tile of rows, passes 2 and 3
        self.cand_x = np.zeros((n_chunks, ck.CAND_W * ck.TILE))
        self.cand_row = np.zeros(ck.ROW_W * n_pairs)
        self.keep = np.zeros(n_pairs, dtype=np.uint8)
        self.row_lost = np.zeros(n_pairs)

    def scatter_ranges(self, pairs, tri_nodes):
        """Narrow each node range's pairs to those from the first to the last with a node in it (the list is
        sorted by key and the nodes numbered along the triangles' bandwidth-reducing order, so each range reads
        about its share of the list instead of all of it); and list the pairs' triangles, the only ones whose boxes
        the passes read, and their nodes, the only ones where the contact force can be nonzero (ascending)."""
        self.pair_nodes = np.unique(tri_nodes[pairs].ravel()).astype(np.int64)
        self.pair_tris = np.unique(pairs.ravel()).astype(np.int64)
        if len(pairs) == 0:
            return
        part = np.searchsorted(self.node_lo, tri_nodes[pairs].reshape(len(pairs), 6), side="right") - 1
        for q in range(len(self.part_pairs)):
            hit = np.flatnonzero((part == q).any(axis=1))
            self.part_pairs[q] = (hit[0], hit[-1] + 1) if len(hit) else (0, 0)

    def boxes(self, node_x, tri_nodes, node_x_ref):
        """The triangles' boxes and coordinate rows now; returns the largest displacement since node_x_ref (m)."""
        return ck.triangle_boxes(node_x, tri_nodes, self.tri_box, self.tri_xy, node_x_ref, self.pair_tris)

    def forces(self, node_x, node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp, stamp, dt,
               node_force, boxes_now=False):
        """node_force (nn, 2) = the contact force of the pairs (N/m); returns the work lost in sliding (J/m).
        boxes_now: boxes() was called at these positions already."""
        if not boxes_now:
            self.boxes(node_x, tri_nodes, node_x)
        warmup.wait("contact")          # the pair kernels: compiled by `fdem run`'s helper process, if it has one
        ck.compile_row_kernels()        # vectorised, before the passes that call them compile (once)
        return ck.pair_forces(node_v, tri_nodes, pairs, pair_pn, pair_pt, pair_mu, pair_slip, pair_stamp,
                              stamp, dt, self.tri_box, self.tri_xy, self.chunk_lo, self.chunk_n, self.cand,
                              self.edge_x, self.cand_x, self.cand_row, self.keep, self.node_lo, self.part_pairs,
                              self.row_lost, node_force)

    def touching(self):
        """(pair indices, result rows (k, ROW_W)) of the pairs that touched in the last call."""
        idx = np.concatenate([np.arange(lo, lo + n) for lo, n in zip(self.chunk_lo[:-1], self.chunk_n)]).astype(np.int64)
        rows = self.cand_row.reshape(-1, ck.ROW_W)[idx]
        on = rows[:, 14] > 0.0
        return self.cand[idx][on], rows[on]


class Contact(Effect):
    name = "contact"

    def __init__(self, sim):
        m = sim.model
        nt = m.n_triangles
        self.pn_tri = _material_array(sim, "pn")
        # neighbours across each local edge, and whether an intact joint bonds them
        e = m.tri_edges
        first = m.edge_tris[e, 0]
        self.neighbors = np.where(first == np.arange(nt)[:, None], m.edge_tris[e, 1], first).astype(np.int64)
        self.neighbor_joint = m.edge_joint[e] if m.edge_joint is not None else -np.ones((nt, 3), dtype=np.int64)
        # Verlet margin: a quarter of the smallest triangle altitude (decision, docs/physics.md)
        self.margin = 0.25 * float(m.tri_h.min())
        self.cell = 1.01 * float(np.max(np.ptp(m.node_x0[m.tri_nodes], axis=1))) + self.margin
        # bodies: triangles connected through internal edges
        A, B = m.edge_tris[m.edge_internal, 0], m.edge_tris[m.edge_internal, 1]
        g = coo_matrix((np.ones(len(A)), (A, B)), shape=(nt, nt))
        self.n_bodies = int(connected_components(g, directed=False)[0])
        self.active = np.zeros(nt, dtype=np.bool_)
        if self.n_bodies > 1:
            self.active |= (self.neighbors < 0).any(axis=1)
        # the triangles at each mesh vertex (CSR; corner slot 3 t + k), for activate_joints
        self.vertex_ptr, self.vertex_corner = csr_from_pairs(sim.mesh.triangles.ravel(), len(sim.mesh.points))
        coh = sim.effect("cohesion") if sim.has("cohesion") else None
        broken = coh.broken if coh is not None else m.joint_preset
        self.activate_joints(sim, np.flatnonzero(broken))
        self.pt_tri = _material_array(sim, "pt")
        self.mu_tri = np.tan(np.radians(_material_array(sim, "fracture_friction_angle")))
        self.pairs = np.zeros((0, 2), dtype=np.int64)
        self.keys = np.zeros(0, dtype=np.int64)
        self.slip = np.zeros((0, 2))
        self.stamp = np.zeros(0, dtype=np.int64)
        self.calls = 0           # pair-force calls: a pair's carried slip is valid if it touched in the last one
        self.node_force = np.zeros((m.n_nodes, 2))
        self.max_pairs = 0
        self.builds = 0          # broad-phase builds (the Verlet list's rebuilds)
        self.stale = True        # the list must be rebuilt before the next use
        self.x_build = None
        self.friction_dissipated = 0.0
        self.work = 0.0          # work done on the solid by contact forces (J/m)
        self._power_old = None

    def activate_joints(self, sim, js):
        m = sim.model
        self.stale = True        # new active triangles, and pairs no longer bonded
        for j in js:
            for v in m.edge_vertices[m.joint_edge[j]]:
                self.active[self.vertex_corner[self.vertex_ptr[v]:self.vertex_ptr[v + 1]] // 3] = True
        self.any_active = bool(self.active.any())

    def bonded(self, sim):
        """(nt, 3) bool: the neighbour across each local edge is bonded by an intact joint."""
        coh = sim.effect("cohesion") if sim.has("cohesion") else None
        broken = coh.broken if coh is not None else sim.model.joint_preset
        nj = self.neighbor_joint
        return (nj >= 0) & ~broken[np.maximum(nj, 0)]

    def solid_forces(self, sim):
        m = sim.model
        self._power_old = None
        if not self.any_active:
            self.pairs = self.pairs[:0]
            return
        if self.stale:
            self.build(sim)
        # the boxes of this step, and the Verlet test in the same pass over the nodes
        if self.scratch.boxes(sim.node_x, m.tri_nodes, self.x_build) > 0.5 * self.margin:
            self.build(sim)
            self.scratch.boxes(sim.node_x, m.tri_nodes, self.x_build)
        pairs = self.pairs
        if len(pairs) == 0:
            return
        if warmup.pending("contact"):
            # the helper still compiles the pair kernels: compile meanwhile what this step calls after them
            self.compile_after_pairs(sim)
        self.calls += 1
        self.friction_dissipated += self.scratch.forces(sim.node_x, sim.node_v, m.tri_nodes, pairs, self.pair_pn,
                                                        self.pair_pt, self.pair_mu, self.slip, self.stamp, self.calls,
                                                        sim.dt, self.node_force, boxes_now=True)
        self._power_old = ck.add_forces(sim.node_f, self.node_force, sim.node_v, self.scratch.pair_nodes)

    def compile_after_pairs(self, sim):
        """Compile (or load from the cache) the kernels a step calls after the pair kernels, its own and the node
        update, on empty views of their arrays: nothing is computed."""
        none = np.zeros(0, dtype=np.int64)
        ck.add_forces(sim.node_f[:0], self.node_force[:0], sim.node_v[:0], none)
        ck.power(self.node_force[:0], sim.node_v[:0], none)
        sim.compile_node_update()

    def build(self, sim):
        """Rebuild the Verlet pair list (sorted by key, so the scatter order does not depend on the build) and
        everything that hangs on it; the slip of pairs that persist is carried over."""
        m = sim.model
        bonded = self.bonded(sim)
        pairs = ck.broad_phase(sim.node_x, m.tri_nodes, self.active, self.neighbors, bonded,
                               fan_labels(sim.mesh.triangles, self.neighbors, bonded), self.cell, self.margin)
        keys = pairs[:, 0] * m.n_triangles + pairs[:, 1]
        order = np.argsort(keys, kind="stable")
        pairs, keys = pairs[order], keys[order]
        slip = np.zeros((len(pairs), 2))
        # only the slip of pairs that touched in the last call is carried (older entries are stale)
        ck.carry_slip(self.keys, np.where((self.stamp == self.calls)[:, None], self.slip, 0.0), keys, slip)
        self.pairs, self.keys, self.slip = pairs, keys, slip
        self.stamp = np.where((slip != 0.0).any(axis=1), self.calls, -1).astype(np.int64)
        self.max_pairs = max(self.max_pairs, len(pairs))
        a, b = pairs[:, 0], pairs[:, 1]
        self.pair_pn = 0.5 * (self.pn_tri[a] + self.pn_tri[b])
        self.pair_pt = 0.5 * (self.pt_tri[a] + self.pt_tri[b])
        self.pair_mu = np.minimum(self.mu_tri[a], self.mu_tri[b])
        self.scratch = PairScratch(len(pairs), m.n_triangles, m.n_nodes)
        self.scratch.scatter_ranges(pairs, m.tri_nodes)
        self.x_build = sim.node_x.copy()
        self.stale = False
        self.builds += 1

    def after_restore(self, sim):
        """After a checkpoint's arrays are restored: the scratch that hangs on the restored pair list."""
        if not self.stale:
            m = sim.model
            self.scratch = PairScratch(len(self.pairs), m.n_triangles, m.n_nodes)
            self.scratch.scatter_ranges(self.pairs, m.tri_nodes)

    def after_step(self, sim):
        """Accumulate the work of this step's contact forces, f . (v_old + v_new) dt / 2."""
        if self._power_old is not None:
            self.work += 0.5 * sim.dt * (self._power_old + ck.power(self.node_force, sim.node_v, self.scratch.pair_nodes))

    def stable_dt(self, sim):
        m = sim.model
        # a penetrating edge sees a stiffness of about pn L / h on a node of mass m
        k = self.pn_tri * np.max(np.ptp(m.node_x0[m.tri_nodes], axis=1), axis=1) / m.tri_h
        mass = m.node_mass[m.tri_nodes[:, 0]]
        w2 = 2.0 * k / mass
        t = int(np.argmax(w2))
        return float(2.0 / np.sqrt(w2[t])), f"contact penalty pn = {self.pn_tri[t]:.3g} Pa on triangle {t}"

    def energies(self, sim):
        # energy held by or lost in contact = -(work of contact forces on the solid)
        return {"contact_energy": -self.work - self.friction_dissipated, "friction_dissipated": self.friction_dissipated,
                "contact_pairs": len(self.pairs), "active_contact_triangles": int(self.active.sum())}
