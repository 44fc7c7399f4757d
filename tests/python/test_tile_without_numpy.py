"""A farm tile never imports numpy (farm/morpho_farm/tile_render.py, docs/FARM.md "Measured
costs": 0.15-0.2 CPU s per tile process), nor dataclasses, inspect or typing (~0.015), nor json, re
or enum (~0.012, session 12: export/plain_json.py): it reads its frame export as read-only memoryviews
(export/frame_file.py arrays="memoryview"), morpho_core reads them through the buffer protocol
(bindings/numpy_arrays.h) and returns the images as memoryviews (Scene.render(arrays=
"memoryview")), and the tile file it writes holds the same bytes as the same region rendered
from the same export with numpy."""
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import morpho_core
from conftest import BUILD_DIR
from render_scenes import gold_bug_scene, uv_sphere
from test_render_textured_paths import split_diffuse_material
from test_shader_compiler import image_diffuse_material

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python_addon"))
from morpho.engine import layer_passes as passes_of  # noqa: E402
from morpho.engine.builder import build_scene  # noqa: E402
from morpho.export import frame_file  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData  # noqa: E402

from test_export_builder import simple_scene_data  # noqa: E402

ADDON = BUILD_DIR / "addon" / "addons" / "morpho"
TILE_RENDER = ROOT / "farm" / "morpho_farm" / "tile_render.py"

# Runs tile_render.py in a Python where importing numpy fails, and says what it imported.
WITHOUT_NUMPY = r'''
import os, sys

class NoNumpy:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy" or name.startswith("numpy."):
            raise ImportError(f"this Python has no numpy (importing {name})")

sys.meta_path.insert(0, NoNumpy())
script, request = sys.argv[1:]
sys.path.insert(0, os.path.dirname(script))   # as task.py calls it (runpy would import typing)
try:
    import tile_render
    tile_render.main(request)
finally:
    # numpy, and what the tile leaves out for its import time (dataclasses pulls in inspect; json
    # re, and re enum)
    print("MODULES " + repr(sorted(m for m in sys.modules if m.split(".")[0] in ("numpy", "dataclasses", "inspect",
                                                                               "typing", "json", "re", "enum"))),
          flush=True)
'''


def textured_material():
    desc, _ = image_diffuse_material("Ramp", np.arange(4 * 4 * 3, dtype=np.uint8).reshape(4, 4, 3) * 5)
    assert "program" in desc
    return desc


def tile_scene():
    """Every kind of array an export holds: mesh arrays (normals, UVs, material indices,
    attributes, texture space, deformation steps), matrices and motion keys, a shader program,
    an image's pixels, a spectral (thin-film) material."""
    data = simple_scene_data(32, 24)
    data.settings.update(samples=2, seed=3, rows_bottom_up=True,
                         passes=["Normal", "CryptoObject", "DiffDir"], hybrid_passes=True)
    quad = data.meshes["quad#0"]
    quad.corner_uvs = np.random.default_rng(1).random((6, 2), dtype=np.float32)
    quad.material_indices = np.array([0, 1], np.uint32)
    quad.attributes = {"Col": np.linspace(0, 1, 18, dtype=np.float32).reshape(6, 3)}
    quad.texture_space = np.array([[0, 0, 0], [1, 1, 0.5]], np.float32)
    quad.motion_vertices = np.stack([quad.vertices, quad.vertices + np.float32([0.05, 0, 0])])
    data.materials["Ramp"] = textured_material()
    data.materials["Split"] = split_diffuse_material()
    data.materials["Shell"] = {"name": "Shell", "elements": [
        {"type": "diffuse", "color": [0.04, 0.03, 0.02]},
        {"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.25}]}
    data.instances[0].material_keys = ["Ramp", "Split"]
    data.instances[0].motion = np.stack([np.eye(4), np.eye(4)])
    data.instances[0].motion[1, 0, 3] = 0.1
    data.instances[0].motion_pass = np.stack([np.eye(4), np.eye(4)])
    data.instances[1].matrix = np.diag([0.5, 0.5, 1.0, 1.0])
    data.instances[1].matrix[:3, 3] = [1.2, 0.3, 0.2]
    sv, st, sn = uv_sphere(0.4, 10, 20)
    data.meshes["bug#0"] = MeshData("bug", sv, st, corner_normals=sn)
    bug = np.eye(4)
    bug[:3, 3] = [-0.6, 0.2, 0.5]
    data.instances.append(InstanceData("bug#0", bug, ["Shell"], object_id=5, name="Bug"))
    return data


def write_tile_request(tmp_path, export, region):
    """tile_render.py's request for the tile `region` of the one-layer export `export` (its
    tile file: tmp_path / "t.tile"); the request's path."""
    assert (ADDON / "morpho_core.cpython-311-x86_64-linux-gnu.so").exists() or list(ADDON.glob("morpho_core*.so")), (
        f"{ADDON} holds no built add-on: run make build")
    request = {"name": "t", "frame": 1, "cpus": 1, "layers": [{"layer": "ViewLayer", "file": str(export), "spectral": None}],
               "tile": {"x0": region[0], "y0": region[1], "x1": region[2], "y1": region[3]},
               "addon": str(ADDON), "tile_files": {"ViewLayer": str(tmp_path / "t.tile")},
               "outputs": str(tmp_path / "outputs.json")}
    (tmp_path / "request.json").write_text(json.dumps(request))
    return tmp_path / "request.json"


def render_tile_without_numpy(tmp_path, export, region, passes, use_pass_hybrid):
    request = write_tile_request(tmp_path, export, region)
    # -S as the batch scripts run a task (site's .pth files import modules of their own)
    run = subprocess.run([sys.executable, "-S", "-c", WITHOUT_NUMPY, str(TILE_RENDER), str(request)],
                         capture_output=True, text=True, timeout=120)
    modules = [line for line in run.stdout.splitlines() if line.startswith("MODULES ")]
    assert run.returncode == 0 and "Done |" in run.stdout, run.stdout + run.stderr
    assert modules == ["MODULES []"], run.stdout
    return frame_file.read_plain(tmp_path / "t.tile", "tile")


def test_a_tile_renders_without_numpy_the_bytes_numpy_renders(tmp_path):
    data = tile_scene()
    region = [5, 3, 27, 19]
    direct = build_scene(morpho_core, data).render(dict(data.settings, region=region))
    names = ["Combined", "Morpho RGB Part", "Morpho Spectral Part", "Morpho Spectral Mask"] + list(direct["passes"])
    assert direct["rgb_part"] is not None and len(direct["passes"]) >= 5     # spectral work, data passes, Cryptomatte
    info = {"layer": "ViewLayer", "passes": [[name, "", ""] for name in names], "use_pass_hybrid": True}
    export = tmp_path / "layer_0.export"
    frame_file.dump_frame_export(export, data, data.settings, info)

    tile = render_tile_without_numpy(tmp_path, export, region, names, True)

    expected, missing = passes_of.layer_passes(direct, names, True)
    assert missing == [] and list(tile["passes"]) == names
    for name in names:
        got, want = tile["passes"][name], np.asarray(expected[name])
        assert got.dtype == np.float32 and got.shape == want.shape, name
        assert got.tobytes() == want.tobytes(), name
    assert tile["region"] == region and tile["cryptomatte"] == direct["cryptomatte"]
    assert np.any(tile["passes"]["Combined"][..., :3] > 0) and np.any(tile["passes"]["Morpho Spectral Mask"] > 0)


def test_memoryview_images_hold_the_numpy_images():
    settings = {"samples": 2, "threads": 1, "passes": ["Normal", "CryptoObject"], "hybrid_passes": True, "spectrum": True}
    as_numpy = gold_bug_scene(12, 10).render(settings)
    as_views = gold_bug_scene(12, 10).render(settings, arrays="memoryview")
    for key in ("combined", "rgb_part", "spectral_part", "spectral_mask", "spectrum", "wavelengths_nm"):
        view = as_views[key]
        assert isinstance(view, memoryview) and view.format == "f" and view.shape == as_numpy[key].shape, key
        assert view.tobytes() == as_numpy[key].tobytes(), key
    assert as_views["passes"].keys() == as_numpy["passes"].keys()
    for name, image in as_numpy["passes"].items():
        assert as_views["passes"][name].tobytes() == image.tobytes(), name
    # The hybrid passes as a view layer holds them: the mask gets its channel axis without a copy.
    views, _ = passes_of.layer_passes(as_views, ["Morpho Spectral Mask"], True)
    assert views["Morpho Spectral Mask"].shape == (10, 12, 1)
    assert np.array_equal(np.asarray(views["Morpho Spectral Mask"])[..., 0], as_numpy["spectral_mask"])
    with pytest.raises(ValueError, match="arrays: expected 'numpy' or 'memoryview'"):
        gold_bug_scene(4, 4).render({"samples": 1}, arrays="list")


def test_buffers_other_than_numpy_arrays_are_checked_as_arrays_are():
    scene = morpho_core.Scene()
    vertices = np.float32([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    triangles = memoryview(np.uint32([[0, 1, 2]]).tobytes()).cast("I", (1, 3))
    with pytest.raises(ValueError, match="a writable memoryview cannot be read in place"):
        scene.add_mesh("m", vertices, memoryview(bytearray(triangles.tobytes())).cast("I", (1, 3)))
    with pytest.raises(ValueError, match=r"vertices: expected dtype float32, got float64 \(a memoryview\)"):
        scene.add_mesh("m", memoryview(vertices.astype(np.float64).tobytes()).cast("d", (3, 3)), triangles)
    with pytest.raises(ValueError, match=r"triangles: expected shape \(N, 3\), got \(3,\)"):
        scene.add_mesh("m", vertices, memoryview(np.uint32([0, 1, 2]).tobytes()).cast("I"))
    mesh = scene.add_mesh("m", memoryview(vertices.tobytes()).cast("f", (3, 3)), triangles)
    assert scene.add_instance(mesh, np.eye(4), [-1]) == 0
