"""Morpho's nodes in the real Blender (scripts/nodes_cases.py, one Blender process): save and
reload with and without the add-on, the layer operators, Cycles ignoring Morpho nodes, a thin
film under a D65 sun against the core driven directly, a dielectric film on glass through the
Thin Film node against the double-precision reference (its colour and its spectral EXR, at two
thicknesses), and bad inputs reported, not crashing."""
import pathlib
import re
import sys

import numpy as np
import pytest

import harness

sys.path.insert(0, str(harness.ROOT / "tests" / "python"))
sys.path.insert(0, str(harness.BUILD_DIR / "python"))
sys.path.insert(0, str(harness.ROOT / "bench"))


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    out = tmp_path_factory.mktemp("nodes")
    results, run = harness.run_script("nodes_cases.py", out)
    sections = dict(re.findall(r"@@case (\w+)\n(.*?)@@end \1", run.output, re.S))
    for name, result in {**results["renders"], "cycles": results["cycles"]}.items():
        result["log"] = sections[name]
        result["warnings"] = [l for l in sections[name].splitlines() if l.startswith("Warning: Morpho:")]
        if (out / f"{name}.npy").exists():
            result["image"] = np.load(out / f"{name}.npy")
    results["_dir"] = out
    return results


def test_nodes_and_light_spectra_survive_save_and_reload(cases):
    trip = cases["round_trip"]
    saved = trip["saved"]
    bug = saved["material:GoldBug"]["nodes"]
    assert set(n["type"] for n in bug.values()) == {"MorphoNodeMaterial", "MorphoNodeThinFilm",
                                                    "MorphoNodeSpectrum", "MorphoNodeConductor"}
    assert bug["Thin Film"]["properties"]["layers"][-1]["n"] == pytest.approx(1.38)
    assert bug["Spectrum"]["properties"]["source"] == "COMPOSITE"
    assert len(bug["Spectrum"]["properties"]["spikes"]) == 2
    assert saved["light_settings"]["SunF11"]["spectrum"]["illuminant"] == "F11"
    assert [w["spectrum"]["cct"] for w in saved["world_settings"].values()] == [7500.0]
    assert trip["reloaded"] == saved


def test_file_opens_without_the_addon_and_loses_nothing_when_resaved(cases, tmp_path):
    saved = cases["round_trip"]["saved"]
    resaved = tmp_path / "resaved.blend"
    empty_scripts = tmp_path / "no_addons"
    empty_scripts.mkdir()
    raw, _ = harness.run_script("nodes_cases.py", tmp_path / "raw", "raw", cases["_dir"] / "nodes.blend",
                                resaved, user_scripts=empty_scripts)
    bug = raw["GoldBug"]
    assert bug["nodes"] == len(saved["material:GoldBug"]["nodes"]) + 2   # + Output, Diffuse
    assert bug["links"] == len(saved["material:GoldBug"]["links"])
    assert {"layers", "source", "spikes"} <= set(bug["stored"])   # the values are kept as ID properties
    assert "morpho" in raw["light_keys"]
    state, _ = harness.run_script("nodes_cases.py", tmp_path / "state", "state", resaved)
    assert state == saved                                         # values and links intact


def test_layer_operators_and_presets(cases):
    steps = cases["operators"]
    assert len(steps["preset"]) == 10 and steps["preset"][0][0] == "TiO2"
    assert steps["added"] == [11, 2, "SiO2"]                    # a copy below the selected layer
    assert steps["moved"] == 0 and steps["removed"] == 10
    assert steps["soap"] == [["water", 400.0], "CONSTANT", 1.0]
    assert steps["full_add"] == ["CANCELLED"]                   # 256 layers at most
    assert steps["spikes"] == [pytest.approx(550.0)]
    assert steps["poll"] == [True, False, False]


def test_spectrum_preview_is_computed_headless(cases):
    size, error, spread = cases["operators"]["preview"]
    assert error is None and size == [128, 128] and spread > 0.05   # a plot, not a blank image


def test_cycles_renders_morpho_materials_without_error(cases):
    result = cases["cycles"]
    assert result["error"] is None and "Error" not in result["log"]
    assert np.isfinite(result["image"]).all()


def rendered(cases, name):
    result = cases["renders"][name]
    assert result["error"] is None, result["error"]
    assert np.isfinite(result["image"]).all()
    return result


def direct_film_render(size=16):
    """The film scene built from hand-written plain data and rendered by the core itself."""
    import morpho_core
    import render_scenes
    scene = morpho_core.Scene()
    vertices, triangles = render_scenes.quad_arrays(half=1.0)
    material = scene.add_material({"name": "FilmD65", "elements": [
        {"type": "diffuse", "color": [0.04, 0.03, 0.02]},
        {"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.3}]})
    scene.add_instance(scene.add_mesh("plane", vertices, triangles), np.eye(4), [material])
    sun = render_scenes.rotation_x(0.4)           # the script's sun: rotation_euler (0.4, 0, 0)
    sun[:3, 3] = (0.0, 0.0, 10.0)
    scene.add_light({"type": "SUN", "matrix": sun, "strength": 3.0, "angle": 0.0,
                     "spectrum": {"kind": "illuminant", "name": "D65"}})
    scene.set_world({"color": [0.0, 0.0, 0.0], "strength": 0.0})
    scene.set_camera({"type": "ORTHO", "matrix": render_scenes.translation(0, 0, 3), "ortho_scale": 2.0,
                      "resolution_x": size, "resolution_y": size, "clip_start": 0.1, "clip_end": 100.0})
    return scene.render({"samples": 4})


def test_thin_film_under_d65_renders_as_the_core_says(cases):
    image = rendered(cases, "film_d65")["image"][..., :3]
    direct = direct_film_render()
    assert np.allclose(image.mean(axis=(0, 1)), direct["combined"][..., :3].mean(axis=(0, 1)), rtol=0.01)
    assert np.allclose(image, direct["combined"][..., :3], rtol=0.05, atol=1e-4)
    # Coloured as a gold film is: red > green > blue, far from grey.
    r, g, b = image.mean(axis=(0, 1))
    assert r > g > b and b < 0.7 * r
    assert direct["stats"]["spectral_share"] > 0.9
    assert "Spectral" in cases["renders"]["film_d65"]["log"]   # the stats line shows the share


FILM_N, GLASS_N = 2.0, 1.5
FILM_ON_GLASS_NM = {"film_glass_120": 120.0, "film_glass_1200": 1200.0}   # as nodes_cases.py
FILM_DELTA_E_TOLERANCE = 0.25   # CIEDE2000; measured 0.031 (120 nm) and 0.050 (1200 nm) at 32 bins


def film_on_glass_delta_e(rgb, thickness_nm):
    import stability_chart as sc
    from metrics import delta_e2000, lab_from_linear_srgb
    reference = sc.film_reference_rgb([(FILM_N, thickness_nm)], 0.0, GLASS_N)
    return float(delta_e2000(lab_from_linear_srgb(rgb), lab_from_linear_srgb(reference)))


def test_thin_film_node_colour_follows_its_thickness(cases):
    """A 120 nm n = 2 film on glass is magenta-red; ten times thicker its fringes crowd together
    and it is nearly grey (17.8 dE apart). Each render is within a fraction of a dE of its
    double-precision reference (R x D65 on a 0.02 nm grid)."""
    colours = {}
    for name, thickness_nm in FILM_ON_GLASS_NM.items():
        image = rendered(cases, name)["image"][..., :3]
        assert np.ptp(image, axis=(0, 1)).max() < 1e-5          # one colour: normal incidence everywhere
        colours[name] = image.mean(axis=(0, 1))
        error = film_on_glass_delta_e(colours[name], thickness_nm)
        assert error < FILM_DELTA_E_TOLERANCE, f"{thickness_nm:g} nm film: {error:.3f} dE from the reference " \
                                               f"(tolerance {FILM_DELTA_E_TOLERANCE})"
    from metrics import delta_e2000, lab_from_linear_srgb
    apart = float(delta_e2000(lab_from_linear_srgb(colours["film_glass_120"]), lab_from_linear_srgb(colours["film_glass_1200"])))
    assert apart > 10.0, f"the two thicknesses render only {apart:.2f} dE apart"


def test_thin_film_node_spectral_exr_holds_the_films_spectrum_band_by_band(cases):
    """The core's spectral EXR of the Blender render, read with oiiotool: band l (from its
    channel name) is R(0 deg, l) x D65's average over the bin, R from Airy's formula."""
    import thin_film_reference as reference
    from exr_channels import read_spectral_exr
    from spectral_reference import d65_bin_averages, xyz_of_bands, xyz_of_rgb
    wavelengths, bands, rgb = read_spectral_exr(cases["_dir"] / "film_glass_120_spectral_1.exr")
    assert len(wavelengths) == 32
    reflectance = 0.5 * sum(reference.airy(pol, 1.0, FILM_N, 120.0, GLASS_N, 0.0, wavelengths) for pol in "sp")
    expected = reflectance * d65_bin_averages(32)
    worst = float(np.max(np.abs(bands / expected - 1.0)))
    # Measured 2.2e-6; a 5 % scale or the order reversed is >= 5e-2 off.
    assert worst < 2e-5, f"EXR bands off by up to {worst:.2e} of R x D65 (tolerance 2e-5)"
    frame = rendered(cases, "film_glass_120")["image"][..., :3]
    np.testing.assert_allclose(rgb, frame, rtol=1e-5, atol=1e-7)        # the same picture, same rows
    xyz_bands, xyz_frame = xyz_of_bands(bands, 32), xyz_of_rgb(frame)
    worst = float(np.max(np.abs(xyz_bands - xyz_frame)) / xyz_frame.max())
    assert worst < 1e-5, f"XYZ of the EXR bands vs Combined: {worst:.2e} of the peak (measured 2.7e-7, tolerance 1e-5)"


def test_a_texture_linked_into_a_spectrum_node_gives_each_pixel_its_texel_upsampled(cases):
    """Image Texture -> Spectrum (From RGB) Color -> Diffuse, in Blender: the element is spectral
    with the texel's colour upsampled per hit, so every pixel integrates back to its own texel
    (40 bins: within 3e-3) and all 16 texels show (2 x 2 pixels each)."""
    result = rendered(cases, "spectrum_texture")
    assert result["warnings"] == [], result["warnings"]
    pixels = result["image"][..., :3].reshape(-1, 3).astype(np.float64)
    texels = np.asarray(result["texels"])
    distance = np.abs(pixels[:, None, :] - texels[None, :, :]).max(axis=2)
    nearest = distance.argmin(axis=1)
    assert distance.min(axis=1).max() < 3e-3, distance.min(axis=1).max()
    assert sorted(np.bincount(nearest, minlength=16)) == [4] * 16


def test_rgb_material_without_morpho_nodes_stays_rgb(cases):
    result = rendered(cases, "plain_rgb")
    assert "Spectral 0.0% (off (no spectral elements))" in result["log"]
    image = result["image"][..., :3]
    assert np.allclose(image[..., 0], image[..., 1], rtol=1e-3) and np.allclose(image[..., 1], image[..., 2], rtol=1e-3)


@pytest.mark.parametrize("case, expected", [
    ("missing_csv", ["no_such_file.csv' does not exist"]),
    ("malformed_csv", ["malformed.csv:3", "left out"]),
    ("bad_layers", ["layer 2 has zero thickness", "negative or non-finite thickness", "Thickness Scale -1"]),
    ("thousand_layers", ["1001 layers", "at most 256"]),
    ("unconnected", ["nothing connected", "renders black"]),
])
def test_bad_inputs_give_a_warning_and_render(cases, case, expected):
    result = rendered(cases, case)
    text = " ".join(result["warnings"])
    for fragment in expected:
        assert fragment in text, (fragment, result["warnings"])
    assert "Error" not in result["log"]
