"""The permeable matrix's per-step kernels (fdem.kernels.poro: backward_euler_rhs, backward_euler_books,
exchange_state) against the NumPy expressions of backward Euler's step that they replaced, written out here on
random data: the right-hand side and the exchange's state to the bit (the same arithmetic in the same order), the
books' sums to rounding (the kernels sum in vertex order, NumPy pairwise)."""
import numpy as np
import pytest
import scipy.sparse as sp

from fdem.kernels import poro

RNG = np.random.default_rng(11)


def _system(nv=40):
    A = sp.random(nv, nv, density=0.15, random_state=3, format="csr")
    K = (A + A.T).tocsr()
    held = np.sort(RNG.choice(nv, 6, replace=False))
    free = np.setdiff1d(np.arange(nv), held)
    return K, free, held


def test_the_right_hand_side_is_the_numpy_expression_to_the_bit():
    nv = 40
    K, f, h = _system(nv)
    storage, q_old, dC, q = RNG.uniform(1e-12, 1e-10, nv), RNG.normal(size=nv) * 1e5, RNG.normal(size=nv) * 1e-7, \
        RNG.normal(size=nv) * 1e5
    T, p_net, p0, dt = RNG.uniform(0, 1e-9, nv), RNG.normal(size=nv) * 1e6, 2e6, 3e-6
    K_fh = K[f][:, h]
    for exchange in (False, True):
        want = storage[f] * q_old[f] - dC[f]
        want -= dt * (K_fh @ q[h])
        if exchange:
            want += dt * T[f] * (p_net[f] - p0)
        rhs = np.empty(len(f))
        poro.backward_euler_rhs(f, h, storage, q_old, dC, K_fh.indptr, K_fh.indices, K_fh.data, q, dt, exchange, T,
                                p_net, p0, rhs)
        assert np.array_equal(rhs, want), exchange


def test_the_books_are_the_numpy_sums():
    nv, nf = 40, 7
    K, f, h = _system(nv)
    storage, q_old, dC, q = RNG.uniform(1e-12, 1e-10, nv), RNG.normal(size=nv) * 1e5, RNG.normal(size=nv) * 1e-7, \
        RNG.normal(size=nv) * 1e5
    T = np.where(RNG.uniform(size=nv) < 0.5, RNG.uniform(0, 1e-9, nv), 0.0)
    p_net, node, p0, dt = RNG.normal(size=nv) * 1e6, RNG.integers(0, nf, nv), 2e6, 3e-6
    due = np.zeros(nf)
    got = poro.backward_euler_books(h, storage, q, q_old, dC, K.indptr, K.indices, K.data, dt, True, T, p_net, node, p0,
                                    due)
    live = np.flatnonzero(T > 0)
    vol = dt * T[live] * ((p_net[live] - p0) - q[live])
    want_due = np.zeros(nf)
    np.add.at(want_due, node[live], vol)
    Kq = K @ q
    inflow = storage[h] * (q[h] - q_old[h]) + dC[h] + dt * Kq[h]
    dp = q - q_old
    want = (vol.sum(), (q[live] * vol).sum(), inflow.sum(), (q[h] * inflow).sum(),
            dt * float(q @ Kq) + 0.5 * float((storage * dp * dp).sum()))
    assert np.array_equal(due, want_due)
    for g, w in zip(got[:5], want):
        assert g == pytest.approx(w, rel=1e-12, abs=1e-300)
    assert got[5] == -1
    q[17] = np.nan
    assert poro.backward_euler_books(h, storage, q, q_old, dC, K.indptr, K.indices, K.data, dt, False, T, p_net, node,
                                     p0, due)[5] == 17


def _exchange_numpy(st, fl, dt, first):
    """MatrixFlow._exchange_state as it was written in NumPy (commit 2364e15)."""
    c = np.flatnonzero(fl["in_network"])
    T = np.zeros(st["nv"])
    np.add.at(T, st["v0"][c], st["cT"][c])
    np.add.at(T, st["v1"][c], st["cT"][c])
    np.add.at(T, st["wv"], st["wT"])
    T[st["held"]] = 0.0
    T[~st["active"]] = 0.0
    node = st["node"]
    node[st["v0"][c]] = fl["f0"][c]
    node[st["v1"][c]] = fl["f1"][c]
    node[st["wv"]] = st["wn"]
    live = T > 0
    st["p_net"][:] = 0.0
    st["p_net"][live] = fl["p"][node[live]]
    n = node[live]
    T_node = np.zeros(len(fl["p"]))
    np.add.at(T_node, n, T[live])
    compliance = np.where(fl["s"] > 0.999, fl["V"] / np.maximum(fl["Kw"], 1e-300), np.inf)
    stale = first or not np.array_equal(T, st["T_raw"]) or bool((compliance[n] < 0.5 * st["comp"][n]).any())
    if stale:
        st["T_raw"][:] = T
        st["comp"][:] = compliance
        with np.errstate(divide="ignore"):
            stiff = np.where(np.isfinite(compliance[n]), dt * T_node[n] / compliance[n], 0.0)
        T[live] = T[live] / (1.0 + stiff)
        st["vertex_T"][:] = T
    return stale


def test_the_exchange_state_is_the_numpy_expression_to_the_bit():
    nv, nc, nf, nw = 30, 25, 12, 4
    v0, v1 = RNG.integers(0, nv, nc), RNG.integers(0, nv, nc)
    base = {"nv": nv, "v0": v0, "v1": v1, "cT": RNG.uniform(1e-10, 1e-9, nc), "wv": RNG.integers(0, nv, nw),
            "wT": RNG.uniform(1e-10, 1e-9, nw), "wn": RNG.integers(0, nf, nw), "held": np.array([3, 8]),
            "active": RNG.uniform(size=nv) < 0.9}
    fl = {"f0": RNG.integers(0, nf, nc), "f1": RNG.integers(0, nf, nc), "p": RNG.normal(size=nf) * 1e6,
          "Kw": np.full(nf, 2e9)}
    a = dict(base, node=-np.ones(nv, np.int64), p_net=np.zeros(nv), T_raw=np.zeros(nv), comp=np.zeros(nf),
             vertex_T=np.zeros(nv))
    b = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in a.items()}
    work = (np.zeros(nv), np.zeros(nf), np.zeros(nf))
    outcomes = []
    for step in range(6):
        # the network grows (steps 0-2, 4); at step 3 nothing changes (the factorisation holds); at step 5 the
        # saturated nodes' volumes fall to 0.3 of theirs (below half: stale)
        if step in (0, 1, 2, 4):
            fl["in_network"] = RNG.uniform(size=nc) < 0.3 + 0.1 * step
            fl["s"] = np.where(RNG.uniform(size=nf) < 0.7, 1.0, 0.5)
            fl["V"] = RNG.uniform(1e-6, 1e-5, nf)
        elif step == 5:
            fl["V"] = 0.3 * fl["V"]
        want = _exchange_numpy(a, fl, 4e-6, step == 0)
        got = poro.exchange_state(fl["in_network"], b["v0"], b["v1"], b["cT"], b["wv"], b["wT"], b["wn"], b["held"],
                                  b["active"], fl["f0"], fl["f1"], fl["p"], fl["s"], fl["V"], fl["Kw"], 4e-6, step == 0,
                                  b["T_raw"], b["comp"], b["vertex_T"], b["p_net"], b["node"], *work)
        assert got == want, step
        outcomes.append(got)
        for k in ("node", "p_net", "T_raw", "comp", "vertex_T"):
            assert np.array_equal(a[k], b[k]), (step, k)
    assert True in outcomes and False in outcomes, outcomes
