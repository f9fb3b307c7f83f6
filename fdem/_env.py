"""Checks that the interpreter sees a numpy that Debian's compiled dolfinx/scipy/petsc4py accept."""
import sys

NUMPY_MAJOR_REQUIRED = 1


def check_environment(verbose: bool = True) -> None:
    """Raise RuntimeError with a plain explanation when numpy is 2.x (Debian's modules need 1.x)."""
    import numpy

    major = int(numpy.__version__.split(".")[0])
    if major != NUMPY_MAJOR_REQUIRED:
        raise RuntimeError(
            f"fdem: numpy {numpy.__version__} is in use, but Debian's compiled dolfinx, petsc4py and "
            f"scipy need numpy {NUMPY_MAJOR_REQUIRED}.x. Reinstall with the constraints file: "
            f"'{sys.executable} -m pip install -c constraints.txt \"numpy<2\"' (or run 'make setup')."
        )
    if verbose:
        print(f"numpy {numpy.__version__} OK")
