"""Deterministic rendering (issue 17): a pixel's samples depend on the seed, the frame, the pixel
and the sample index only, never on the tile, thread or render region that traces it. So a frame
rendered as regions on several machines and pasted together equals the whole-frame render, and
a re-run reproduces it bit for bit: what `farm/morpho-farm --tiles` relies on.

The scene has every kind of work a tile can differ in: a thin film (spectral part, hero and
sampled bins), RGB diffuse and glossy elements, a D65 sun and an RGB world. Both integrators: the
path tracer (the default) draws every bounce's light, lobe, direction and roulette from the
pixel's named dimensions (render/sample_stream.h PathDimension), so its paths are reproducible
too."""
import numpy as np
import pytest

from render_scenes import gold_bug_scene

WIDTH, HEIGHT = 45, 37   # odd sizes: the split below is not on 8-pixel packet boundaries
PASSES = ("combined", "rgb_part", "spectral_part", "spectral_mask", "spectrum")


INTEGRATORS = ("path", "whitted")


def render(scene, integrator, **changes):
    settings = {"samples": 3, "integrator": integrator, "max_depth": 4, "max_bounces": 6,
                "threads": 2, "seed": 5, "frame": 7,
                "hybrid_passes": True, "spectrum": True,
                "spectral": {"representation": "sampled", "samples": 12}}
    settings.update(changes)
    return scene.render(settings)


def passes(output):
    return {name: np.asarray(output[name], np.float64) for name in PASSES}


def split(width, height, columns, rows):
    """Regions [x0, y0, x1, y1] (rows counted from the top) covering the frame, as the farm cuts
    it: x0 = floor(i * W / C)."""
    xs = [i * width // columns for i in range(columns + 1)]
    ys = [j * height // rows for j in range(rows + 1)]
    return [[xs[i], ys[j], xs[i + 1], ys[j + 1]] for j in range(rows) for i in range(columns)]


@pytest.fixture(scope="module")
def scene():
    return gold_bug_scene(WIDTH, HEIGHT)


@pytest.fixture(scope="module", params=INTEGRATORS)
def integrator(request):
    return request.param


@pytest.fixture(scope="module")
def whole(scene, integrator):
    output = render(scene, integrator)
    assert output["stats"]["integrator"] == integrator
    assert output["spectrum"] is not None and output["stats"]["spectral_share"] > 0.05
    return passes(output)


@pytest.mark.parametrize("representation", ["sampled", "hero"])
def test_regions_pasted_together_equal_the_whole_frame(scene, integrator, representation):
    spectral = {"representation": representation, "samples": 12 if representation == "sampled" else 4}
    whole_output = render(scene, integrator, spectral=spectral)
    whole = passes(whole_output)
    pasted = {name: np.zeros_like(image) for name, image in whole.items()}
    # Tiles do not trace what they do not show: their rays add up to the whole frame's.
    rays = ("primary_rays", "shadow_rays", "secondary_rays", "shading_points")
    traced = dict.fromkeys(rays, 0)
    for x0, y0, x1, y1 in split(WIDTH, HEIGHT, 3, 2):
        output = render(scene, integrator, spectral=spectral, region=[x0, y0, x1, y1], threads=1, tile_size=5)
        for key in rays:
            traced[key] += output["stats"][key]
        tile = passes(output)
        for name, image in tile.items():
            assert image.shape[:2] == (y1 - y0, x1 - x0), f"{name}: a region render is its region's size"
            pasted[name][y0:y1, x0:x1] = image
    for name in PASSES:
        assert np.abs(pasted[name] - whole[name]).max() <= 1e-5, name
    assert traced == {key: whole_output["stats"][key] for key in rays}


def test_threads_and_tile_size_do_not_change_a_pixel(scene, integrator, whole):
    for changes in ({"threads": 1}, {"tile_size": 7}, {"threads": 1, "tile_size": 64}):
        other = passes(render(scene, integrator, **changes))
        for name in PASSES:
            assert np.array_equal(other[name], whole[name]), (name, changes)


def test_a_rerun_reproduces_the_frame_bit_for_bit(scene, integrator, whole):
    again = passes(render(scene, integrator))
    for name in PASSES:
        assert np.array_equal(again[name], whole[name]), name


def test_the_frame_draws_a_new_pattern_of_the_same_picture(scene, integrator, whole):
    """Another frame (animated seed) changes the noise, not the expected image: the two differ
    per pixel but agree on average, within 4 standard errors of the per-pixel differences (the
    pixels' streams are independent; at 3 samples the path tracer's noise is far above the
    Whitted tracer's). Frame 0 is the pattern renders had before the frame."""
    other = passes(render(scene, integrator, frame=8))["combined"][..., :3]
    mine = whole["combined"][..., :3]
    assert np.abs(other - mine).max() > 1e-3
    difference = (other - mine).mean(axis=-1).ravel()
    standard_error = difference.std() / np.sqrt(difference.size)
    assert abs(difference.mean()) < 4.0 * standard_error, (difference.mean(), standard_error)
    default = passes(render(scene, integrator, frame=0))["combined"]
    unset = scene.render({"samples": 3, "integrator": integrator, "max_depth": 4, "max_bounces": 6,
                          "threads": 2, "seed": 5, "hybrid_passes": True,
                          "spectrum": True, "spectral": {"representation": "sampled", "samples": 12}})
    assert np.array_equal(np.asarray(unset["combined"], np.float64), default)
