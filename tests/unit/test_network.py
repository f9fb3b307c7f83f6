"""Exact graph tests of the hydraulic fracture network update (Sect. 4)."""
import itertools

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from fdem.kernels.network import grow_network
from fdem.model import csr_from_pairs


class Graph:
    """Cracks as fluid-node pairs, with the CSR that the kernel walks."""

    def __init__(self, n_nodes, cracks):
        c = np.asarray(cracks, dtype=np.int64).reshape(-1, 2)
        self.f0, self.f1 = c[:, 0].copy(), c[:, 1].copy()
        owner = np.concatenate([self.f0, self.f1])
        self.ptr, order = csr_from_pairs(owner, n_nodes)
        self.fcrack = np.concatenate([np.arange(len(c))] * 2)[order]
        self.active = np.zeros(len(c), dtype=np.bool_)
        self.in_net = np.zeros(len(c), dtype=np.bool_)
        self.node_in = np.zeros(n_nodes, dtype=np.bool_)

    def seed(self, nodes):
        self.node_in[list(nodes)] = True

    def crack(self, ids):
        ids = np.asarray(ids, dtype=np.int64)
        self.active[ids] = True
        return grow_network(ids, self.f0, self.f1, self.active, self.in_net, self.node_in, self.ptr, self.fcrack)


def test_chain_joins_in_one_update_whatever_the_order():
    for order in itertools.permutations([0, 1, 2, 3]):
        g = Graph(5, [(0, 1), (1, 2), (2, 3), (3, 4)])
        g.seed([0])
        assert g.crack(list(order)) == 4
        assert g.in_net.all() and g.node_in.all()


def test_T_and_loop():
    g = Graph(6, [(0, 1), (1, 2), (1, 3), (3, 4), (4, 1)])
    g.seed([0])
    g.crack([4, 3, 2, 1, 0])
    assert g.in_net.all()
    assert not g.node_in[5]


def test_isolated_crack_stays_out_until_reached():
    g = Graph(6, [(0, 1), (3, 4), (1, 2), (2, 3)])
    g.seed([0])
    g.crack([0, 1])
    assert g.in_net.tolist() == [True, False, False, False]
    assert not g.node_in[3] and not g.node_in[4]
    g.crack([2])
    assert g.in_net.tolist() == [True, False, True, False]
    g.crack([3])       # the bridge reaches the isolated crack: it joins in the same update
    assert g.in_net.all()


def test_two_new_elements_in_reverse_order():
    g = Graph(3, [(0, 1), (1, 2)])
    g.seed([0])
    g.crack([1, 0])    # element 1 is seen first, before its link to the network exists
    assert g.in_net.all()


def test_paper_fig7_1_3_4_join_2_5_stay_isolated():
    # existing network: node 0-1 (crack e0). New set N = {1,...,5}: 3 touches the network at node 1,
    # 1 touches 3, 4 touches 1; 2 and 5 touch nothing in it.
    cracks = [(0, 1), (2, 3), (9, 8), (1, 2), (3, 4), (6, 7)]
    names = {1: 1, 2: 2, 3: 3, 4: 4, 5: 5}   # crack id i is the paper's element i
    for order in itertools.permutations([1, 2, 3, 4, 5]):
        g = Graph(10, cracks)
        g.seed([0, 1])
        g.crack([0])
        g.crack(list(order))
        joined = {names[i] for i in range(1, 6) if g.in_net[i]}
        assert joined == {1, 3, 4}, order
        assert not g.in_net[2] and not g.in_net[5]


@pytest.mark.parametrize("seed", range(20))
def test_random_triangulations_match_connected_components(seed):
    rng = np.random.default_rng(seed)
    pts = rng.random((60, 2))
    from scipy.spatial import Delaunay
    tri = Delaunay(pts).simplices
    e = np.unique(np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1), axis=0)
    broken = rng.random(len(e)) < 0.35
    sources = rng.choice(60, size=2, replace=False)
    g = Graph(60, e)
    g.seed(sources)
    ids = np.flatnonzero(broken)
    # events arrive in random batches and orders
    rng.shuffle(ids)
    for batch in np.array_split(ids, 4):
        g.crack(batch)
    be = e[broken]
    A = coo_matrix((np.ones(len(be)), (be[:, 0], be[:, 1])), shape=(60, 60))
    _, label = connected_components(A, directed=False)
    src_labels = set(label[sources])
    expected = np.array([broken[i] and label[e[i, 0]] in src_labels for i in range(len(e))])
    assert np.array_equal(g.in_net, expected)


def test_the_compact_sub_steps_are_sub_steps_on_the_full_arrays():
    """advance_network gathers the network into compact arrays and runs its sub-steps there (kernels.fluid); the same
    sub-steps done with the full-array kernels (crack_flows, node_volumes_and_inflow, update_nodes) give the same
    bits: the same arithmetic, each node's inflow summed in the same order."""
    import numpy as np
    from fdem.bench import coupled
    from fdem.kernels import fluid
    from fdem.simulation import Simulation
    sim = Simulation(coupled.network_scene(0.05, "explicit"))
    coupled.fill_network(sim)
    for _ in range(5):
        sim.step()
    fl = sim.effect("fluid_flow")
    fl.refresh(sim)
    state = ("e", "p", "s", "Vprev", "Q", "crack_q")
    before = {k: getattr(fl, k).copy() for k in state}
    h, nsub = sim.dt / 4, 4
    got = fluid.advance_network(nsub, h, fl.net_cracks, fl.net_nodes, *fl.net_graph, fl.crack_aperture,
                                fl.crack_length, fl.y, fl.rho_g, fl.mu, fl.V, fl.Vprev, fl.inject, fl.bc_kind, fl.bc_p,
                                fl.Kw_node, fl.e, fl.p, fl.s, fl.crack_q, fl.Q)
    after = {k: getattr(fl, k).copy() for k in state}
    for k in state:
        getattr(fl, k)[:] = before[k]
    V, ksum = fl.V.copy(), fl.ksum.copy()
    added = removed = 0.0
    for it in range(nsub):
        if it > 0:
            fluid.crack_flows(fl.net_cracks, fl.crack_f0, fl.crack_f1, fl.crack_aperture, fl.crack_length, fl.p, fl.s,
                              fl.y, fl.rho_g, fl.mu, fl.crack_q)
            fluid.node_volumes_and_inflow(fl.net_nodes, fl.ptr, fl.fcrack, fl.fsign, fl.crack_q, fl.crack_in_network,
                                          fl.crack_aperture, fl.crack_length, fl.mu, V, fl.Q, ksum)
        a, r = fluid.update_nodes(fl.net_nodes, h, fl.V, fl.Vprev, fl.Q, fl.inject, fl.bc_kind, fl.bc_p, fl.Kw_node,
                                  fl.e, fl.p, fl.s)
        added += a
        removed += r
    assert np.abs(fl.p - before["p"]).max() > 0          # the sub-steps moved the pressures
    for k in state:
        assert np.array_equal(getattr(fl, k), after[k]), k
    assert got == (added, removed)
