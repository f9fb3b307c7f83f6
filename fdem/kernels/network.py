"""Hydraulic fracture network update (Yan et al. 2016, Sect. 4) as an incremental graph search.

A crack element joins the network when one of its fluid nodes is in it; joining marks its other
node, from which further (already cracked) elements join, until none can. The closure is the union
of connected components that touch the network, so the result does not depend on event order.
Cost: linear in the crack elements visited.
"""
import numpy as np
from numba import njit


@njit(cache=True)
def grow_network(seed_cracks, crack_f0, crack_f1, crack_active, crack_in_network, fluid_in_network,
                 fluid_ptr, fluid_crack):
    """Add active cracks reachable from seed_cracks (k,) whose node is in the network; returns the number added."""
    nf = fluid_ptr.shape[0] - 1
    stack = np.empty(nf + 1, dtype=np.int64)
    onstack = np.zeros(nf, dtype=np.bool_)
    top = 0
    added = 0
    for i in range(seed_cracks.shape[0]):
        c = seed_cracks[i]
        if not crack_active[c] or crack_in_network[c]:
            continue
        a, b = crack_f0[c], crack_f1[c]
        if fluid_in_network[a] or fluid_in_network[b]:
            crack_in_network[c] = True
            added += 1
            for n in (a, b):
                if not fluid_in_network[n]:
                    fluid_in_network[n] = True
                if not onstack[n]:
                    onstack[n] = True
                    stack[top] = n
                    top += 1
            while top > 0:
                top -= 1
                n = stack[top]
                for k in range(fluid_ptr[n], fluid_ptr[n + 1]):
                    cc = fluid_crack[k]
                    if crack_active[cc] and not crack_in_network[cc]:
                        crack_in_network[cc] = True
                        added += 1
                        other = crack_f1[cc] if crack_f0[cc] == n else crack_f0[cc]
                        fluid_in_network[other] = True
                        if not onstack[other]:
                            onstack[other] = True
                            stack[top] = other
                            top += 1
    return added
