"""Spectral inputs from textures (issue 11): a Thin Film's Thickness Scale and a film's or
conductor's Roughness driven per hit by the material's node program (spatially varying
iridescence, as glTF's KHR_materials_iridescence thickness texture). Each pixel must be the
film colour of its own thickness: the same plane with the film made at that thickness by the
description's constant "thickness_scale" (which scales the layers when the film is built, a
separate code path from the per-hit scale in the film kernel), and the bare substrate's Fresnel
reflectance where the scale is 0."""
import math
import pathlib
import sys

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, translation
from spectral_reference import normal_reflectance
from test_shader_compiler import VALUE, VECTOR, link, node

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export.materials import material_from_graph  # noqa: E402

WIDTH = 8
# A single 300 nm MgF2-like layer (n = 1.38) on glass-like n = 1.9: strongly coloured, lossless.
FILM = {"layers": [{"material": "CONSTANT", "n": 1.38, "k": 0.0, "thickness_nm": 300.0}],
        "substrate": "CONSTANT", "substrate_n": 1.9, "substrate_k": 0.0, "ambient_n": 1.0}


def socket(name, value=None, source=None):
    entry = {"name": name, "value": value}
    if source:
        entry["link"] = {"node": source[0], "socket": source[1]}
    return entry


def film_material(thickness=1.0, roughness=0.0, conductor=False):
    """Morpho Material <- Thin Film (or Spectral Conductor) whose Thickness Scale / Roughness are
    `link`s into a node chain, or constants."""
    nodes = {
        # s = x + 1 on the plane x in [-1, 1]: 0 at the left edge, 2 at the right.
        "Geometry": node("NEW_GEOMETRY", outputs={"Position": VECTOR}),
        "Sep": node("SEPXYZ", {"Vector": (VECTOR, link("Geometry", "Position"))}, {"X": VALUE, "Y": VALUE, "Z": VALUE}),
        "Scale": node("MATH", {"Value": (VALUE, link("Sep", "X")), "Value_001": (VALUE, 1.0), "Value_002": (VALUE, 0.0)},
                      {"Value": VALUE}, {"operation": "ADD", "use_clamp": False}),
        # r = (x + 1) / 2 in [0, 1]
        "Rough": node("MATH", {"Value": (VALUE, link("Scale", "Value")), "Value_001": (VALUE, 0.5), "Value_002": (VALUE, 0.0)},
                      {"Value": VALUE}, {"operation": "MULTIPLY", "use_clamp": False}),
        "Zero": node("MATH", {"Value": (VALUE, link("Sep", "X")), "Value_001": (VALUE, 0.0), "Value_002": (VALUE, 0.0)},
                     {"Value": VALUE}, {"operation": "MULTIPLY", "use_clamp": False}),
    }
    if conductor:
        nodes["Film"] = {"type": "MorphoNodeConductor", "kind": "Spectral Conductor", "outputs": {},
                         "inputs": {"Roughness": socket("Roughness", roughness if not isinstance(roughness, tuple) else 0.0,
                                                        roughness if isinstance(roughness, tuple) else None)},
                         "properties": {"material": "Au"}}
    else:
        nodes["Film"] = {"type": "MorphoNodeThinFilm", "kind": "Thin Film", "outputs": {}, "properties": FILM, "inputs": {
            "Thickness Scale": socket("Thickness Scale", thickness if not isinstance(thickness, tuple) else 1.0,
                                      thickness if isinstance(thickness, tuple) else None),
            "Roughness": socket("Roughness", roughness if not isinstance(roughness, tuple) else 0.0,
                                roughness if isinstance(roughness, tuple) else None)}}
    nodes["Morpho Material"] = {"type": "MorphoNodeMaterial", "kind": "Morpho Material", "outputs": {}, "properties": {},
                                "inputs": {"Shader": socket("Shader"), "Spectral": socket("Spectral", None, ("Film", "BSDF")),
                                           "Reflectance": socket("Reflectance")}}
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": ("SHADER", link("Morpho Material", "Shader"))})
    desc, warnings = material_from_graph("Film", {"output": "Material Output", "nodes": nodes})
    assert warnings == [], warnings
    return desc


def render_plane(material, mode, samples=1, world=(1.0, 1.0, 1.0), sun=False):
    """The plane z = 0, x, y in [-1, 1], seen straight down by an orthographic camera, one row of
    WIDTH pixels; every sample at the pixel centre (filter_width 0)."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(1.0)
    scene.add_instance(scene.add_mesh("plane", vertices, triangles), np.eye(4), [scene.add_material(material)])
    scene.set_world({"color": list(world)})
    if sun:
        tilt = math.radians(30.0)
        matrix = np.eye(4)
        matrix[:3, :3] = [[1, 0, 0], [0, math.cos(tilt), -math.sin(tilt)], [0, math.sin(tilt), math.cos(tilt)]]
        scene.add_light({"type": "SUN", "matrix": matrix, "energy": 2.0, "angle": 0.0})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 3), "ortho_scale": 2.0, "resolution_x": WIDTH,
                      "resolution_y": 1, "clip_start": 0.01, "clip_end": 100.0})
    settings = {"samples": samples, "mode": mode, "filter_width": 0.0, "integrator": "path", "seed": 3}
    if mode == "spectral" or mode == "hybrid":
        settings["spectral"] = {"representation": "sampled", "samples": 40}
    result = scene.render(settings)
    assert result["stats"]["dropped_samples"] == 0
    return result["combined"][0, :, :3].astype(np.float64)


def pixel_scales():
    """s = x + 1 at each pixel's sample point: Cycles' pixel centre, 1/2048 px right of the middle
    (integrators/integrator_types.h kPixelCentre)."""
    x = -1.0 + (np.arange(WIDTH) + 0.5 + 1.0 / 2048.0) * 2.0 / WIDTH
    return x + 1.0


@pytest.mark.parametrize("mode", ["hybrid", "spectral", "rgb_integrated", "rgb"])
def test_texture_driven_thickness_gives_each_pixel_the_film_colour_of_its_thickness(mode):
    driven = render_plane(film_material(thickness=("Scale", "Value")), mode)
    for i, s in enumerate(pixel_scales()):
        constant = render_plane(film_material(thickness=float(s)), mode)
        assert driven[i] == pytest.approx(constant[i], rel=2e-4, abs=1e-6), (mode, i, s)
    # The colour really varies across the plane (iridescence), not one film for all pixels.
    assert np.ptp(driven, axis=0).max() > 0.05


def test_a_zero_thickness_scale_is_the_bare_substrate():
    """A per-hit scale of 0: the Fresnel reflectance of the substrate (n = 1.9) under the white
    world, R = ((n - 1) / (n + 1))^2, in every channel."""
    pixels = render_plane(film_material(thickness=("Zero", "Value")), "hybrid")  # x * 0: per hit, never folded
    expected = normal_reflectance(1.9)
    assert pixels == pytest.approx(np.full_like(pixels, expected), rel=1e-3)


def test_texture_driven_film_and_conductor_roughness_match_constant_roughness_per_pixel():
    """Roughness r = (x + 1) / 2 per hit on a film and on a gold conductor, lit by a sun and a dim
    world: each pixel as the constant-roughness material (same seed: the same samples)."""
    for conductor in (False, True):
        driven = render_plane(film_material(roughness=("Rough", "Value"), conductor=conductor), "hybrid", samples=16,
                              world=(0.2, 0.2, 0.2), sun=True)
        for i, s in enumerate(pixel_scales()):
            constant = render_plane(film_material(roughness=float(s) / 2.0, conductor=conductor), "hybrid", samples=16,
                                    world=(0.2, 0.2, 0.2), sun=True)
            assert driven[i] == pytest.approx(constant[i], rel=1e-3, abs=1e-5), (conductor, i)
        assert np.ptp(driven, axis=0).max() > 0.01


def test_linked_thickness_scale_and_roughness_become_per_hit_inputs():
    desc = film_material(thickness=("Scale", "Value"), roughness=("Rough", "Value"))
    film = desc["elements"][0]
    assert set(film["inputs"]) == {"thickness_scale", "roughness"}
    assert film["thickness_scale"] == 1.0  # the per-hit value multiplies the authored stack
    assert "program" in desc
    conductor = film_material(roughness=("Rough", "Value"), conductor=True)["elements"][0]
    assert conductor["type"] == "conductor" and set(conductor["inputs"]) == {"roughness"}
    with pytest.raises(ValueError, match="thickness_scale"):
        bad = film_material(roughness=("Rough", "Value"), conductor=True)
        bad["elements"] = [{"type": "diffuse", "color": [0.5] * 3, "inputs": {"thickness_scale": film["inputs"]["thickness_scale"]}}]
        bad["program"] = desc["program"]
        morpho_core.Scene().add_material(bad)
