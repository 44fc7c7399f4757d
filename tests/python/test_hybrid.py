"""The paper's method end to end: hybrid vs full spectral vs RGB on the same scene."""
import pathlib
import sys

import numpy as np
import pytest

from render_scenes import gold_bug_scene

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
from metrics import XYZ_FROM_LINEAR_SRGB, image_delta_e  # noqa: E402
from todays_bounds import assert_no_worse_than  # noqa: E402

SAMPLES = 4
SHORTCUT_PATH, INTEGRATED_PATH = 3.69, 1.37  # measured 3.687 and 1.372


def render(scene, mode, integrator="path", **spectral):
    settings = {"samples": SAMPLES, "mode": mode, "max_depth": 4, "spectrum": True, "integrator": integrator}
    if spectral:
        settings["spectral"] = spectral
    return scene.render(settings)


def test_hybrid_equals_spectral_when_every_element_and_light_is_spectral():
    all_spectral = dict(
        ground={"name": "Ground", "elements": [{"type": "spectral_diffuse", "reflectance": {"kind": "reference", "name": "CC14"}}]},
        shell={"name": "Shell", "elements": [{"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.25}]},
        world={"color": [1, 1, 1], "strength": 0.3, "spectrum": {"kind": "daylight", "cct": 9000}},
    )
    hybrid = render(gold_bug_scene(**all_spectral), "hybrid", samples=16)
    spectral = render(gold_bug_scene(**all_spectral), "spectral", samples=16)
    assert hybrid["stats"]["spectral_share"] == pytest.approx(1.0)
    np.testing.assert_allclose(hybrid["combined"], spectral["combined"], rtol=2e-3, atol=1e-5)
    assert np.all(hybrid["rgb_part"] == 0.0)


def test_a_mirror_film_sees_an_rgb_world_in_the_worlds_spectral_form():
    # The world is RGB, everything else spectral: the film's reflected rays that escape must
    # take the world's precomputed spectrum (what its direct light and spectral mode use), not
    # the RGB converted at the film through the primaries (a different metamer).
    scene = dict(
        ground={"name": "Ground", "elements": [{"type": "spectral_diffuse", "reflectance": {"kind": "reference", "name": "CC14"}}]},
        shell={"name": "Shell", "elements": [{"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.0}]},
        world={"color": [0.05, 0.2, 0.9], "strength": 1.0},
    )
    hybrid = render(gold_bug_scene(**scene), "hybrid", samples=16)
    spectral = render(gold_bug_scene(**scene), "spectral", samples=16)
    shell = hybrid["spectral_mask"] == 1.0  # every sample on the shell (edge pixels also see sky)
    assert shell.sum() > 100
    # On the shell; where the camera sees the sky itself hybrid keeps its exact RGB, spectral
    # mode its 16-bin spectrum's RGB.
    np.testing.assert_allclose(hybrid["combined"][shell], spectral["combined"][shell], rtol=2e-3, atol=1e-5)


def test_hybrid_equals_rgb_when_no_element_is_spectral():
    rgb_only = dict(shell={"name": "Plastic", "elements": [
        {"type": "diffuse", "color": [0.6, 0.1, 0.1]},
        {"type": "glossy", "color": [1, 1, 1], "roughness": 0.2, "fresnel": "dielectric"}]})
    hybrid = render(gold_bug_scene(**rgb_only), "hybrid")
    rgb = render(gold_bug_scene(**rgb_only), "rgb")
    np.testing.assert_array_equal(hybrid["combined"], rgb["combined"])
    assert hybrid["stats"]["spectral_share"] == 0.0
    assert hybrid["stats"]["spectral"].startswith("off")


def test_hybrid_matches_the_one_nanometre_reference_on_the_gold_bug():
    # The Whitted tracer makes the same decisions at 16 and 401 bins, so the difference is the
    # representation's alone; path-traced noise (lobe choices follow the spectral albedo) would
    # swamp it at 4 samples. The path tracer's convergence to spectral is test_hybrid_paths.py's.
    reference = render(gold_bug_scene(), "spectral", "whitted", samples=401)  # 1 nm bins over 380-780 nm
    hybrid = render(gold_bug_scene(), "hybrid", "whitted", samples=16)
    shell = hybrid["spectral_mask"] > 0.5
    assert shell.sum() > 100  # the bug covers part of the frame
    de_all = image_delta_e(hybrid["combined"], reference["combined"])
    de_shell = image_delta_e(hybrid["combined"], reference["combined"], mask=shell)
    # Measured mean dE2000 0.117 over the image (the RGB ground against its upsampled spectrum)
    # and 0.058 on the shell; a 3 % brighter shell is 0.46 on the shell, 0.18 over the image.
    assert de_all["mean"] < 0.3, f"{de_all} (measured mean 0.117, tolerance 0.3)"
    assert de_shell["mean"] < 0.2, f"{de_shell} (measured mean 0.058, tolerance 0.2)"
    # The shell's brightness on its own: luminance ratio measured 0.9983.
    y = XYZ_FROM_LINEAR_SRGB[1]
    ratio = float((hybrid["combined"][..., :3] @ y)[shell].sum() / (reference["combined"][..., :3] @ y)[shell].sum())
    assert abs(ratio - 1.0) < 0.01, f"shell luminance hybrid / 1 nm reference = {ratio:.4f} (tolerance 1 %)"
    # Only the shell did spectral work: the share of shading points is well below one.
    assert 0.0 < hybrid["stats"]["spectral_share"] < 0.6


@pytest.mark.parametrize("mode", ["hybrid", "spectral", "rgb", "rgb_integrated"])
@pytest.mark.parametrize("representation", ["sampled", "hero"])
def test_no_nan_and_no_negative_radiance_in_any_pass(mode, representation):
    result = render(gold_bug_scene(), mode, representation=representation, samples=8)
    spectral_work = mode in ("hybrid", "spectral")
    assert (result["spectrum"] is not None) == spectral_work
    for name in ("combined", "rgb_part", "spectral_part", "spectral_mask", "spectrum"):
        values = result[name]
        if values is None:
            continue
        assert np.all(np.isfinite(values)), name
        assert np.all(values >= 0.0), (name, values.min())
    assert result["stats"]["dropped_samples"] == 0


@pytest.mark.parametrize("integrator", ["whitted", "path"])
def test_modes_differ_where_the_film_is_and_agree_elsewhere(integrator):
    results = {m: render(gold_bug_scene(), m, integrator) for m in ("hybrid", "rgb", "rgb_integrated")}
    mask = results["hybrid"]["spectral_mask"] > 0.5
    if integrator == "whitted":
        # Without indirect light a pixel no sample of which met the film is the same in every
        # mode. (Path-traced light reaches every pixel from the film too.)
        untouched = results["hybrid"]["spectral_mask"] == 0.0
        for m in ("rgb", "rgb_integrated"):
            np.testing.assert_array_equal(results[m]["combined"][untouched], results["hybrid"]["combined"][untouched])
    # The classic three-wavelength shortcut is visibly off on the film, integration closer: bounds
    # that allow either to improve, not expected values. Measured mean dE2000 on the film: Whitted
    # 2.81 / 0.78; path at 4 samples 3.69 / 1.37 (the renders are deterministic;
    # the path figures include the noise of paths that diverge between modes).
    today = {"whitted": (2.81, 0.78), "path": (SHORTCUT_PATH, INTEGRATED_PATH)}[integrator]
    shortcut = image_delta_e(results["rgb"]["combined"], results["hybrid"]["combined"], mask=mask)["mean"]
    integrated = image_delta_e(results["rgb_integrated"]["combined"], results["hybrid"]["combined"], mask=mask)["mean"]
    assert_no_worse_than(shortcut, today[0], "rgb mode vs hybrid on the film")
    assert_no_worse_than(integrated, today[1], "rgb_integrated vs hybrid on the film")


def test_spectral_exr_is_readable_by_oiiotool(tmp_path):
    import shutil
    import subprocess
    path = tmp_path / "bug.exr"
    result = gold_bug_scene(16, 16).render({"samples": 1, "spectral": {"samples": 8}, "spectral_exr": str(path)})
    assert path.exists()
    if shutil.which("oiiotool") is None:
        pytest.skip("oiiotool (Debian openimageio-tools) is not installed")
    info = subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout
    for wavelength in result["wavelengths_nm"]:
        assert "S0.%snm" % ("%f" % wavelength).replace(".", ",") in info
    assert "spectralLayoutVersion" in info and "12 channel" in info  # R, G, B, A + 8 wavelengths


def film_shell(layers):
    return {"name": "Film", "elements": [{"type": "diffuse", "color": [0.05, 0.05, 0.05]},
                                         {"type": "thin_film", "layers": layers, "substrate": 1.0, "roughness": 0.2}]}


def chosen_bins(result):
    text = result["stats"]["spectral"]
    assert text.startswith("auto: sampled"), text
    return int(text.split("sampled ")[1].split(" bins")[0])


def test_auto_models_no_more_than_the_scene_needs():
    auto = {"samples": 2, "spectral": {"representation": "auto"}}
    # No spectral element: spectral work is off altogether.
    plain = gold_bug_scene(16, 16, shell={"name": "Plastic", "elements": [{"type": "diffuse", "color": [0.5, 0.2, 0.2]}]})
    assert plain.render(auto)["stats"]["spectral"].startswith("off")
    # Thicker films fringe faster in wavelength: auto picks more bins for them.
    thin = chosen_bins(gold_bug_scene(16, 16, shell=film_shell([{"n": 1.5, "thickness_nm": 300}])).render(auto))
    thick = chosen_bins(gold_bug_scene(16, 16, shell=film_shell([{"n": 1.5, "thickness_nm": 5000}])).render(auto))
    assert thick > 2 * thin
    # A tighter tolerance never picks fewer bins.
    tight = {"samples": 2, "spectral": {"representation": "auto", "tolerance": 0.1}}
    assert chosen_bins(gold_bug_scene(16, 16, shell=film_shell([{"n": 1.5, "thickness_nm": 300}])).render(tight)) >= thin


@pytest.mark.parametrize("thickness_nm", [400, 2000])
def test_auto_meets_its_tolerance_against_the_reference(thickness_nm):
    shell = film_shell([{"n": 1.45, "thickness_nm": thickness_nm}])
    reference = render(gold_bug_scene(shell=shell), "spectral", samples=401)
    result = gold_bug_scene(shell=shell).render({"samples": SAMPLES, "max_depth": 4, "spectral": {"representation": "auto"}})
    film = result["spectral_mask"] > 0.5
    # The hybrid's own RGB-element error is tiny under D65; the representation error is bounded by auto.
    assert image_delta_e(result["combined"], reference["combined"], mask=film)["mean"] < 0.5


def test_combined_is_the_same_with_and_without_the_hybrid_passes():
    # Without the passes the film sums each sample's RGB part + RGB(spectral part) directly; with
    # them it keeps the parts apart and adds them at the end: the same sum, up to float rounding.
    apart = gold_bug_scene(24, 24).render({"samples": 4, "hybrid_passes": True})
    summed = gold_bug_scene(24, 24).render({"samples": 4, "hybrid_passes": False})
    assert summed["rgb_part"] is None and summed["spectrum"] is None
    np.testing.assert_allclose(summed["combined"], apart["combined"], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(apart["rgb_part"] + apart["spectral_part"], apart["combined"][..., :3], rtol=1e-5, atol=1e-6)
