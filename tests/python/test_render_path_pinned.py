"""The path integrator's images pinned to the ones main rendered before its speed work (issue 10:
path rays >= 60 % of bare Embree). Speed-ups (no division in the sample streams, lazy records,
cheaper shading points, ...) must not change a single sample: the same seeds give the same image
up to float rounding, so the tolerance is far below any sampling change (one sample differently
drawn moves pixels by ~1e-2).

The references were rendered by main at af14a27 (tests/python/pinned/path_images.npz). A change
that is meant to alter the picture (new sample dimensions, another lobe model) re-records them,
and says so in its commit:

    PYTHONPATH=build/python /usr/bin/python3 tests/python/test_render_path_pinned.py --record
"""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from render_scenes import box_room, gold_bug_scene  # noqa: E402

REFERENCE = pathlib.Path(__file__).resolve().parent / "pinned" / "path_images.npz"

# name: (scene builder, settings). Together they reach every lobe kind of the two scenes, lamps,
# emissive triangles, the world, the hybrid fold-back, Hero wavelengths, spectral mode, and a
# sample count that is not a power of two (the streams' general permutation).
CASES = {
    "box_rgb": (lambda: box_room(24), {"mode": "rgb", "samples": 16}),
    "box_spectral": (lambda: box_room(16), {"mode": "spectral", "samples": 6}),
    "bug_hybrid_sampled": (lambda: gold_bug_scene(24, 24), {"mode": "hybrid", "samples": 12}),
    "bug_hybrid_hero": (lambda: gold_bug_scene(24, 24),
                        {"mode": "hybrid", "samples": 8, "spectral": {"representation": "hero", "samples": 4}}),
}


def render(name):
    build, settings = CASES[name]
    result = build().render(dict(settings, threads=2, integrator="path"))
    return np.asarray(result["combined"], np.float32)


@pytest.mark.parametrize("name", sorted(CASES))
def test_path_image_matches_main_before_the_speed_work(name):
    reference = np.load(REFERENCE)[name]
    image = render(name)
    assert image.shape == reference.shape
    assert np.isfinite(image).all()
    assert float(reference[..., :3].mean()) > 1e-3, "the reference must show something"
    # Float rounding only (e.g. another Embree ISA); a resampled pixel differs by orders more.
    np.testing.assert_allclose(image, reference, rtol=1e-4, atol=1e-6)


if __name__ == "__main__" and "--record" in sys.argv:
    REFERENCE.parent.mkdir(exist_ok=True)
    np.savez_compressed(REFERENCE, **{name: render(name) for name in sorted(CASES)})
    print("recorded", REFERENCE)
