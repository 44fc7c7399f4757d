"""Renders through the real Blender with Morpho: image orientation, film transparency, and bad
input (empty scene, no lights, broken geometry, no material, 1x1, 8K, absurd resolution), each
with the message Blender's report shows. One Blender process renders all cases."""
import re

import numpy as np
import pytest

import harness


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    out = tmp_path_factory.mktemp("render")
    results, run = harness.run_script("render_cases.py", out)
    sections = dict(re.findall(r"@@case (\w+)\n(.*?)@@end \1", run.output, re.S))
    for name, result in results.items():
        result["log"] = sections[name]
        result["warnings"] = [line for line in sections[name].splitlines()
                              if line.startswith("Warning: Morpho:")]
        if (out / f"{name}.npy").exists():
            result["image"] = np.load(out / f"{name}.npy")
    return results


def rendered(renders, name):
    result = renders[name]
    assert result["error"] is None, result["error"]
    assert not any("non-finite" in w for w in result["warnings"]), result["warnings"]
    if "image" in result:
        assert np.isfinite(result["image"]).all()
    return result


def test_image_is_upright_and_not_mirrored(renders):
    image = rendered(renders, "orientation")["image"]
    height, width = image.shape[:2]
    top_left = image[: height // 2 - 1, : width // 2 - 1, :3]
    rest = [image[height // 2 + 1:, :, :3], image[:, width // 2 + 1:, :3]]
    assert np.allclose(top_left, 1.0, atol=1e-4)       # the white emitter, radiance 1
    assert all(np.all(part == 0.0) for part in rest)    # black world elsewhere
    assert np.all(image[..., 3] == 1.0)                 # opaque film


def test_transparent_film_gives_coverage_as_alpha(renders):
    image = rendered(renders, "transparent")["image"]
    height, width = image.shape[:2]
    alpha = image[..., 3]
    assert np.all(alpha[: height // 2 - 1, : width // 2 - 1] == 1.0)
    assert np.all(alpha[height // 2 + 1:] == 0.0) and np.all(alpha[:, width // 2 + 1:] == 0.0)
    assert np.all(image[height // 2 + 1:, :, :3] == 0.0)   # the grey world is not drawn
    edge = alpha[height // 2 - 1: height // 2 + 1, : width // 2 - 1]
    assert np.all((edge >= 0.0) & (edge <= 1.0))


def test_empty_scene_shows_the_world_and_says_so(renders):
    result = rendered(renders, "empty")
    assert np.allclose(result["image"][..., :3], [0.2, 0.3, 0.4], atol=1e-5)
    assert any("no visible mesh objects" in w for w in result["warnings"])


def test_scene_without_lights_is_black_with_a_warning(renders):
    result = rendered(renders, "unlit")
    assert np.all(result["image"][..., :3] == 0.0)
    assert any("no lights" in w for w in result["warnings"])


def test_broken_geometry_is_skipped_with_warnings(renders):
    result = rendered(renders, "bad_geometry")
    warnings = " ".join(result["warnings"])
    assert "'Broken'" in warnings and "degenerate" in warnings and "NaN/Inf" in warnings
    assert result["image"][..., :3].max() > 0.0


def test_objects_without_material_render_default_grey(renders):
    image = rendered(renders, "no_material")["image"]
    lit = image[image.shape[0] // 2:, :, :3].reshape(-1, 3)
    assert lit.min() > 0.0
    assert np.allclose(lit[:, 0], lit[:, 1], rtol=1e-5) and np.allclose(lit[:, 1], lit[:, 2], rtol=1e-5)


def test_one_pixel_render(renders):
    result = rendered(renders, "tiny")
    assert result["shape"] == [1, 1, 4] and result["image"][0, 0, :3].max() > 0.0


def test_8k_single_sample_finishes(renders):
    result = rendered(renders, "8k")
    assert "Done |" in result["log"]
    # A hang guard, not a benchmark: on the 2-core test machine it takes about 20 s.
    assert result["seconds"] < 240


def test_absurd_resolution_fails_clearly_before_allocating(renders):
    error = renders["huge"]["error"]
    assert error and "65536x65536" in error and "GiB" in error and "lower the resolution" in error


def test_render_region_is_the_matching_part_of_the_frame(renders):
    full = rendered(renders, "region_full")["image"]
    region = rendered(renders, "region")["image"]
    assert region.shape == (16, 24, 4)                 # 48x32 frame, x 0.25-0.75, top half
    assert np.allclose(region, full[:16, 12:36], atol=1e-6)


def test_every_element_type_renders(renders):
    image = rendered(renders, "all_elements")["image"]
    assert image[..., :3].max() > 0.0


def test_status_shows_the_phases(renders):
    log = renders["all_elements"]["log"]
    for phase in ("Exporting scene", "Building scene", "Building BVH", "Rendering 100%", "Done | Export"):
        assert phase in log, phase


def test_zero_size_and_zero_power_lights_are_skipped_with_a_warning(renders):
    """Issue 10, bad input: each degenerate light is named in Blender's report; the sun still
    lights the ground."""
    result = rendered(renders, "degenerate_lights")
    skipped = [w for w in result["warnings"] if "zero area or power and is skipped" in w]
    assert len(skipped) == 2, result["warnings"]
    assert any("'Flat area'" in w for w in skipped) and any("'Dark point'" in w for w in skipped)
    assert result["image"][..., :3].max() > 0.0


def _wall_patch(image):
    """The middle of the wall's camera-facing side (the sun lights only its back)."""
    height, width = image.shape[:2]
    return image[height // 2 - 4: height // 2, width // 2 - 4: width // 2 + 4, :3]


def test_bounces_zero_everywhere_is_direct_light_only(renders):
    """Every bounce cap at 0 (Cycles' meaning: direct light only): the wall's side in the sun's
    shadow gets nothing; at 8 bounces the sunlit ground lights it."""
    zero = rendered(renders, "bounces_zero")["image"]
    eight = rendered(renders, "bounces_eight")["image"]
    assert np.all(_wall_patch(zero) == 0.0)
    assert _wall_patch(eight).mean() > 0.005     # measured 0.014 at 16 samples
    assert zero[..., :3].max() > 0.1          # the sunlit ground, lit directly


def test_closed_mirror_box_terminates(renders):
    """Perfect mirrors all round and caps of 1024 bounces: every path runs to the cap (Russian
    roulette keeps a throughput of 1) and ends; the image is finite and shows the lamp."""
    result = rendered(renders, "mirror_box")
    assert "Done |" in result["log"]
    assert result["image"][..., :3].max() > 0.0
    assert result["seconds"] < 120         # a hang guard: a few seconds on the test machine
