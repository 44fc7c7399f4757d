"""Bad images (issue 11's "Bad input"), end to end through the core's render: an image-textured
Diffuse plane under a white sun (every pixel is the texture's colour) for each bad image. Each
renders a finite picture; a missing, unreadable, zero-byte or pixel-less image is Cycles'
magenta with a warning naming the image; 1-, 2- and 4-channel images follow Cycles' layouts
(grey, grey + alpha, RGBA); NaN texels render black (Cycles zeroes them when loading), with a
warning naming the image.

The C++ side of each (ImageTable.*) tests the table alone; here the render's result and its
warnings are what a user sees.
"""
import numpy as np
import pytest

from test_render_textured_spectral import material_from_graph, render, uv_nodes
from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, node

MAGENTA = (1.0, 0.0, 1.0)


def textured(image):
    """A Diffuse BSDF coloured by an Image Texture (Closest, Linear) of `image` (its desc)."""
    image = dict({"colorspace": "Linear", "alpha": "STRAIGHT"}, **image)
    nodes = dict(uv_nodes())
    nodes["Image"] = node("TEX_IMAGE", {"Vector": (VECTOR, link("UV", "Vector"))}, {"Color": RGBA, "Alpha": VALUE},
                          {"image": image, "interpolation": "Closest", "extension": "EXTEND", "projection": "FLAT"})
    nodes["Diffuse"] = node("BSDF_DIFFUSE", {"Color": (RGBA, link("Image", "Color")), "Roughness": (VALUE, 0.0),
                                             "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER})
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Diffuse", "BSDF"))})
    desc, warnings = material_from_graph("Card", {"output": "Material Output", "nodes": nodes})
    assert warnings == [], warnings
    return desc


def rendered(image):
    result = render(textured(image), "rgb")
    pixels = result["combined"][..., :3]
    assert np.isfinite(result["combined"]).all()
    return pixels, result["warnings"] + result["scene_warnings"]


@pytest.mark.parametrize("kind", ["missing", "corrupt", "zero_bytes"])
def test_unreadable_image_files_render_magenta_with_a_warning_naming_the_file(tmp_path, kind):
    path = tmp_path / f"{kind}.png"
    if kind == "corrupt":
        path.write_bytes(b"\x89PNG\r\n\x1a\n not a png at all")
    elif kind == "zero_bytes":
        path.write_bytes(b"")
    pixels, warnings = rendered({"name": f"Bad {kind}", "path": str(path)})
    assert pixels == pytest.approx(np.broadcast_to(MAGENTA, pixels.shape), abs=1e-6)
    assert any(path.name in w for w in warnings), warnings


def test_an_image_without_pixels_renders_magenta_with_a_warning_naming_it():
    """A packed or generated image of size 0 (the exporter gives it no pixels and no path)."""
    pixels, warnings = rendered({"name": "Empty generated", "path": ""})
    assert pixels == pytest.approx(np.broadcast_to(MAGENTA, pixels.shape), abs=1e-6)
    assert any("Empty generated" in w for w in warnings), warnings


@pytest.mark.parametrize("channels, expected", [(1, (0.25, 0.25, 0.25)), (2, (0.25, 0.25, 0.25)),
                                                (4, (0.25, 0.5, 0.75))])
def test_one_two_and_four_channel_images_follow_cycles_layouts(channels, expected):
    """Grey, grey + alpha (alpha 1 here), RGBA: a constant 2 x 2 image of each."""
    texel = {1: [0.25], 2: [0.25, 1.0], 4: [0.25, 0.5, 0.75, 1.0]}[channels]
    image = np.ascontiguousarray(np.broadcast_to(np.float32(texel), (2, 2, channels)))
    pixels, warnings = rendered({"name": f"{channels} channels", "pixels": image})
    assert pixels == pytest.approx(np.broadcast_to(expected, pixels.shape), abs=1e-6)
    assert warnings == []


def test_nan_texels_render_black_and_the_others_as_they_are():
    image = np.full((2, 2, 3), 0.5, np.float32)
    image[0, 0] = (np.nan, 0.5, 0.5)   # texture row 0 = the plane's bottom-left quarter
    image[1, 1, 2] = np.inf
    pixels, _ = rendered({"name": "NaN texels", "pixels": image})
    size = pixels.shape[0]
    assert pixels[size // 2:, :size // 2] == pytest.approx(0.0)        # bottom left: NaN -> black
    assert pixels[:size // 2, size // 2:] == pytest.approx(0.0)        # top right: Inf -> black
    assert pixels[:size // 2, :size // 2] == pytest.approx(0.5, abs=1e-6)


def test_nan_texels_warn_naming_the_image():
    """Once, naming the image (core/shading/image_table.cpp scans a pixel array when it is added)."""
    image = np.full((2, 2, 3), 0.5, np.float32)
    image[0, 0, 0] = np.nan
    _, warnings = rendered({"name": "NaN texels", "pixels": image})
    assert [w for w in warnings if "NaN texels" in w] == ["image 'NaN texels' has 1 texel with NaN or infinite "
                                                          "values; they render black"], warnings
