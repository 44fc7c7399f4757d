"""The scenes of blend_scenes/ through the real Blender: build_all.py builds every .blend in one
Blender (10 % resolution, 2 samples), a second Blender opens each file, counts its evaluated
triangles, renders it with Morpho and reads the image back (tests/blender/scripts/
blend_scenes_cases.py). Checked: the paper's triangle counts (Dong et al. 2006, Table 1) within
15 %, the scenes without the insect, pictures that are not blank and finite, the insect where
the camera should see it, D65 suns, the test card's films and ColorChecker patches; the textured
figures (issue 11) the same plants and insect with image-textured, alpha-cut, normal-mapped blades
and the procedural HDR world read from files beside the .blend, and the test card under it."""
import json
import os
import re
import sys

import numpy as np
import pytest

import harness
from exr_channels import read_exr_channels

sys.path.insert(0, str(harness.ROOT / "blend_scenes"))
import sky_model  # noqa: E402

# Dong et al. 2006, Table 1: triangles of the plant and of the insect.
PAPER = {"fig1": {"plant": 18086, "insect": 49832},
         "fig2a": {"plant": 32848, "insect": 49832},
         "fig2b": {"plant": 60894, "insect": 49832}}
FILM = {"fig1": "gold_500nm_on_copper", "fig2a": "gold_500nm_on_copper",
        "fig2b": "gold_300nm_on_copper"}
RESOLUTION = {"fig1": [680, 680], "fig2a": [600, 600], "fig2b": [600, 600],
              "fig2a_textured": [600, 600], "fig2b_textured": [600, 600], "test_card_d65": [960, 640],
              "test_card_f11": [960, 640], "test_card_hdr": [960, 640], "cornell": [256, 256],
              "interior": [320, 240]}
FIGURES = sorted(PAPER)
TEXTURED = {"fig2a_textured": "fig2a", "fig2b_textured": "fig2b"}   # textured figure -> its figure
WITH_INSECT = FIGURES + sorted(TEXTURED)
GI_SCENES = ["cornell", "interior"]
CARDS = ["test_card_d65", "test_card_f11", "test_card_hdr"]
SCENES = WITH_INSECT + [f"{f}_no_insect" for f in WITH_INSECT] + CARDS + GI_SCENES
PERCENTAGE, CARD_PERCENTAGE = 10, 25


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    scenes = tmp_path_factory.mktemp("scenes")
    run = harness.run_blender(["--python-exit-code", "1", "--python",
                               harness.ROOT / "blend_scenes" / "build_all.py", "--",
                               "--output-dir", scenes, "--resolution-percentage", PERCENTAGE,
                               "--samples", 2])
    assert run.returncode == 0, run.output[-6000:]
    run.assert_clean()
    return scenes, run


@pytest.fixture(scope="module")
def scenes(built, tmp_path_factory):
    scenes_dir, _ = built
    out = tmp_path_factory.mktemp("scene_renders")
    results, run = harness.run_script("blend_scenes_cases.py", out, scenes_dir, CARD_PERCENTAGE)
    sections = dict(re.findall(r"@@case (\w+)\n(.*?)@@end \1", run.output, re.S))
    for name, result in results.items():
        result["warnings"] = [line for line in sections[name].splitlines()
                              if line.startswith(("Warning: Morpho:", "Error: Morpho:"))]
        image = out / f"{name}.npy"
        result["image"] = np.load(image) if image.exists() else None
        mask = out / f"{name}_spectral_mask.npy"
        result["spectral_mask"] = np.load(mask) if mask.exists() else None
    return results


def test_build_all_writes_every_scene_and_its_counts(built, scenes):
    scenes_dir, run = built
    assert sorted(p.stem for p in scenes_dir.glob("*.blend")) == sorted(SCENES)
    manifest = json.loads((scenes_dir / "scenes.json").read_text())
    assert sorted(manifest) == sorted(f"{name}.blend" for name in SCENES)
    for name in SCENES:   # what the build printed is what the saved file holds
        assert manifest[f"{name}.blend"] == scenes[name]["triangles"], name
    for figure in ("Fig. 1", "Fig. 2a", "Fig. 2b", "Fig. 2a textured", "Fig. 2b textured"):
        assert re.search(rf"Morpho scene {figure}: plant \d+ triangles, insect \d+ triangles",
                         run.output)


@pytest.mark.parametrize("figure", FIGURES)
def test_triangle_counts_are_the_papers(scenes, figure):
    counts = scenes[figure]["triangles"]
    for part, paper in PAPER[figure].items():
        assert abs(counts[part] - paper) <= 0.15 * paper, (part, counts[part], paper)
    assert counts["total"] == counts["plant"] + counts["insect"]


@pytest.mark.parametrize("figure", WITH_INSECT)
def test_without_the_insect_only_the_insect_is_gone(scenes, figure):
    with_insect, without = scenes[figure], scenes[f"{figure}_no_insect"]
    assert with_insect["insect_objects"] == ["Gold bug"]
    assert without["insect_objects"] == [] and without["triangles"].get("insect", 0) == 0
    assert without["triangles"]["plant"] == with_insect["triangles"]["plant"]
    assert without["triangles"]["total"] == with_insect["triangles"]["plant"]
    assert not any(m["film_preset"] for m in without["materials"].values())


@pytest.mark.parametrize("name", SCENES)
def test_scene_renders_with_morpho(scenes, name):
    result = scenes[name]
    assert result["error"] is None and result["engine"] == "MORPHO"
    assert not any("Error" in w or "non-finite" in w or "degenerate" in w
                   for w in result["warnings"]), result["warnings"]
    assert result["resolution"] == RESOLUTION[name.replace("_no_insect", "")]
    image = result["image"]
    width, height = (r * result["percentage"] // 100 for r in result["resolution"])
    assert image.shape == (height, width, 4)
    assert np.isfinite(image).all() and np.all(image[..., 3] == 1.0)
    rgb = image[..., :3]
    # Spectral colours outside the sRGB gamut (ColorChecker cyan under D65, yellows under F11,
    # interference colours) have slightly negative linear channels; nothing else may. Under the
    # HDR sky the films are lit more brightly than by the dim lamp world: there the negative
    # channel may reach a tenth of the pixel's brightest.
    floor = -0.1 * (np.maximum(rgb.max(axis=-1), 1.0) if name == "test_card_hdr" else 1.0)
    assert (rgb.min(axis=-1) > floor).all() and rgb.std() > 0.02 and rgb.max() - rgb.min() > 0.2


def _box_pixels(box, shape, grow):
    """Pixel rows/columns of a 0..1 box (top left origin), grown by `grow` of its size + 1 px."""
    height, width = shape
    x0, y0, x1, y1 = box
    dx, dy = (x1 - x0) * grow, (y1 - y0) * grow
    return (slice(max(int((y0 - dy) * height) - 1, 0), int(np.ceil((y1 + dy) * height)) + 1),
            slice(max(int((x0 - dx) * width) - 1, 0), int(np.ceil((x1 + dx) * width)) + 1))


@pytest.mark.parametrize("figure", WITH_INSECT)
def test_the_insect_is_where_the_camera_sees_it(scenes, figure):
    """Rendering with and without the insect differs where the insect projects (its shadow
    and the light it blocks stay close to it), and only there."""
    result = scenes[figure]
    x0, y0, x1, y1 = result["insect_box"]
    assert result["insect_in_front"] and 0.0 < x0 < x1 < 1.0 and 0.0 < y0 < y1 < 1.0
    width = x1 - x0
    if figure == "fig1":
        assert width > 0.3, "Fig. 1 is a close-up of the bug"
    if figure.startswith("fig2a"):
        assert width < 0.2, "the bug is small in the frame of Fig. 2a"
    changed = np.abs(result["image"][..., :3]
                     - scenes[f"{figure}_no_insect"]["image"][..., :3]).max(axis=-1) > 0.05
    near = np.zeros_like(changed)
    near[_box_pixels(result["insect_box"], changed.shape, 0.4)] = True
    inside = np.zeros_like(changed)
    inside[_box_pixels(result["insect_box"], changed.shape, 0.0)] = True
    assert changed.sum() >= 4
    assert (changed & near).sum() >= 0.95 * changed.sum()
    assert (changed & inside).sum() >= 0.1 * inside.sum()   # legs and antennae leave gaps


@pytest.mark.parametrize("figure", FIGURES)
def test_the_insect_carries_the_papers_film_under_a_d65_sun(scenes, figure):
    result = scenes[figure]
    shell = result["materials"]["Beetle shell"]
    assert shell["film_preset"] == FILM[figure] and shell["fake_user"] and shell["users"] >= 2
    assert all(m["fake_user"] for m in result["materials"].values())
    suns = [light for light in result["lights"] if light["type"] == "SUN"]
    assert len(suns) == 1 and suns[0]["spectrum"] == "D65"


@pytest.mark.parametrize("figure", WITH_INSECT)
def test_spectral_work_happens_on_the_insect_only(scenes, figure):
    """Dong et al.'s point: full-spectral work only where the scene needs it. The film-coated
    insect is the only spectral material, so the spectral mask covers the insect (and whatever
    mirrors it) and the scene without the insect does no spectral work at all."""
    result = scenes[figure]
    shell = result["materials"]["Beetle shell"]
    assert {"MorphoNodeMaterial", "MorphoNodeThinFilm"} <= set(shell["node_types"])
    mask = result["spectral_mask"]
    assert mask is not None and 0.0 < result["spectral_share"] < 0.5
    spectral = mask > 0.0
    near = np.zeros_like(spectral)
    near[_box_pixels(result["insect_box"], spectral.shape, 0.4)] = True
    assert spectral.sum() >= 4 and (spectral & near).sum() >= 0.95 * spectral.sum()
    without = scenes[f"{figure}_no_insect"]
    assert without["spectral_share"] == 0.0
    assert without["spectral_mask"] is None or not without["spectral_mask"].any()


@pytest.mark.parametrize("card, illuminant", [("test_card_d65", "D65"), ("test_card_f11", "F11")])
def test_test_card_has_every_film_and_the_colorchecker(scenes, card, illuminant):
    result = scenes[card]
    presets = result["film_presets"]
    assert len(presets) >= 8 and {"gold_500nm_on_copper", "soap_film_400nm"} <= set(presets)
    films = {m["film_preset"] for m in result["materials"].values() if m["film_preset"]}
    assert films == set(presets)
    patches = {m["reflectance"]: m for m in result["materials"].values() if m["reflectance"]}
    assert sorted(patches) == [f"CC{k:02d}" for k in range(1, 25)]
    assert all("MorphoNodeSpectrum" in m["node_types"] for m in patches.values())
    assert [light["spectrum"] for light in result["lights"]] == [illuminant]
    assert result["world_spectrum"] == illuminant


@pytest.mark.parametrize("textured", sorted(TEXTURED))
def test_textured_figure_is_its_figure_with_image_textured_blades_under_an_hdr(scenes, textured):
    """The textured figure has its figure's plant (same triangles), insect and film; its leaves
    (and petals) are a Principled BSDF fed by an sRGB Image Texture's Color and Alpha and a
    tangent-space Normal Map of a Non-Color image; its world is an Environment Texture of a
    float EXR; no lamp (the sun is in the HDR). Every image is a file beside the .blend, by a
    relative path, not packed."""
    result, figure = scenes[textured], scenes[TEXTURED[textured]]
    assert result["textured"] and not figure["textured"]
    assert result["triangles"] == figure["triangles"]
    assert result["materials"]["Beetle shell"]["film_preset"] == figure["materials"]["Beetle shell"]["film_preset"]
    assert result["lights"] == []
    leaf = result["materials"]["Leaf (textured)"]
    links = {(a, b, c, d) for a, b, c, d in leaf["links"]}
    assert {("ShaderNodeTexImage", "Color", "ShaderNodeBsdfPrincipled", "Base Color"),
            ("ShaderNodeTexImage", "Alpha", "ShaderNodeBsdfPrincipled", "Alpha"),
            ("ShaderNodeTexImage", "Color", "ShaderNodeNormalMap", "Color"),
            ("ShaderNodeNormalMap", "Normal", "ShaderNodeBsdfPrincipled", "Normal")} <= links
    assert "ShaderNodeTexEnvironment" in result["world"]["node_types"]
    assert result["uv_maps"]["Plant Leaves"] == ["UVMap"] and result["uv_maps"]["Plant Stems"] == []
    assert all(uv_maps == [] for uv_maps in figure["uv_maps"].values())
    images = result["images"]
    assert all(i["filepath"].startswith("//textures/") and i["exists"] and not i["packed"]
               for i in images.values()), images
    sky = images[result["world"]["environment_images"][0]]
    assert sky["is_float"] and sky["filepath"].endswith(".exr") and sky["size"] == [1024, 512]
    assert {i["colorspace"] for i in images.values() if not i["is_float"]} == {"sRGB", "Non-Color"}


def test_test_card_under_the_hdr_has_no_lamp_and_every_film(scenes):
    result, lamp_card = scenes["test_card_hdr"], scenes["test_card_d65"]
    assert result["lights"] == [] and result["world_spectrum"] is None
    assert "ShaderNodeTexEnvironment" in result["world"]["node_types"]
    assert result["film_presets"] == lamp_card["film_presets"]
    assert result["triangles"] == lamp_card["triangles"]
    sky = result["images"][result["world"]["environment_images"][0]]
    assert sky["is_float"] and sky["exists"] and sky["filepath"] == "//textures/sky_test_card.exr"


# The HDR skies the textured scenes write (sky_model.Sky's sky_radiance, the sun's Strength).
SKY_FILES = {"sky_fig2a_textured": 3.5, "sky_fig2b_textured": 3.5, "sky_test_card": 3.0}


def sky_file_radiance(path):
    """What an HDR sky file holds, read by oiiotool (not Blender): (the sun disc's irradiance at
    normal incidence, luminance x solid angle summed within 1 deg of the brightest texel; the
    mean luminance of the rest of the upper hemisphere; the brightest texel's luminance)."""
    channels = read_exr_channels(path)
    rgb = np.stack([channels[c] for c in "RGB"], axis=-1)[::-1]      # rows from the bottom
    height, width = rgb.shape[:2]
    luminance = rgb @ np.array([0.2126, 0.7152, 0.0722])
    d = sky_model.directions(width, height)
    solid = np.broadcast_to(sky_model.pixel_solid_angles(width, height), luminance.shape)
    sun = d @ d[np.unravel_index(np.argmax(luminance), luminance.shape)] > np.cos(np.radians(1.0))
    sky = (d[..., 2] > 0.0) & ~sun
    return (float((luminance * solid)[sun].sum()),
            float((luminance * solid)[sky].sum() / solid[sky].sum()), float(luminance.max()))


@pytest.mark.parametrize("name", sorted(SKY_FILES))
def test_hdr_sky_files_hold_the_linear_radiance_sky_model_made(built, name):
    """The EXR beside the .blend holds sky_model's radiance as it is: the sun disc brings the
    Strength it was made with and the sky its mean radiance. Blender 3.4 saved a "Linear" float
    image sRGB-encoded (scene_kit.image_file until issue 11: measured, the brightest texel 4.875
    instead of 4e4-6e4, the sun's irradiance 0.0017 instead of 3.5, the sky's mean 0.75 instead
    of 0.55)."""
    scenes_dir, _ = built
    irradiance, sky_mean, peak = sky_file_radiance(scenes_dir / "textures" / f"{name}.exr")
    assert irradiance == pytest.approx(SKY_FILES[name], rel=0.02), (irradiance, sky_mean, peak)
    assert sky_mean == pytest.approx(sky_model.Sky().sky_radiance, rel=0.03), (irradiance, sky_mean, peak)


def _patch_colours(result):
    image = result["image"]
    return {name: image[r - 2:r + 3, c - 2:c + 3, :3].reshape(-1, 3).mean(axis=0)
            for name, (r, c) in result["patch_pixels"].items()}


def test_colorchecker_greys_are_neutral_and_ordered_under_d65(scenes):
    colours = _patch_colours(scenes["test_card_d65"])
    greys = [colours[f"CC{k}"] for k in range(19, 25)]
    for grey in greys:
        assert (grey.max() - grey.min()) / grey.mean() < 0.08, grey
    luminance = [float(g @ [0.2126, 0.7152, 0.0722]) for g in greys]
    assert all(a > b for a, b in zip(luminance, luminance[1:])), luminance
    # White (CC19, reflectance ~0.9) over black (CC24, ~0.03): a wide range, as measured.
    assert luminance[0] / luminance[-1] > 10.0


def _core():
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core
    return morpho_core


@pytest.mark.parametrize("card, illuminant, tolerance", [("test_card_d65", "D65", 0.05),
                                                         ("test_card_f11", "F11", 0.07)])
def test_colorchecker_colours_match_colorimetry(scenes, card, illuminant, tolerance):
    """Each patch, relative to the white patch CC19, has the colour of its reflectance under
    the illuminant by CIE 1931 colorimetry at 1 nm (the core's xyz_from_reflectance), within
    `tolerance` of the patch's largest channel. Measured at these settings (25 %, 8 samples):
    2.5 % (D65, 16 bins) and 3.8 % (F11, composite; 16 uniform bins give 10 %)."""
    core = _core()
    wavelengths = np.arange(360.0, 831.0)
    rendered = _patch_colours(scenes[card])
    expected = {name: np.asarray(core.linear_srgb_from_xyz(np.asarray(core.xyz_from_reflectance(
        wavelengths, np.asarray(core.reflectance(name, wavelengths)), illuminant))))
        for name in rendered}
    balance = rendered["CC19"] / expected["CC19"]
    assert np.allclose(balance / balance[1], 1.0, atol=0.03), balance   # white stays white
    errors = {name: float(np.abs(rendered[name] - expected[name] * balance[1]).max()
                          / expected[name].max()) for name in rendered}
    assert max(errors.values()) < tolerance, errors


def test_f11_card_is_lit_by_a_warm_white(scenes):
    """F11's white (about 4000 K) is warmer than D65: the white patch is redder than blue."""
    white = _patch_colours(scenes["test_card_f11"])["CC19"]
    d65_white = _patch_colours(scenes["test_card_d65"])["CC19"]
    assert white[0] / white[2] > 1.2 * d65_white[0] / d65_white[2]


def test_the_exported_normals_of_a_scene_are_the_same_on_every_run(built, tmp_path):
    """Blender 3.4 sums vertex normals with atomic adds across threads: two evaluations of Fig. 1
    gave the gold bug's normals an ulp apart in ~1 % of the values, so a re-render or a farm
    frame split into tiles did not reproduce the whole frame. The export sums them itself in a
    fixed order (export/meshes.py: _vertex_normals): three runs, with 4 threads, give the same
    bytes."""
    scenes_dir, _ = built
    digests = []
    for run_index in range(3):
        out = tmp_path / f"normals_{run_index}.json"
        run = harness.run_blender([scenes_dir / "fig1.blend", "-t", 4, "--python-exit-code", "1", "--python",
                                   harness.SCRIPTS / "mesh_normals_digest.py", "--", out])
        assert run.returncode == 0, run.output[-4000:]
        digests.append(json.loads(out.read_text()))
    assert digests[0]["Gold bug"] is not None
    assert digests[1] == digests[0] and digests[2] == digests[0]


def test_a_scene_script_runs_on_its_own_command_line(tmp_path):
    output = tmp_path / "fig2b_no_insect.blend"
    relative = os.path.relpath(output, harness.ROOT)      # Blender runs in the repository root
    run = harness.run_blender(["--python-exit-code", "1", "--python",
                               harness.ROOT / "blend_scenes" / "fig2b.py", "--", "--output",
                               relative, "--no-insect", "--resolution-percentage", 10,
                               "--samples", 1])
    assert run.returncode == 0 and output.exists(), run.output[-4000:]
    run.assert_clean()
    assert re.search(r"Morpho scene Fig. 2b: plant \d+ triangles, total \d+ triangles", run.output)
    bad = harness.run_blender(["--python-exit-code", "1", "--python",
                               harness.ROOT / "blend_scenes" / "fig1.py", "--", "--output",
                               tmp_path / "x.blend", "--samples", "0"])
    assert bad.returncode != 0 and "--samples must be at least 1" in bad.output
    assert not (tmp_path / "x.blend").exists()


@pytest.mark.parametrize("name", GI_SCENES)
def test_gi_scenes_are_path_traced_with_cycles_light_paths(scenes, name):
    """The global illumination scenes (issue 10) save Morpho's path integrator at 8 bounces of
    every kind; the Cornell box has Diffuse walls, a Glossy GGX sphere, an area light and an
    Emission mesh; the interior a sun and a sky."""
    result = scenes[name]
    assert result["light_paths"] == {"integrator": "PATH", "max_bounces": 8}
    nodes = {n for m in result["materials"].values() for n in m["node_types"]}
    lights = sorted(light["type"] for light in result["lights"])
    if name == "cornell":
        assert {"ShaderNodeBsdfDiffuse", "ShaderNodeBsdfGlossy", "ShaderNodeEmission"} <= nodes
        assert lights == ["AREA"]
    else:
        assert lights == ["SUN"] and {"ShaderNodeBsdfDiffuse", "ShaderNodeBsdfGlossy"} <= nodes
