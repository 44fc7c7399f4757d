"""The path integrator through the module: emissive meshes light like area lights, each MIS
strategy alone converges to the same image, paths in closed mirror boxes end, bad settings are
rejected and a cancel is answered within 0.2 s at any bounce depth."""
import math
import time

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, translation

HEIGHT = 1.5   # the light above the plane
SIDE = 2.0     # the square light's side
POWER = 80.0   # W (Blender's area light: radiance P / (4 A) from its front)


def form_factor_below_centre(side, height):
    """Point-to-parallel-square form factor under the centre: four corner rectangles (Howell C-11)."""
    a = side / 2 / height
    s = a / math.sqrt(1 + a * a)
    return 4 * (2 * s * math.atan(s)) / (2 * math.pi)


def lit_plane(light="area", glossy=False, size=8):
    """A Lambertian (or GGX) plane under a square light at HEIGHT; an orthographic camera between
    them looks down at the middle of the plane."""
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=20.0)
    elements = ([{"type": "glossy", "color": [1, 1, 1], "roughness": 0.5, "fresnel": "none"}] if glossy
                else [{"type": "diffuse", "color": [0.5, 0.5, 0.5]}])
    scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4), [scene.add_material({"elements": elements})])
    radiance = POWER / (4 * SIDE * SIDE)
    if light == "area":
        scene.add_light({"type": "AREA", "matrix": translation(0, 0, HEIGHT), "energy": POWER, "size": SIDE})
    else:  # the same square as a mesh with an Emission shader (emits from both sides)
        qv, qt = quad_arrays(half=SIDE / 2, z=0.0)
        mat = scene.add_material({"elements": [{"type": "emission", "color": [1, 1, 1], "strength": radiance}]})
        scene.add_instance(scene.add_mesh("panel", qv, qt), translation(0, 0, HEIGHT), [mat])
    scene.set_world({"color": [0, 0, 0]})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 0.5 * HEIGHT), "ortho_scale": 0.02,
                      "resolution_x": size, "resolution_y": size, "clip_start": 0.01, "clip_end": 10.0})
    return scene, radiance


def mean_and_error(result):
    assert result["stats"]["dropped_samples"] == 0
    pixels = result["combined"][..., 1].ravel()
    return float(pixels.mean()), float(pixels.std(ddof=1) / math.sqrt(pixels.size))


@pytest.mark.parametrize("strategy", ["next_event_estimation", "forward_path_tracing"])
def test_an_emissive_square_a_few_centimetres_away_lights_by_next_event_as_by_bsdf_rays(strategy):
    """Shadow rays leave from an origin offset towards the light; they must still stop short of
    the sampled point on the emitting triangle. Measured before the fix: next-event estimation
    gave 0 here (and 73 % of the light of a small sphere 0.22 m away)."""
    side, height, radiance = 0.1, 0.05, 10.0
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=20.0)
    scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4),
                       [scene.add_material({"elements": [{"type": "diffuse", "color": [0.5, 0.5, 0.5]}]})])
    qv, qt = quad_arrays(half=side / 2, z=0.0)
    panel = scene.add_material({"elements": [{"type": "emission", "color": [1, 1, 1], "strength": radiance}]})
    scene.add_instance(scene.add_mesh("panel", qv, qt), translation(0, 0, height), [panel])
    scene.set_world({"color": [0, 0, 0]})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 0.5 * height), "ortho_scale": 0.002,
                      "resolution_x": 8, "resolution_y": 8, "clip_start": 0.001, "clip_end": 10.0})
    expected = 0.5 * radiance * form_factor_below_centre(side, height)  # rho / pi * (pi L F)
    mean, error = mean_and_error(scene.render({"samples": 256, "max_bounces": 0, "direct_light_sampling": strategy}))
    assert mean == pytest.approx(expected, rel=0.01), (mean, error, expected)


@pytest.mark.parametrize("light", ["area", "emissive_mesh"])
def test_a_square_light_gives_the_form_factor_irradiance(light):
    scene, radiance = lit_plane(light)
    expected = 0.5 * radiance * form_factor_below_centre(SIDE, HEIGHT)  # rho / pi * (pi L F)
    mean, error = mean_and_error(scene.render({"samples": 64, "max_bounces": 0}))
    assert mean == pytest.approx(expected, rel=0.01), (mean, error, expected)


@pytest.mark.parametrize("light", ["area", "emissive_mesh"])
@pytest.mark.parametrize("glossy", [False, True])
def test_next_event_only_bsdf_only_and_mis_agree(light, glossy):
    means = {}
    for strategy in ("multiple_importance", "next_event_estimation", "forward_path_tracing"):
        scene, _ = lit_plane(light, glossy)
        means[strategy] = mean_and_error(scene.render({"samples": 256, "max_bounces": 0, "sample_clamp_indirect": 0,
                                                       "direct_light_sampling": strategy}))
    reference, reference_error = means["multiple_importance"]
    for strategy, (mean, error) in means.items():
        assert abs(mean - reference) < 4 * math.hypot(error, reference_error) + 1e-4 * reference, (strategy, means)


def mirror_box(size=16):
    """A closed cube of perfect white mirrors with a small light inside: without caps a path never ends."""
    scene = morpho_core.Scene()
    mirror = scene.add_material({"elements": [{"type": "mirror", "color": [1, 1, 1]}]})
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], np.float32)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = np.array([[a, b, c] for a, b, c, d in faces] + [[a, c, d] for a, b, c, d in faces], np.uint32)
    scene.add_instance(scene.add_mesh("box", v, t), np.eye(4), [mirror])
    scene.add_light({"type": "POINT", "matrix": translation(0.3, 0.2, 0.5), "energy": 10.0, "radius": 0.05})
    scene.set_camera({"type": "PERSP", "matrix": translation(0, 0, -0.5), "resolution_x": size, "resolution_y": size})
    return scene


def test_paths_in_a_closed_mirror_box_end_at_the_bounce_cap():
    for caps, bound in (({}, 4), ({"max_bounces": 300, "glossy_bounces": 300}, 300)):
        result = mirror_box().render(dict(caps, samples=1))
        stats = result["stats"]
        assert np.all(np.isfinite(result["combined"])) and stats["dropped_samples"] == 0
        # Russian roulette never ends a lossless mirror path (survival 1): the glossy cap does.
        assert stats["secondary_rays"] == stats["primary_rays"] * (bound + 1), (caps, stats["secondary_rays"])


def test_cancel_returns_within_a_fifth_of_a_second_at_any_depth():
    scene = mirror_box(64)
    asked = []

    def cancel():
        now = time.monotonic()
        if now - start > 0.4:
            asked.append(now)
            return True
        return False

    start = time.monotonic()
    result = scene.render({"samples": 64, "max_bounces": 1024, "glossy_bounces": 1024, "tile_size": 16}, cancel=cancel)
    returned = time.monotonic()
    assert result["cancelled"]
    assert returned - asked[0] < 0.2, returned - asked[0]


@pytest.mark.parametrize("key, value", [("max_bounces", -1), ("diffuse_bounces", 5000), ("sample_clamp_indirect", -1.0),
                                        ("integrator", "bidirectional"), ("direct_light_sampling", "both"),
                                        ("rgb_to_spectrum", "magic")])
def test_bad_light_path_settings_are_rejected_naming_the_key(key, value):
    scene, _ = lit_plane()
    with pytest.raises(ValueError, match=key):
        scene.render({key: value})


def test_extreme_materials_and_lights_never_put_nan_in_the_image():
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=5.0)
    materials = [
        {"elements": [{"type": "glass", "ior": 1.0001, "roughness": 0.001}]},
        {"elements": [{"type": "glass", "ior": 3.0, "roughness": 1.0}, {"type": "diffuse", "color": [1, 1, 1]}]},
        {"elements": [{"type": "glossy", "color": [1, 1, 1], "roughness": 0.011, "fresnel": "schlick"}]},
        {"elements": [{"type": "emission", "color": [1, 1, 1], "strength": 1e6}, {"type": "diffuse"}]},
    ]
    for i, m in enumerate(materials):
        scene.add_instance(scene.add_mesh(f"q{i}", v, t), translation(0, 0, 0.5 * i), [scene.add_material(m)])
    scene.add_light({"type": "POINT", "matrix": translation(0, 0, 3), "energy": 1e6, "radius": 1e-6})
    scene.add_light({"type": "AREA", "matrix": translation(0, 0, 4), "energy": 100.0, "size": 0.0})  # zero area
    scene.add_light({"type": "SUN", "energy": 3.0, "angle": 1e-6})
    assert any("zero area or power" in w for w in scene.warnings())
    scene.set_world({"color": [0.5, 0.5, 0.5]})
    scene.set_camera({"type": "PERSP", "matrix": translation(0.3, 0.1, 6), "resolution_x": 16, "resolution_y": 16})
    result = scene.render({"samples": 8, "sample_clamp_indirect": 0})
    assert np.all(np.isfinite(result["combined"]))
    assert result["stats"]["dropped_samples"] == 0


def test_a_lamp_hidden_from_the_camera_still_shows_in_a_mirror():
    """Blender 3.4 light objects are invisible to camera rays by default (Object > Visibility >
    Camera off; Cycles' SHADER_EXCLUDE_CAMERA): the camera looking straight at an area light sees
    the black world, unless "visible_camera" is on (the core's default is Blender's, off);
    through a mirror it sees the light either way."""
    def render(visible, mirror):
        scene = morpho_core.Scene()
        scene.add_light({"type": "AREA", "matrix": translation(0, 0, 2), "energy": 40.0, "size": 4.0,
                         "visible_camera": visible})           # shines down (-Z), radiance 40 / (4 * 16)
        if mirror:   # a mirror below the camera, which looks down at it: the light is behind the camera
            v, t = quad_arrays(half=20.0)
            mat = scene.add_material({"elements": [{"type": "mirror", "color": [1, 1, 1]}]})
            scene.add_instance(scene.add_mesh("mirror", v, t), np.eye(4), [mat])
            matrix = translation(0, 0, 1)
        else:        # the camera under the light looks up at it
            matrix = np.diag([1.0, -1.0, -1.0, 1.0])
        scene.set_world({"color": [0, 0, 0]})
        scene.set_camera({"type": "ORTHO", "matrix": matrix, "ortho_scale": 0.5, "resolution_x": 4, "resolution_y": 4})
        return float(scene.render({"samples": 4})["combined"][..., 1].mean())

    radiance = 40.0 / (4 * 16.0)
    assert render(visible=True, mirror=False) == pytest.approx(radiance, rel=1e-4)
    assert render(visible=False, mirror=False) == 0.0
    assert render(visible=False, mirror=True) == pytest.approx(radiance, rel=1e-4)


@pytest.mark.parametrize("lamp, radiance", [
    ({"type": "AREA", "energy": 100.0, "size": 1.0}, 100.0 / 4.0),                          # P / (4 A)
    ({"type": "POINT", "energy": 100.0, "radius": 0.5}, 100.0 / (4 * math.pi) / (math.pi * 0.25)),  # I / (pi r^2)
    ({"type": "SUN", "strength": 3.0, "angle": math.radians(20)},
     3.0 / (math.pi * math.tan(math.radians(10)) ** 2)),                                      # E / (pi tan^2), on axis
])
def test_lamps_show_in_mirrors_not_to_the_camera_as_in_cycles(lamp, radiance):
    """Measured in Blender 3.4.1's Cycles: these lamps are black to the camera and show in a
    mirror (Glossy, roughness 0, colour 0.8) with exactly these radiances."""
    def render(mirror):
        scene = morpho_core.Scene()
        scene.set_world({"color": [0, 0, 0]})
        scene.add_light(dict(lamp, matrix=translation(0, 0, 3)))  # shines down -Z
        if mirror:
            v, t = quad_arrays(half=20.0)
            m = scene.add_material({"elements": [{"type": "glossy", "color": [0.8, 0.8, 0.8], "roughness": 0.0}]})
            scene.add_instance(scene.add_mesh("mirror", v, t), np.eye(4), [m])
            camera = translation(0, 0, 1.5)  # looks down -Z at the mirror
        else:
            camera = np.diag([1.0, -1.0, -1.0, 1.0])  # looks up +Z at the lamp
        scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 200.0, "resolution_x": 3, "resolution_y": 3})
        return scene.render({"samples": 4})["combined"][1, 1, :3]

    np.testing.assert_array_equal(render(False), 0.0)
    np.testing.assert_allclose(render(True), 0.8 * radiance, rtol=2e-3)
