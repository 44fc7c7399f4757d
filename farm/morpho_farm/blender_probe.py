"""Inside Blender, at submit time: what the farm needs to know about the scene, as JSON.

blender -b --factory-startup SCENE.blend --python blender_probe.py -- REQUEST.json RESULT.json

REQUEST: {"output": pattern, "format": file format, "frames": [...]}. RESULT: the scene's frame
range, resolution (with its percentage), view layers, and for every requested frame the image
path Blender itself makes of the output pattern (RenderSettings.frame_path: '#' runs, '//',
the extension). Needs no add-on: it reads only Blender's own settings."""

import json
import sys

import bpy


def main():
    request_path, result_path = sys.argv[sys.argv.index("--") + 1:][:2]
    with open(request_path) as handle:
        request = json.load(handle)
    scene = bpy.context.scene
    render = scene.render
    render.filepath = request["output"]
    render.image_settings.file_format = request["format"]
    result = {
        "scene": scene.name,
        "engine": render.engine,
        "frame_start": scene.frame_start,
        "frame_end": scene.frame_end,
        "width": render.resolution_x * render.resolution_percentage // 100,
        "height": render.resolution_y * render.resolution_percentage // 100,
        "use_border": bool(render.use_border),
        "view_layers": [layer.name for layer in scene.view_layers if layer.use],
        "images": {str(frame): bpy.path.abspath(render.frame_path(frame=frame)) for frame in request["frames"]},
        "has_camera": scene.camera is not None,
    }
    with open(result_path, "w") as handle:
        json.dump(result, handle)


main()
