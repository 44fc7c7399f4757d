"""Scene.benchmark_path_rays (bench/bench_path_rays.py, issue 10's "path rays >= 60 % of the
bare Embree rate on the same rays"): the bare loop must replay the rays the render traced."""
import pytest

from render_scenes import box_room, gold_bug_scene


@pytest.mark.parametrize("build, settings", [
    # RGB paths with bounces, a wide pixel filter (the camera rays' jitter) and a row that is not
    # a multiple of the 8-ray packets.
    (lambda: box_room(20), {"samples": 3, "filter_width": 1.5}),
    # The hybrid film (recorded paths) with hero wavelengths: the wavelength dimension is drawn.
    (lambda: gold_bug_scene(17, 12), {"samples": 2, "spectral": {"representation": "hero", "samples": 4}}),
    (lambda: gold_bug_scene(17, 12), {"samples": 2}),
])
def test_replay_logs_exactly_the_rays_the_render_traced(build, settings):
    scene = build()  # fresh: never prepared or rendered (the benchmark prepares it)
    b = scene.benchmark_path_rays(dict(settings, threads=1), repeats=1)
    assert b["rays"] > 0 and b["bounce_rays"] > 0 and b["shadow_rays"] > 0
    # The same camera, bounce and shadow rays, so the same count (a replay that jittered or
    # sampled differently from the render's tile loop would trace other paths).
    assert b["logged_rays"] == b["rays"]
    for key in ("bare_embree_mrays_per_s", "bare_embree_cpu_mrays_per_s", "bare_embree_packet_cpu_mrays_per_s"):
        assert b[key] > 0.0, key
