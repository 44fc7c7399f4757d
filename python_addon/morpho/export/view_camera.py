"""The 3D viewport's own view -> Morpho's camera dict, and the viewport's render border. No bpy:
the inputs are the region's size and RegionView3D's matrices as numpy arrays.

Any view works the same way, as Cycles does it (blender_camera_from_view): free navigation,
orthographic views and the camera view (whose window matrix already holds the camera's lens,
shift, sensor fit and clipping, plus the viewport's zoom and pan around the camera frame). The
window matrix is an OpenGL projection; its frustum is turned into the core's Blender-camera
parameters with a horizontal sensor fit:

    perspective:  P00 = 2n/(r-l), P02 = (r+l)/(r-l), P11 = 2n/(t-b), P12 = (t+b)/(t-b),
                  P22 = -(f+n)/(f-n), P23 = -2fn/(f-n)
    orthographic: P00 = 2/(r-l), P03 = -(r+l)/(r-l), P11 = 2/(t-b), P13 = -(t+b)/(t-b),
                  P22 = -2/(f-n), P23 = -(f+n)/(f-n)
"""

import numpy as np

from .camera import matrix_without_scale
from .scene_data import ExportError

SENSOR_WIDTH_MM = 36.0


def _frustum(window_matrix):
    """(is_perspective, left, right, bottom, top, near, far): for a perspective projection the
    extents are at unit distance from the eye."""
    p = np.asarray(window_matrix, dtype=np.float64).reshape(4, 4)
    if not np.all(np.isfinite(p)) or p[0, 0] == 0.0 or p[1, 1] == 0.0:
        raise ExportError("the viewport's projection is degenerate")
    if p[3, 2] != 0.0:  # perspective: w = -z
        left, right = (p[0, 2] - 1.0) / p[0, 0], (p[0, 2] + 1.0) / p[0, 0]
        bottom, top = (p[1, 2] - 1.0) / p[1, 1], (p[1, 2] + 1.0) / p[1, 1]
        near, far = p[2, 3] / (p[2, 2] - 1.0), p[2, 3] / (p[2, 2] + 1.0)
        return True, left, right, bottom, top, near, far
    left, right = (-1.0 - p[0, 3]) / p[0, 0], (1.0 - p[0, 3]) / p[0, 0]
    bottom, top = (-1.0 - p[1, 3]) / p[1, 1], (1.0 - p[1, 3]) / p[1, 1]
    near, far = (p[2, 3] + 1.0) / p[2, 2], (p[2, 3] - 1.0) / p[2, 2]
    return False, left, right, bottom, top, near, far


def camera_from_view(view_matrix, window_matrix, width, height):
    """The camera dict (docs/ARCHITECTURE.md) that renders exactly what a width x height region
    with these RegionView3D matrices shows; view_matrix is camera-from-world."""
    if width < 1 or height < 1:
        raise ExportError(f"the viewport is {width} x {height} pixels")
    perspective, left, right, bottom, top, near, far = _frustum(window_matrix)
    world_from_camera = matrix_without_scale(np.linalg.inv(np.asarray(view_matrix, dtype=np.float64).reshape(4, 4)))
    span_x, span_y = right - left, top - bottom
    desc = {
        "type": "PERSP" if perspective else "ORTHO",
        "sensor_fit": "HORIZONTAL",
        "sensor_width": SENSOR_WIDTH_MM,
        "sensor_height": SENSOR_WIDTH_MM * span_y / span_x,
        # Blender's shifts are in units of the fitted (horizontal) side of the view plane.
        "shift_x": float(0.5 * (left + right) / span_x),
        "shift_y": float(0.5 * (bottom + top) / span_x),
        "resolution_x": int(width), "resolution_y": int(height), "resolution_percentage": 100,
        # The pixel aspect carries the frustum's height: a region's pixels are square, so this
        # is 1 up to rounding.
        "pixel_aspect_x": 1.0,
        "pixel_aspect_y": float((span_y / span_x) * width / height),
    }
    if perspective:
        desc.update(lens=float(SENSOR_WIDTH_MM / span_x), clip_start=float(near), clip_end=float(far))
    else:
        # Blender's orthographic views clip from -clip_end / 2 (behind the view point): the core
        # starts rays at the camera plane, so the plane moves back to the near clip.
        if near < 0.0:
            world_from_camera = world_from_camera.copy()
            world_from_camera[:3, 3] += world_from_camera[:3, 2] * -near
            near, far = 0.0, far - near
        desc.update(ortho_scale=float(span_x), clip_start=float(near), clip_end=float(far))
    desc["matrix"] = world_from_camera
    return desc


DOF_KEYS = ("use_dof", "focus_distance", "aperture_fstop", "aperture_blades", "aperture_rotation", "aperture_ratio")


def with_camera_lens(view_desc, camera_desc):
    """The camera view's dict (camera_from_view) with the scene camera's depth of field, as
    Cycles' camera view renders it (blender_camera_from_object): the same aperture and plane of
    focus. The aperture radius is lens / (2 f-stop) (orthographic: 1 / (2 f-stop)); the view
    dict's lens carries the viewport's zoom and sensor, so the f-stop is scaled to keep the
    camera's radius. A free view has no lens: Cycles renders it as a pinhole."""
    desc = dict(view_desc)
    for key in DOF_KEYS:
        if key in camera_desc:
            desc[key] = camera_desc[key]
    if desc.get("use_dof") and desc["type"] == "PERSP" and camera_desc.get("type", "PERSP") == "PERSP":
        desc["aperture_fstop"] = float(camera_desc["aperture_fstop"]) * desc["lens"] / float(camera_desc["lens"])
    return desc


def region_from_fractions(border, width, height):
    """A render border (xmin, ymin, xmax, ymax) as fractions of the region, bottom-up, -> the
    core's region [x0, y0, x1, y1] in pixels with rows counted from the top, truncated as
    Blender and Cycles do; None for the whole region. An empty border keeps one pixel."""
    xmin, ymin, xmax, ymax = (min(max(float(v), 0.0), 1.0) for v in border)
    x0, x1 = int(xmin * width), int(xmax * width)
    y0, y1 = int(ymin * height), int(ymax * height)
    x1, y1 = max(x1, min(x0 + 1, width)), max(y1, min(y0 + 1, height))
    x0, y0 = min(x0, x1 - 1), min(y0, y1 - 1)
    if (x0, y0, x1, y1) == (0, 0, width, height):
        return None
    return [x0, height - y1, x1, height - y0]


def camera_frame_fractions(perspective_matrix, frame_corners_world, width, height):
    """Where the camera's frame lies in the region, as fractions (xmin, ymin, xmax, ymax)
    bottom-up: its corners (world space, from Camera.view_frame) projected by the region's
    perspective matrix (window @ view)."""
    m = np.asarray(perspective_matrix, dtype=np.float64).reshape(4, 4)
    corners = np.column_stack([np.asarray(frame_corners_world, dtype=np.float64).reshape(-1, 3), np.ones(4)])
    clip = corners @ m.T
    ndc = clip[:, :2] / clip[:, 3:4]
    fx, fy = (ndc[:, 0] + 1.0) * 0.5, (ndc[:, 1] + 1.0) * 0.5
    return float(fx.min()), float(fy.min()), float(fx.max()), float(fy.max())


def camera_view_border(frame, render_border):
    """The scene's Render Region (fractions of the camera frame) as fractions of the region,
    for the camera view: the frame (camera_frame_fractions) scaled by the border."""
    fxmin, fymin, fxmax, fymax = frame
    bxmin, bymin, bxmax, bymax = render_border
    sx, sy = fxmax - fxmin, fymax - fymin
    return fxmin + bxmin * sx, fymin + bymin * sy, fxmin + bxmax * sx, fymin + bymax * sy
