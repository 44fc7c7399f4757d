"""The path integrator's lean camera-miss route (PathIntegrator::shade_camera_miss: a camera ray
that escapes, no light pass asked for, no lamp visible to the camera) gives the pixels the full
path loop gives. A light pass sends the samples of a world node program (read per direction) and
of Hero wavelengths (drawn per sample) through the loop and leaves Combined as it is, so the same
render with and without one must agree bit for bit, in rgb, hybrid and spectral mode (the world's
spectral form). A constant world's sky samples take the tile loop's constant radiance with or
without passes (renderer.cpp trace_tile); that this radiance and its Environment pass are the
loop's, bit for bit, is the gtest PathCameraMiss (core/render/integrators/path_camera_miss_test.cpp)."""
import numpy as np
import pytest

from render_scenes import gold_bug_scene
from test_render_hdr_world import sun_sky_world


def bug(world_program):
    scene = gold_bug_scene(20, 20)
    if world_program:
        scene.set_world(sun_sky_world())
    return scene


@pytest.mark.parametrize("world_program", [False, True], ids=["constant_world", "world_program"])
@pytest.mark.parametrize("mode", ["rgb", "hybrid", "spectral", "spectral_hero"])
def test_camera_misses_match_the_path_loop(world_program, mode):
    settings = {"mode": mode, "samples": 4, "threads": 1, "integrator": "path", "seed": 3}
    if mode == "spectral_hero":
        settings.update(mode="spectral", spectral={"representation": "hero", "samples": 4})
    lean = np.asarray(bug(world_program).render(settings)["combined"])
    loop = np.asarray(bug(world_program).render(dict(settings, passes=["Env"]))["combined"])
    escaped = np.asarray(bug(world_program).render(dict(settings, transparent=True))["combined"])[..., 3] < 1.0
    assert 0.2 < escaped.mean() < 0.9  # the camera sees both the world and the bug
    assert np.array_equal(lean, loop)
    assert lean[escaped][..., :3].max() > 0.0
