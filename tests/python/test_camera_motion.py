"""Camera and time through the Python API: the motion export's shutter arithmetic (Cycles'
sync_motion), the core's camera keys, motion arrays and their errors, and depth of field /
motion blur / panoramas rendered through morpho_core against closed forms."""
import math
import pathlib
import sys

import numpy as np
import pytest

import morpho_core
import render_scenes

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import motion  # noqa: E402


def test_motion_keys_follow_cycles_object_motion_steps():
    assert motion.motion_keys(False, 3) == 0
    assert [motion.motion_keys(True, s) for s in (1, 2, 3, 7)] == [3, 5, 9, 129]
    assert motion.motion_keys(True, 1, parent=(True, 3)) == 9      # the instancer's steps win
    assert motion.motion_keys(True, 3, parent=(False, 1)) == 0     # and its switch
    assert motion.relative_times(3) == [-1.0, 0.0, 1.0]
    assert motion.relative_times(5) == [-1.0, -0.5, 0.0, 0.5, 1.0]


@pytest.mark.parametrize("position, expected", [
    ("CENTER", [(9, 0.75), (10, 0.0), (10, 0.25)]),   # shutter 0.5 around frame 10
    ("START", [(10, 0.0), (10, 0.25), (10, 0.5)]),    # opens at the current frame
    ("END", [(9, 0.5), (9, 0.75), (10, 0.0)]),        # closes at it
])
def test_shutter_times_are_frames_with_subframes(position, expected):
    got = [motion.frame_at(10, 0.0, 0.5, position, t) for t in (-1.0, 0.0, 1.0)]
    assert [(f, pytest.approx(s)) for f, s in got] == expected


def test_shutter_settings_messages():
    assert motion.shutter_problems(False, 0.5, "CENTER") == (False, [])
    on, messages = motion.shutter_problems(True, 0.0, "CENTER")
    assert not on and "never opens" in messages[0]
    on, messages = motion.shutter_problems(True, 2.5, "CENTER")
    assert on and "longer than a frame" in messages[0] and "2.5 frames" in messages[0]
    on, messages = motion.shutter_problems(True, 0.5, "CENTER", "TOP")
    assert on and "Rolling Shutter" in messages[0]
    assert motion.shutter_curve_samples(lambda x: 0.0) is None
    assert len(motion.shutter_curve_samples(lambda x: x)) == 256


def test_static_keys_and_undeformed_meshes_carry_no_motion():
    still = np.eye(4)
    assert motion.stacked_keys(still, {-1.0: still, 1.0: still}, [-1.0, 0.0, 1.0]) is None
    moved = np.eye(4)
    moved[0, 3] = 1.0
    keys = motion.stacked_keys(still, {-1.0: still, 1.0: moved}, [-1.0, 0.0, 1.0])
    assert keys.shape == (3, 4, 4) and keys[2, 0, 3] == 1.0
    vertices = np.zeros((4, 3), np.float32)
    assert motion.stacked_vertices(vertices, {-1.0: vertices, 1.0: vertices}, [-1.0, 0.0, 1.0]) is None
    steps = motion.stacked_vertices(vertices, {-1.0: vertices - 1, 1.0: vertices + 1}, [-1.0, 0.0, 1.0])
    assert steps.shape == (3, 4, 3) and steps.dtype == np.float32 and steps[0, 0, 0] == -1
    assert steps.base.size == 3 * 4 * 3 + 3  # one padding vertex for Embree
    assert "topology changes" in motion.topology_warning("Blob", 10, 12)


def strip_scene(width=0.5, motion_keys=None, motion_vertices=None, camera=None):
    """An emissive strip x in [0, width], y in [-1, 1] seen from above by an orthographic camera
    spanning x in [-2, 2], 32 x 4 pixels, on a black world."""
    scene = morpho_core.Scene()
    vertices = np.array([[0, -1, 0], [width, -1, 0], [width, 1, 0], [0, 1, 0]], np.float32)
    triangles = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    mesh = scene.add_mesh("strip", vertices, triangles, motion_vertices=motion_vertices)
    mat = scene.add_material({"name": "Glow", "elements": [{"type": "emission", "color": [1, 1, 1], "strength": 1.0}]})
    scene.add_instance(mesh, np.eye(4), [mat], motion=motion_keys)
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    cam = {"type": "ORTHO", "matrix": render_scenes.translation(0, 0, 5), "ortho_scale": 4.0,
           "resolution_x": 32, "resolution_y": 4, "clip_end": 100.0}
    cam.update(camera or {})
    scene.set_camera(cam)
    return scene


def covered(width, start, end, pixels=32, n=200):
    """Expected row: the fraction of (pixel position, time) the strip covers as its left edge
    moves linearly from `start` to `end` over the shutter."""
    x = -2.0 + 4.0 * (np.arange(pixels)[:, None] + (np.arange(n) + 0.5)[None, :] / n) / pixels
    t = (np.arange(n) + 0.5) / n
    left = start + (end - start) * t
    inside = (x[:, :, None] >= left[None, None, :]) & (x[:, :, None] <= left[None, None, :] + width)
    return inside.mean(axis=(1, 2))


def test_instance_and_camera_motion_blur_through_the_api():
    keys = np.stack([render_scenes.translation(-1, 0, 0), render_scenes.translation(1, 0, 0)])
    row = strip_scene(motion_keys=keys).render({"samples": 256, "max_depth": 0})["combined"][1, :, 0]
    assert np.abs(row - covered(0.5, -1.0, 1.0)).max() < 0.02
    # The camera moving the other way doubles the strip's speed across the film.
    camera_keys = np.stack([render_scenes.translation(1, 0, 5), render_scenes.translation(-1, 0, 5)])
    row = strip_scene(motion_keys=keys, camera={"motion": camera_keys}).render(
        {"samples": 256, "max_depth": 0})["combined"][1, :, 0]
    assert np.abs(row - covered(0.5, -2.0, 2.0)).max() < 0.02


def test_shutter_curve_moves_the_exposure():
    # All the exposure in the second half of the shutter: the strip is seen only on its way
    # from x = 0 to x = 1.
    keys = np.stack([render_scenes.translation(-1, 0, 0), render_scenes.translation(1, 0, 0)])
    curve = [0.0] * 128 + [1.0] * 128
    row = strip_scene(motion_keys=keys, camera={"shutter_curve": curve}).render(
        {"samples": 256, "max_depth": 0})["combined"][1, :, 0]
    assert np.abs(row - covered(0.5, 0.0, 1.0)).max() < 0.03
    assert row[4] == 0.0  # x = -1.4: only reached in the first half


def test_deformation_blur_through_the_api():
    base = np.array([[0, -1, 0], [0.5, -1, 0], [0.5, 1, 0], [0, 1, 0]], np.float32)
    steps = np.stack([base + [-1, 0, 0], base, base + [1, 0, 0]]).astype(np.float32)
    row = strip_scene(motion_vertices=steps).render({"samples": 256, "max_depth": 0})["combined"][1, :, 0]
    assert np.abs(row - covered(0.5, -1.0, 1.0)).max() < 0.02


def test_bad_motion_arrays_are_named():
    scene = morpho_core.Scene()
    vertices, triangles = render_scenes.quad_arrays()
    with pytest.raises(ValueError, match="motion_vertices.*shape"):
        scene.add_mesh("q", vertices, triangles, motion_vertices=np.zeros((3, 5, 3), np.float32))
    with pytest.raises(ValueError, match="motion_vertices"):
        scene.add_mesh("q", vertices, triangles, motion_vertices=np.zeros((3, 4, 3), np.float64))
    mesh = scene.add_mesh("q", vertices, triangles)
    with pytest.raises(ValueError, match="motion: needs 2 to 129 motion keys"):
        scene.add_instance(mesh, np.eye(4), motion=[np.eye(4)])
    with pytest.raises(ValueError, match="4x4"):
        scene.add_instance(mesh, np.eye(4), motion=[np.eye(4), np.eye(3)])
    # A singular key renders the object without motion, and says so.
    flat = np.diag([1.0, 1.0, 0.0, 1.0])
    scene.add_instance(mesh, np.eye(4), motion=[np.eye(4), flat], name="Squash")
    assert any("Squash" in w and "without motion blur" in w for w in scene.warnings())


def test_camera_keys_and_their_errors():
    scene = morpho_core.Scene()
    base = {"type": "PERSP", "matrix": np.eye(4), "resolution_x": 8, "resolution_y": 8}
    scene.set_camera(dict(base, type="PANO", panorama_type="MIRRORBALL"))
    scene.set_camera(dict(base, use_dof=True, aperture_fstop=1.4, focus_distance=2.0, aperture_blades=6,
                          aperture_rotation=0.1, aperture_ratio=1.2))
    with pytest.raises(ValueError, match="PERSP, ORTHO or PANO"):
        scene.set_camera(dict(base, type="FISH"))
    with pytest.raises(ValueError, match="panorama_type"):
        scene.set_camera(dict(base, type="PANO", panorama_type="CUBE"))
    with pytest.raises(ValueError, match="'aperture_fstop' must be within 1e-05 to 1e\\+06"):
        scene.set_camera(dict(base, use_dof=True, aperture_fstop=0.0))
    with pytest.raises(ValueError, match="'focus_distance' must be within 1e-06"):
        scene.set_camera(dict(base, use_dof=True, focus_distance=-1.0))
    with pytest.raises(ValueError, match="shutter curve"):
        scene.set_camera(dict(base, shutter_curve=[0.0, 0.0]))
    with pytest.raises(ValueError, match="camera: 'motion': needs 2 to 129 motion keys"):
        scene.set_camera(dict(base, motion=[np.eye(4)]))


def test_defocused_emitter_spreads_over_the_circle_of_confusion():
    """A small emitter far behind the plane of focus images as the thin lens' disk, of diameter
    c = f^2 / N |1/s - 1/d| on the sensor, convolved with the emitter's own image: per axis the
    intensity-weighted variance is (c/2)^2 / 4 + a^2 / 12 (+ 1/12 px^2 for the pixel)."""
    scene = morpho_core.Scene()
    half = 0.2  # a 0.4 m square 8 m in front: a = 50 mm * 0.4 / 8 = 2.5 mm on the sensor
    vertices = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]], np.float32)
    mesh = scene.add_mesh("dot", vertices, np.array([[0, 1, 2], [0, 2, 3]], np.uint32))
    mat = scene.add_material({"name": "Glow", "elements": [{"type": "emission", "color": [1, 1, 1], "strength": 1.0}]})
    scene.add_instance(mesh, render_scenes.translation(0, 0, -8.0), [mat])
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    size = 64
    camera = {"type": "PERSP", "matrix": np.eye(4), "lens": 50.0, "sensor_width": 36.0,
              "sensor_fit": "HORIZONTAL", "resolution_x": size, "resolution_y": size, "clip_end": 100.0}
    scene.set_camera(dict(camera, use_dof=True, aperture_fstop=0.25, focus_distance=1.0))
    image = scene.render({"samples": 128, "max_depth": 0})["combined"][..., 0].astype(np.float64)
    px_per_mm = size / 36.0
    coc_px = 50.0 ** 2 / 0.25 * abs(1 / 1000.0 - 1 / 8000.0) * px_per_mm  # 15.6 px
    a_px = 50.0 * 0.4 / 8.0 * px_per_mm
    centre = (np.arange(size) + 0.5) - size / 2
    variance_x = (image.sum(axis=0) * centre ** 2).sum() / image.sum()
    variance_y = (image.sum(axis=1) * centre ** 2).sum() / image.sum()
    expected = (coc_px / 2) ** 2 / 4 + a_px ** 2 / 12 + 1 / 12
    assert variance_x == pytest.approx(expected, rel=0.05)
    assert variance_y == pytest.approx(expected, rel=0.05)
    # The lens moves light, it does not make or lose it: the total is the pinhole image's.
    scene.set_camera(camera)
    pinhole = scene.render({"samples": 128, "max_depth": 0})["combined"][..., 0]
    assert image.sum() == pytest.approx(pinhole.sum(), rel=0.03)
    pinhole_variance = (pinhole.sum(axis=0) * centre ** 2).sum() / pinhole.sum()
    assert pinhole_variance < 0.2 * expected  # the test sees the blur
