"""Inside Blender: the last render's combined pass saved as a numpy array, and a render timed
(bench/blender_render.py, bench/gi_render.py, bench/textures_speed_render.py)."""
import os
import resource
import sys
import tempfile
import time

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


def cpu_seconds():
    """User + system CPU seconds of this Blender process, all its threads (both engines render in
    it): on a machine shared with other jobs, what a render cost rather than what it waited."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def timed_render(scene, engine, samples, seed, save=None):
    """One F12 render by Morpho or by Cycles set up as Morpho's path tracer
    (scene_kit.cycles_as_path_tracer): (wall seconds, CPU seconds) around bpy.ops.render.render();
    `save`: the Combined pass as .npy."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "blend_scenes"))
    import scene_kit
    if engine == "MORPHO":
        scene.render.engine = "MORPHO"
        scene.morpho.samples, scene.morpho.seed = samples, seed
    else:
        scene_kit.cycles_as_path_tracer(scene, samples, seed)
    start, cpu = time.perf_counter(), cpu_seconds()
    bpy.ops.render.render()
    seconds, cpu = time.perf_counter() - start, cpu_seconds() - cpu
    if save:
        save_combined(save)
    return seconds, cpu
