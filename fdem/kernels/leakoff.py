"""Carter leak-off from the faces of wetted crack elements into the rock (Carter 1957; Howard & Fast 1957).

Each face of a crack element wetted at time t0 loses fluid at the Carter velocity C_L / sqrt(t - t0) (m/s), so by
time t a face of unit area has lost S_p + 2 C_L sqrt(t - t0): the spurt S_p at wetting, then the integral of the
velocity. With C' = 2 C_L for the two faces, this is the leak-off of the KGD and radial solutions (Adachi &
Detournay 2008; PyFrac's C_L). A step's volume is integrated exactly, so successive steps add up to the closed form
(no rate-times-dt error near t0, where the velocity is infinite).
"""
import math

import numpy as np
from numba import njit

from .fluid import update_nodes


@njit(cache=True)
def carter_volume(C_L, t0, t, dt):
    """Volume lost per unit area of one face over [t, t + dt] by a face wetted at t0 <= t (m)."""
    return 2.0 * C_L * (math.sqrt(t + dt - t0) - math.sqrt(t - t0))


@njit(cache=True)
def leak_off_volumes(net_cracks, crack_f0, crack_f1, crack_length, crack_wet, crack_wet_since, crack_spurted, C_L,
                     spurt, t, dt, fluid_stored, fluid_owed, fluid_sink_volume):
    """The volumes (m^2 per m of thickness) the network's nodes lose over the step [t, t + dt] (s), into
    fluid_sink_volume (nf,), zeroed here: each crack element wetted now (crack_wet) or before loses from both faces,
    half to each end node. One wetted for the first time (crack_wet_since NaN) is stamped t + dt, when it was first seen wet, and
    its Carter loss starts with the next step; its spurt goes at once (crack_spurted marks it). A node loses at most
    the fluid it holds (fluid_stored, m^2); what it could not pay is owed (fluid_owed, m^2, carried between steps)
    and taken when fluid reaches it, so that the volume lost plus the volume owed is always Carter's closed form
    (a front node wetted by a trickle cannot pay its spurt at once)."""
    for n in range(fluid_sink_volume.shape[0]):
        fluid_sink_volume[n] = 0.0
    for k in range(net_cracks.shape[0]):
        c = net_cracks[k]
        if not crack_wet[c] and math.isnan(crack_wet_since[c]):
            continue
        # once wetted, a face leaks by Carter's law whatever its nodes hold now (an emptied node owes it)
        vol = 0.0
        if math.isnan(crack_wet_since[c]):
            crack_wet_since[c] = t + dt
        elif crack_wet_since[c] <= t:
            vol = 2.0 * crack_length[c] * carter_volume(C_L, crack_wet_since[c], t, dt)
        if not crack_spurted[c]:
            crack_spurted[c] = True
            vol += 2.0 * spurt * crack_length[c]
        fluid_sink_volume[crack_f0[c]] += 0.5 * vol
        fluid_sink_volume[crack_f1[c]] += 0.5 * vol
    for n in range(fluid_sink_volume.shape[0]):
        due = fluid_sink_volume[n] + fluid_owed[n]
        paid = min(due, max(fluid_stored[n], 0.0))
        fluid_sink_volume[n] = paid
        fluid_owed[n] = due - paid


@njit(cache=True)
def remove_volumes(net_nodes, volume, no_flow, removal, fluid_e, fluid_V, fluid_Vprev, fluid_bc_kind, fluid_bc_p,
                   fluid_Kw, fluid_p, fluid_s):
    """Take volume[n] (m^2) out of each network node through the flow's own node update (so p and s follow by
    Eqs. 7 and 9, and a held node is refilled by its boundary). no_flow (nf,) holds zeros; removal (nf,) is scratch.
    Returns the boundary volumes (added, removed) (m^2)."""
    losing = np.empty(net_nodes.shape[0], np.int64)
    m = 0
    for k in range(net_nodes.shape[0]):
        n = net_nodes[k]
        if volume[n] == 0.0:
            continue
        # one unit step with no flow, the pore volume unchanged and the removal as a negative injection
        removal[n] = -volume[n]
        fluid_Vprev[n] = fluid_V[n]
        losing[m] = n
        m += 1
    return update_nodes(losing[:m], 1.0, fluid_V, fluid_Vprev, no_flow, removal, fluid_bc_kind, fluid_bc_p, fluid_Kw,
                        fluid_e, fluid_p, fluid_s)
