"""Inside Blender: export the open .blend exactly as a Morpho render would, and save the plain data.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup scene.blend \
        --python-exit-code 1 --python bench/scene_dump.py -- out.npz

A real F12 render is started with the Morpho engine; the add-on's own export (the render
depsgraph, modifiers at render levels, the camera override, the scene's Morpho settings) runs
unchanged, its SceneData is written to out.npz (bench/scene_io.py) and the render is stopped
before the core is built. Prints one line "@@dump {json}" with the export time and counts.
"""
import json
import os
import sys
import time

import addon_utils
import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 1:
        raise SystemExit("usage: blender -b scene.blend --python bench/scene_dump.py -- out.npz")
    output = argv[0]
    if addon_utils.enable("morpho", default_set=True) is None:
        raise SystemExit("the Morpho add-on could not be enabled: set BLENDER_USER_SCRIPTS to build/addon")
    import scene_io  # after the add-on, so that `morpho` is the installed one
    from morpho.engine import session
    from morpho.export.depsgraph import ExportCancelled

    real_export = session.export_scene
    captured = {}

    def export_and_stop(*args, **kwargs):
        start = time.perf_counter()
        data = real_export(*args, **kwargs)
        captured["seconds"] = time.perf_counter() - start
        captured["data"] = data
        raise ExportCancelled()  # the session reports "cancelled while exporting" and returns

    session.export_scene = export_and_stop
    scene = bpy.context.scene
    scene.render.engine = "MORPHO"
    try:
        bpy.ops.render.render()
    finally:
        session.export_scene = real_export
    if "data" not in captured:
        raise SystemExit("scene_dump: the Morpho render did not reach the export (see the messages above)")
    data = captured["data"]
    # What the session adds to the export's settings (engine/session.py): the hybrid passes only
    # when the view layer shows them, so a replay costs what `blender -f 1` costs.
    data.settings = dict(data.settings, hybrid_passes=bool(bpy.context.view_layer.morpho.use_pass_hybrid))
    meta = {"blend": bpy.data.filepath, "scene": scene.name, "export_seconds": captured["seconds"],
            "triangles": data.num_triangles, "blender": bpy.app.version_string,
            "custom": {k: _plain(scene[k]) for k in scene.keys() if k.startswith("morpho_")}}
    scene_io.save_scene_data(output, data, meta)
    print("@@dump " + json.dumps({"output": output, "export_seconds": captured["seconds"],
                                  "triangles": data.num_triangles, "meshes": len(data.meshes),
                                  "instances": len(data.instances)}), flush=True)


def _plain(value):
    """A scene custom property as JSON (ID properties are dict- or list-like)."""
    if hasattr(value, "to_dict"):
        return value.to_dict()
    if hasattr(value, "to_list"):
        return value.to_list()
    return value if isinstance(value, (int, float, str, bool)) else str(value)


main()
