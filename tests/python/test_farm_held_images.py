"""A split frame's HDR world is read once, by its export (docs/FARM.md "Measured costs"): the
export asks the core for the world image's MIP levels as the image table holds them
(Scene.held_images, engine/builder.py inputs_for_tiles) and writes them into the frame's export;
each tile keeps them (morpho_core.keep_image_levels, farm/morpho_farm/tile_render.py) and never
loads the OpenImageIO plugin (~0.44 CPU s of loader time per tile), with the bytes of a render
that reads the image through OpenImageIO."""
import numpy as np

import morpho_core
from test_farm_world_map import hdr_scene, run_tile

from morpho.engine.builder import build_scene, inputs_for_tiles  # noqa: E402  (test_farm_world_map's path)
from morpho.export import frame_file  # noqa: E402


def render_tile(tmp_path, data, region, info):
    """(the tile's Combined, whether its process mapped OpenImageIO) from an export with `info`."""
    export = tmp_path / "layer_0.export"
    frame_file.dump_frame_export(export, data, data.settings, info)
    tile, said = run_tile(tmp_path, export, region)
    return tile["passes"]["Combined"], said["OPENIMAGEIO"] == "True"


def tile_info(inputs):
    return {"layer": "ViewLayer", "passes": [["Combined", "RGBA", "COLOR"]], "use_pass_hybrid": False, **inputs}


def test_the_export_gives_every_level_of_the_world_image(tmp_path):
    data = hdr_scene(tmp_path)
    inputs = inputs_for_tiles(morpho_core, data, data.settings)
    (image,) = inputs["held_images"]
    assert image["channels"] == 3 and image["associated"]
    sizes = [(w, h) for w, h, _ in image["levels"]]
    assert sizes == [(64 >> m, max(32 >> m, 1)) for m in range(7)]   # the 64 x 32 EXR down to 1 x 1
    w, h, texels = image["levels"][0]
    assert texels.dtype == np.float32 and texels.shape == (32, 64 * 3)
    # Level 0 is the file's pixels (oiiotool's sky 0.3, 0.4, 0.6 and its 3 x 2 sun of 300, 250, 200).
    rgb = texels.reshape(32, 64, 3)
    assert np.allclose(rgb[0, 0], [0.3, 0.4, 0.6]) and np.allclose(rgb[6, 40], [300, 250, 200])
    # No held levels where the table would not hold them all: a texture limit too small for them.
    tiny = dict(data.settings, texture_memory_mb=0.001)
    assert "held_images" not in inputs_for_tiles(morpho_core, data, tiny)
    assert build_scene(morpho_core, data).held_images(tiny) is None


def test_a_tile_with_the_held_levels_never_loads_openimageio_and_renders_the_same_bytes(tmp_path):
    data = hdr_scene(tmp_path)
    region = [4, 2, 20, 13]
    direct = np.asarray(build_scene(morpho_core, data).render(dict(data.settings, region=region))["combined"])
    assert direct[..., :3].max() > 0.0
    inputs = inputs_for_tiles(morpho_core, data, data.settings)

    held, held_mapped = render_tile(tmp_path, data, region, tile_info(inputs))
    through_oiio, oiio_mapped = render_tile(tmp_path, data, region, tile_info({"world_map": inputs["world_map"]}))

    assert not held_mapped and oiio_mapped
    assert held.tobytes() == direct.tobytes()
    assert through_oiio.tobytes() == direct.tobytes()
    # The tile really reads the held levels: the same levels a little brighter give other pixels.
    (image,) = inputs["held_images"]
    brighter = dict(image, levels=[(w, h, texels * np.float32(1.01)) for w, h, texels in image["levels"]])
    other, _ = render_tile(tmp_path, data, region, tile_info(dict(inputs, held_images=[brighter])))
    assert other.tobytes() != direct.tobytes()


def test_held_levels_of_another_version_of_the_file_are_not_used(tmp_path):
    data = hdr_scene(tmp_path)
    inputs = inputs_for_tiles(morpho_core, data, data.settings)
    (image,) = inputs["held_images"]
    # The key is the image's version (its file's path, size and modification time): a tile whose
    # file changed since the export reads the file through OpenImageIO instead.
    stale = dict(image, key=image["key"] + "0")
    region = [0, 0, 24, 16]
    direct = np.asarray(build_scene(morpho_core, data).render(dict(data.settings, region=region))["combined"])
    tile, mapped = render_tile(tmp_path, data, region, tile_info(dict(inputs, held_images=[stale])))
    assert mapped and tile.tobytes() == direct.tobytes()
