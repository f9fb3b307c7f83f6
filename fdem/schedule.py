"""Boundary values in time: a constant, a ramp value + rate t, or a table of (time, value) rows, linear between rows.

Units are those of the value per second of simulated time (a pressure rate in Pa/s); nothing here counts steps, so
refining a mesh (a smaller dt) never changes a loading history. A table holds its first value before its first
row and its last value after its last row; two rows at one time make a jump (the later row holds from that time on),
so an injection is shut in by `[t, Q], [t, 0]`. `mean(t0, t1)` is the exact average over [t0, t1], so a rate
integrated step by step (an injected volume, a prescribed displacement) is exact to rounding.
"""
from __future__ import annotations

import numpy as np


class Schedule:
    """value(t) (c,) for t in s: `value + rate * t`, or the piecewise-linear table `times` (k,) s, `values` (k, c)."""

    def __init__(self, value=None, rate=None, table=None):
        if table is not None:
            rows = np.asarray(table, dtype=np.float64)
            self.times, self.values = rows[:, 0].copy(), rows[:, 1:].copy()
            self.value, self.rate = None, None
        else:
            self.times = None
            self.value = np.atleast_1d(np.asarray(value, dtype=np.float64)).copy()
            self.rate = np.zeros_like(self.value) if rate is None else np.broadcast_to(
                np.asarray(rate, dtype=np.float64), self.value.shape).copy()

    @property
    def constant(self):
        return self.times is None and not self.rate.any()

    def at(self, t):
        """The value at time t (s)."""
        if self.times is None:
            return self.value + self.rate * t
        tt = self.times
        if t <= tt[0]:
            return self.values[0].copy() if t < tt[0] else self.values[np.searchsorted(tt, t, side="right") - 1].copy()
        if t >= tt[-1]:
            return self.values[-1].copy()
        i = int(np.searchsorted(tt, t, side="right")) - 1       # tt[i] <= t < tt[i + 1]; the later row of a jump
        w = (t - tt[i]) / (tt[i + 1] - tt[i])
        return self.values[i] + w * (self.values[i + 1] - self.values[i])

    def integral(self, t):
        """The integral of the value from 0 to t (value x s)."""
        if self.times is None:
            return self.value * t + 0.5 * self.rate * t * t
        tt, vv = self.times, self.values
        total = np.zeros(vv.shape[1])
        if t <= 0.0:
            return total
        # before the first row the first value holds (from t = 0)
        if tt[0] > 0.0:
            total += vv[0] * min(t, tt[0])
        for i in range(len(tt) - 1):
            a, b = max(tt[i], 0.0), min(tt[i + 1], t)
            if b <= a:
                continue
            if tt[i + 1] == tt[i]:
                continue
            va = vv[i] + (a - tt[i]) / (tt[i + 1] - tt[i]) * (vv[i + 1] - vv[i])
            vb = vv[i] + (b - tt[i]) / (tt[i + 1] - tt[i]) * (vv[i + 1] - vv[i])
            total += 0.5 * (va + vb) * (b - a)
        if t > tt[-1]:
            total += vv[-1] * (t - max(tt[-1], 0.0))
        return total

    def mean(self, t0, t1):
        """The average value over [t0, t1] (exact for a ramp and a table)."""
        if self.times is None:
            return self.value + self.rate * (0.5 * (t0 + t1))
        return (self.integral(t1) - self.integral(t0)) / (t1 - t0)


def of_bc(bc, n_values):
    """The Schedule of a boundary condition's resolved table: its `schedule` rows, or `value` (+ `pressure_rate` t)."""
    if bc.get("schedule"):
        return Schedule(table=bc["schedule"])
    value = bc["value"]
    value = [value] if np.isscalar(value) else list(value)[:n_values]
    return Schedule(value=value, rate=bc.get("pressure_rate", 0.0) or 0.0)
