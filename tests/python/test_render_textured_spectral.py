"""Spectral inputs from textures (issue 11): an RGB texture that meets spectral work is upsampled
per hit (Jakob-Hanika table), not once per material and not left RGB.

- Spectral mode, an image-textured Diffuse plane under a white sun: each pixel's XYZ (the
  combined image is the XYZ of the pixel's spectrum) must give back its texel's colour within
  the Jakob-Hanika table's round trip.
- Hybrid mode, a Spectrum node (From RGB) whose Color is linked to the texture, on a Diffuse
  BSDF's Color: the pixel's spectrum divided by a white plane's is the reflectance, which must be
  the sigmoid of the texel's RGB - its coefficients computed here, in numpy, from the
  generated table file (trilinear interpolation in the table's own node parameter), not by the
  core's lookup.
"""
import math
import pathlib
import sys

import numpy as np
import pytest

import morpho_core
from conftest import BUILD_DIR
from render_scenes import quad_arrays, translation
from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, node

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export.materials import material_from_graph  # noqa: E402

SIZE = 8  # pixels per side; the texture has SIZE / 2 texels per side (2 x 2 pixels per texel)
TEXELS = SIZE // 2


def texture_pixels():
    """A TEXELS x TEXELS linear RGB texture of saturated and pale colours (distinct channels:
    no ties for the table's largest-channel choice), rows bottom-up as Blender stores them."""
    rng = np.random.default_rng(11)
    pixels = rng.uniform(0.03, 0.97, size=(TEXELS, TEXELS, 3)).astype(np.float32)
    pixels[0, 0] = (0.9, 0.1, 0.05)
    pixels[0, 1] = (0.05, 0.6, 0.2)
    pixels[1, 0] = (0.1, 0.2, 0.85)
    pixels[1, 1] = (0.7, 0.65, 0.2)
    return np.ascontiguousarray(pixels)


PIXELS = texture_pixels()


def image_node(pixels=PIXELS):
    """Image Texture (Closest, Linear colour space) at the plane's (x, y) mapped to [0, 1]."""
    return node("TEX_IMAGE", {"Vector": (VECTOR, link("UV", "Vector"))}, {"Color": RGBA, "Alpha": VALUE},
                {"image": {"name": "Card", "pixels": pixels, "colorspace": "Linear", "alpha": "STRAIGHT"},
                 "interpolation": "Closest", "extension": "EXTEND", "projection": "FLAT"})


def uv_nodes():
    """(P + 1) / 2 from the Geometry node: the plane x, y in [-1, 1] -> texture [0, 1]."""
    return {
        "Geometry": node("NEW_GEOMETRY", outputs={"Position": VECTOR}),
        "Shift": node("VECT_MATH", {"Vector": (VECTOR, link("Geometry", "Position")), "Vector_001": (VECTOR, (1.0, 1.0, 1.0)),
                                    "Vector_002": (VECTOR, (0.0, 0.0, 0.0)), "Scale": (VALUE, 1.0)},
                      {"Vector": VECTOR, "Value": VALUE}, {"operation": "ADD"}),
        "UV": node("VECT_MATH", {"Vector": (VECTOR, link("Shift", "Vector")), "Vector_001": (VECTOR, (0.0, 0.0, 0.0)),
                                 "Vector_002": (VECTOR, (0.0, 0.0, 0.0)), "Scale": (VALUE, 0.5)},
                   {"Vector": VECTOR, "Value": VALUE}, {"operation": "SCALE"}),
    }


def spectrum_node(properties, color_link=None):
    inputs = {"Color": {"name": "Color", "value": (0.8, 0.8, 0.8, 1.0)}}
    if color_link:
        inputs["Color"]["link"] = {"node": color_link[1], "socket": color_link[2]}
    return {"type": "MorphoNodeSpectrum", "kind": "Spectrum", "inputs": inputs,
            "outputs": {"Spectrum": None}, "output_types": {"Spectrum": "CUSTOM"}, "properties": properties}


def diffuse_material(color_source, spectrum=None, pixels=PIXELS):
    """A Diffuse BSDF whose Color is linked to `color_source` (node, socket), with the node chain
    of the textured colour (an image of `pixels`)."""
    nodes = dict(uv_nodes(), Image=image_node(pixels))
    if spectrum is not None:
        nodes["Spectrum"] = spectrum
    nodes["Diffuse"] = node("BSDF_DIFFUSE", {"Color": (RGBA, link(*color_source)), "Roughness": (VALUE, 0.0),
                                             "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER})
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Diffuse", "BSDF"))})
    desc, warnings = material_from_graph("Card", {"output": "Material Output", "nodes": nodes})
    assert warnings == [], warnings
    return desc


def render(material, mode, bins=401, spectral=None):
    """The plane z = 0 (x, y in [-1, 1]) seen straight down by an orthographic camera, under a
    white sun straight above of irradiance pi (a Lambertian pixel is its albedo); every sample at
    the pixel centre."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(1.0)
    scene.add_instance(scene.add_mesh("plane", vertices, triangles), np.eye(4), [scene.add_material(material)])
    scene.set_world({"color": [0.0, 0.0, 0.0]})
    scene.add_light({"type": "SUN", "matrix": np.eye(4), "energy": math.pi, "angle": 0.0})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 3), "ortho_scale": 2.0, "resolution_x": SIZE,
                      "resolution_y": SIZE, "clip_start": 0.01, "clip_end": 100.0})
    settings = {"samples": 1, "mode": mode, "filter_width": 0.0, "integrator": "path", "max_bounces": 0, "spectrum": True,
                "spectral": spectral or {"representation": "sampled", "samples": bins}}
    result = scene.render(settings)
    assert result["stats"]["dropped_samples"] == 0
    result["scene_warnings"] = scene.warnings()  # the images' among them
    return result


def texel_of_pixels():
    """The texel under each pixel (rows of the image from the top, texture rows bottom-up)."""
    rows = np.arange(SIZE)[::-1] // 2  # image row 0 is the plane's top (y = +1): texture row TEXELS - 1
    cols = np.arange(SIZE) // 2
    return PIXELS[rows][:, cols]


def test_the_textured_plane_maps_texels_to_pixels_as_the_test_assumes():
    """An RGB render of the same plane: each pixel is its texel's colour (Lambert under the sun),
    which pins the orientation the other tests use."""
    rgb = render(diffuse_material(("Image", "Color")), "rgb")["combined"][..., :3]
    assert rgb == pytest.approx(texel_of_pixels(), abs=2e-6)


# The Jakob-Hanika table's round trip (color/upsampling_jakob_hanika.h: "within 1e-3 over the
# sRGB cube"), plus the 1 nm sum over 380-780 nm instead of 360-830 nm.
ROUND_TRIP = 1.5e-3


def test_spectral_mode_upsamples_a_textured_colour_per_hit_and_integrates_back_to_the_texel():
    result = render(diffuse_material(("Image", "Color")), "spectral")
    assert result["stats"]["mode"] == "spectral"
    assert result["spectral_mask"] == pytest.approx(np.ones((SIZE, SIZE)))  # every sample did spectral work
    pixels = result["combined"][..., :3].astype(np.float64)
    expected = texel_of_pixels()
    assert np.abs(pixels - expected).max() <= ROUND_TRIP
    # Each pixel carries its own texel's spectrum (per hit), not one spectrum for the material:
    # the texels' colours are far apart, so the pixels are too.
    assert np.ptp(pixels.reshape(-1, 3), axis=0).min() > 0.3
    # All of it in the spectral part (spectral mode): nothing left in RGB.
    assert np.abs(result["rgb_part"]).max() == 0.0


# ---- the independent reference: the generated Jakob-Hanika table, read and interpolated in numpy


def load_table():
    files = sorted((BUILD_DIR / "generated" / "color").glob("jakob_hanika_srgb_*.bin"))
    assert files, "the build's generated Jakob-Hanika table is missing"
    blob = files[0].read_bytes()
    assert blob[:4] == b"MJHT"
    version, res = np.frombuffer(blob[4:12], np.int32)
    assert version == 2
    data = np.frombuffer(blob[12:], np.float32)
    nodes = data[:res].astype(np.float64)
    coefficients = data[res:].reshape(3, res, res, res, 3).astype(np.float64)
    return int(res), nodes, coefficients


def node_parameter(v, res):
    """t in [0, res - 1] with smoothstep(smoothstep(t / (res - 1))) = v (the table's node
    spacing, sigmoid_fit.h), by bisection."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        s = mid * mid * (3 - 2 * mid)
        if s * s * (3 - 2 * s) < v:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi) * (res - 1)


def table_coefficients(rgb, table):
    res, nodes, coefficients = table
    m = int(np.argmax(rgb))
    z = rgb[m]
    index = []
    for v in (rgb[(m + 1) % 3] / z, rgb[(m + 2) % 3] / z, z):
        t = node_parameter(v, res)
        i = min(int(t), res - 2)
        index.append((i, t - i))
    (xi, dx), (yi, dy), (zi, dz) = index
    c = np.zeros(3)
    for kz, wz in ((zi, 1 - dz), (zi + 1, dz)):
        for ky, wy in ((yi, 1 - dy), (yi + 1, dy)):
            for kx, wx in ((xi, 1 - dx), (xi + 1, dx)):
                c += wz * wy * wx * coefficients[m, kz, ky, kx]
    return c


def sigmoid_reflectance(c, wavelengths_nm):
    u = (np.asarray(wavelengths_nm, np.float64) - 595.0) / 235.0
    x = (c[0] * u + c[1]) * u + c[2]
    return 0.5 + 0.5 * x / np.sqrt(1.0 + x * x)


def test_the_reference_table_reader_reproduces_the_tables_own_round_trip():
    """The numpy reader is right: its spectra integrate back to their RGB under D65."""
    table = load_table()
    wavelengths = np.arange(360.0, 831.0)
    for rgb in PIXELS.reshape(-1, 3).astype(np.float64):
        reflectance = sigmoid_reflectance(table_coefficients(rgb, table), wavelengths)
        xyz = morpho_core.xyz_from_reflectance(wavelengths, reflectance, "D65")
        assert morpho_core.linear_srgb_from_xyz(xyz) == pytest.approx(rgb, abs=1e-3)


def from_rgb(method="jakob_hanika", kind="reflectance"):
    return {"source": "RGB", "color": (0.8, 0.8, 0.8), "method": method, "kind": kind}


@pytest.mark.parametrize("bins", [16, 40])
def test_a_linked_spectrum_nodes_reflectance_is_the_upsampled_texel_at_every_pixel(bins):
    textured = diffuse_material(("Spectrum", "Spectrum"), spectrum_node(from_rgb(), link("Image", "Color")))
    element = textured["elements"][0]
    assert element["spectrum"]["kind"] == "rgb" and "color" in element["inputs"]
    white = diffuse_material(("Spectrum", "Spectrum"), spectrum_node({"source": "CONSTANT", "value": 1.0}))
    lit = render(textured, "hybrid", bins)
    reference = render(white, "hybrid", bins)
    assert lit["stats"]["mode"] == "hybrid"
    wavelengths = np.asarray(lit["wavelengths_nm"], np.float64)
    reflectance = lit["spectrum"].astype(np.float64) / reference["spectrum"].astype(np.float64)
    table = load_table()
    texels = texel_of_pixels()
    for y in range(SIZE):
        for x in range(SIZE):
            expected = sigmoid_reflectance(table_coefficients(texels[y, x].astype(np.float64), table), wavelengths)
            assert reflectance[y, x] == pytest.approx(expected, abs=2e-4), (y, x)
    # And the picture is the texture, through the spectrum (hybrid: the element is spectral);
    # XYZ summed over 16 (25 nm) or 40 bins adds its own error to the round trip.
    assert lit["combined"][..., :3] == pytest.approx(texels, abs=1e-2 if bins == 16 else 3e-3)


def test_a_linked_spectrum_in_the_rgb_modes_is_the_texel_or_its_three_wavelength_shortcut():
    textured = diffuse_material(("Spectrum", "Spectrum"), spectrum_node(from_rgb(), link("Image", "Color")))
    texels = texel_of_pixels()
    integrated = render(textured, "rgb_integrated")["combined"][..., :3]
    assert integrated == pytest.approx(texels, abs=1e-6)  # the round trip of the upsampling: the colour itself
    shortcut = render(textured, "rgb")["combined"][..., :3].astype(np.float64)
    table = load_table()
    for y, x in ((0, 0), (3, 5), (7, 7)):
        c = table_coefficients(texels[y, x].astype(np.float64), table)
        assert shortcut[y, x] == pytest.approx(sigmoid_reflectance(c, [700.0, 546.1, 435.8]), abs=2e-4)


def test_a_linked_color_on_a_spectrum_that_is_not_from_rgb_is_ignored_with_a_warning():
    nodes = dict(uv_nodes(), Image=image_node(),
                 Spectrum=spectrum_node({"source": "REFLECTANCE", "reflectance": "CC02"}, link("Image", "Color")))
    nodes["Diffuse"] = node("BSDF_DIFFUSE", {"Color": (RGBA, link("Spectrum", "Spectrum")), "Roughness": (VALUE, 0.0),
                                             "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER})
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Diffuse", "BSDF"))})
    desc, warnings = material_from_graph("Card", {"output": "Material Output", "nodes": nodes})
    assert any("not From RGB" in w for w in warnings), warnings
    assert desc["elements"][0]["spectrum"] == {"kind": "reference", "name": "CC02"}
    assert "inputs" not in desc["elements"][0]


def test_a_linked_sun_or_illuminant_from_rgb_is_upsampled_per_hit_by_jakob_hanika_with_a_warning():
    nodes = dict(uv_nodes(), Image=image_node(),
                 Spectrum=spectrum_node(from_rgb("sun", "illuminant"), link("Image", "Color")))
    nodes["Diffuse"] = node("BSDF_DIFFUSE", {"Color": (RGBA, link("Spectrum", "Spectrum")), "Roughness": (VALUE, 0.0),
                                             "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER})
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Diffuse", "BSDF"))})
    desc, warnings = material_from_graph("Card", {"output": "Material Output", "nodes": nodes})
    assert any("Jakob-Hanika" in w for w in warnings) and any("as a reflectance" in w for w in warnings), warnings
    spectrum = desc["elements"][0]["spectrum"]
    assert spectrum["method"] == "jakob_hanika" and spectrum["type"] == "reflectance"


def test_the_core_rejects_a_per_hit_rgb_spectrum_it_cannot_upsample():
    desc = diffuse_material(("Spectrum", "Spectrum"), spectrum_node(from_rgb(), link("Image", "Color")))
    for key, value, message in (("method", "sun", "jakob_hanika"), ("type", "illuminant", "reflectance")):
        bad = dict(desc, elements=[dict(desc["elements"][0], spectrum=dict(desc["elements"][0]["spectrum"], **{key: value}))])
        with pytest.raises(ValueError, match=message):
            morpho_core.Scene().add_material(bad)


# ---- "auto" with per-hit colours: the representation must hold for the texture's colours

AUTO_TOLERANCE = 0.5  # CIEDE2000: the core's default auto_tolerance (spectral_basis.h)
# Saturated texels (primaries, secondaries and between), the hardest for a coarse grid.
SATURATED = np.array([
    [0.95, 0.02, 0.02], [0.02, 0.9, 0.02], [0.02, 0.02, 0.95], [0.9, 0.9, 0.02],
    [0.02, 0.9, 0.9], [0.9, 0.02, 0.9], [0.95, 0.4, 0.02], [0.4, 0.95, 0.02],
    [0.02, 0.95, 0.4], [0.02, 0.4, 0.95], [0.4, 0.02, 0.95], [0.95, 0.02, 0.4],
    [0.6, 0.05, 0.01], [0.01, 0.3, 0.05], [0.05, 0.01, 0.5], [0.7, 0.7, 0.7]], np.float32).reshape(TEXELS, TEXELS, 3)


def pixel_delta_e(result, reference):
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
    from metrics import delta_e2000, lab_from_linear_srgb
    lab = lambda r: lab_from_linear_srgb(r["combined"][..., :3].astype(np.float64))  # noqa: E731
    return delta_e2000(lab(result), lab(reference))


@pytest.mark.parametrize("mode", ["spectral", "hybrid"])
def test_auto_picks_a_representation_that_holds_for_colours_known_only_per_hit(mode):
    """A texture's colours are upsampled per hit, after "auto" has picked the representation:
    before, auto saw no reflectance but a white one under the white sun and took 16 bins, which
    puts the saturated texels up to 0.59 dE2000 off a 401-bin render (tolerance 0.5). Now it
    bounds them by the sRGB cube's steepest sigmoids and every pixel is within its tolerance. In
    hybrid mode the colour comes through a Spectrum node (From RGB) linked to the texture; in
    spectral mode straight into the Diffuse BSDF."""
    if mode == "spectral":
        material = diffuse_material(("Image", "Color"), pixels=SATURATED)
    else:
        material = diffuse_material(("Spectrum", "Spectrum"), spectrum_node(from_rgb(), link("Image", "Color")),
                                    pixels=SATURATED)
    auto = render(material, mode, spectral={"representation": "auto"})
    description = auto["stats"]["spectral"]
    error = pixel_delta_e(auto, render(material, mode, bins=401))
    assert error.max() <= AUTO_TOLERANCE, f"{description}: worst pixel dE2000 {error.max():.2f}"
    assert "per-hit colours" in description, description  # the stats line says what auto assumed
