"""Inside Blender, on a farm node, before the frame renders (`--python` ahead of `-f`): sets up
one task of a farm job.

blender -b --addons morpho SCENE.blend --python blender_task.py -E MORPHO -f N -- REQUEST.json

REQUEST (written by task.py): frame, cpus, samples (or null), width/height the job was planned
for, the tile's pixel rectangle (or null), where the image and the spectral EXRs go, and where
to write what they will be called (OUTPUTS). It checks that Morpho is there (else exit 3 with
"Engine 'MORPHO' not available"), that the scene is the one the job was planned on, fixes the
threads to the task's CPUs, writes 32-bit float EXR and, for a tile, sets Blender's Render Region
to the tile with Crop on: the image holds the tile's pixels only, and Morpho traces only them,
with the same per-pixel samples as the whole frame (the core's spectral EXR holds the tile's
pixels as its data window inside the whole frame's display window)."""

import json
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from morpho_farm import spec  # noqa: E402 (the farm's own package, next to this file)

MARKER = "MORPHO-FARM"
NO_ENGINE = 3
WRONG_SCENE = 4


def fail(code, message):
    print(f"{MARKER} ERROR: {message}", flush=True)
    sys.exit(code)


def registered_engines():
    return {engine.bl_idname for engine in bpy.types.RenderEngine.__subclasses__() if engine.is_registered}


def spectral_outputs(scene, request):
    """[(file the core writes for this task, file the job delivers)] for each rendered view
    layer, named by the add-on's own rule (export/settings.py), or [] without a spectral EXR."""
    from morpho.export import settings as morpho_settings

    template = scene.morpho.spectral_exr.strip()
    if not template:
        return []
    frame, blend_dir = request["frame"], os.path.dirname(bpy.data.filepath)
    pairs = []
    for layer in scene.view_layers:
        if not layer.use:
            continue
        suffix = morpho_settings.spectral_exr_layer(scene.render, scene.view_layers, layer.name)
        pairs.append((morpho_settings.spectral_exr_path(request["spectral_template"], None, frame, suffix),
                      morpho_settings.spectral_exr_path(template, blend_dir, frame, suffix)))
    return pairs


def main():
    with open(sys.argv[sys.argv.index("--") + 1]) as handle:
        request = json.load(handle)
    if "MORPHO" not in registered_engines():
        fail(NO_ENGINE, "Engine 'MORPHO' not available: the Morpho add-on is not installed (or does not "
                        "load) for this node's Blender")
    scene = bpy.context.scene
    render = scene.render
    width = render.resolution_x * render.resolution_percentage // 100
    height = render.resolution_y * render.resolution_percentage // 100
    if (width, height) != (request["width"], request["height"]):
        fail(WRONG_SCENE, f"the scene renders {width}x{height} pixels but the job was planned for "
                          f"{request['width']}x{request['height']}: the .blend changed after submitting")

    scene.morpho.threads = 0             # follow Blender's threads, fixed to this task's CPUs
    render.threads_mode = "FIXED"
    render.threads = request["cpus"]
    if request["samples"]:
        scene.morpho.samples = request["samples"]
    render.filepath = request["image_pattern"]
    render.use_file_extension = True
    render.use_overwrite = True
    render.use_placeholder = False
    image = render.image_settings
    image.file_format = request["format"]
    if image.file_format in ("OPEN_EXR", "OPEN_EXR_MULTILAYER"):
        image.color_depth = "32"         # tiles are pasted exactly: no half floats
        image.exr_codec = "ZIP"
    tile = request["tile"]
    if tile is not None:
        render.use_border = True
        render.use_crop_to_border = True
        (render.border_min_x, render.border_max_x,
         render.border_min_y, render.border_max_y) = spec.blender_border(tile, width, height)

    spectral = spectral_outputs(scene, request)
    if spectral:
        scene.morpho.spectral_exr = request["spectral_template"]
    outputs = {"image": bpy.path.abspath(render.frame_path(frame=request["frame"])),
               "spectral": [{"written": written, "final": final} for written, final in spectral]}
    with open(request["outputs"], "w") as handle:
        json.dump(outputs, handle)
    print(f"{MARKER}: task set up: frame {request['frame']}"
          + (f", tile x {tile['x0']}-{tile['x1']} y {tile['y0']}-{tile['y1']}" if tile else "")
          + f", {request['cpus']} threads", flush=True)


main()
