"""OpenImageIO is a plugin of the core (core/base/oiio_plugin.h, libmorpho_oiio.so beside the
module), loaded on first use: a process that renders a scene without image textures and writes no
spectral EXR never maps OpenImageIO (a farm tile's start), one that does loads it then, and without
the plugin those two report a clear error (image textures: the material is refused, ValueError;
the spectral EXR: a warning, as for an unwritable file, the render intact) while everything else
renders. Each case is a fresh Python: what a process has loaded stays loaded."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import BUILD_DIR, ROOT

PYTHON = "/usr/bin/python3"

# argv: what to do (plain, texture, exr), a spectral EXR path. Prints one JSON line.
SCRIPT = r'''
import json, sys
sys.path[:0] = [sys.argv[3], sys.argv[4], sys.argv[5]]
import numpy as np
import morpho_core
from render_scenes import gold_bug_scene

def mapped():
    maps = open("/proc/self/maps").read()
    return {"oiio": "libOpenImageIO" in maps, "plugin": "libmorpho_oiio" in maps}

out = {"import": mapped()}
scene = gold_bug_scene(8, 8)
settings = {"samples": 1}
try:
    if sys.argv[1] == "texture":
        from test_shader_compiler import image_diffuse_material
        desc, _ = image_diffuse_material("Grey", np.full((4, 4, 3), 200, np.uint8), colorspace="Non-Color")
        scene = gold_bug_scene(8, 8, ground=desc)
    elif sys.argv[1] == "exr":
        settings["spectral_exr"] = sys.argv[2]
    result = scene.render(settings)
    out["pixels"] = float(np.asarray(result["combined"])[..., :3].sum())
    out["warnings"] = list(result.get("warnings", []))
except ValueError as error:
    out["error"] = str(error)
out["render"] = mapped()
print(json.dumps(out))
'''


def run(what, tmp_path, plugin=None):
    environment = dict(os.environ)
    environment.pop("MORPHO_OIIO_PLUGIN", None)
    if plugin is not None:
        environment["MORPHO_OIIO_PLUGIN"] = str(plugin)
    completed = subprocess.run(
        [PYTHON, "-c", SCRIPT, what, str(tmp_path / "spectral.exr"), str(BUILD_DIR / "python"),
         str(ROOT / "python_addon"), str(pathlib.Path(__file__).parent)],
        capture_output=True, text=True, env=environment, timeout=300)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    return json.loads(completed.stdout.strip().splitlines()[-1])


def test_the_plugin_is_built_beside_the_module_and_the_module_does_not_link_openimageio():
    plugin = BUILD_DIR / "python" / "libmorpho_oiio.so"
    assert plugin.is_file()
    module = next((BUILD_DIR / "python").glob("morpho_core*.so"))
    needed = subprocess.run(["readelf", "-d", str(module)], capture_output=True, text=True, check=True).stdout
    assert "OpenImageIO" not in needed and "morpho_oiio" not in needed
    assert "libOpenImageIO" in subprocess.run(["readelf", "-d", str(plugin)], capture_output=True, text=True,
                                             check=True).stdout


def test_a_render_without_textures_or_spectral_exr_never_loads_openimageio(tmp_path):
    out = run("plain", tmp_path)
    assert "error" not in out and out["pixels"] > 0.0
    assert out["import"] == {"oiio": False, "plugin": False}
    assert out["render"] == {"oiio": False, "plugin": False}


@pytest.mark.parametrize("what", ["texture", "exr"])
def test_an_image_texture_or_a_spectral_exr_loads_the_plugin_when_needed(tmp_path, what):
    out = run(what, tmp_path)
    assert "error" not in out and not any("plugin" in w for w in out["warnings"]), out
    assert out["import"] == {"oiio": False, "plugin": False}
    assert out["render"] == {"oiio": True, "plugin": True}
    if what == "exr":
        assert (tmp_path / "spectral.exr").stat().st_size > 0
    else:  # the ground is the texture's grey (200/255, Non-Color), not the default
        assert out["pixels"] != run("plain", tmp_path)["pixels"]


@pytest.mark.parametrize("what", ["texture", "exr"])
def test_without_the_plugin_textures_and_spectral_exr_fail_clearly_and_the_rest_renders(tmp_path, what):
    missing = tmp_path / "nowhere" / "libmorpho_oiio.so"
    out = run(what, tmp_path, plugin=missing)
    if what == "texture":
        needed_for, message = "image textures", out["error"]
    else:  # the render itself is intact
        needed_for, message = "the spectral EXR", " ".join(out["warnings"])
        assert "error" not in out and out["pixels"] > 0.0 and not (tmp_path / "spectral.exr").exists()
    assert f"{needed_for} needs Morpho's OpenImageIO plugin (libmorpho_oiio.so" in message, out
    assert str(missing) in message and "morpho_addon.zip" in message
    assert out["render"] == {"oiio": False, "plugin": False}
    assert run("plain", tmp_path, plugin=missing)["pixels"] > 0.0


def test_a_library_that_is_not_the_plugin_is_refused_by_name(tmp_path):
    out = run("exr", tmp_path, plugin=next((BUILD_DIR / "python").glob("morpho_core*.so")))
    assert "has no morpho_oiio_api: it is not Morpho's OpenImageIO plugin" in " ".join(out["warnings"]), out


def test_the_addon_zip_carries_the_plugin_beside_the_module():
    import zipfile
    with zipfile.ZipFile(BUILD_DIR / "morpho_addon.zip") as archive:
        names = set(archive.namelist())
    assert "morpho/libmorpho_oiio.so" in names
    assert any(name.startswith("morpho/morpho_core") and name.endswith(".so") for name in names)
