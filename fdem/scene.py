"""Scene files (TOML): read, validate and resolve into a plain Scene with every default filled in.

The schema below is the single source of truth: `docs/scene-format.md` is generated from it
(`python -m fdem.scene --doc`), so the documentation cannot drift from the validator.
Every error is a SceneError naming the file, the key, the value and what was expected.
"""
from __future__ import annotations

import copy
import math
import os
import tomllib
from dataclasses import dataclass, field

from .errors import SceneError

REQUIRED = object()

EFFECTS = ("elasticity", "cohesion", "contact", "gravity", "damping", "loads", "fluid_flow", "leak_off", "coupling",
           "matrix_flow")


# --- key specifications -------------------------------------------------------------------------
# (type, default, check, unit, doc). type: float|int|bool|str|point|floats|strs|number_or_auto|strs_or_str
def _pos(v):
    return v > 0


def _nonneg(v):
    return v >= 0


MATERIAL_KEYS = {
    "density": ("float", REQUIRED, (_pos, "a positive number"), "kg/m^3", "mass density rho"),
    "youngs_modulus": ("float", REQUIRED, (_pos, "a positive number"), "Pa", "Young's modulus E"),
    "poisson_ratio": ("float", REQUIRED, (lambda v: -1 < v < 0.5, "a number in (-1, 0.5)"), "-", "Poisson's ratio nu"),
    "damping_ratio": ("float", 0.0, (_nonneg, "a number >= 0"), "-",
                      "viscous material damping as a fraction of the critical value 2 h sqrt(E rho) of each triangle (Munjiza 2004)"),
    "tensile_strength": ("float", 1e6, (_pos, "a positive number"), "Pa", "joint tensile strength ft"),
    "cohesion": ("float", 5e6, (_pos, "a positive number"), "Pa", "joint cohesion c"),
    "friction_angle": ("float", 30.0, (lambda v: 0 <= v < 90, "degrees in [0, 90)"), "deg", "friction angle of the intact material (joint shear strength c + sigma_n tan phi)"),
    "fracture_friction_angle": ("float", 30.0, (lambda v: 0 <= v < 90, "degrees in [0, 90)"), "deg", "friction angle of fractures (contact friction)"),
    "GI": ("float", 10.0, (_pos, "a positive number"), "J/m^2", "mode I fracture energy"),
    "GII": ("float", 50.0, (_pos, "a positive number"), "J/m^2", "mode II fracture energy"),
    "pn": ("float", None, (_pos, "a positive number"), "Pa", "normal contact penalty (default 10 E)"),
    "pt": ("float", None, (_pos, "a positive number"), "Pa/m", "tangential contact penalty (default pn / 10 per metre)"),
    "pf": ("float", None, (_pos, "a positive number"), "Pa", "joint (fracture) penalty (default 10 E)"),
    "breakable": ("bool", True, None, "-", "whether joints inside this material may break"),
    "permeability": ("float", 0.0, (_nonneg, "a number >= 0"), "m^2",
                     "intrinsic permeability k of the rock matrix; above 0 the material is permeable and poroelastic "
                     "(the 'matrix_flow' effect, Darcy flow with fluid.viscosity; docs/physics.md, Permeable matrix)"),
    "biot_coefficient": ("float", 1.0, (lambda v: 0 <= v <= 1, "a number in [0, 1]"), "-",
                         "Biot coefficient alpha of a permeable material: total stress = CST stress - alpha (p - p0) I"),
    "biot_modulus": ("float", None, (_pos, "a positive number"), "Pa",
                     "Biot modulus M of a permeable material (required there): 1/M = phi / K_f + (alpha - phi) / K_s"),
}

SECTIONS = {
    "scene": {
        "name": ("str", "scene", None, "-", "a name for the run"),
        "description": ("str", "", None, "-", "free text"),
    },
    "geometry": {
        "mesh_size": ("float", None, (_pos, "a positive length"), "m", "target edge length (required unless mesh_file is given)"),
        "mesh_file": ("str", "", None, "-", "a gmsh .msh file read through meshio, relative to the scene file (replaces shapes)"),
        "grading": ("float", 0.5, (lambda v: 0 < v <= 1, "a number in (0, 1]"), "-",
                    "how fast the element size grows away from a refined hole, crack or shape (size change per unit distance)"),
        "structured": ("bool", False, None, "-", "structured right-triangle mesh (one rectangle, no holes; cracks on grid lines)"),
        "grid": ("floats", None, (lambda v: len(v) == 2 and all(x >= 1 and x == int(x) for x in v), "two positive integers [nx, ny]"), "-",
                 "cells along x and y of a structured mesh (default: from mesh_size)"),
        "rectangles": ("tables", [], None, "-", "rectangles: {name, corner = [x, y], size = [w, h], material}"),
        "polygons": ("tables", [], None, "-", "polygons: {name, points = [[x, y], ...], material}"),
        "mesh_algorithm": ("str", "frontal-delaunay", (lambda v: v in ("frontal-delaunay", "delaunay", "meshadapt"),
                                                        "'frontal-delaunay', 'delaunay' or 'meshadapt'"), "-",
                           "gmsh's 2D algorithm. Fractures run along mesh edges: 'frontal-delaunay' (the best shapes) lays lattices whose rows steer them (Example 4: by 15-20 deg); use 'delaunay', whose edges point every way, where a fracture's path is the result (docs/examples.md)"),
        "node_jitter": ("float", 0.0, (lambda v: 0 <= v <= 0.4, "a number in [0, 0.4]"), "-",
                        "move each vertex off the boundaries, holes, cracks and material interfaces by a random offset up to this fraction of its mean edge length (a move that would leave an angle below 15 deg is undone): breaks up the straight chains of edges of gmsh's near-regular patches, along which fractures (which run on edges) can be steered; it costs stable step (the smaller angles), and on Example 4 it did not straighten the paths (docs/examples.md)"),
        "jitter_seed": ("int", 0, (lambda v: v >= 0, "an integer >= 0"), "-", "seed of node_jitter's random offsets (the same seed, the same mesh)"),
        "holes": ("tables", [], None, "-", "circular holes / boreholes: {name, center = [x, y], radius, mesh_size}"),
        "cracks": ("tables", [], None, "-", "pre-set cracks as line segments: {name, start = [x, y], end = [x, y]}"),
        "refine": ("tables", [], None, "-",
                   "size-only refinement discs: {name, center = [x, y], radius, mesh_size}: the mesh is mesh_size inside "
                   "the disc and grows outside it with `grading`; no mesh line is laid on the disc's rim, so fractures are "
                   "not steered by it (e.g. a fine mesh where a fracture's path is judged, docs/examples.md)"),
    },
    "model": {
        "plane": ("str", "strain", (lambda v: v in ("strain", "stress"), "'strain' or 'stress'"), "-", "plane condition"),
        "rigid": ("bool", False, None, "-", "rigid solid: no solid mechanics at all (seepage-only scenes)"),
        "continuous": ("bool", False, None, "-",
                       "triangles share their vertices' nodes: plain continuous CST finite elements, no joints, so no "
                       "fracture, contact or fluid (a reference, e.g. the wave speed without joints)"),
        "joints": ("strs_or_str", "everywhere", None, "-",
                   "where joints may break: 'everywhere', 'nowhere', or a list of material region names"),
        "gravity": ("point", [0.0, 0.0], None, "m/s^2", "body acceleration of the solid"),
        "global_damping": ("float", 0.0, (_nonneg, "a number >= 0"), "1/s",
                           "mass-proportional global damping c: a force -c m v on every node (quasi-static loading); 0 = off"),
        "local_damping": ("float", 0.0, (lambda v: 0.0 <= v < 1.0, "a number in [0, 1)"), "-",
                          "Cundall's local damping alpha: a force -alpha |f| sign(v) on each free component of every "
                          "node, f its unbalanced force (quasi-static loading without a viscous drag on steady "
                          "motion); 0 = off"),
    },
    "fluid": {
        "bulk_modulus": ("float", 2.2e9, (_pos, "a positive number"), "Pa", "fluid bulk modulus Kw"),
        "viscosity": ("float", 1e-3, (_pos, "a positive number"), "Pa s", "dynamic viscosity mu"),
        "density": ("float", 1000.0, (_pos, "a positive number"), "kg/m^3", "fluid density rho_w"),
        "gravity": ("float", 0.0, (_nonneg, "a number >= 0"), "m/s^2", "gravity acting on the fluid, along -y"),
        "a0": ("float", 5e-5, (_pos, "a positive number"), "m", "initial hydraulic aperture a0"),
        "ares": ("float", 2.5e-5, (_pos, "a positive number"), "m", "minimum (residual) aperture"),
        "amax": ("float", 1e-2, (_pos, "a positive number"), "m", "maximum aperture"),
        "aperture": ("str", "mechanical", (lambda v: v in ("mechanical", "fixed"), "'mechanical' or 'fixed'"), "-",
                     "'fixed' keeps a = a0 (Examples 1 and 2); 'mechanical' uses a = a0 + u_n bounded to [ares, amax]"),
        "flow_paths": ("str", "cracks", (lambda v: v in ("cracks", "all_edges"), "'cracks' or 'all_edges'"), "-",
                       "'all_edges' makes every internal mesh edge a crack element (a jointed medium, Example 1)"),
        "scheme": ("str", "explicit", (lambda v: v in ("explicit", "implicit", "auto", "steady"), "'explicit', 'implicit', 'auto' or 'steady'"), "-",
                   "'explicit': the paper's scheme (Eqs. 7, 9), sub-cycled inside a solid step; 'implicit': one backward-Euler "
                   "network solve per step, no fluid step limit (docs/physics.md); 'auto': explicit, or, in a solid step that "
                   "would need more than 20 fluid sub-steps, one implicit solve (deforming scenes); 'steady': a direct steady "
                   "network solve (rigid scenes)"),
        "initial_saturation": ("float", 0.0, (lambda v: 0 <= v <= 1, "a number in [0, 1]"), "-",
                               "saturation of the network's crack elements at the start (1: filled at p = 0, as Example 2 assumes)"),
        "initial_pressure": ("float", 0.0, (_nonneg, "a number >= 0"), "Pa",
                             "pressure of the fluid in the network at the start (with initial_saturation = 1): e.g. the "
                             "confining stress, so that a seed crack starts open to it, in equilibrium (docs/propagation.md)"),
        "subcycles": ("int", 0, (lambda v: 0 <= v <= 10 ** 6, "an integer in [0, 1000000]"), "-", "fluid sub-steps per solid step; 0 = chosen from the stable steps"),
        "leak_off": ("float", 0.0, (_nonneg, "a number >= 0"), "m/s^0.5",
                     "Carter leak-off coefficient C_L: each face of a wetted crack element loses C_L / sqrt(t - t0) "
                     "(m/s) into the rock, t0 when it was wetted (the 'leak_off' effect, docs/physics.md); 0 = none"),
        "spurt": ("float", 0.0, (_nonneg, "a number >= 0"), "m",
                  "spurt loss S_p: the volume per unit face area a crack element's faces lose at once when wetted"),
        "enter_joints": ("str", "broken", (lambda v: v in ("broken", "softening"), "'broken' or 'softening'"), "-",
                         "when a joint becomes a crack element for the fluid: 'broken' (D = 1, Yan et al. 2016) or "
                         "'softening' (past its peak, D > 0: the fluid fills the cohesive zone, as cohesive-zone "
                         "hydraulic-fracture models do; docs/propagation.md)"),
    },
    "in_situ_stress": {
        "sxx": ("float", 0.0, None, "Pa", "initial stress xx (tension positive)"),
        "syy": ("float", 0.0, None, "Pa", "initial stress yy"),
        "sxy": ("float", 0.0, None, "Pa", "initial stress xy"),
        "pore_pressure": ("float", 0.0, None, "Pa",
                          "initial pore pressure p0 of a permeable matrix (the in-situ stresses are total stresses: "
                          "the pore pressure loads the triangles by alpha (p - p0))"),
    },
    "time": {
        "dt": ("number_or_auto", "auto", None, "s", "time step, or 'auto' (safety x the stable step)"),
        "safety": ("float", 0.5, (lambda v: 0 < v <= 1, "a number in (0, 1]"), "-", "safety factor on the stable step"),
        "steps": ("int", None, (_pos, "a positive integer"), "-", "number of steps (or give end_time)"),
        "end_time": ("float", None, (_pos, "a positive number"), "s", "end time (or give steps)"),
        "mode": ("str", "dynamic", (lambda v: v in ("dynamic", "quasi_static"), "'dynamic' or 'quasi_static'"), "-",
                 "'quasi_static': dynamic relaxation to equilibrium (scaled masses, kinetic damping); time is then a pseudo-time"),
        "equilibrium_tol": ("float", 1e-6, (_pos, "a positive number"), "-",
                            "quasi_static: stop when the largest free nodal force is below this fraction of the largest load"),
        "check_dt": ("bool", True, None, "-", "refuse a dt above the stable step; false runs it and lets the guards catch trouble"),
        "stop_at_steady": ("float", 0.0, (_nonneg, "a number >= 0"), "-",
                           "stop early when |inflow - outflow| / inflow falls below this (0 = never)"),
    },
    "output": {
        "interval": ("int", None, (_nonneg, "an integer >= 0"), "steps",
                     "steps between VTU frames and history rows (0 = none by steps; default 100, or 0 when "
                     "time_interval or times is given)"),
        "time_interval": ("float", 0.0, (_nonneg, "a number >= 0"), "s",
                          "simulated time between frames and history rows (the first step at or past each multiple); 0 = none"),
        "times": ("floats_or_empty", [], None, "s", "simulated times at which to write a frame and a history row (the first step at or past each)"),
        "fields": ("strs", ["displacement", "velocity", "stress", "joint_damage", "crack_aperture", "fluid_pressure",
                            "fluid_saturation"], None, "-",
                   "optional arrays of the VTU files, by the names of the files and of Simulation.fields() (units and "
                   "meanings in each run's fields.json, docs/runs.md); displacement, fluid_pressure, material and the "
                   "network flags are always written"),
        "probes": ("tables", [], None, "-", "probe points: {name, point = [x, y]}: fluid pressure at the nearest fluid node (pore pressure at the nearest vertex of a permeable matrix)"),
        "pictures": ("bool", True, None, "-", "draw PNG pictures at the end"),
        "compression": ("str", "zlib", (lambda v: v in ("zlib", "none"), "'zlib' or 'none'"), "-",
                        "how the VTU frames' arrays are stored: 'zlib' (compressed) or 'none' (larger files, the fastest "
                        "to write); ParaView and meshio read both (docs/performance.md, \"Writing frames\")"),
        "compression_level": ("int", 1, (lambda v: 1 <= v <= 9, "an integer in [1, 9]"), "-",
                              "zlib's level for the frames: 1 the fastest to write (the default), 9 the smallest files "
                              "(docs/performance.md, \"Writing frames\")"),
        "checkpoint_interval": ("int", 0, (lambda v: 0 <= v <= 2**53, "an integer >= 0"), "steps",
                                "steps between checkpoints (the whole state, for `fdem resume`; docs/runs.md); 0 = none by steps"),
        "checkpoint_time_interval": ("float", 0.0, (_nonneg, "a number >= 0"), "s",
                                     "simulated time between checkpoints; 0 = none by time (either interval, or both, may be set)"),
        "checkpoint_keep": ("int", 3, (lambda v: 1 <= v <= 1000, "an integer in [1, 1000]"), "-",
                            "how many of the newest checkpoints a run folder keeps"),
    },
}

LIST_SECTIONS = {
    "boundaries": {
        "name": ("str", REQUIRED, None, "-", "boundary name, used by boundary conditions"),
        "box": ("floats", REQUIRED, None, "m", "[xmin, ymin, xmax, ymax]: the boundary edges with both ends inside"),
    },
    "mechanical_bc": {
        "boundary": ("str", REQUIRED, None, "-", "a boundary name (geometry, hole, crack or [[boundaries]])"),
        "type": ("str", REQUIRED, (lambda v: v in ("fixed", "velocity", "traction", "pressure", "plate"),
                                   "'fixed', 'velocity', 'traction', 'pressure' or 'plate'"), "-",
                 "kind of condition; 'plate' makes the boundary a rigid, frictionless plate: its nodes keep one common "
                 "velocity in the listed components, and the loads on them (a traction on the same boundary is the "
                 "plate's total force) act on the plate as a whole (Mandel's problem, docs/physics.md)"),
        "value": ("floats", [0.0, 0.0], None, "m/s, Pa", "velocity [vx, vy], traction [tx, ty], or pressure [p] (compression positive, along -n)"),
        "components": ("strs", ["x", "y"], None, "-", "which components a 'fixed', 'velocity' or 'plate' condition holds"),
        "pressure_rate": ("float", None, None, "Pa/s", "for 'pressure': p = value + pressure_rate x t, t in s of simulated time (a ramp; default 0)"),
        "schedule": ("rows", [], None, "s, then the value's units",
                     "a table of rows [t, value...] ([t, p] for 'pressure', [t, vx, vy] for 'velocity', [t, tx, ty] for "
                     "'traction'), linear between rows, the first value before the first row and the last after the last; "
                     "two rows at one time make a jump; replaces value (docs/scene-format.md, Schedules)"),
        "rate": ("float", None, None, "-", "no longer accepted: it was per step; write pressure_rate in Pa/s"),
    },
    "initial_velocity": {
        "material": ("str", REQUIRED, None, "-", "the material whose triangles start moving"),
        "value": ("point", REQUIRED, None, "m/s", "[vx, vy]"),
    },
    "hydraulic_bc": {
        "boundary": ("str", REQUIRED, None, "-", "a boundary name"),
        "type": ("str", REQUIRED, (lambda v: v in ("pressure", "ramp", "hydrostatic", "injection", "seepage", "wellbore"),
                                   "'pressure', 'ramp', 'hydrostatic', 'injection', 'seepage' or 'wellbore'"), "-",
                 "kind of condition; 'wellbore' (on a hole) makes the borehole one fluid-filled volume: every crack that "
                 "reaches its wall draws from it, its pressure acts on the wall and it stores fluid by its volume and Kw "
                 "(wellbore storage, docs/physics.md); the injection rate goes into it"),
        "value": ("float", 0.0, None, "Pa", "pressure (pressure), start pressure (ramp), the well's initial pressure (wellbore)"),
        "rate": ("float", None, None, "m^2/s", "for 'injection' and 'wellbore': the total injection rate Q0 (per m of thickness; default 0)"),
        "well_volume": ("float", None, (_pos, "a positive volume per m of thickness in m^2"), "m^2",
                        "for 'wellbore': the fluid volume the well holds per m of thickness (default: the hole's area pi r^2; "
                        "larger for the surface lines and casing an injection system adds to the storage)"),
        "pressure_rate": ("float", None, None, "Pa/s", "for 'ramp': p = value + pressure_rate x t, t in s of simulated time (default 0)"),
        "schedule": ("rows", [], None, "s, then Pa or m^2/s",
                     "a table of rows [t, p] ('pressure', 'ramp') or [t, Q] ('injection'), linear between rows, the first "
                     "value before the first row and the last after the last; two rows at one time make a jump, so "
                     "[[0, Q], [t1, Q], [t1, 0]] shuts in at t1 ('wellbore' too); replaces value, rate and pressure_rate"),
        "level": ("float", 0.0, None, "m", "water level for 'hydrostatic': p = rho_w g (level - y) below it, a seepage face above"),
    },
}

_POS_LENGTH = (_pos, "a positive length in m")
def _name(meaning):
    return ("str", REQUIRED, None, "-", "a unique name; " + meaning)


_MESH_SIZE = ("float", None, _POS_LENGTH, "m", "element edge length on and near this item (default: geometry.mesh_size)")
TABLE_KEYS = {
    ("geometry", "rectangles"): {
        "name": _name("its edges are the boundaries NAME.left, NAME.right, NAME.bottom, NAME.top (a lone shape's also left, right, bottom, top)"),
        "corner": ("point", REQUIRED, None, "m", "lower-left corner [x, y]"),
        "size": ("point", REQUIRED, None, "m", "width and height [w, h]"),
        "material": ("str", REQUIRED, None, "-", "the name of a [materials.NAME] table"),
        "mesh_size": _MESH_SIZE},
    ("geometry", "polygons"): {
        "name": _name("its edges are the boundaries NAME.edge0, NAME.edge1, ... (edge i from point i to point i + 1)"),
        "points": ("points", REQUIRED, None, "m", "vertices [[x, y], ...] in order, a simple polygon (the last joins the first)"),
        "material": ("str", REQUIRED, None, "-", "the name of a [materials.NAME] table"),
        "mesh_size": _MESH_SIZE},
    ("geometry", "holes"): {
        "name": _name("the boundary name of the hole's wall (for a pressure or an injection in a borehole)"),
        "center": ("point", REQUIRED, None, "m", "centre [x, y], inside the shapes"),
        "radius": ("float", REQUIRED, None, "m", "radius (a borehole's wall is the boundary named by `name`)"),
        "mesh_size": _MESH_SIZE},
    ("geometry", "cracks"): {
        "name": _name("the boundary name of the crack's faces (a crack-mouth injection, a pressure on the faces)"),
        "start": ("point", REQUIRED, None, "m", "one end [x, y]"),
        "end": ("point", REQUIRED, None, "m", "the other end [x, y]; the segment becomes joints that start broken "
                                               "(a pre-set or natural fracture)"),
        "broken": ("bool", True, None, "-",
                   "true: the segment's joints start broken; false: a weak plane, whose joints start intact and may "
                   "break whatever the materials' `breakable` says, with the strength of the material on one side "
                   "(a fracture confined to a plane, as planar hydraulic-fracture benchmarks assume; docs/propagation.md)"),
        "mesh_size": _MESH_SIZE},
    ("geometry", "refine"): {
        "name": _name("a label (a refine disc lays no boundary)"),
        "center": ("point", REQUIRED, None, "m", "centre [x, y], inside the shapes"),
        "radius": ("float", REQUIRED, None, "m", "radius of the disc meshed at mesh_size"),
        "mesh_size": ("float", REQUIRED, _POS_LENGTH, "m", "element edge length inside the disc (grows outside it with "
                                                            "geometry.grading)")},
    ("output", "probes"): {
        "name": ("str", REQUIRED, None, "-", "a unique name; the history column is p_NAME [Pa]"),
        "point": ("point", REQUIRED, None, "m", "[x, y]; the probe reads the fluid pressure at the nearest fluid node, or the pore pressure at the nearest vertex of a permeable matrix")},
}

# Limits that keep every accepted scene runnable (docs/runs.md, "What a scene may hold"): numbers within the
# floating-point range the kernels' products stay finite in, coordinates within 10,000 km, and table lengths a
# scene file (not a mesh file) is for; past them a run would overflow, lose precision or mesh for hours.
MAX_MAGNITUDE = 1e30          # |v| of any number; squares and products of two stay below the float64 limit 1.8e308
MIN_MAGNITUDE = 1e-30         # the smallest non-zero |v| (a density or modulus below makes dt or energies degenerate)
MAX_INT = 2 ** 53             # the largest integer (exact in float64, within int64)
MAX_COORDINATE = 1e7          # m
MAX_FILE_BYTES = 16 * 2 ** 20
MAX_ITEMS = {"geometry.cracks": 20000, "geometry.holes": 10000, "geometry.polygons": 10000, "geometry.rectangles": 10000,
             "geometry.refine": 1000, "output.probes": 1000, "boundaries": 1000, "mechanical_bc": 1000,
             "hydraulic_bc": 1000, "initial_velocity": 1000}
MAX_POLYGON_POINTS = 5000

TOP_KEYS = set(SECTIONS) | set(LIST_SECTIONS) | {"materials", "effects"}


@dataclass
class Scene:
    """A validated scene: `data` is the resolved dict (every default filled), `path` the file it came from."""
    path: str
    data: dict
    effects: list = field(default_factory=list)
    effects_inferred: bool = True
    raw: dict = None          # the scene as written (before defaults), from which with_changes() re-validates

    def with_changes(self, changes: dict) -> "Scene":
        """A new Scene with `changes` applied to the scene as written and validated again, as a file would be:
        keys are dotted paths, list items by index, e.g. {"fluid.viscosity": 1e-3, "materials.rock.GI": 20.0,
        "hydraulic_bc[0].rate": 2e-3}; a value of None removes the key (its default applies). Derived defaults
        follow (pn = 10 E when E changes and pn was not written). Raises SceneError naming the key."""
        raw = copy.deepcopy(self.raw if self.raw is not None else self.data)
        for path, value in changes.items():
            _set_path(raw, path, value, self.path)
        return parse_scene(raw, self.path)

    @property
    def base_dir(self):
        return os.path.dirname(os.path.abspath(self.path))

    def __getitem__(self, key):
        return self.data[key]

    def to_toml(self) -> str:
        return dump_toml(self.data)


# --- type checking --------------------------------------------------------------------------------
def _is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_type(file, key, v, typ):
    ok = {
        "float": _is_num(v),
        "int": isinstance(v, int) and not isinstance(v, bool),
        "bool": isinstance(v, bool),
        "str": isinstance(v, str),
        "point": isinstance(v, list) and len(v) == 2 and all(_is_num(x) for x in v),
        "points": isinstance(v, list) and len(v) >= 3 and all(isinstance(p, list) and len(p) == 2 and all(_is_num(x) for x in p) for p in v),
        "floats": isinstance(v, list) and len(v) >= 1 and all(_is_num(x) for x in v),
        "strs": isinstance(v, list) and all(isinstance(x, str) for x in v),
        "strs_or_str": isinstance(v, str) or (isinstance(v, list) and all(isinstance(x, str) for x in v)),
        "number_or_auto": v == "auto" or (_is_num(v) and v > 0),
        "rows": isinstance(v, list) and all(isinstance(r, list) and len(r) >= 2 and all(_is_num(x) for x in r) for r in v),
        "floats_or_empty": isinstance(v, list) and all(_is_num(x) for x in v),
        "tables": isinstance(v, list) and all(isinstance(x, dict) for x in v),
    }[typ]
    if not ok:
        expected = {
            "float": "a finite number", "int": "an integer", "bool": "true or false", "str": "a string",
            "point": "a pair of numbers [x, y]", "points": "a list of at least 3 points [[x, y], ...]",
            "floats": "a list of numbers", "strs": "a list of strings", "strs_or_str": "a string or a list of strings",
            "number_or_auto": "a positive number or \"auto\"", "tables": "an array of tables",
            "rows": "a list of rows [t, value...] of numbers", "floats_or_empty": "a list of numbers",
        }[typ]
        raise SceneError(file, key, v, expected)
    if typ == "rows":
        return [[float(x) for x in r] for r in v]
    return float(v) if typ == "float" else ([float(x) for x in v] if typ in ("point", "floats", "floats_or_empty") else v)


def _resolve_table(file, prefix, given, spec):
    if not isinstance(given, dict):
        raise SceneError(file, prefix, given, "a table")
    out = {}
    for k in given:
        if k not in spec:
            raise SceneError(file, f"{prefix}.{k}", given[k], f"one of the known keys {sorted(spec)}")
    for k, s in spec.items():
        typ, default = s[0], s[1]
        if k in given:
            v = _check_type(file, f"{prefix}.{k}", given[k], typ)
            if len(s) > 2 and s[2] is not None and v is not None:
                check, expected = s[2]
                if not check(v):
                    raise SceneError(file, f"{prefix}.{k}", given[k], expected)
            out[k] = v
        elif default is REQUIRED:
            raise SceneError(file, f"{prefix}.{k}", None, "this key (it is required)")
        else:
            out[k] = copy.deepcopy(default)
    return out


# --- the validator ----------------------------------------------------------------------------------
def load_scene(path) -> Scene:
    """Read and validate a TOML scene file; raise SceneError on any problem."""
    path = str(path)
    if not os.path.isfile(path):
        raise SceneError(path, "<file>", path, "an existing scene file")
    try:
        size = os.path.getsize(path)
        if size > MAX_FILE_BYTES:
            raise SceneError(path, "<file>", f"{size} bytes", f"a scene file of at most {MAX_FILE_BYTES // 2 ** 20} MiB "
                             f"(give large geometry as geometry.mesh_file)")
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise SceneError(path, "<file>", path, f"a readable scene file ({e.strerror})")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[:e.start].count(b"\n") + 1
        raise SceneError(path, "<encoding>", None, message=f"{path}: not UTF-8 text (byte {data[e.start]:#04x} at line "
                         f"{line}); TOML files are UTF-8: save it as UTF-8")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(path, "<toml>", None, message=f"{path}: not valid TOML: {e}")
    except RecursionError:
        raise SceneError(path, "<toml>", None, message=f"{path}: arrays or tables nested too deeply to be a scene")
    return parse_scene(raw, path)


def _set_path(raw, path, value, file):
    """Set raw[a][b][i]... = value for the dotted path 'a.b[i]...', making tables on the way; None deletes."""
    import re
    parts = []
    for name in path.split("."):
        m = re.fullmatch(r"([^\[\]]+)((?:\[\d+\])*)", name)
        if not m:
            raise SceneError(file, path, value, "a dotted key path such as fluid.viscosity or hydraulic_bc[0].rate")
        parts.append(m.group(1))
        parts += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    d = raw
    for k, nxt in zip(parts[:-1], parts[1:]):
        if isinstance(k, int):
            if not isinstance(d, list) or k >= len(d):
                raise SceneError(file, path, value, f"an existing list item (index {k})")
            d = d[k]
        else:
            if not isinstance(d, dict):
                raise SceneError(file, path, value, f"a table at '{k}'")
            d = d.setdefault(k, [] if isinstance(nxt, int) else {})
    last = parts[-1]
    if isinstance(last, int):
        if not isinstance(d, list) or last >= len(d):
            raise SceneError(file, path, value, f"an existing list item (index {last})")
        d[last] = value
    elif value is None:
        d.pop(last, None)
    else:
        d[last] = value


def _check_count(file, key, items):
    if isinstance(items, list) and key in MAX_ITEMS and len(items) > MAX_ITEMS[key]:
        raise SceneError(file, key, f"<{len(items)} entries>", f"at most {MAX_ITEMS[key]} entries (a scene file is for "
                         f"geometry a person writes; give a larger geometry as geometry.mesh_file)")


def _check_magnitudes(file, v, key=""):
    """Every number in the raw scene within [MIN_MAGNITUDE, MAX_MAGNITUDE] in size (or 0), every integer <= MAX_INT."""
    stack = [(key, v)]
    while stack:
        k, x = stack.pop()
        if isinstance(x, dict):
            stack += [(f"{k}.{kk}" if k else str(kk), xx) for kk, xx in x.items()]
        elif isinstance(x, list):
            stack += [(f"{k}[{i}]", xx) for i, xx in enumerate(x)]
        elif isinstance(x, bool):
            continue
        elif isinstance(x, int):
            if abs(x) > MAX_INT:
                raise SceneError(file, k, x, f"an integer of at most {MAX_INT} in size")
        elif isinstance(x, float):
            if math.isfinite(x) and (abs(x) > MAX_MAGNITUDE or 0 < abs(x) < MIN_MAGNITUDE):
                raise SceneError(file, k, x, f"a number between {MIN_MAGNITUDE:g} and {MAX_MAGNITUDE:g} in size (or 0): "
                                 f"beyond that the products in the kernels overflow or vanish (SI units: Pa, m, kg/m^3, s)")


def parse_scene(raw: dict, path="<scene>") -> Scene:
    """Validate a scene given as a dict (as tomllib returns it); `path` is used in messages and for relative files."""
    file = path
    if not isinstance(raw, dict):
        raise SceneError(file, "<scene>", type(raw).__name__, "a table of sections")
    _check_magnitudes(file, raw)
    for k in raw:
        if k not in TOP_KEYS:
            raise SceneError(file, k, raw[k], f"one of the known sections {sorted(TOP_KEYS)}")
    data = {}
    for sec, spec in SECTIONS.items():
        data[sec] = _resolve_table(file, sec, raw.get(sec, {}), spec)
    for sec, spec in LIST_SECTIONS.items():
        items = raw.get(sec, [])
        if not isinstance(items, list):
            raise SceneError(file, sec, items, f"an array of tables [[{sec}]]")
        data[sec] = [_resolve_table(file, f"{sec}[{i}]", it, spec) for i, it in enumerate(items)]
    for sec in LIST_SECTIONS:
        _check_count(file, sec, raw.get(sec, []))
    for (sec, key), spec in TABLE_KEYS.items():
        _check_count(file, f"{sec}.{key}", data[sec][key])
        data[sec][key] = [_resolve_table(file, f"{sec}.{key}[{i}]", it, spec) for i, it in enumerate(data[sec][key])]

    # materials
    mats_raw = raw.get("materials", {})
    if not isinstance(mats_raw, dict):
        raise SceneError(file, "materials", mats_raw, "a table of material tables [materials.NAME]")
    data["materials"] = {}
    for name, m in mats_raw.items():
        mat = _resolve_table(file, f"materials.{name}", m, MATERIAL_KEYS)
        E = mat["youngs_modulus"]
        for k, factor in (("pn", 10.0), ("pf", 10.0)):
            if mat[k] is None:
                mat[k] = factor * E
        if mat["pt"] is None:
            mat["pt"] = mat["pn"] / 10.0
        data["materials"][name] = mat

    _check_semantics(file, raw, data)
    effects, inferred = _effects(file, raw, data)
    data["effects"] = effects
    return Scene(path=path, data=data, effects=effects, effects_inferred=inferred, raw=copy.deepcopy(raw))


def _check_semantics(file, raw, data):
    g, t, fl = data["geometry"], data["time"], data["fluid"]
    shapes = g["rectangles"] + g["polygons"]
    if g["mesh_file"]:
        mf = g["mesh_file"] if os.path.isabs(g["mesh_file"]) else os.path.join(os.path.dirname(os.path.abspath(file)), g["mesh_file"])
        if not os.path.isfile(mf):
            raise SceneError(file, "geometry.mesh_file", g["mesh_file"], f"an existing mesh file (looked for {mf})")
        if not data["materials"]:
            raise SceneError(file, "materials", {}, "at least one [materials.NAME] table")
    else:
        if not shapes:
            raise SceneError(file, "geometry.rectangles", [], "at least one rectangle or polygon (or geometry.mesh_file)")
        if g["mesh_size"] is None:
            raise SceneError(file, "geometry.mesh_size", None, "a positive length in m (required when shapes are meshed)")
    for i, s in enumerate(shapes):
        kind = "rectangles" if i < len(g["rectangles"]) else "polygons"
        j = i if kind == "rectangles" else i - len(g["rectangles"])
        if s["material"] not in data["materials"]:
            raise SceneError(file, f"geometry.{kind}[{j}].material", s["material"],
                             f"a material defined under [materials] (have {sorted(data['materials'])})")
        if kind == "rectangles" and (s["size"][0] <= 0 or s["size"][1] <= 0):
            raise SceneError(file, f"geometry.rectangles[{j}].size", s["size"], "positive width and height")
    bbox = _shapes_bbox(shapes)
    for i, h in enumerate(g["holes"]):
        if h["radius"] <= 0:
            raise SceneError(file, f"geometry.holes[{i}].radius", h["radius"], "a positive radius")
        if bbox and not _inside_bbox(h["center"], bbox):
            raise SceneError(file, f"geometry.holes[{i}].center", h["center"], f"a point inside the domain {bbox}")
    for i, c in enumerate(g["cracks"]):
        if c["start"] == c["end"]:
            raise SceneError(file, f"geometry.cracks[{i}]", c["start"], "a segment of non-zero length")
        for end in ("start", "end"):
            if bbox and not _inside_bbox(c[end], bbox, tol=1e-9):
                raise SceneError(file, f"geometry.cracks[{i}].{end}", c[end], f"a point inside the domain {bbox}")
    for i, z in enumerate(g["refine"]):
        for key in ("radius", "mesh_size"):
            if not z[key] > 0:
                raise SceneError(file, f"geometry.refine[{i}].{key}", z[key], "a positive length in m")
        if bbox and not _inside_bbox(z["center"], bbox):
            raise SceneError(file, f"geometry.refine[{i}].center", z["center"], f"a point inside the domain {bbox}")
        if g["mesh_file"] or g["structured"]:
            raise SceneError(file, f"geometry.refine[{i}]", z["name"], "no refine disc with mesh_file or structured "
                             "(the refinement is gmsh's size field)")
    if g["structured"]:
        if len(g["rectangles"]) != 1 or g["polygons"] or g["holes"]:
            raise SceneError(file, "geometry.structured", True, "exactly one rectangle and no holes or polygons")
    _check_geometry(file, g, data)

    # materials named in model.joints
    j = data["model"]["joints"]
    if isinstance(j, str):
        if j not in ("everywhere", "nowhere"):
            raise SceneError(file, "model.joints", j, "'everywhere', 'nowhere' or a list of material names")
    else:
        for name in j:
            if name not in data["materials"]:
                raise SceneError(file, "model.joints", name, f"material names from [materials] (have {sorted(data['materials'])})")

    if "fluid" in raw:
        if fl["ares"] > fl["a0"]:
            raise SceneError(file, "fluid.ares", fl["ares"], f"a value <= a0 = {fl['a0']}")
        if fl["amax"] < fl["a0"]:
            raise SceneError(file, "fluid.amax", fl["amax"], f"a value >= a0 = {fl['a0']}")
        if fl["initial_pressure"] > 0 and fl["initial_saturation"] != 1.0:
            raise SceneError(file, "fluid.initial_pressure", fl["initial_pressure"],
                             f"0 unless fluid.initial_saturation = 1 (it is {fl['initial_saturation']}): only a full node holds a pressure")
        if fl["scheme"] == "steady" and not data["model"]["rigid"]:
            raise SceneError(file, "fluid.scheme", "steady", "'explicit' unless model.rigid = true (the steady solve has no solid)")
        if fl["scheme"] == "auto" and data["model"]["rigid"]:
            raise SceneError(file, "fluid.scheme", "auto", "'explicit' or 'implicit' with model.rigid = true ('auto' "
                             "chooses per solid step between sub-cycles and one implicit solve; a rigid scene has no "
                             "solid step)")
        if fl["scheme"] == "auto" and fl["subcycles"]:
            raise SceneError(file, "fluid.subcycles", fl["subcycles"], "0 with fluid.scheme = 'auto' (it chooses the "
                             "sub-steps, or an implicit solve, itself)")
    if t["steps"] is None and t["end_time"] is None:
        raise SceneError(file, "time.steps", None, "time.steps or time.end_time")
    if t["steps"] is not None and t["end_time"] is not None:
        raise SceneError(file, "time.end_time", t["end_time"], "only one of time.steps and time.end_time")

    _check_rates_and_schedules(file, raw, data)
    renamed = {"damage": "joint_damage", "aperture": "crack_aperture", "pressure": "fluid_pressure",
               "saturation": "fluid_saturation"}
    known = ("displacement", "velocity", "stress", "joint_damage", "crack_aperture", "fluid_pressure", "fluid_saturation")
    for f in data["output"]["fields"]:
        if f in renamed:
            raise SceneError(file, "output.fields", f, f"'{renamed[f]}' (the files, the scene and the API now share one "
                             f"set of names)")
        if f not in known:
            raise SceneError(file, "output.fields", f, f"names from {list(known)}")
    out = data["output"]
    if out["interval"] is None:
        out["interval"] = 0 if (out["time_interval"] > 0 or out["times"]) else 100
    if out["interval"] == 0 and not (out["time_interval"] > 0 or out["times"]):
        raise SceneError(file, "output.interval", 0, "a positive number of steps, unless output.time_interval or output.times is given")
    if any(b < a for a, b in zip(out["times"], out["times"][1:])) or any(x < 0 for x in out["times"]):
        raise SceneError(file, "output.times", out["times"], "times >= 0 in increasing order")

    names = {b["name"] for b in data["boundaries"]} | _geometry_boundary_names(data)
    for sec in ("mechanical_bc", "hydraulic_bc"):
        for i, bc in enumerate(data[sec]):
            if names is not None and bc["boundary"] not in names and not g["mesh_file"]:
                raise SceneError(file, f"{sec}[{i}].boundary", bc["boundary"], f"a known boundary name (have {sorted(names)})")
            if sec == "mechanical_bc":
                need = {"fixed": None, "velocity": 2, "traction": 2, "pressure": 1, "plate": None}[bc["type"]]
                if need and not bc["schedule"] and len(bc["value"]) != need:
                    raise SceneError(file, f"{sec}[{i}].value", bc["value"], f"{need} number(s) for type '{bc['type']}'")
                for c in bc["components"]:
                    if c not in ("x", "y"):
                        raise SceneError(file, f"{sec}[{i}].components", bc["components"], "a list of 'x' and/or 'y'")
            if sec == "hydraulic_bc" and "fluid" not in raw:
                raise SceneError(file, f"{sec}[{i}]", bc["boundary"], "a [fluid] section (hydraulic boundaries need a fluid)")
    for i, iv in enumerate(data["initial_velocity"]):
        if iv["material"] not in data["materials"]:
            raise SceneError(file, f"initial_velocity[{i}].material", iv["material"], f"a material from [materials] (have {sorted(data['materials'])})")
        if data["model"]["rigid"]:
            raise SceneError(file, f"initial_velocity[{i}]", iv["material"], "a deformable scene (model.rigid = false)")
    if data["model"]["rigid"]:
        for key in ("global_damping", "local_damping"):
            if data["model"][key] > 0:
                raise SceneError(file, f"model.{key}", data["model"][key], "0 when model.rigid = true (a rigid scene "
                                 "has no solid to damp)")
    for i, b in enumerate(data["boundaries"]):
        if len(b["box"]) != 4 or b["box"][0] > b["box"][2] or b["box"][1] > b["box"][3]:
            raise SceneError(file, f"boundaries[{i}].box", b["box"], "[xmin, ymin, xmax, ymax] with xmin <= xmax, ymin <= ymax")
    if t["mode"] == "quasi_static":
        if data["model"]["rigid"]:
            raise SceneError(file, "time.mode", "quasi_static", "a deformable scene (model.rigid = false)")
        if t["dt"] != "auto":
            raise SceneError(file, "time.dt", t["dt"], "\"auto\" with time.mode = \"quasi_static\" (the pseudo-time step is 1)")
        for i, bc in enumerate(data["hydraulic_bc"]):
            if bc["type"] not in ("pressure", "ramp"):
                raise SceneError(file, f"hydraulic_bc[{i}].type", bc["type"], "'pressure' or 'ramp' in a quasi-static scene (no flow in pseudo-time)")
    if data["time"]["dt"] == "auto" and data["model"]["rigid"] and "fluid" not in raw:
        raise SceneError(file, "model.rigid", True, "a [fluid] section (a rigid scene without fluid has nothing to simulate)")


def _check_geometry(file, g, data):
    """Geometry gmsh can mesh: coordinates in range, no degenerate or self-intersecting shapes, holes inside the
    domain and apart, cracks long enough to be a line and outside the holes, unique names."""
    seen = {}
    for key in ("rectangles", "polygons", "holes", "cracks", "refine"):
        for i, item in enumerate(g[key]):
            where = f"geometry.{key}[{i}]"
            if item["name"] in seen:
                raise SceneError(file, f"{where}.name", item["name"], f"a name not used before (also {seen[item['name']]})")
            seen[item["name"]] = where
            for k in ("corner", "size", "center", "start", "end", "radius", "mesh_size"):
                vals = item.get(k)
                vals = [] if vals is None else (vals if isinstance(vals, list) else [vals])
                if any(abs(x) > MAX_COORDINATE for x in vals):
                    raise SceneError(file, f"{where}.{k}", item[k], f"coordinates and lengths within {MAX_COORDINATE:g} m")
            if key == "polygons":
                _check_polygon(file, where, item["points"])
    # probes (history columns p_NAME) and [[boundaries]] each have a namespace of their own
    for key, names in (("output.probes", [pr["name"] for pr in data["output"]["probes"]]),
                       ("boundaries", [b["name"] for b in data["boundaries"]])):
        first = {}
        for i, n in enumerate(names):
            if n in first:
                raise SceneError(file, f"{key}[{i}].name", n, f"a name not used before (also {key}[{first[n]}])")
            first[n] = i
    if abs(g["mesh_size"] or 0) > MAX_COORDINATE:
        raise SceneError(file, "geometry.mesh_size", g["mesh_size"], f"a length within {MAX_COORDINATE:g} m")
    shapes = g["rectangles"] + g["polygons"]
    if not shapes or g["mesh_file"]:
        return
    outlines = [_outline(s) for s in shapes]
    bbox = _shapes_bbox(shapes)
    diag = math.hypot(bbox[2] - bbox[0], bbox[3] - bbox[1])
    ang = [2 * math.pi * k / 64 for k in range(64)]
    for i, h in enumerate(g["holes"]):
        rim = [(h["center"][0] + h["radius"] * math.cos(a), h["center"][1] + h["radius"] * math.sin(a)) for a in ang]
        if not all(any(_inside_polygon(p, o) for o in outlines) for p in rim):
            raise SceneError(file, f"geometry.holes[{i}].radius", h["radius"],
                             f"a hole inside the domain: the circle about {h['center']} must lie within the shapes {bbox}")
        for j, o in enumerate(g["holes"][:i]):
            if math.dist(h["center"], o["center"]) <= h["radius"] + o["radius"]:
                raise SceneError(file, f"geometry.holes[{i}]", h["name"], f"a hole apart from geometry.holes[{j}] "
                                 f"('{o['name']}'): they overlap or touch")
    for i, c in enumerate(g["cracks"]):
        L = math.dist(c["start"], c["end"])
        if L < 1e-6 * diag:
            raise SceneError(file, f"geometry.cracks[{i}]", [c["start"], c["end"]],
                             f"a crack at least 1e-6 of the domain's size long ({1e-6 * diag:.3g} m); it is {L:.3g} m")
        for end in ("start", "end"):
            for h in g["holes"]:
                if math.dist(c[end], h["center"]) < h["radius"] * (1 - 1e-6):
                    raise SceneError(file, f"geometry.cracks[{i}].{end}", c[end],
                                     f"a point outside hole '{h['name']}' (a crack may start on its rim)")


def _outline(s):
    if "corner" in s:
        (x, y), (w, h) = s["corner"], s["size"]
        return [(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
    return [tuple(p) for p in s["points"]]


def _inside_polygon(p, poly, tol=1e-9):
    """Point in (or on, within tol of the polygon's size) a polygon, by the crossing rule."""
    xs, ys = [q[0] for q in poly], [q[1] for q in poly]
    t = tol * max(max(xs) - min(xs), max(ys) - min(ys))
    if not (min(xs) - t <= p[0] <= max(xs) + t and min(ys) - t <= p[1] <= max(ys) + t):
        return False
    inside = False
    n = len(poly)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        # on the edge
        dx, dy = x2 - x1, y2 - y1
        L2 = dx * dx + dy * dy
        if L2 > 0:
            u = max(0.0, min(1.0, ((p[0] - x1) * dx + (p[1] - y1) * dy) / L2))
            if math.hypot(p[0] - x1 - u * dx, p[1] - y1 - u * dy) <= t:
                return True
        if (y1 > p[1]) != (y2 > p[1]) and p[0] < x1 + (p[1] - y1) * dx / dy:
            inside = not inside
    return inside


def _check_polygon(file, where, pts):
    n = len(pts)
    if n > MAX_POLYGON_POINTS:
        raise SceneError(file, f"{where}.points", f"<{n} points>", f"at most {MAX_POLYGON_POINTS} points")
    area = 0.5 * sum(pts[i][0] * pts[i - 1][1] - pts[i - 1][0] * pts[i][1] for i in range(n))
    size = max(max(p[0] for p in pts) - min(p[0] for p in pts), max(p[1] for p in pts) - min(p[1] for p in pts))
    if not abs(area) > 1e-12 * size * size:
        raise SceneError(file, f"{where}.points", pts if n < 8 else f"<{n} points>", "a polygon of non-zero area")
    for i in range(n):
        if math.dist(pts[i], pts[(i + 1) % n]) <= 1e-9 * size:
            raise SceneError(file, f"{where}.points[{i}]", pts[i], "a point apart from the next (no repeated points)")

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue          # adjacent through the closing edge
            c, d = pts[j], pts[(j + 1) % n]
            d1, d2, d3, d4 = cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d)
            if ((d1 > 0) != (d2 > 0) and (d3 > 0) != (d4 > 0)) or 0.0 in (d1, d2, d3, d4) and _touch(a, b, c, d):
                raise SceneError(file, f"{where}.points", pts if n < 8 else f"<{n} points>",
                                 f"a simple polygon: edge {i} crosses edge {j}")


def _touch(a, b, c, d):
    """Segments ab and cd share a point (collinear or end-on cases)."""
    def on(p, q, r):
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1]) and \
            (q[0] - p[0]) * (r[1] - p[1]) == (q[1] - p[1]) * (r[0] - p[0])
    return on(a, b, c) or on(a, b, d) or on(c, d, a) or on(c, d, b)


SCHEDULE_WIDTH = {("mechanical_bc", "pressure"): 2, ("mechanical_bc", "velocity"): 3, ("mechanical_bc", "traction"): 3,
                  ("hydraulic_bc", "pressure"): 2, ("hydraulic_bc", "ramp"): 2, ("hydraulic_bc", "injection"): 2,
                  ("hydraulic_bc", "wellbore"): 2}


def _check_rates_and_schedules(file, raw, data):
    """Rates are per second of simulated time; the per-step `rate` of a pressure ramp is refused with what to write."""
    dt = data["time"]["dt"]
    for sec in ("mechanical_bc", "hydraulic_bc"):
        for i, (bc, given) in enumerate(zip(data[sec], raw.get(sec, []))):
            key = f"{sec}[{i}]"
            per_step = (sec == "mechanical_bc" and "rate" in given) or (sec == "hydraulic_bc" and "rate" in given
                                                                           and bc["type"] not in ("injection", "wellbore"))
            if per_step:
                r = given["rate"]
                eq = (f"{r} Pa per step at dt = {dt:g} s is pressure_rate = {r / dt:.6g} Pa/s" if dt != "auto" and _is_num(r)
                      else "pressure_rate = the old rate / the dt your runs used")
                raise SceneError(file, f"{key}.rate", r, message=f"{file}: key '{key}.rate' = {r!r}: a per-step rate is no "
                                 f"longer accepted (refining the mesh changed dt and so the loading rate); rates are per "
                                 f"second of simulated time: write pressure_rate in Pa/s ({eq})"
                                 + ("; 'rate' is the injection rate of type 'injection'" if sec == "hydraulic_bc" else ""))
            if "pressure_rate" in given and bc["type"] not in ("pressure", "ramp"):
                raise SceneError(file, f"{key}.pressure_rate", given["pressure_rate"], "no pressure_rate except for type "
                                 "'pressure' (mechanical) or 'ramp' (hydraulic)")
            if sec == "hydraulic_bc" and bc["type"] == "pressure" and "pressure_rate" in given:
                raise SceneError(file, f"{key}.pressure_rate", given["pressure_rate"], "type 'ramp' for a hydraulic pressure ramp")
            # resolved: the rate keys a type uses get their default 0, the others stay out of the resolved scene
            if sec == "hydraulic_bc":
                bc["rate"] = (bc["rate"] or 0.0) if bc["type"] in ("injection", "wellbore") and not bc["schedule"] else None
            if bc["type"] in ("pressure", "ramp") and not (sec == "hydraulic_bc" and bc["type"] == "pressure") and not bc["schedule"]:
                bc["pressure_rate"] = bc["pressure_rate"] or 0.0
            else:
                bc["pressure_rate"] = None
            rows = bc["schedule"]
            if not rows:
                continue
            width = SCHEDULE_WIDTH.get((sec, bc["type"]))
            if width is None:
                raise SceneError(file, f"{key}.schedule", "<rows>", f"no schedule for type '{bc['type']}' (schedules are "
                                 f"for {sorted({t for s_, t in SCHEDULE_WIDTH if s_ == sec})})")
            for j, r in enumerate(rows):
                if len(r) != width:
                    raise SceneError(file, f"{key}.schedule[{j}]", r, f"{width} numbers [t, value{'s' if width > 2 else ''}] "
                                     f"for type '{bc['type']}'")
                if r[0] < 0 or (j and r[0] < rows[j - 1][0]):
                    raise SceneError(file, f"{key}.schedule[{j}]", r, "times >= 0 in non-decreasing order")
                if j > 1 and r[0] == rows[j - 1][0] == rows[j - 2][0]:
                    raise SceneError(file, f"{key}.schedule[{j}]", r, "at most two rows at one time (a jump)")
            for k in ("value", "rate", "pressure_rate"):
                if k in given and not (k == "value" and bc["type"] == "wellbore"):
                    raise SceneError(file, f"{key}.{k}", given[k], "no value, rate or pressure_rate with a schedule "
                                     "(the schedule gives the values)")
            if bc["type"] != "wellbore":       # a well's value is its initial pressure, which a schedule does not give
                bc["value"] = None
    _check_wellbores(file, raw, data)


def _check_wellbores(file, raw, data):
    """A 'wellbore' is a hole of the geometry, the only hydraulic condition on it, loaded by nothing else."""
    holes = {h["name"]: h for h in data["geometry"]["holes"]}
    wells = {}
    for i, (bc, given) in enumerate(zip(data["hydraulic_bc"], raw.get("hydraulic_bc", []))):
        key = f"hydraulic_bc[{i}]"
        if bc["type"] != "wellbore":
            if "well_volume" in given:
                raise SceneError(file, f"{key}.well_volume", given["well_volume"], "no well_volume except for type 'wellbore'")
            continue
        if bc["boundary"] not in holes:
            raise SceneError(file, f"{key}.boundary", bc["boundary"], f"the name of a hole of geometry.holes for type "
                             f"'wellbore' (have {sorted(holes)})")
        if data["fluid"]["scheme"] == "steady":
            raise SceneError(file, "fluid.scheme", "steady", "'explicit' or 'implicit' with a 'wellbore' (its storage is "
                             "a transient)")
        if bc["value"] < 0:
            raise SceneError(file, f"{key}.value", bc["value"], "an initial well pressure >= 0 Pa")
        wells[bc["boundary"]] = i
        if bc["well_volume"] is None:
            bc["well_volume"] = math.pi * holes[bc["boundary"]]["radius"] ** 2
    for i, bc in enumerate(data["hydraulic_bc"]):
        if bc["boundary"] in wells and wells[bc["boundary"]] != i:
            raise SceneError(file, f"hydraulic_bc[{i}].boundary", bc["boundary"], f"a boundary other than the wellbore of "
                             f"hydraulic_bc[{wells[bc['boundary']]}] (a well is the only hydraulic condition on its hole)")
    for i, bc in enumerate(data["mechanical_bc"]):
        if bc["boundary"] in wells and bc["type"] in ("pressure", "traction"):
            raise SceneError(file, f"mechanical_bc[{i}].boundary", bc["boundary"], f"no {bc['type']} on the wall of the "
                             f"wellbore of hydraulic_bc[{wells[bc['boundary']]}]: the well's own pressure acts on its wall")


def _geometry_boundary_names(data):
    g = data["geometry"]
    names = set()
    for r in g["rectangles"]:
        names |= {f"{r['name']}.{side}" for side in ("left", "right", "bottom", "top")}
        if len(g["rectangles"]) + len(g["polygons"]) == 1:
            names |= {"left", "right", "bottom", "top"}
    for p in g["polygons"]:
        names |= {f"{p['name']}.edge{i}" for i in range(len(p["points"]))}
    names |= {h["name"] for h in g["holes"]} | {c["name"] for c in g["cracks"]}
    names |= {"all", "outer"}
    return names


def _shapes_bbox(shapes):
    xs, ys = [], []
    for s in shapes:
        if "corner" in s:
            xs += [s["corner"][0], s["corner"][0] + s["size"][0]]
            ys += [s["corner"][1], s["corner"][1] + s["size"][1]]
        else:
            xs += [p[0] for p in s["points"]]
            ys += [p[1] for p in s["points"]]
    return [min(xs), min(ys), max(xs), max(ys)] if xs else None


def _inside_bbox(p, b, tol=0.0):
    return b[0] - tol <= p[0] <= b[2] + tol and b[1] - tol <= p[1] <= b[3] + tol


def _effects(file, raw, data):
    """The physics the scene calls for: given by `effects = [...]`, or inferred from its content."""
    has_fluid = "fluid" in raw
    rigid = data["model"]["rigid"]
    continuous = data["model"]["continuous"]
    permeable = any(m["permeability"] > 0 for m in data["materials"].values())
    if continuous:
        if rigid:
            raise SceneError(file, "model.continuous", True, "false when model.rigid = true (a rigid scene has no triangles to join)")
        if data["geometry"]["cracks"]:
            raise SceneError(file, "model.continuous", True, "false in a scene with geometry.cracks (a continuous mesh has no joints to crack)")
        if has_fluid and not permeable:
            raise SceneError(file, "model.continuous", True, "false in a scene with a [fluid] section and no permeable "
                             "material (fluid flows in joints, or in a permeable matrix)")
    if permeable:
        from .matrix_flow import check_scene
        check_scene(file, data, has_fluid)
    inferred = []
    if not rigid:
        inferred.append("elasticity")
        if not continuous:
            inferred.append("cohesion")
        g = data["geometry"]
        can_touch = g["cracks"] or data["model"]["joints"] != "nowhere" or len(g["rectangles"]) + len(g["polygons"]) > 1 \
            or g["mesh_file"]
        if can_touch and not continuous:
            inferred.append("contact")
        if any(v != 0 for v in data["model"]["gravity"]):
            inferred.append("gravity")
        if (data["model"]["global_damping"] > 0 or data["model"]["local_damping"] > 0
                or any(m["damping_ratio"] > 0 for m in data["materials"].values())):
            inferred.append("damping")
        if data["mechanical_bc"] or any(data["in_situ_stress"][k] != 0 for k in ("sxx", "syy", "sxy")):
            inferred.append("loads")
    if permeable:
        # the pore fluid is the [fluid] section's; a jointed mesh also has the fracture network, which exchanges
        # with the matrix through the crack faces (matrix_flow's fluid_losses)
        inferred.append("matrix_flow")
        if not continuous:
            inferred += ["fluid_flow", "coupling"]
    elif has_fluid:
        inferred.append("fluid_flow")
        if data["fluid"]["leak_off"] > 0 or data["fluid"]["spurt"] > 0:
            if data["fluid"]["scheme"] == "steady":
                raise SceneError(file, "fluid.scheme", "steady", "'explicit' or 'implicit' with leak-off (a Carter loss "
                                 "depends on the time since wetting; a steady state has none)")
            inferred.append("leak_off")
        if not rigid:
            inferred.append("coupling")
    if "effects" not in raw:
        # in EFFECTS' order, as a given list is: the resolved scene (a checkpoint's) then parses to itself (inferred
        # in the order found, a permeable jointed scene read its effects back in another order, and its checkpoints
        # were refused as another scene's); the Simulation builds and steps the effects in its own order either way
        return [e for e in EFFECTS if e in inferred], True
    given = raw["effects"]
    if not isinstance(given, list) or not all(isinstance(e, str) for e in given):
        raise SceneError(file, "effects", given, f"a list of effect names from {list(EFFECTS)}")
    for e in given:
        if e not in EFFECTS:
            raise SceneError(file, "effects", e, f"effect names from {list(EFFECTS)}")
    if rigid and any(e in given for e in ("elasticity", "cohesion", "contact", "gravity", "damping", "loads", "coupling")):
        raise SceneError(file, "effects", given, "no solid effects when model.rigid = true")
    if ("fluid_flow" in given or "coupling" in given or "leak_off" in given) and not has_fluid:
        raise SceneError(file, "effects", given, "a [fluid] section for fluid effects")
    if "coupling" in given and "elasticity" not in given:
        raise SceneError(file, "effects", given, "'elasticity' with 'coupling'")
    if "leak_off" in given and "fluid_flow" not in given:
        raise SceneError(file, "effects", given, "'fluid_flow' with 'leak_off' (the fluid leaks from the network)")
    leaks = has_fluid and (data["fluid"]["leak_off"] > 0 or data["fluid"]["spurt"] > 0)
    if leaks != ("leak_off" in given):
        raise SceneError(file, "effects", given, "'leak_off' in the list exactly when fluid.leak_off or fluid.spurt "
                         "is above 0 (a coefficient with no effect to apply it, or the effect with nothing to apply)")
    if continuous and any(e in given for e in ("cohesion", "contact")):
        raise SceneError(file, "effects", given, "no 'cohesion' or 'contact' when model.continuous = true (no joints)")
    if not rigid and "elasticity" not in given:
        raise SceneError(file, "effects", given, "'elasticity' in every non-rigid scene (or set model.rigid = true)")
    if permeable != ("matrix_flow" in given):
        raise SceneError(file, "effects", given, "'matrix_flow' in the list exactly when a material has permeability > 0")
    if "matrix_flow" in given and "leak_off" in given:
        raise SceneError(file, "effects", given, "no 'leak_off' with 'matrix_flow' (the matrix takes up the fracture's "
                         "fluid by its own flow)")
    if "matrix_flow" in given and continuous and "fluid_flow" in given:
        raise SceneError(file, "effects", given, "no 'fluid_flow' with model.continuous = true (no joints to crack)")
    return [e for e in EFFECTS if e in given], False


# --- a small TOML writer for the resolved scene -------------------------------------------------------
def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items() if x is not None) + "}"
    raise TypeError(v)


def dump_toml(data: dict) -> str:
    """Serialise the resolved scene dict (sections of scalars, arrays and arrays of tables) to TOML."""
    out = []
    top = {k: v for k, v in data.items() if not isinstance(v, (dict, list)) or (isinstance(v, list) and not any(isinstance(x, dict) for x in v))}
    for k, v in top.items():
        out.append(f"{k} = {_toml_value(v)}")
    for k, v in data.items():
        if k in top:
            continue
        if isinstance(v, dict):
            if k == "materials":
                for name, m in v.items():
                    out.append(f"\n[materials.{name}]")
                    out += [f"{kk} = {_toml_value(vv)}" for kk, vv in m.items() if vv is not None]
                continue
            out.append(f"\n[{k}]")
            for kk, vv in v.items():
                if vv is None:
                    continue
                out.append(f"{kk} = {_toml_value(vv)}")
        elif isinstance(v, list):
            for item in v:
                out.append(f"\n[[{k}]]")
                out += [f"{kk} = {_toml_value(vv)}" for kk, vv in item.items() if vv is not None]
    return "\n".join(out) + "\n"


# --- documentation generated from the schema -----------------------------------------------------------
def schema_markdown() -> str:
    def rows(spec):
        lines = ["| key | type | default | unit | meaning |", "|---|---|---|---|---|"]
        for k, s in spec.items():
            typ, default = s[0], s[1]
            d = "required" if default is REQUIRED else ("—" if default is None else f"`{_toml_value(default)}`")
            unit = s[3] if len(s) > 3 else ""
            doc = s[4] if len(s) > 4 else ""
            if len(s) > 2 and s[2] is not None:
                doc += f" (must be {s[2][1]})"
            lines.append(f"| `{k}` | {typ} | {d} | {unit} | {doc} |")
        return "\n".join(lines)

    parts = []
    for sec, spec in SECTIONS.items():
        parts.append(f"### `[{sec}]`\n\n{rows(spec)}\n")
        for (s2, key), tspec in TABLE_KEYS.items():
            if s2 == sec:
                parts.append(f"#### `{sec}.{key}` entries\n\n" + rows(tspec) + "\n")
    parts.append(f"### `[materials.NAME]`\n\n{rows(MATERIAL_KEYS)}\n")
    for sec, spec in LIST_SECTIONS.items():
        parts.append(f"### `[[{sec}]]`\n\n{rows(spec)}\n")
    parts.append("### `effects`\n\nA top-level list drawn from " + ", ".join(f"`{e}`" for e in EFFECTS)
                 + ". When omitted the effects are inferred (see above).\n")
    return "\n".join(parts)


if __name__ == "__main__":
    print(schema_markdown())
