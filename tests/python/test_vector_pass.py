"""The Vector pass (Cycles 3.4's motion pass, kernel/geom/primitive.h primitive_motion_vector):
per pixel the hit point carried to the previous and the next frame by its object's motion,
projected by the camera of that frame, in raster pixels (x right, y up):
    Vector = (pre - now, now - post),
so an object moving v pixels per frame reads (-v, -v) and a camera moving c pixels per frame
makes a still object read (+c, +c). Instances give their previous/next-frame matrices as
`motion_pass`, the camera as its "motion_pass" key (the export reads them at frame -+ 1)."""
import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, top_down_camera, translation

SIZE, SCALE = 32, 4.0          # orthographic: 32 pixels over 4 units, 8 pixels per unit
PIXELS_PER_UNIT = SIZE / SCALE


def card_scene(card_motion=None, camera_motion=None, half=1.0):
    """A square card of side 2 * half facing an orthographic top-down camera, over nothing."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(half)
    material = scene.add_material({"name": "Card", "elements": [{"type": "diffuse", "color": [0.5] * 3}]})
    scene.add_instance(scene.add_mesh("card", vertices, triangles), np.eye(4), [material], object_id=1,
                       motion_pass=card_motion)
    scene.set_world({"color": [0, 0, 0], "strength": 1.0})
    camera = top_down_camera(size=SIZE, scale=SCALE)
    if camera_motion is not None:
        camera["motion_pass"] = camera_motion
    scene.set_camera(camera)
    return scene


def vector(scene, samples=1, filter_width=0.0):
    return scene.render({"samples": samples, "passes": ["Vector"], "filter_width": filter_width})["passes"]["Vector"]


def card_pixels(half=1.0):
    """Pixels whose centres see the card (it spans [-half, half] around the frame's centre)."""
    centres = (np.arange(SIZE) + 0.5 - SIZE / 2) / PIXELS_PER_UNIT
    inside = np.abs(centres) < half
    return inside[:, None] & inside[None, :]


def test_a_still_scene_has_no_motion():
    assert not vector(card_scene()).any()


def test_an_object_moving_right_reads_minus_its_speed_in_pixels_both_ways():
    step = 0.25  # units per frame along +x: 2 pixels
    v = vector(card_scene(card_motion=[translation(-step, 0, 0), translation(step, 0, 0)]))
    card = card_pixels()
    expected = -step * PIXELS_PER_UNIT
    np.testing.assert_allclose(v[card], [[expected, 0.0, expected, 0.0]] * int(card.sum()), atol=1e-5)
    assert not v[~card].any()  # the background does not move


def test_accelerating_motion_keeps_previous_and_next_apart_and_y_points_up():
    # +y in the world is up in the frame (top-down camera, +Y up): the raster's y is up too.
    v = vector(card_scene(card_motion=[translation(0, -0.125, 0), translation(0, 0.5, 0)]))
    centre = v[SIZE // 2, SIZE // 2]
    np.testing.assert_allclose(centre, [0.0, -0.125 * PIXELS_PER_UNIT, 0.0, -0.5 * PIXELS_PER_UNIT], atol=1e-5)


def test_a_moving_camera_moves_the_still_world_the_other_way():
    step = 0.5
    height = top_down_camera()["matrix"][2][3]
    v = vector(card_scene(camera_motion=[translation(-step, 0, height), translation(step, 0, height)], half=3.0))
    expected = step * PIXELS_PER_UNIT
    np.testing.assert_allclose(v[SIZE // 2, SIZE // 2], [expected, 0.0, expected, 0.0], atol=1e-5)


def test_a_rotating_object_moves_each_point_along_its_circle():
    angle = np.radians(10.0)
    c, s = np.cos(angle), np.sin(angle)

    def rotation(a):
        m = np.eye(4)
        m[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
        return m

    v = vector(card_scene(card_motion=[rotation(-angle), rotation(angle)], half=1.5))
    y, x = 4, SIZE // 2 + 8  # a pixel on the card away from the axis
    px = (x + 0.5 - SIZE / 2) / PIXELS_PER_UNIT
    py = (SIZE / 2 - (y + 0.5)) / PIXELS_PER_UNIT  # row 0 is the top row
    pre = np.array([c * px + s * py, -s * px + c * py])
    post = np.array([c * px - s * py, s * px + c * py])
    now = np.array([px, py])
    expected = np.concatenate([(pre - now), (now - post)]) * PIXELS_PER_UNIT
    np.testing.assert_allclose(v[y, x], expected, atol=2e-3)


def test_edge_pixels_average_over_the_samples_that_hit_as_cycles():
    """Cycles divides the motion pass by its hit count (pass_motion_weight), so a pixel half on
    the card reads the card's whole motion, not half of it."""
    step = 0.25
    v = vector(card_scene(card_motion=[translation(-step, 0, 0), translation(step, 0, 0)], half=1.0 + 0.5 / PIXELS_PER_UNIT),
               samples=64, filter_width=1.0)
    edge = v[SIZE // 2, SIZE // 2 + int(PIXELS_PER_UNIT)]  # the column the card's edge halves
    np.testing.assert_allclose(edge, [-step * PIXELS_PER_UNIT, 0.0, -step * PIXELS_PER_UNIT, 0.0], atol=1e-5)


def test_motion_pass_needs_two_matrices():
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(1.0)
    mesh = scene.add_mesh("card", vertices, triangles)
    with pytest.raises(ValueError, match="motion_pass"):
        scene.add_instance(mesh, np.eye(4), [], motion_pass=[np.eye(4)] * 3)
    camera = dict(top_down_camera(), motion_pass=[np.eye(4)])
    with pytest.raises(ValueError, match="motion_pass"):
        scene.set_camera(camera)
