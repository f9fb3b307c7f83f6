"""Mesh files: a gmsh .msh read through meshio, its physical groups as materials, boundaries and cracks;
the quality check refuses a degenerate triangle."""
import os
import subprocess
import sys

import meshio
import numpy as np

import fdem
from fdem.scene import load_scene

SCENE = """
[geometry]
mesh_file = "{msh}"
[materials.rock]
density = 2000.0
youngs_modulus = 1e9
poisson_ratio = 0.25
[[mechanical_bc]]
boundary = "base"
type = "fixed"
[time]
steps = 2
"""


def write_msh(path):
    import gmsh
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("m")
    occ = gmsh.model.occ
    s = occ.addRectangle(0, 0, 0, 1, 1)
    ln = occ.addLine(occ.addPoint(0.3, 0.5, 0), occ.addPoint(0.7, 0.5, 0))
    occ.fragment([(2, s)], [(1, ln)])
    occ.synchronize()
    surf = [t for _, t in gmsh.model.getEntities(2)]
    gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, surf), "rock")
    base, crack = [], []
    for _, c in gmsh.model.getEntities(1):
        x, y, _ = occ.getCenterOfMass(1, c)
        if abs(y) < 1e-9:
            base.append(c)
        elif abs(y - 0.5) < 1e-9 and 0.3 <= x <= 0.7:
            crack.append(c)
    gmsh.model.setPhysicalName(1, gmsh.model.addPhysicalGroup(1, base), "base")
    gmsh.model.setPhysicalName(1, gmsh.model.addPhysicalGroup(1, crack), "slot")
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.1)
    gmsh.model.mesh.generate(2)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.write(str(path))
    gmsh.finalize()


def test_msh_file_is_read_with_its_groups(tmp_path):
    msh = tmp_path / "plate.msh"
    write_msh(msh)
    scene_path = tmp_path / "s.toml"
    scene_path.write_text(SCENE.format(msh="plate.msh"))
    sim = fdem.Simulation(load_scene(str(scene_path)))
    assert sim.model.n_triangles > 100
    assert len(sim.mesh.boundary_edges["base"]) >= 5
    assert len(sim.mesh.crack_edges["slot"]) >= 3          # an interior line group is a pre-set crack
    assert sim.model.joint_preset.sum() == len(sim.mesh.crack_edges["slot"])
    sim.run()


def test_degenerate_triangle_in_a_mesh_file_is_refused(tmp_path):
    pts = np.array([[0, 0], [1, 0], [0, 1], [0.5, 0.5], [1, 1]], dtype=float)
    cells = [("triangle", np.array([[0, 1, 2], [1, 4, 2], [1, 3, 2]]))]   # the last one has zero area
    meshio.write(str(tmp_path / "bad.msh"), meshio.Mesh(np.column_stack([pts, np.zeros(5)]), cells), file_format="gmsh22")
    scene_path = tmp_path / "s.toml"
    scene_path.write_text(SCENE.format(msh="bad.msh").replace('boundary = "base"', 'boundary = "all"'))
    r = subprocess.run([sys.executable, "-m", "fdem.cli", "info", str(scene_path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "degenerate" in r.stderr and "Traceback" not in r.stderr
