"""Light size against closed forms: the penumbra of a sphere (point, spot) light and of the sun
from their radius and angle, and an area light's irradiance at a point from its shape.

Each scene is one receiving plane (plus a black occluder) under the light in a black world:
light leaving the plane never comes back, so the answers hold for a direct-light (Whitted)
integrator and for a path tracer alike.
"""
import math

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, translation

HEIGHT_LIGHT, HEIGHT_EDGE = 2.0, 1.0      # the light above the ground; the occluder's edge
STRIP_HALF, STRIP_PIXELS = 0.5, 64         # the camera's view of the ground across the edge
X = (np.arange(STRIP_PIXELS) + 0.5) / STRIP_PIXELS * 2 * STRIP_HALF - STRIP_HALF


def visible_fraction(t):
    """The part of a uniform disk of radius 1 beyond the chord at signed distance t from its
    centre (t = -1: all of it; t = 1: none): (acos t - t sqrt(1 - t^2)) / pi."""
    t = np.clip(t, -1.0, 1.0)
    return (np.arccos(t) - t * np.sqrt(1.0 - t * t)) / np.pi


def edge_scene(light, occluder=True):
    """A grey ground at z = 0; a black half-plane x < 0 at z = HEIGHT_EDGE (black, so no light
    bounces between it and the ground); an orthographic camera below the occluder looking down
    at the strip |x| < STRIP_HALF across the shadow's edge."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(10.0)
    grey = scene.add_material({"name": "Ground", "elements": [{"type": "diffuse", "color": [0.5] * 3}]})
    scene.add_instance(scene.add_mesh("ground", vertices, triangles), np.eye(4), [grey])
    if occluder:
        storage = np.zeros((5, 3), np.float32)
        storage[:4] = [(-10, -10, HEIGHT_EDGE), (0, -10, HEIGHT_EDGE), (0, 10, HEIGHT_EDGE), (-10, 10, HEIGHT_EDGE)]
        black = scene.add_material({"name": "Occluder", "elements": [{"type": "diffuse", "color": [0.0] * 3}]})
        mesh = scene.add_mesh("occluder", storage[:4], np.array([[0, 1, 2], [0, 2, 3]], np.uint32))
        scene.add_instance(mesh, np.eye(4), [black])
    scene.add_light(light)
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 0.5 * HEIGHT_EDGE), "ortho_scale": 2 * STRIP_HALF,
                      "resolution_x": STRIP_PIXELS, "resolution_y": 4, "clip_start": 0.01, "clip_end": 10.0})
    return scene


def shadow_profile(light, samples=128):
    """Shadowed / unshadowed radiance along x: the fraction of the light each ground point sees."""
    def render(occluder):
        return edge_scene(light, occluder).render({"samples": samples})["combined"][..., 1].mean(axis=0)
    return render(True) / render(False)


def fitted_half_width(profile):
    """The half-width w of the penumbra whose profile visible_fraction(-x / w) fits best."""
    widths = np.linspace(0.001, 1.0, 9991)
    errors = [np.sum((profile - visible_fraction(-X / w)) ** 2) for w in widths]
    return float(widths[int(np.argmin(errors))])


# A sphere light of radius r at height H, an edge at height D: a ground point at x sees the part
# of the light's disk beyond the chord where its rays graze the edge, at -x (H - D) / D from the
# centre, so the penumbra's half-width is r D / (H - D). The sun's directions fill a disk of
# radius tan(angle / 2) around its axis: half-width D tan(angle / 2).
RADIUS, SUN_ANGLE = 0.25, 0.4
SPHERE_HALF_WIDTH = RADIUS * HEIGHT_EDGE / (HEIGHT_LIGHT - HEIGHT_EDGE)
LIGHTS = {
    "point": ({"type": "POINT", "matrix": translation(0, 0, HEIGHT_LIGHT), "energy": 100.0, "radius": RADIUS},
              SPHERE_HALF_WIDTH),
    "spot": ({"type": "SPOT", "matrix": translation(0, 0, HEIGHT_LIGHT), "energy": 100.0, "radius": RADIUS,
              "spot_size": 2.0, "spot_blend": 0.0}, SPHERE_HALF_WIDTH),
    "sun": ({"type": "SUN", "matrix": np.eye(4), "strength": 3.0, "angle": SUN_ANGLE},
            HEIGHT_EDGE * math.tan(0.5 * SUN_ANGLE)),
}
WIDTH_TOLERANCE = 0.03   # relative; measured 0.16-0.25 % here (128 spp x 4 rows), up to 1.9 % at 64 spp x 2 rows


@pytest.mark.parametrize("name", list(LIGHTS))
def test_soft_shadow_penumbra_width_follows_the_light_size(name):
    light, expected = LIGHTS[name]
    profile = shadow_profile(light)
    width = fitted_half_width(profile)
    error = abs(width / expected - 1.0)
    assert error < WIDTH_TOLERANCE, f"{name}: penumbra half-width {width:.4f} vs closed form {expected:.4f} " \
                                    f"(error {error:.2%}, tolerance {WIDTH_TOLERANCE:.0%})"
    # The whole profile, not only its width: a noise-level residual (RMS 0.004-0.005 measured).
    rms = float(np.sqrt(np.mean((profile - visible_fraction(-X / expected)) ** 2)))
    assert rms < 0.015, f"{name}: profile RMS {rms:.4f} vs the closed form (tolerance 0.015)"


def test_a_point_light_without_radius_casts_a_hard_shadow():
    light = dict(LIGHTS["point"][0], radius=0.0)
    profile = shadow_profile(light, samples=4)
    np.testing.assert_array_equal(profile, (X > 0).astype(np.float32))


# Irradiance on the axis of a uniform emitter of radiance L at distance c (Cycles' area light: L =
# P / (4 A) from its front side, A its area). Rectangle a x b: four corner form factors; ellipse
# with semi-axes p, q: pi L p q / sqrt((c^2 + p^2)(c^2 + q^2)) (the disk's pi L R^2 / (c^2 + R^2)
# for p = q = R), from E = L/2 * integral over phi of rho^2 / (c^2 + rho^2).
def rectangle_irradiance(radiance, a, b, c):
    x, y = 0.5 * a / c, 0.5 * b / c
    f = (x / math.sqrt(1 + x * x) * math.atan(y / math.sqrt(1 + x * x))
         + y / math.sqrt(1 + y * y) * math.atan(x / math.sqrt(1 + y * y)))
    return 2.0 * radiance * f


def ellipse_irradiance(radiance, a, b, c):
    p, q = 0.5 * a, 0.5 * b
    return math.pi * radiance * p * q / math.sqrt((c * c + p * p) * (c * c + q * q))


POWER, SIZE, SIZE_Y, DISTANCE, ALBEDO = 100.0, 2.0, 0.8, 0.3, 0.5
AREA_CASES = {  # shape: (size_y, expected irradiance at the point under the centre)
    "SQUARE": rectangle_irradiance(POWER / (4 * SIZE * SIZE), SIZE, SIZE, DISTANCE),
    "RECTANGLE": rectangle_irradiance(POWER / (4 * SIZE * SIZE_Y), SIZE, SIZE_Y, DISTANCE),
    "DISK": ellipse_irradiance(POWER / (math.pi * SIZE * SIZE), SIZE, SIZE, DISTANCE),
    "ELLIPSE": ellipse_irradiance(POWER / (math.pi * SIZE * SIZE_Y), SIZE, SIZE_Y, DISTANCE),
}
IRRADIANCE_TOLERANCE = 0.01  # relative; measured 0.01-0.13 % (16 x 16 pixels x 64 spp)


@pytest.mark.parametrize("shape", list(AREA_CASES))
def test_area_light_irradiance_at_a_point_follows_its_shape(shape):
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(10.0)
    material = scene.add_material({"name": "Lambert", "elements": [{"type": "diffuse", "color": [ALBEDO] * 3}]})
    scene.add_instance(scene.add_mesh("ground", vertices, triangles), np.eye(4), [material])
    scene.add_light({"type": "AREA", "matrix": translation(0, 0, DISTANCE), "energy": POWER, "shape": shape,
                     "size": SIZE, "size_y": SIZE_Y})
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    # A tiny footprint under the light's centre, seen from between the plane and the light.
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 0.5 * DISTANCE), "ortho_scale": 0.002,
                      "resolution_x": 16, "resolution_y": 16, "clip_start": 0.001, "clip_end": 10.0})
    measured = float(scene.render({"samples": 64})["combined"][..., 1].mean()) * math.pi / ALBEDO
    expected = AREA_CASES[shape]
    error = abs(measured / expected - 1.0)
    assert error < IRRADIANCE_TOLERANCE, f"{shape}: E = {measured:.4f} vs closed form {expected:.4f} " \
                                         f"(error {error:.3%}, tolerance {IRRADIANCE_TOLERANCE:.0%})"


def test_the_shapes_differ_by_far_more_than_the_tolerance():
    """Close to the light the ellipse (its power on 79 % of the rectangle's area) is 24 % brighter."""
    assert AREA_CASES["ELLIPSE"] / AREA_CASES["RECTANGLE"] - 1.0 > 10 * IRRADIANCE_TOLERANCE
    assert AREA_CASES["DISK"] / AREA_CASES["SQUARE"] - 1.0 > 10 * IRRADIANCE_TOLERANCE
