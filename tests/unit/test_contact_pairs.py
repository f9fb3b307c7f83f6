"""Which triangle pairs enter contact: not those bonded by an intact joint, and not those that share only a vertex
and are joined around it by intact joints (fdem.contact.fan_labels); always those across a broken joint."""
import itertools

import numpy as np

import fdem
from fdem.bench import block_scene
from fdem.contact import fan_labels


def hexagon_fan():
    """Six triangles (0, i, i+1) around vertex 0: local edge 0 is (0, i), shared with triangle i-1; edge 1 is the
    rim; edge 2 is (i+1, 0), shared with triangle i+1."""
    tri = np.array([[0, 1 + i, 1 + (i + 1) % 6] for i in range(6)])
    nb = np.array([[(i - 1) % 6, -1, (i + 1) % 6] for i in range(6)])
    return tri, nb


def bonds(nb, broken):
    """bonded (6, 3) with the joints between the triangle pairs in broken cut."""
    out = nb >= 0
    for a, b in broken:
        for t, u in ((a, b), (b, a)):
            out[t, list(nb[t]).index(u)] = False
    return out


def test_fan_labels_join_the_corners_of_an_intact_chain():
    tri, nb = hexagon_fan()
    lab = fan_labels(tri, nb, bonds(nb, []))
    assert len(set(lab[:, 0])) == 1                  # all six joined at the centre
    lab = fan_labels(tri, nb, bonds(nb, [(0, 1)]))
    assert len(set(lab[:, 0])) == 1                  # one cut: still joined the other way round
    lab = fan_labels(tri, nb, bonds(nb, [(0, 1), (3, 4)]))
    assert {lab[1, 0], lab[2, 0], lab[3, 0]} == {lab[1, 0]} and {lab[4, 0], lab[5, 0], lab[0, 0]} == {lab[4, 0]}
    assert lab[1, 0] != lab[4, 0]
    # an outer vertex i + 1 is shared by triangles i (corner 2) and i + 1 (corner 1), through the joint between them
    assert lab[1, 2] == lab[2, 1] and lab[0, 2] != lab[1, 1]
    # labels of different vertices never meet
    assert len(set(lab[:, 0]) & set(lab[:, 1:].ravel())) == 0


def expected_pairs(sim):
    """The pair list by brute force: active triangles with grown boxes overlapping, minus edge neighbours with an
    intact joint and vertex neighbours joined around their vertex by intact joints (walked here triangle by
    triangle, independently of fan_labels)."""
    co, m = sim.effect("contact"), sim.model
    tris, nbr, bonded = sim.mesh.triangles, co.neighbors, co.bonded(sim)
    x = sim.node_x[m.tri_nodes]
    lo, hi = x.min(axis=1) - 0.5 * co.margin, x.max(axis=1) + 0.5 * co.margin
    act = np.flatnonzero(co.active)
    out = set()
    for a, b in itertools.combinations(act, 2):
        if (lo[b] > hi[a]).any() or (lo[a] > hi[b]).any():
            continue
        shared = set(tris[a]) & set(tris[b])
        if b in nbr[a]:
            if bonded[a, list(nbr[a]).index(b)]:
                continue
        elif len(shared) == 1:
            v = shared.pop()
            seen, stack = {a}, [a]
            while stack:
                t = stack.pop()
                for k in range(3):
                    u = nbr[t, k]
                    if u >= 0 and bonded[t, k] and v in tris[u] and u not in seen:
                        seen.add(u)
                        stack.append(u)
            if b in seen:
                continue
        out.add((int(a), int(b)))
    return out


def test_the_pair_list_leaves_out_exactly_the_bonded_pairs():
    sim = fdem.Simulation(block_scene(0.08))
    rng = np.random.default_rng(3)
    js = np.flatnonzero(rng.random(sim.model.n_joints) < 0.3)
    sim.effect("cohesion").break_joints(sim, js)
    co = sim.effect("contact")
    co.build(sim)
    got = {tuple(int(v) for v in p) for p in co.pairs}
    want = expected_pairs(sim)
    assert got == want
    # the rule removes pairs (a fan joined by intact joints) but keeps every pair across a broken joint
    tris = sim.mesh.triangles
    vertex_pairs = [p for p in got if len(set(tris[p[0]]) & set(tris[p[1]])) == 1]
    assert vertex_pairs
    m = sim.model
    for j in js:
        a, b = sorted(int(t) for t in m.edge_tris[m.joint_edge[j]])
        assert (a, b) in got
