"""The viewport's own view -> the core camera (export/view_camera.py): points projected by the
region's matrices (as Blender draws them) land on the pixels the core renders them at, for
perspective and orthographic views, off-centre frusta (camera view zoom and pan), the
orthographic view's negative near clip, and non-square frusta; and the render border maps."""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import view_camera  # noqa: E402
from morpho.export.scene_data import ExportError  # noqa: E402

morpho_core = pytest.importorskip("morpho_core")


def look_at(eye, target, up=(0.0, 0.0, 1.0)):
    """camera-from-world (Blender's RegionView3D.view_matrix) looking from eye at target."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    true_up = np.cross(back, right)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = right, true_up, back
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def frustum(left, right, bottom, top, near, far):
    """glFrustum, as Blender's perspective window matrix."""
    return np.array([[2 * near / (right - left), 0, (right + left) / (right - left), 0],
                     [0, 2 * near / (top - bottom), (top + bottom) / (top - bottom), 0],
                     [0, 0, -(far + near) / (far - near), -2 * far * near / (far - near)],
                     [0, 0, -1, 0]])


def ortho(left, right, bottom, top, near, far):
    """glOrtho, as Blender's orthographic window matrix."""
    return np.array([[2 / (right - left), 0, 0, -(right + left) / (right - left)],
                     [0, 2 / (top - bottom), 0, -(top + bottom) / (top - bottom)],
                     [0, 0, -2 / (far - near), -(far + near) / (far - near)],
                     [0, 0, 0, 1]])


def projected_pixel(view, window, point, width, height):
    """Where Blender draws a world point: (x to the right, y down from the top) in pixels."""
    clip = window @ view @ np.append(point, 1.0)
    ndc = clip[:3] / clip[3]
    return (ndc[0] + 1) * 0.5 * width, (1 - ndc[1]) * 0.5 * height


EMITTERS = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])


def render_markers(view, window, width, height, points, half_size):
    """Renders a small emitting square facing the view at each point (red, green, blue)."""
    camera = view_camera.camera_from_view(view, window, width, height)
    scene = morpho_core.Scene()
    right, up = view[0, :3], view[1, :3]
    triangles = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    for point, color in zip(points, EMITTERS):
        corners = [point + half_size * (sx * right + sy * up) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        mesh = scene.add_mesh("marker", np.array(corners, dtype=np.float32), triangles)
        material = scene.add_material({"elements": [{"type": "emission", "color": color, "strength": 1.0}]})
        scene.add_instance(mesh, np.eye(4), [material])
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    scene.set_camera(camera)
    return scene.render({"samples": 4, "threads": 2})["combined"]


def centroid(image, channel):
    weight = image[..., channel] * (image[..., [c for c in range(3) if c != channel]].max(axis=-1) < 0.5)
    assert weight.sum() > 0, "the marker is not in the picture"
    rows, cols = np.indices(weight.shape)
    return (cols + 0.5).ravel() @ weight.ravel() / weight.sum(), (rows + 0.5).ravel() @ weight.ravel() / weight.sum()


def check_markers(view, window, width, height, points, half_size):
    image = render_markers(view, window, width, height, points, half_size)
    for channel, point in enumerate(points):
        expected = projected_pixel(view, window, point, width, height)
        assert np.allclose(centroid(image, channel), expected, atol=0.35), (channel, expected)


POINTS = [np.array(p) for p in ((0.3, -0.2, 0.1), (-0.6, 0.4, 0.5), (0.5, 0.6, -0.4))]


def test_perspective_free_view():
    view = look_at((4.0, -3.0, 2.5), (0.0, 0.0, 0.0))
    width, height = 120, 80
    half_x = 0.03 * 4.0
    window = frustum(-half_x, half_x, -half_x * height / width, half_x * height / width, 0.1, 100.0)
    check_markers(view, window, width, height, POINTS, 0.06)


def test_off_centre_perspective_as_in_the_camera_view():
    """Camera view: the window matrix holds the lens, shift and the viewport's zoom and pan."""
    view = look_at((-3.0, -4.0, 1.0), (0.2, 0.1, 0.0))
    width, height = 96, 96
    window = frustum(-0.02, 0.05, -0.01, 0.045, 0.05, 50.0)
    check_markers(view, window, width, height, POINTS, 0.05)
    camera = view_camera.camera_from_view(view, window, width, height)
    assert camera["type"] == "PERSP" and camera["clip_start"] == pytest.approx(0.05)
    assert camera["clip_end"] == pytest.approx(50.0)
    assert camera["shift_x"] != 0.0 and camera["shift_y"] != 0.0


def test_orthographic_view_clips_from_behind_the_view_point():
    """Blender's ortho views clip from -clip_end/2: a point 'behind' the eye is still drawn."""
    eye = np.array((2.0, 0.5, 0.0))
    view = look_at(eye, (0.0, 0.5, 0.0), up=(0.0, 0.0, 1.0))
    width, height = 100, 60
    window = ortho(-2.0, 2.0, -1.2, 1.2, -10.0, 20.0)
    behind = eye + np.array((1.5, 0.3, -0.2))  # 1.5 behind the view point along the view axis
    check_markers(view, window, width, height, [POINTS[0], POINTS[1], behind], 0.05)
    camera = view_camera.camera_from_view(view, window, width, height)
    assert camera["type"] == "ORTHO" and camera["clip_start"] == 0.0
    assert camera["ortho_scale"] == pytest.approx(4.0) and camera["clip_end"] == pytest.approx(30.0)


def test_non_square_frustum_goes_into_the_pixel_aspect():
    view = look_at((0.0, -5.0, 0.0), (0.0, 0.0, 0.0))
    width, height = 90, 90
    window = frustum(-0.1, 0.1, -0.05, 0.05, 0.1, 100.0)  # twice as wide as tall on square pixels
    check_markers(view, window, width, height, POINTS, 0.08)
    assert view_camera.camera_from_view(view, window, width, height)["pixel_aspect_y"] == pytest.approx(0.5)


def test_zero_size_and_degenerate_views_are_errors():
    with pytest.raises(ExportError):
        view_camera.camera_from_view(np.eye(4), frustum(-1, 1, -1, 1, 0.1, 10), 0, 10)
    with pytest.raises(ExportError):
        view_camera.camera_from_view(np.eye(4), np.zeros((4, 4)), 10, 10)


def test_render_border_fractions_to_core_pixels():
    assert view_camera.region_from_fractions((0.0, 0.0, 1.0, 1.0), 100, 50) is None
    # Bottom-up fractions -> rows from the top, truncated as Blender does.
    assert view_camera.region_from_fractions((0.25, 0.5, 0.755, 1.0), 100, 50) == [25, 0, 75, 25]
    assert view_camera.region_from_fractions((0.5, 0.5, 0.5, 0.5), 10, 10) == [5, 4, 6, 5]  # one pixel kept
    frame = (0.1, 0.2, 0.9, 0.8)  # the camera frame inside the region
    assert view_camera.camera_view_border(frame, (0.0, 0.0, 0.5, 0.5)) == pytest.approx((0.1, 0.2, 0.5, 0.5))


def test_camera_frame_projects_to_its_fractions():
    view = look_at((0.0, -5.0, 0.0), (0.0, 0.0, 0.0))
    window = frustum(-0.01, 0.01, -0.01, 0.01, 0.1, 100.0)  # half the view is 0.5 wide at distance 5
    # A square at distance 5 spanning half the view: x, z in [-0.25, 0.25].
    corners = [(x, 0.0, z) for x, z in ((-0.25, -0.25), (0.25, -0.25), (0.25, 0.25), (-0.25, 0.25))]
    fractions = view_camera.camera_frame_fractions(window @ view, corners, 200, 200)
    assert fractions == pytest.approx((0.25, 0.25, 0.75, 0.75))


def test_camera_view_renders_the_cameras_depth_of_field():
    """The camera view of a camera with depth of field (Blender's window matrix for a region that
    shows exactly the camera frame) renders what the camera renders: same aperture radius and
    plane of focus, though the view's dict has another lens (its sensor is 36 mm, the camera's
    24 mm) and so another f-stop."""
    width, height = 48, 32
    eye, target = np.array((0.4, -2.5, 1.2)), np.array((0.0, 0.0, 0.3))
    view = look_at(eye, target)
    lens, sensor, near = 50.0, 24.0, 0.1
    half_x = near * 0.5 * sensor / lens
    window = frustum(-half_x, half_x, -half_x * height / width, half_x * height / width, near, 100.0)
    camera = {"type": "PERSP", "matrix": np.linalg.inv(view), "lens": lens, "sensor_width": sensor,
              "sensor_fit": "HORIZONTAL", "resolution_x": width, "resolution_y": height, "clip_start": near,
              "clip_end": 100.0, "use_dof": True, "focus_distance": 1.5, "aperture_fstop": 0.5,
              "aperture_blades": 5, "aperture_rotation": 0.2, "aperture_ratio": 1.0}
    viewed = view_camera.with_camera_lens(view_camera.camera_from_view(view, window, width, height), camera)
    assert viewed["lens"] == pytest.approx(lens * 36.0 / sensor)
    assert viewed["aperture_fstop"] == pytest.approx(0.5 * 36.0 / sensor)

    def render(desc):
        scene = morpho_core.Scene()
        squares = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
        for i, (x, depth) in enumerate(((-0.4, 0.2), (0.0, 1.0), (0.5, 2.5))):  # near, in focus, far
            centre = eye + (target - eye) / np.linalg.norm(target - eye) * (1.5 * depth) + np.array((x, 0.0, 0.0))
            corners = [centre + 0.15 * np.array((sx, 0.0, sy)) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            material = scene.add_material({"elements": [{"type": "emission", "color": [1.0, 0.5 * i, 0.2],
                                                         "strength": 1.0}]})
            scene.add_instance(scene.add_mesh(f"card{i}", np.array(corners, dtype=np.float32), squares), np.eye(4),
                               [material])
        scene.set_world({"color": [0.0, 0.0, 0.0], "strength": 0.0})
        scene.set_camera(desc)
        return scene.render({"samples": 16, "threads": 2})["combined"]

    expected = render(camera)
    assert np.allclose(render(viewed), expected, atol=1e-4)
    pinhole = render(dict(camera, use_dof=False))
    assert not np.allclose(pinhole, expected, atol=1e-2)  # the lens blurs what is out of focus
    # A free view has no lens; neither has a view of a camera without one.
    assert view_camera.with_camera_lens(viewed, {"use_dof": False})["use_dof"] is False
