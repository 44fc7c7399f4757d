"""Inside Blender: the last render's combined pass saved as a numpy array (bench/blender_render.py,
bench/gi_render.py)."""
import os
import tempfile

import bpy
import numpy as np


def save_combined(path):
    """The last render's combined pass as linear float32, row 0 at the top."""
    with tempfile.TemporaryDirectory() as tmp:
        exr = os.path.join(tmp, "render.exr")
        settings = bpy.context.scene.render.image_settings
        settings.file_format, settings.color_depth, settings.color_mode = "OPEN_EXR", "32", "RGBA"
        bpy.data.images["Render Result"].save_render(exr)
        image = bpy.data.images.load(exr)
        pixels = np.empty(image.size[0] * image.size[1] * 4, np.float32)
        image.pixels.foreach_get(pixels)
        array = pixels.reshape(image.size[1], image.size[0], 4)[::-1]
        bpy.data.images.remove(image)
    np.save(path, np.ascontiguousarray(array))
