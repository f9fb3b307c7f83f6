"""fdem: combined finite-discrete element hydraulic-fracturing simulator (after Yan et al. 2016, Y-flow).

Python API (docs/api.md):
    scene = fdem.load_scene("examples/example2_crack.toml")
    sim = fdem.Simulation(scene)
    sim.run(steps=1000)
    sim.fields()["fluid_pressure"]
"""
from ._env import check_environment, numba_cache_dir

check_environment(verbose=False)
numba_cache_dir()          # before Numba is imported: compiled kernels in the user's cache folder

from .errors import SceneError, NumericalError  # noqa: E402
from .scene import load_scene, parse_scene  # noqa: E402
from .results import load_run  # noqa: E402

__version__ = "0.1.0"
__all__ = ["load_scene", "parse_scene", "Simulation", "load_run", "SceneError", "NumericalError"]

# Simulation (which imports Numba and every kernel: some 0.6 s) is imported when first asked for, so that `fdem info`
# or `fdem run` refuses a bad scene file in a third of a second instead of in one (PEP 562)
_LAZY = {"Simulation": ".simulation"}


def __getattr__(name):
    if name in _LAZY:
        import importlib
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
