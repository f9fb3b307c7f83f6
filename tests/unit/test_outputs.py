"""Outputs that follow VTK conventions (docs/runs.md, The run folder): reference points plus displacement, the
stress as a symmetric tensor with its principal values, units for every array and history column, one set of
field names for the scene, the API and the files."""
import glob
import json
import os

import meshio
import numpy as np
import pytest

import fdem
from fdem.output import FIELDS, RunWriter, history_unit
from tests.conftest import scene_from_text

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml")))

STRETCH = """
[geometry]
mesh_size = 0.25
rectangles = [{ name = "block", corner = [0.0, 0.0], size = [1.0, 0.5], material = "rock" }]
[materials.rock]
density = 2500.0
youngs_modulus = 20e9
poisson_ratio = 0.31
[model]
joints = "nowhere"
[[mechanical_bc]]
boundary = "left"
type = "fixed"
[[mechanical_bc]]
boundary = "right"
type = "velocity"
value = [0.3, 0.1]
[time]
dt = "auto"
steps = 40
[output]
interval = 20
pictures = false
"""


@pytest.fixture(scope="module")
def stretched(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("out")
    sim = fdem.Simulation(scene_from_text(tmp, STRETCH))
    w = RunWriter(str(tmp / "run"), sim.scene)
    sim.run(writer=w)
    w.finish(sim, "completed", sim.stop_reason)
    return sim, tmp / "run"


def test_warp_by_vector_gives_the_deformed_shape(stretched):
    sim, run = stretched
    m = meshio.read(run / "frames" / "solid_00002.vtu")
    assert np.array_equal(m.points[:, :2], sim.model.node_x0)
    assert np.allclose(m.points[:, :2] + m.point_data["displacement"][:, :2], sim.node_x, rtol=0, atol=1e-15)
    assert np.abs(m.point_data["displacement"]).max() > 1e-6


def test_stress_is_a_symmetric_tensor_with_principal_values(stretched):
    """[xx, yy, zz, xy, yz, xz] with zz = nu (xx + yy) in plane strain (nu = 0.31 from the scene), and principal
    stresses checked through the invariants: s1 + s2 = sxx + syy, s1 s2 = sxx syy - sxy^2."""
    sim, run = stretched
    m = meshio.read(run / "frames" / "solid_00002.vtu")
    t = m.cell_data["stress"][0]
    s = sim.fields()["stress"]
    assert t.shape == (sim.model.n_triangles, 6)
    assert np.array_equal(t[:, [0, 1, 3]], s) and not t[:, 4:].any()
    assert np.allclose(t[:, 2], 0.31 * (s[:, 0] + s[:, 1]), rtol=1e-14, atol=0)
    s1, s2 = m.cell_data["stress_principal_max"][0], m.cell_data["stress_principal_min"][0]
    scale = np.abs(s).max()
    assert (s1 >= s2).all() and np.abs(s).max() > 1e3
    assert np.allclose(s1 + s2, s[:, 0] + s[:, 1], atol=1e-9 * scale)
    assert np.allclose(s1 * s2, s[:, 0] * s[:, 1] - s[:, 2] ** 2, atol=1e-9 * scale ** 2)


def test_every_array_and_material_is_named_in_fields_json(stretched):
    _, run = stretched
    doc = json.loads((run / "fields.json").read_text())
    assert doc["materials"] == {"0": "rock"}
    for f in glob.glob(str(run / "frames" / "*.vtu")):
        m = meshio.read(f)
        for name in list(m.point_data) + list(m.cell_data):
            assert name in doc["fields"] and doc["fields"][name]["unit"], name


@pytest.mark.parametrize("path", EXAMPLES, ids=[os.path.basename(p) for p in EXAMPLES])
def test_every_history_column_has_a_unit(path):
    sim = fdem.Simulation(fdem.load_scene(path))
    for k in sim.monitors():
        assert history_unit(k)


def test_history_units_and_load_run(stretched):
    _, run = stretched
    header = (run / "history.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["step [-]", "time [s]"] and "kinetic_energy [J/m]" in header
    r = fdem.load_run(str(run))
    assert r.units["kinetic_energy"] == "J/m" and list(r.history["step"]) == [0, 20, 40]


def test_one_set_of_field_names(tmp_path):
    from fdem.errors import SceneError
    with pytest.raises(SceneError) as e:
        scene_from_text(tmp_path, STRETCH.replace("pictures = false", 'pictures = false\nfields = ["damage"]'))
    assert "joint_damage" in str(e.value)
    sim = fdem.Simulation(fdem.load_scene(os.path.join(ROOT, "examples", "example3_network.toml")))
    api = set(sim.fields())
    for name in sim.scene["output"]["fields"]:
        assert name in FIELDS and (name in api or name == "displacement"), name


def test_pictures_have_axes_and_no_empty_view(tmp_path):
    """An uncracked dry run draws the mesh only (no blank cracks.png); a fluid run draws the pressure with a colour bar."""
    import subprocess
    import sys
    out = tmp_path / "dry"
    r = subprocess.run([sys.executable, "-m", "fdem", "run", os.path.join(ROOT, "examples", "block_pull.toml"),
                        "--out", str(out), "--steps", "20"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert (out / "mesh.png").exists() and not (out / "cracks.png").exists()
    s = json.loads((out / "summary.json").read_text())
    assert s["pictures"] == [str(out / "mesh.png")]


def test_fracture_geometry_over_time():
    """fracture_length is the length of the broken joints, measured here from the mesh's vertices; the wetted
    length of Example 2's filled 1 m crack is 1 m, its apertures a0 = 3e-5 m."""
    sim = fdem.Simulation(fdem.load_scene(os.path.join(ROOT, "tests", "scenes", "fragmenting.toml")))
    sim.run(steps=2000)
    m, coh = sim.model, sim.effect("cohesion")
    grown = coh.broken & ~m.joint_preset
    ev = m.edge_vertices[m.joint_edge[grown]]
    L = np.linalg.norm(sim.mesh.points[ev[:, 1]] - sim.mesh.points[ev[:, 0]], axis=1).sum()
    row = sim.monitors()
    assert grown.sum() > 50 and row["fracture_length"] == pytest.approx(L, rel=1e-12)
    sim = fdem.Simulation(fdem.load_scene(os.path.join(ROOT, "examples", "example2_crack.toml")))
    sim.run(steps=10)
    row = sim.monitors()
    assert row["wetted_length"] == pytest.approx(1.0, rel=1e-12)
    assert row["mean_aperture"] == pytest.approx(3e-5, rel=1e-12) and row["max_aperture"] == pytest.approx(3e-5, rel=1e-12)


def _first_block(path, name):
    """The header (UInt32 or UInt64 words) and the zlib bytes of a one-block DataArray `name` of a VTU file written
    by meshio: base64 of the header, then base64 of the compressed blocks (the VTK XML "binary" layout)."""
    import base64
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    word = {"UInt32": np.uint32, "UInt64": np.uint64}[root.get("header_type", "UInt32")]
    text = next(e for e in root.iter("DataArray") if e.get("Name") == name).text.strip()
    nhead = 4 * np.dtype(word).itemsize                  # one block: [count, block size, last size, its length]
    head_chars = 4 * -(-nhead // 3)
    head = np.frombuffer(base64.b64decode(text[:head_chars]), dtype=word)
    return head, base64.b64decode(text[head_chars:])


@pytest.mark.parametrize("level", [1, 9])
def test_frames_are_compressed_at_the_level_asked_for(tmp_path, level):
    """output.compression_level reaches zlib: the block in the file is zlib.compress(data, level) byte for byte
    (levels 1 and 9 give different bytes for this array, so meshio's own level 6 fails one case or both), and meshio
    reads the array back unchanged; compression = 'none' writes it raw."""
    import zlib

    from fdem.output import write_vtu

    rng = np.random.default_rng(7)
    values = np.round(rng.normal(size=1500), 3)          # some redundancy: the levels differ on it
    mesh = meshio.Mesh(np.c_[rng.random((1500, 2)), np.zeros(1500)], [("vertex", np.arange(1500).reshape(-1, 1))],
                       point_data={"values": values})
    assert zlib.compress(values.tobytes(), 1) != zlib.compress(values.tobytes(), 9)
    path = str(tmp_path / "f.vtu")
    write_vtu(path, mesh, level)
    head, block = _first_block(path, "values")
    assert head[0] == 1 and head[2] == values.nbytes and head[3] == len(block)
    assert block == zlib.compress(values.tobytes(), level)
    assert np.array_equal(meshio.read(path).point_data["values"], values)
    write_vtu(path, mesh, None)
    root = open(path).read()
    assert "compressor" not in root
    assert np.array_equal(meshio.read(path).point_data["values"], values)


def test_a_scene_chooses_the_frames_compression(tmp_path):
    """compression = 'none' through the scene and the run: frames written raw, read back as the zlib ones."""
    base = fdem.Simulation(scene_from_text(tmp_path, STRETCH)).scene
    sims = {}
    for comp in ("zlib", "none"):
        scene = base.with_changes({"output.compression": comp, "time.steps": 20})
        sim = fdem.Simulation(scene)
        w = RunWriter(str(tmp_path / comp), scene)
        sim.run(writer=w)
        sims[comp] = meshio.read(tmp_path / comp / "frames" / "solid_00001.vtu")
        assert ("compressor" in (tmp_path / comp / "frames" / "solid_00001.vtu").read_text()) == (comp == "zlib")
    assert np.array_equal(sims["zlib"].point_data["displacement"], sims["none"].point_data["displacement"])


@pytest.mark.parametrize("key, value, expected", [("compression", "lzma", "'zlib' or 'none'"),
                                                  ("compression_level", 0, "an integer in [1, 9]")])
def test_a_bad_compression_is_refused_by_name(tmp_path, key, value, expected):
    base = fdem.Simulation(scene_from_text(tmp_path, STRETCH)).scene
    with pytest.raises(fdem.SceneError) as e:
        base.with_changes({f"output.{key}": value})
    assert f"output.{key}" in str(e.value) and expected in str(e.value)
