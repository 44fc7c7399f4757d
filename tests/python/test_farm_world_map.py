"""A split frame's HDR world is mapped once (docs/FARM.md "Measured costs"): the frame's export
builds the world's importance map (engine/builder.py world_map_for_tiles, the core's
Scene.world_map) and writes it beside the scene; each tile hands it to the core
(morpho_core.keep_world_map, farm/morpho_farm/tile_render.py) and evaluates the world no more
(~2 CPU s per tile for an HDR world at Map Resolution 1024), with the pixels of a render that
builds its own map."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import morpho_core
from test_render_session_parity import sky_world

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python_addon"))
from morpho.engine.builder import build_scene, world_map_for_tiles  # noqa: E402
from morpho.export import frame_file  # noqa: E402

from test_export_builder import simple_scene_data  # noqa: E402
from test_tile_without_numpy import TILE_RENDER, write_tile_request  # noqa: E402

# Runs tile_render.py as a farm task does and says how many world maps its core built and whether
# its process mapped OpenImageIO (test_farm_held_images.py).
COUNTING = r'''
import runpy, sys
script, request = sys.argv[1:]
sys.argv = [script, request]
try:
    runpy.run_path(script, run_name="__main__")
finally:
    cores = [m for name, m in sys.modules.items() if name.endswith("morpho_core") and hasattr(m, "world_maps_built")]
    print("WORLD MAPS BUILT", cores[0].world_maps_built() if cores else None, flush=True)
    print("OPENIMAGEIO", "libOpenImageIO" in open("/proc/self/maps").read(), flush=True)
'''


def hdr_scene(tmp_path):
    """The builder's small test scene under an Environment Texture world on a real EXR with a
    bright patch (a sun), mapped at 128 x 64."""
    data = simple_scene_data(24, 16)
    data.world = sky_world(tmp_path, "Sky", (40, 6))
    data.settings.update(samples=2, seed=3, rows_bottom_up=True, world_map_resolution=128)
    return data


def test_the_export_map_is_the_map_a_render_builds_and_keeps(tmp_path):
    data = hdr_scene(tmp_path)
    settings = data.settings
    world = world_map_for_tiles(morpho_core, data, settings)
    assert world is not None and world["width"] == 128
    cells = world["cells"]
    assert cells.dtype == np.float32 and cells.shape == (64, 128) and cells.max() > 100.0 * np.median(cells)
    # The same scene built again asks for the same key: a render finds the kept map.
    built = morpho_core.world_maps_built()
    again = build_scene(morpho_core, data).world_map(settings)
    assert again["key"] == world["key"] and again["cells"].tobytes() == cells.tobytes()
    assert morpho_core.world_maps_built() == built
    other = build_scene(morpho_core, data).world_map(dict(settings, world_map_resolution=64))
    assert other["key"] != world["key"] and other["cells"].shape == (32, 64)
    # No map where a render builds none.
    for off in ({"world_lighting": False}, {"world_map_resolution": 0}, {"integrator": "whitted"}):
        assert build_scene(morpho_core, data).world_map(dict(settings, **off)) is None
    constant = simple_scene_data(24, 16)
    assert world_map_for_tiles(morpho_core, constant, constant.settings) is None


def test_a_kept_map_renders_the_pixels_of_the_built_map(tmp_path):
    data = hdr_scene(tmp_path)
    world = world_map_for_tiles(morpho_core, data, data.settings)
    reference = build_scene(morpho_core, data).render(data.settings)["combined"]
    # The map rebuilt from its cells (as a tile gets it) replaces the kept one under its key.
    morpho_core.keep_world_map(world["key"], world["width"], memoryview(world["cells"].tobytes()).cast("f", (64, 128)))
    built = morpho_core.world_maps_built()
    kept = build_scene(morpho_core, data).render(data.settings)["combined"]
    assert morpho_core.world_maps_built() == built
    assert kept.tobytes() == reference.tobytes()
    # A map that differs is used as it is: the check above can see a wrong one.
    halved = np.ascontiguousarray(world["cells"][:, ::-1])
    morpho_core.keep_world_map(world["key"], world["width"], halved)
    assert build_scene(morpho_core, data).render(data.settings)["combined"].tobytes() != reference.tobytes()
    with pytest.raises(ValueError, match="negative or not finite"):
        morpho_core.keep_world_map(1, 128, np.full((64, 128), -1.0, np.float32))
    with pytest.raises(ValueError, match=r"cells: expected shape \(64, 128\)"):
        morpho_core.keep_world_map(1, 128, np.zeros((64, 127), np.float32))
    morpho_core.keep_world_map(world["key"], world["width"], world["cells"])


def run_tile(tmp_path, export, region):
    """(the tile file, {'WORLD MAPS BUILT': .., 'OPENIMAGEIO': ..} as printed) of tile_render.py's run."""
    request = write_tile_request(tmp_path, export, region)
    run = subprocess.run([sys.executable, "-c", COUNTING, str(TILE_RENDER), str(request)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "Done |" in run.stdout, run.stdout + run.stderr
    said = {key: line.split()[-1] for line in run.stdout.splitlines() for key in ("WORLD MAPS BUILT", "OPENIMAGEIO")
            if line.startswith(key)}
    return frame_file.read_plain(tmp_path / "t.tile", "tile"), said


def render_tile(tmp_path, export, region):
    tile, said = run_tile(tmp_path, export, region)
    return tile, int(said["WORLD MAPS BUILT"])


@pytest.mark.parametrize("with_map", [True, False], ids=["map_in_the_export", "no_map"])
def test_a_tile_reads_the_exported_map_instead_of_building_it(tmp_path, with_map):
    data = hdr_scene(tmp_path)
    region = [4, 2, 20, 13]
    direct = build_scene(morpho_core, data).render(dict(data.settings, region=region))["combined"]
    info = {"layer": "ViewLayer", "passes": [["Combined", "RGBA", "COLOR"]], "use_pass_hybrid": False}
    if with_map:
        info["world_map"] = world_map_for_tiles(morpho_core, data, data.settings)
    export = tmp_path / "layer_0.export"
    frame_file.dump_frame_export(export, data, data.settings, info)

    tile, built = render_tile(tmp_path, export, region)

    assert built == (0 if with_map else 1)
    assert tile["passes"]["Combined"].tobytes() == np.asarray(direct).tobytes()
    assert np.asarray(direct)[..., :3].max() > 0.0
