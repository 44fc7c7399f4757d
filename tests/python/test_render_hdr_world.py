"""A world with a small bright sun (a node program, as an HDR map would be) is importance-sampled
for next-event estimation: the lit plane converges to the closed form with every direct light
strategy, and at equal samples MIS is many times less noisy than BSDF sampling alone (the
variance against uniform world directions: core/render/lights/world_map_test.cpp)."""
import math

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, translation
from test_render_textured_paths import world  # the add-on's export modules, on sys.path there
from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, node

SUN = np.array([0.3, 0.2, 0.9]) / np.linalg.norm([0.3, 0.2, 0.9])
SUN_COS = math.cos(math.radians(2.0))
SUN_RADIANCE, SKY = 5000.0, 0.5


def sun_sky_world():
    """Radiance SKY everywhere, SUN_RADIANCE within 2 degrees of SUN."""
    nodes = {
        "Geometry": node("NEW_GEOMETRY", outputs={"Position": VECTOR}),
        "Dot": node("VECT_MATH", {"Vector": (VECTOR, link("Geometry", "Position")), "Vector_001": (VECTOR, tuple(SUN)),
                                  "Vector_002": (VECTOR, (0.0, 0.0, 0.0)), "Scale": (VALUE, 1.0)},
                    {"Value": VALUE, "Vector": VECTOR}, {"operation": "DOT_PRODUCT"}),
        "InSun": node("MATH", {"Value": (VALUE, link("Dot", "Value")), "Value_001": (VALUE, SUN_COS),
                               "Value_002": (VALUE, 0.0)}, {"Value": VALUE}, {"operation": "GREATER_THAN", "use_clamp": False}),
        "Radiance": node("MATH", {"Value": (VALUE, link("InSun", "Value")), "Value_001": (VALUE, SUN_RADIANCE - SKY),
                                  "Value_002": (VALUE, SKY)}, {"Value": VALUE},
                         {"operation": "MULTIPLY_ADD", "use_clamp": False}),
        "Background": node("BACKGROUND", {"Color": (RGBA, link("Radiance", "Value")), "Strength": (VALUE, 1.0)},
                           {"Background": SHADER}),
    }
    nodes["World Output"] = node("OUTPUT_WORLD", {"Surface": (SHADER, link("Background", "Background"))})
    desc, warnings = world.world_from_graph("SunSky", {"output": "World Output", "nodes": nodes})
    assert warnings == [] and "program" in desc
    return desc


def plane_under_sun_sky():
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=50.0)
    scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4),
                       [scene.add_material({"elements": [{"type": "diffuse", "color": [0.5] * 3}]})])
    scene.set_world(sun_sky_world())
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 1.0), "ortho_scale": 1.0, "resolution_x": 16,
                      "resolution_y": 16, "clip_start": 0.01, "clip_end": 10.0})
    return scene


def expected_radiance():
    """rho / pi * E, E = pi SKY + (SUN - SKY) 2 pi (1 - cos a) cos(theta_sun) (small cone)."""
    irradiance = math.pi * SKY + (SUN_RADIANCE - SKY) * 2 * math.pi * (1 - SUN_COS) * SUN[2]
    return 0.5 / math.pi * irradiance


def render(strategy, samples, **extra):
    settings = {"samples": samples, "max_bounces": 0, "direct_light_sampling": strategy, "world_map_resolution": 512}
    settings.update(extra)
    return plane_under_sun_sky().render(settings)["combined"][..., 1]


@pytest.mark.parametrize("strategy", ["multiple_importance", "next_event_estimation"])
def test_the_sun_in_the_world_converges_to_the_closed_form(strategy):
    image = render(strategy, 64)
    assert image.mean() == pytest.approx(expected_radiance(), rel=0.02)


def test_importance_sampling_is_far_less_noisy_than_bsdf_sampling():
    """Per-pixel spread at equal samples (each pixel an independent estimate of one value);
    world_map_resolution 0 (Cycles' Sampling > None) is BSDF sampling of the world alone."""
    mis = render("multiple_importance", 16)
    for forward in (render("forward_path_tracing", 16), render("multiple_importance", 16, world_map_resolution=0)):
        assert mis.std() * 10 < forward.std(), (mis.std(), forward.std())
        # Unbiased too, within its own noise.
        assert abs(forward.mean() - expected_radiance()) < 5 * forward.std() / math.sqrt(forward.size)
