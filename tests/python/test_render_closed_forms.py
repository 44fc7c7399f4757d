"""The render core against closed forms, through the Python module."""
import math

import numpy as np
import pytest

import morpho_core
from render_scenes import (centre, lambert_plane_scene, quad_arrays, rotation_x, top_down_camera,
                           translation)


@pytest.mark.parametrize("theta", [0.0, 0.4, 1.0])
def test_lambertian_plane_under_sun(theta):
    albedo, irradiance = 0.6, 4.0
    scene = lambert_plane_scene(albedo)
    scene.add_light({"type": "SUN", "matrix": rotation_x(theta), "color": [1, 1, 1], "strength": irradiance})
    image = scene.render({"samples": 4})["combined"]
    expected = albedo / math.pi * irradiance * math.cos(theta)
    assert image.dtype == np.float32 and image.shape == (16, 16, 4)
    np.testing.assert_allclose(image[..., :3], expected, rtol=1e-5)
    np.testing.assert_array_equal(image[..., 3], 1.0)


def test_point_light_falls_off_with_the_inverse_square():
    power, albedo = 500.0, 0.5
    values = []
    for height in (1.0, 2.0, 4.0):
        scene = lambert_plane_scene(albedo)
        scene.add_light({"type": "POINT", "matrix": translation(0, 0, height), "energy": power, "radius": 0.0})
        scene.set_camera(top_down_camera(height=height + 1.0, size=9, scale=0.01))
        values.append(centre(scene.render({"samples": 1})["combined"]))
    for height, value in zip((1.0, 2.0, 4.0), values):
        # Cycles' convention: radiant intensity P / (4 pi); diffuse radiance albedo / pi * E.
        assert value == pytest.approx(albedo / math.pi * power / (4 * math.pi * height ** 2), rel=1e-4)
    assert values[0] / values[1] == pytest.approx(4.0, rel=1e-4)
    assert values[1] / values[2] == pytest.approx(4.0, rel=1e-4)


def test_an_occluder_casts_a_hard_shadow_from_a_point_light():
    scene = lambert_plane_scene()
    blocker_v, blocker_t = quad_arrays(half=0.25, z=0.0)
    blocker = scene.add_mesh("blocker", blocker_v, blocker_t)
    scene.add_instance(blocker, translation(0, 0, 1.0), [], object_id=2)
    scene.add_light({"type": "POINT", "matrix": translation(0, 0, 2.0), "energy": 100.0})
    scene.set_camera(top_down_camera(height=0.5, size=32, scale=2.0))  # below the blocker
    image = scene.render({"samples": 1})["combined"]
    # The blocker (half size 0.25 at z = 1) shadows |x|,|y| < 0.5 on the ground under a light at z = 2.
    assert image[16, 16, 0] == 0.0
    assert image[1, 1, 0] > 0.0  # the corner (x, y = -0.94) is lit


def test_film_transparent_gives_coverage_alpha():
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=0.5)
    scene.add_instance(scene.add_mesh("small", v, t), np.eye(4), [])
    scene.set_world({"color": [0.2, 0.3, 0.4], "strength": 1.0})
    scene.set_camera(top_down_camera(size=20, scale=2.0))
    opaque = scene.render({"samples": 4})["combined"]
    transparent = scene.render({"samples": 4, "transparent": True})["combined"]
    assert np.all(opaque[..., 3] == 1.0)
    assert transparent[0, 0, 3] == 0.0 and np.all(transparent[0, 0, :3] == 0.0)
    assert transparent[10, 10, 3] == 1.0
    np.testing.assert_allclose(opaque[0, 0, :3], [0.2, 0.3, 0.4], rtol=1e-6)
    # The covered fraction of the image equals the quad's share of the frame: 1 / 4.
    assert transparent[..., 3].mean() == pytest.approx(0.25, abs=1e-6)


def test_padded_vertices_are_shared_not_copied():
    def covered(move_after_adding):
        scene = morpho_core.Scene()
        v, t = quad_arrays(half=10.0, padded=True)
        scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4), [])
        # The BVH is built at render time from this same memory. The view handed to add_mesh is
        # read-only now (changing it is an error); its base array still writes the shared memory.
        with pytest.raises(ValueError, match="read-only"):
            v[0, 0] = 1.0
        v.base[:4, 0] += move_after_adding
        scene.set_camera(top_down_camera(size=4))
        return scene.render({"samples": 1, "transparent": True})["combined"][2, 2, 3]

    assert covered(0.0) == 1.0
    assert covered(100.0) == 0.0


@pytest.mark.parametrize("kwargs, name", [
    ({"vertices": np.zeros((3, 3), np.float64)}, "vertices"),
    ({"vertices": np.zeros((3, 2), np.float32)}, "vertices"),
    ({"triangles": np.zeros((1, 3), np.int64)}, "triangles"),
    ({"triangles": np.array([[0, 1, 9]], np.uint32)}, "vertex index 9"),
    ({"corner_normals": np.zeros((2, 3), np.float32)}, "corner_normals"),
    ({"corner_uvs": np.zeros((3, 3), np.float32)}, "corner_uvs"),
    ({"material_indices": np.zeros(2, np.uint32)}, "material_indices"),
])
def test_bad_arrays_raise_value_errors_naming_the_argument(kwargs, name):
    args = {"vertices": np.zeros((3, 3), np.float32), "triangles": np.array([[0, 1, 2]], np.uint32)}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        morpho_core.Scene().add_mesh("bad", **args)


def test_callbacks_report_progress_and_cancel():
    scene = lambert_plane_scene()
    scene.add_light({"type": "SUN", "strength": 1.0})
    scene.set_camera(top_down_camera(size=256))
    calls = []
    result = scene.render({"samples": 64, "tile_size": 8}, progress=lambda d, t: calls.append((d, t)),
                          cancel=lambda: True)
    assert result["cancelled"]
    assert calls and calls[-1][1] == (256 // 8) ** 2
    assert np.all(np.isfinite(result["combined"]))


def test_a_raising_callback_stops_the_render_with_its_message():
    scene = lambert_plane_scene()
    scene.set_camera(top_down_camera(size=256))

    def boom(done, total):
        raise KeyError("from the callback")

    # The callback's own exception, as raised (a KeyboardInterrupt stays one too).
    with pytest.raises(KeyError, match="from the callback"):
        scene.render({"samples": 64}, progress=boom)


def test_render_releases_the_gil():
    import threading
    scene = lambert_plane_scene()
    scene.add_light({"type": "SUN", "strength": 1.0})
    scene.set_camera(top_down_camera(size=192))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)

    thread = threading.Thread(target=count)
    thread.start()
    try:
        scene.render({"samples": 16, "threads": 1})
    finally:
        done.set()
        thread.join()
    assert len(ticks) > 1000  # the other Python thread ran while C++ rendered


def test_warnings_name_degenerate_and_nonfinite_triangles():
    scene = morpho_core.Scene()
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0], [np.nan, 0, 0]], np.float32)
    t = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4]], np.uint32)
    scene.add_instance(scene.add_mesh("broken", v, t), np.eye(4), [])
    scene.set_camera(top_down_camera())
    text = " ".join(scene.warnings())
    assert "broken" in text and "degenerate" in text and "NaN" in text
    image = scene.render({"samples": 2})["combined"]
    assert np.all(np.isfinite(image))


@pytest.mark.parametrize("fresnel", ["schlick", "dielectric", "none"])
def test_element_weight_scales_the_lobe_after_its_fresnel_term(fresnel):
    def render(weight):
        scene = morpho_core.Scene()
        v, t = quad_arrays(half=10.0)
        mat = scene.add_material({"elements": [{"type": "glossy", "color": [0.04, 0.04, 0.04], "roughness": 0.4,
                                                "fresnel": fresnel, "weight": weight}]})
        scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4), [mat])
        scene.add_light({"type": "SUN", "matrix": rotation_x(1.3), "strength": 5.0})  # grazing light
        scene.set_world({"color": [0, 0, 0]})
        camera = rotation_x(-1.3)
        camera[:3, 3] = (0, 3.0, 0.8)
        scene.set_camera({"type": "PERSP", "matrix": camera, "resolution_x": 8, "resolution_y": 8})
        return scene.render({"samples": 1})["combined"][..., :3]

    full, half = render(1.0), render(0.5)
    assert full.max() > 0.0
    np.testing.assert_allclose(half, 0.5 * full, rtol=1e-5, atol=1e-8)


def ggx_albedo_at_normal_incidence(alpha, n=200000):
    """Independent 1D reference: wi = reflect(n) about h, dw_i = 4 cos(theta_h) dw_h."""
    th = (np.arange(n) + 0.5) / n * (np.pi / 4)
    c = np.cos(th)
    a2 = alpha * alpha
    d = a2 / (np.pi * (c * c * (a2 - 1) + 1) ** 2)
    zi = np.cos(2 * th)
    g1 = 2 / (1 + np.sqrt(1 + a2 * (1 - zi * zi) / (zi * zi)))
    return float(np.sum(d * g1 * c * np.sin(th) * 2 * np.pi * (np.pi / 4 / n)))


@pytest.mark.parametrize("roughness", [0.2, 0.5])
def test_glossy_plane_in_a_uniform_world_reflects_its_directional_albedo(roughness):
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=50.0)
    mat = scene.add_material({"elements": [{"type": "glossy", "color": [1, 1, 1], "roughness": roughness, "fresnel": "none"}]})
    scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4), [mat])
    scene.set_world({"color": [1, 1, 1], "strength": 1.0})
    scene.set_camera(top_down_camera(size=8, scale=0.1))
    image = scene.render({"samples": 256})["combined"]
    expected = ggx_albedo_at_normal_incidence(roughness ** 2)
    assert float(image[..., 1].mean()) == pytest.approx(expected, rel=0.01)


def test_render_region_traces_only_its_pixels():
    scene = lambert_plane_scene()
    scene.add_light({"type": "SUN", "strength": 2.0})
    scene.set_camera(top_down_camera(size=64))
    full = scene.render({"samples": 2})
    part = scene.render({"samples": 2, "region": [8, 16, 40, 24]})
    # The images are the region's own pixels (a farm tile does not pay for the whole frame).
    assert part["combined"].shape == (8, 32, 4) and part["region"] == [8, 16, 40, 24]
    assert full["region"] == [0, 0, 64, 64]
    np.testing.assert_array_equal(part["combined"], full["combined"][16:24, 8:40])
    assert part["stats"]["primary_rays"] == 32 * 8 * 2
    # Blender's row order flips the rows inside the region.
    bottom_up = scene.render({"samples": 2, "region": [8, 16, 40, 24], "rows_bottom_up": True})
    np.testing.assert_array_equal(bottom_up["combined"], part["combined"][::-1])
    # A region reaching past the frame is clamped to it; one wholly outside is refused.
    edge = scene.render({"samples": 2, "region": [60, 60, 80, 70]})
    assert edge["combined"].shape == (4, 4, 4) and edge["region"] == [60, 60, 64, 64]
    np.testing.assert_array_equal(edge["combined"], full["combined"][60:, 60:])
    with pytest.raises(ValueError, match="outside"):
        scene.render({"samples": 1, "region": [64, 0, 70, 5]})
    with pytest.raises(ValueError, match="region"):
        scene.render({"region": [5, 5, 5, 9]})
