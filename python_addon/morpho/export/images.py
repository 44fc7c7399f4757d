"""A bpy Image -> the plain image dict the core's image table reads (core/shading/image_table.h):

    {"name": "Leaf", "path": "/abs/leaf.png",     # or "pixels": (H, W, C) float32/uint8
     "tiles": [1001, 1002],                         # UDIM: the path has "<UDIM>"
     "colorspace": "sRGB", "alpha": "STRAIGHT", "premultiplied": False}

File images are read by OpenImageIO from their paths ('//' resolved against the .blend's folder,
library images against their library); packed and generated images come as Blender's pixels
(rows bottom-up, as the core expects them). Byte buffers are passed as uint8 (exact and a
quarter of the memory), float buffers as float32 (premultiplied, as Blender stores them).
"""

import os
import re

import numpy as np

_UDIM_NUMBER = re.compile(r"(?<!\d)1\d{3}(?!\d)")


def resolve_path(path, base_dir, library_path=None):
    """An image path as an absolute file path: '//' is relative to the .blend's folder (or to
    the library's, for linked images)."""
    if path.startswith("//"):
        anchor = os.path.dirname(resolve_path(library_path, base_dir)) if library_path else base_dir
        path = os.path.join(anchor or "", path[2:])
    return os.path.normpath(path) if path else path


def udim_pattern(path):
    """Blender's tile path ('tex.1001.png' or 'tex.<UDIM>.png') with the <UDIM> token."""
    if "<UDIM>" in path:
        return path
    matches = list(_UDIM_NUMBER.finditer(os.path.basename(path)))
    if not matches:
        return path
    match = matches[-1]
    start = len(path) - len(os.path.basename(path)) + match.start()
    return path[:start] + "<UDIM>" + path[start + 4:]


def _pixels(image):
    width, height = image.size
    channels = image.channels
    if width * height * channels == 0:
        return None
    data = np.empty(width * height * channels, dtype=np.float32)
    image.pixels.foreach_get(data)
    data = data.reshape(height, width, channels)
    if not image.is_float:
        data = np.round(np.clip(data, 0.0, 1.0) * 255.0).astype(np.uint8)
    return np.ascontiguousarray(data)


def image_desc(image, base_dir):
    """The plain dict of a bpy Image (see the module docstring)."""
    desc = {"name": image.name, "colorspace": image.colorspace_settings.name, "alpha": image.alpha_mode}
    library = image.library.filepath if image.library is not None else None
    if image.packed_file is not None or image.source == "GENERATED":
        pixels = _pixels(image)
        if pixels is not None:
            desc["pixels"] = pixels
            desc["premultiplied"] = bool(image.is_float)
        else:
            desc["path"] = ""
        return desc
    path = resolve_path(image.filepath_raw or image.filepath, base_dir, library)
    if image.source == "TILED":
        desc["path"] = udim_pattern(path)
        desc["tiles"] = sorted(int(tile.number) for tile in image.tiles)
    else:
        desc["path"] = path
    return desc
