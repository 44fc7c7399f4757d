"""Blender's camera -> Morpho's camera dict: Blender's raw parameters; the core computes the view
frame exactly as Blender does (sensor fit, shift, pixel aspect, resolution percentage), the
panoramic projections, the thin lens and the shutter as Cycles 3.4 does."""

import math

import numpy as np

from .scene_data import ExportError

# What Blender renders when the scene camera is not a camera object (an Empty, a mesh): Cycles
# then uses the default camera parameters with that object's transform.
DEFAULT_CAMERA = {"type": "PERSP", "lens": 50.0, "sensor_width": 36.0, "sensor_height": 24.0,
                  "sensor_fit": "AUTO", "ortho_scale": 6.0, "shift_x": 0.0, "shift_y": 0.0,
                  "clip_start": 0.1, "clip_end": 100.0}

# Cycles 3.4's panoramic camera settings (camera.data.cycles), with Cycles' defaults for a
# camera whose Cycles settings cannot be read (the Cycles add-on disabled).
PANORAMA_DEFAULTS = {"panorama_type": "FISHEYE_EQUISOLID", "fisheye_fov": math.pi, "fisheye_lens": 10.5,
                     "latitude_min": -0.5 * math.pi, "latitude_max": 0.5 * math.pi,
                     "longitude_min": -math.pi, "longitude_max": math.pi,
                     "fisheye_polynomial_k0": -1.1735143712967577e-05,
                     "fisheye_polynomial_k1": -0.019988736953434998,
                     "fisheye_polynomial_k2": -3.3525322965709175e-06,
                     "fisheye_polynomial_k3": 3.099275275886036e-06,
                     "fisheye_polynomial_k4": -2.6064646454854524e-08}
PANORAMA_TYPES = ("EQUIRECTANGULAR", "FISHEYE_EQUIDISTANT", "FISHEYE_EQUISOLID", "FISHEYE_LENS_POLYNOMIAL",
                  "MIRRORBALL", "EQUIANGULAR_CUBEMAP_FACE")
# Cycles clamps the f-stop and the focus distance to this (blender/camera.cpp, scene/camera.cpp).
CYCLES_MIN_FSTOP = 1e-5
CYCLES_MIN_FOCUS = 1e-5


def matrix_without_scale(matrix):
    """World-from-camera with the axes normalised: Blender and Cycles ignore a camera's scale."""
    m = np.array(matrix, dtype=np.float64).reshape(4, 4)
    lengths = np.linalg.norm(m[:3, :3], axis=0)
    if not np.all(np.isfinite(m)) or np.any(lengths < 1e-12):
        raise ExportError("the camera's transform has zero scale or is not finite: fix its Scale")
    m[:3, :3] /= lengths
    return m


def panorama_params(name, camera):
    """(panorama keys, warnings) from camera.data.cycles."""
    cycles = getattr(camera, "cycles", None)
    warnings = []
    if cycles is None:
        warnings.append(f"camera '{name}' is panoramic but its Cycles settings are not available (the "
                        "Cycles add-on is disabled): rendering Cycles' default fisheye")
        params = dict(PANORAMA_DEFAULTS)
    else:
        params = {key: getattr(cycles, key, default) for key, default in PANORAMA_DEFAULTS.items()}
    params = {key: (value if isinstance(value, str) else float(value)) for key, value in params.items()}
    if params["panorama_type"] not in PANORAMA_TYPES:
        raise ExportError(f"camera '{name}': panorama type '{params['panorama_type']}' is not one Morpho "
                          f"renders ({', '.join(PANORAMA_TYPES)})")
    if params["panorama_type"] == "EQUIRECTANGULAR":
        for axis in ("latitude", "longitude"):
            low, high = params[f"{axis}_min"], params[f"{axis}_max"]
            if low == high:
                warnings.append(f"camera '{name}': the equirectangular {axis} range is empty "
                                f"(Min = Max = {math.degrees(low):g} degrees): the whole image shows "
                                f"that one {axis}; set {axis.title()} Min below Max")
    return params, warnings


def focus_distance_to(camera_matrix, target_matrix):
    """Cycles' focus distance for a focus object: the signed distance of its origin in front of
    the camera along the view axis (Cycles renders its absolute value)."""
    cam = matrix_without_scale(camera_matrix)
    target = np.array(target_matrix, dtype=np.float64).reshape(4, 4)
    view_back = cam[:3, 2]  # the camera looks down -Z
    return float(np.dot(view_back, cam[:3, 3] - target[:3, 3]))


def depth_of_field(name, camera, camera_matrix, focus_matrix=None, focus_name=None):
    """(dof keys, warnings) from camera.dof; focus_matrix is the focus object's (or its focus
    bone's) world matrix when one is set."""
    dof = getattr(camera, "dof", None) if camera is not None else None
    if dof is None or not dof.use_dof:
        return {"use_dof": False}, []
    warnings = []
    fstop = float(dof.aperture_fstop)
    if not fstop > 0.0:
        warnings.append(f"camera '{name}': F-Stop {fstop:g} is not an aperture. Rendered as Cycles does, "
                        f"at f/{CYCLES_MIN_FSTOP:g}: an aperture so wide that everything off the plane of "
                        "focus dissolves; set an F-Stop above 0")
        fstop = CYCLES_MIN_FSTOP
    if focus_matrix is not None:
        signed = focus_distance_to(camera_matrix, focus_matrix)
        if signed < 0.0:
            warnings.append(f"camera '{name}': the focus object '{focus_name}' is behind the camera; "
                            f"focusing at its distance along the view axis ({-signed:g} m), as Cycles does")
        distance = abs(signed)
        source = f"the focus object '{focus_name}' lies in the camera's plane"
    else:
        distance = float(dof.focus_distance)
        source = "Focus Distance is 0"
    if not distance > CYCLES_MIN_FOCUS:
        warnings.append(f"camera '{name}': {source}, so nothing is in focus (Cycles focuses "
                        f"{CYCLES_MIN_FOCUS:g} m from the lens too); set the Focus Distance or a Focus Object")
        distance = CYCLES_MIN_FOCUS
    return {"use_dof": True, "focus_distance": distance, "aperture_fstop": fstop,
            "aperture_blades": int(dof.aperture_blades), "aperture_rotation": float(dof.aperture_rotation),
            "aperture_ratio": float(dof.aperture_ratio)}, warnings


def camera_desc(name, matrix, camera, render):
    """`camera`: the camera datablock (bpy.types.Camera) or None for a non-camera object;
    `render`: the scene's RenderSettings (resolution, percentage, pixel aspect). Depth of field
    and motion are added by the caller (depth_of_field, and the motion keys)."""
    if camera is None:
        params = dict(DEFAULT_CAMERA)
    else:
        params = {key: getattr(camera, key) for key in DEFAULT_CAMERA}
    desc = {key: (value if isinstance(value, str) else float(value)) for key, value in params.items()}
    desc["matrix"] = matrix_without_scale(matrix)
    desc.update(
        resolution_x=int(render.resolution_x), resolution_y=int(render.resolution_y),
        resolution_percentage=int(render.resolution_percentage),
        pixel_aspect_x=float(render.pixel_aspect_x), pixel_aspect_y=float(render.pixel_aspect_y),
    )
    return desc


def camera_warnings(name, camera, render):
    """Camera settings Morpho does not honour yet."""
    warnings = []
    if camera is not None and getattr(camera, "type", "PERSP") == "PANO":
        if getattr(getattr(camera, "stereo", None), "use_spherical_stereo", False) and \
                getattr(render, "use_multiview", False):
            warnings.append(f"camera '{name}': spherical stereo is not rendered by Morpho yet")
    return warnings
