"""The path integrator's images against ones main rendered before its speed work (issue 10: path
rays >= 60 % of bare Embree). A speed-up must not change the picture: the same seeds draw the
same samples, so the pixels are the same up to float rounding. `--compare` prints the largest
difference to the references (0.0 for the speed work: bit for bit).

The test allows a few pixels to move, so that a change meant to alter rare events only (a shadow
ray's end point, a fixed grazing case) keeps these references: at least 95 % of the pixels match
within float rounding, and the image's mean within 1 %. A bias (a lost light path, a
double-counted light, a wrong MIS weight) or a different draw of the samples moves nearly every
pixel and fails it.

The references were rendered by main at db65180 (tests/python/pinned/path_images.npz); a change
that is meant to alter the picture re-records them and says so in its commit. The two film cases
with fixed wavelengths (bug_hybrid_sampled, bug_camera_passes) were re-recorded by perf in session
9, when every film evaluation at fixed wavelengths began to read the film's cosine table (within
3e-5 of the exact kernel in reflectance; the images moved by at most 2.9e-6):

    PYTHONPATH=build/python /usr/bin/python3 tests/python/test_render_path_pinned.py --record
    PYTHONPATH=build/python /usr/bin/python3 tests/python/test_render_path_pinned.py --compare
"""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from render_scenes import box_room, gold_bug_scene, rotation_x  # noqa: E402
from test_light_passes import ALPHA_FILM_SHELL  # noqa: E402

REFERENCE = pathlib.Path(__file__).resolve().parent / "pinned" / "path_images.npz"

# name: (scene builder, settings). Together they reach every lobe kind of the two scenes, lamps,
# emissive triangles, the world, the hybrid fold-back, Hero wavelengths, spectral mode, and a
# sample count that is not a power of two (the streams' general permutation); the camera case
# adds depth of field, camera motion blur (the lens and time dimensions), a half-transparent
# film shell (the transparent dimensions) and the light passes the path integrator files.
LIGHT_PASSES = ["DiffDir", "DiffInd", "GlossDir", "GlossInd", "TransDir", "Emit", "Env"]


def camera_effects_bug():
    scene = gold_bug_scene(24, 24, shell=ALPHA_FILM_SHELL)
    start, end = rotation_x(1.1), rotation_x(1.12)
    start[:3, 3], end[:3, 3] = (0.0, -4.2, 2.4), (0.15, -4.2, 2.4)
    scene.set_camera({"type": "PERSP", "matrix": start, "lens": 40.0, "resolution_x": 24, "resolution_y": 24,
                      "use_dof": True, "aperture_fstop": 1.4, "focus_distance": 4.0, "aperture_blades": 6,
                      "motion": np.stack([start, end])})
    return scene


CASES = {
    "box_rgb": (lambda: box_room(24), {"mode": "rgb", "samples": 16}),
    "box_spectral": (lambda: box_room(16), {"mode": "spectral", "samples": 6}),
    "bug_hybrid_sampled": (lambda: gold_bug_scene(24, 24), {"mode": "hybrid", "samples": 12}),
    "bug_hybrid_hero": (lambda: gold_bug_scene(24, 24),
                        {"mode": "hybrid", "samples": 8, "spectral": {"representation": "hero", "samples": 4}}),
    "bug_camera_passes": (camera_effects_bug, {"mode": "hybrid", "samples": 8, "passes": LIGHT_PASSES}),
}


def render(name, seed=0):  # seed: for checking that the test fails on a different draw
    build, settings = CASES[name]
    result = build().render(dict(settings, threads=2, integrator="path", seed=seed))
    # Combined, then each light pass asked for, side by side (the first 4 channels are Combined).
    images = [result["combined"]] + [result["passes"][name] for name in settings.get("passes", [])]
    return np.concatenate([np.asarray(i, np.float32).reshape(*np.shape(i)[:2], -1) for i in images], axis=-1)


@pytest.mark.parametrize("name", sorted(CASES))
def test_path_image_matches_main_before_the_speed_work(name):
    reference = np.load(REFERENCE)[name]
    image = render(name)
    assert image.shape == reference.shape
    assert np.isfinite(image).all()
    assert float(reference[..., :3].mean()) > 1e-3, "the reference must show something"
    # Float rounding only (e.g. another Embree ISA); a resampled pixel differs by orders more.
    same = np.all(np.isclose(image, reference, rtol=1e-4, atol=1e-6), axis=-1)
    assert same.mean() >= 0.95, f"{same.mean():.1%} of the pixels match the reference"
    np.testing.assert_allclose(image[..., :3].mean(axis=(0, 1)), reference[..., :3].mean(axis=(0, 1)), rtol=0.01)


if __name__ == "__main__" and "--record" in sys.argv:
    REFERENCE.parent.mkdir(exist_ok=True)
    np.savez_compressed(REFERENCE, **{name: render(name) for name in sorted(CASES)})
    print("recorded", REFERENCE)
elif __name__ == "__main__" and "--compare" in sys.argv:
    pinned = np.load(REFERENCE)
    for name in sorted(CASES):
        print(f"{name:20s} largest difference to the reference: {np.abs(render(name) - pinned[name]).max():.3g}")
