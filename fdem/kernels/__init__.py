"""Numba kernels: plain @njit functions over NumPy arrays, no I/O, no Python objects.

Each force kernel is race-free under prange: a triangle owns its 3 nodes; joints and contacts write
per-element force slots that a per-node CSR gather sums in a fixed order (bit-for-bit repeatable for
a fixed thread count).
"""
