"""continuum_ref: dolfinx (0.5.2) + PETSc reference solvers for the problems fdem solves discretely.

Each solver takes SI inputs and returns plain results (NumPy arrays and floats). Every call that
depends on the dolfinx version lives in `continuum_ref._dolfinx`. This package never imports fdem.
"""


class ContinuumError(ValueError):
    """A bad parameter: the message names it, its value and what was expected."""


class SolverError(RuntimeError):
    """A PETSc solver did not converge; the message gives its converged reason."""
