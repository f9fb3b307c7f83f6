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
from .simulation import Simulation  # noqa: E402
from .results import load_run  # noqa: E402

__version__ = "0.1.0"
__all__ = ["load_scene", "parse_scene", "Simulation", "load_run", "SceneError", "NumericalError"]
