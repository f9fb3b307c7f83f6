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


def numba_cache_dir():
    """The folder of fdem's compiled-kernel cache: NUMBA_CACHE_DIR if set, else the user's cache folder
    ($XDG_CACHE_HOME or ~/.cache, then fdem/numba) when it can be written, else None (Numba's own default: the
    __pycache__ beside the sources). Set before Numba is imported, so the source tree stays clean."""
    import os
    if os.environ.get("NUMBA_CACHE_DIR"):
        return os.environ["NUMBA_CACHE_DIR"]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    path = os.path.join(base, "fdem", "numba")
    try:
        os.makedirs(path, exist_ok=True)
        probe = os.path.join(path, f".probe{os.getpid()}")
        with open(probe, "w"):
            pass
        os.unlink(probe)
    except OSError:
        return None
    os.environ["NUMBA_CACHE_DIR"] = path
    return path


def kernels_compiled():
    """Whether compiled kernels of this fdem source are in the cache (a guess: the contact kernels' index files)."""
    import glob
    import os
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "kernels")
    cache = os.environ.get("NUMBA_CACHE_DIR")
    places = [os.path.join(cache, "kernels_*")] if cache else [os.path.join(here, "__pycache__")]
    src = os.path.getmtime(os.path.join(here, "contact.py"))
    for place in places:
        for f in glob.glob(os.path.join(place, "contact.*.nbi")):
            if os.path.getmtime(f) >= src:
                return True
    return False
