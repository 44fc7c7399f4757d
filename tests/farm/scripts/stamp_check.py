"""Inside Blender: renders frame 30 of the farm tests' scene with every metadata field of Output
Properties > Metadata on (a marker, a note, the lens, frame range, memory, hostname; frames
1-250 at 25 fps) into a multilayer EXR, and prints, as JSON after "STAMP-CHECK", the string
fields of the header Blender wrote and what morpho_farm.stamp predicts for the frame.

Usage: blender -b --addons morpho SCENE.blend --python stamp_check.py -- OUTPUT_DIR
"""
import json
import os
import sys

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "farm"))
from morpho_farm import exr, stamp  # noqa: E402


def main():
    out_dir = sys.argv[sys.argv.index("--") + 1]
    scene = bpy.context.scene
    render = scene.render
    render.engine = "MORPHO"
    scene.morpho.samples = 1
    scene.morpho.spectral_exr = ""
    render.resolution_x, render.resolution_y, render.resolution_percentage = 8, 6, 100
    scene.frame_start, scene.frame_end = 1, 250
    render.fps, render.fps_base = 25, 1.0
    scene.timeline_markers.new("Hero", frame=30)
    render.stamp_note_text = "farm check"
    for name in ("date", "time", "render_time", "frame", "frame_range", "memory", "hostname", "camera", "lens",
                 "scene", "marker", "filename", "note"):
        setattr(render, f"use_stamp_{name}", True)
    image = render.image_settings
    image.file_format, image.color_depth, image.exr_codec = "OPEN_EXR_MULTILAYER", "32", "ZIP"
    render.filepath = os.path.join(out_dir, "stamp")      # a still: written as named, no frame number
    scene.frame_set(30)
    predicted, dynamic = stamp.stamp_fields(scene, 30, bpy.data.filepath)
    bpy.ops.render.render(write_still=True)
    with open(os.path.join(out_dir, "stamp.exr"), "rb") as handle:
        attributes, _ = exr.read_header(handle.read())
    written = {name: value for name, (kind, value) in attributes.items() if kind == "string"}
    print("STAMP-CHECK " + json.dumps({"written": written, "predicted": predicted, "dynamic": dynamic}), flush=True)


main()
