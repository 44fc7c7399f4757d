"""Inside Blender, on a farm node: sets up one Blender task of a farm job (`--python` ahead of
`-f`, or alone). REQUEST (written by task.py) says which:

- "frame": a whole frame, `blender -b --addons morpho SCENE --python blender_task.py -E MORPHO
  -f N -- REQUEST`: Morpho renders it and Blender writes it;
- "export" (the first task of a split frame): `blender -b --addons morpho SCENE --python
  blender_task.py -- REQUEST`: renders the frame with a session that exports every view layer
  (the add-on's own RenderSession.export_frame, in the render depsgraph, with motion blur's
  frame steps) and dumps it (export/frame_file.py) for the tiles, which then render without
  Blender (tile_render.py); nothing is traced and no image is written;
- "merge" (the last task of a split frame): `... -E MORPHO -f N -- REQUEST` with a session that
  fills Blender's render result with the tiles' passes instead of rendering: Blender then writes
  the frame exactly as the frame task would (its file format, multilayer channel names and
  header, the Cryptomatte metadata, the compositor and, for 8-bit formats, its colour
  management).

All of them check that Morpho is there (else exit 3 with "Engine 'MORPHO' not available"), that
the scene is the one the job was planned on, and fix the threads to the task's CPUs; the frame
and the merge write 32-bit float EXR (ZIP), with no Render Region (the scene's own is replaced
by the job's tiles)."""

import json
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from morpho_farm import stamp  # noqa: E402

MARKER = "MORPHO-FARM"
NO_ENGINE = 3
WRONG_SCENE = 4
NO_EXPORT = 5


def fail(code, message):
    print(f"{MARKER} ERROR: {message}", flush=True)
    sys.exit(code)


def registered_engines():
    return {engine.bl_idname for engine in bpy.types.RenderEngine.__subclasses__() if engine.is_registered}


def spectral_outputs(scene, request):
    """[(file the core writes for this task, file the job delivers, view layer, its suffix)] for each
    rendered view layer, named by the add-on's own rule (export/settings.py), or [] without a
    spectral EXR."""
    from morpho.export import settings as morpho_settings

    template = scene.morpho.spectral_exr.strip()
    if not template:
        return []
    frame, blend_dir = request["frame"], os.path.dirname(bpy.data.filepath)
    outputs = []
    for layer in scene.view_layers:
        if not layer.use:
            continue
        suffix = morpho_settings.spectral_exr_layer(scene.render, scene.view_layers, layer.name)
        outputs.append((morpho_settings.spectral_exr_path(request["spectral_template"], None, frame, suffix),
                        morpho_settings.spectral_exr_path(template, blend_dir, frame, suffix), layer.name, suffix))
    return outputs


def set_up_scene(request):
    """The checks and settings every Blender task shares; returns the scene."""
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
    render.engine = "MORPHO"
    scene.morpho.threads = 0             # follow Blender's threads, fixed to this task's CPUs
    render.threads_mode = "FIXED"
    render.threads = request["cpus"]
    if request["samples"]:
        scene.morpho.samples = request["samples"]
    render.use_border = False            # a split frame's tiles replace the scene's own region
    render.filepath = request["image_pattern"]
    render.use_file_extension = True
    render.use_overwrite = True
    render.use_placeholder = False
    image = render.image_settings
    image.file_format = request["format"]
    if image.file_format in ("OPEN_EXR", "OPEN_EXR_MULTILAYER"):
        image.color_depth = "32"         # as a local farm render: full float, lossless
        image.exr_codec = "ZIP"
    return scene


def python_merge_blockers(scene):
    """Why this frame's merge needs Blender (what only Blender can apply to the frame), or []:
    then the merge writes the multilayer EXR from the tiles' passes in plain Python
    (merge_render.py), with the header Blender would write."""
    render = scene.render
    blockers = []
    if render.image_settings.file_format != "OPEN_EXR_MULTILAYER":
        blockers.append(f"the format {render.image_settings.file_format} (colour management, a single layer)")
    if render.use_compositing and scene.use_nodes and scene.node_tree is not None and len(scene.node_tree.nodes):
        blockers.append("the compositor")
    if render.use_sequencer and scene.sequence_editor is not None and len(scene.sequence_editor.sequences_all):
        blockers.append("the sequencer's strips")
    if render.use_multiview:
        blockers.append("stereoscopy / multi-view")
    if render.use_stamp:
        blockers.append("metadata burnt into the image")
    if render.use_stamp_sequencer_strip:
        blockers.append("the strip metadata")
    if render.image_settings.use_preview:
        blockers.append("the JPEG preview")
    return blockers


def export_session_class(request, exported):
    """A RenderSession that exports its view layer and dumps it instead of rendering."""
    from morpho.core_loader import load_core
    from morpho.engine import builder, session
    from morpho.export import frame_file
    from morpho.export.passes import render_passes
    from morpho.export.scene_data import ExportError

    if not hasattr(session.RenderSession, "export_frame"):
        fail(NO_EXPORT, "this node's Morpho add-on is older than the farm (no RenderSession.export_frame): "
                        "install the add-on built with this farm (build/morpho_addon.zip) or submit with --addon")

    class ExportSession(session.RenderSession):
        def _render(self):
            core = load_core()
            if self.engine.resolution_x < 1 or self.engine.resolution_y < 1:
                raise ExportError("the render has zero size: check Resolution and its percentage")
            data, settings = self.export_frame(core)
            layer = self.depsgraph.view_layer
            # An HDR world's importance map and its image's levels, made once here instead of in every tile.
            tile_inputs = builder.inputs_for_tiles(core, data, settings)
            path = os.path.join(request["export_dir"], f"layer_{len(exported)}.export")
            passes = [[name, channel_ids, kind] for name, channel_ids, kind in render_passes(layer, self.depsgraph.scene)]
            frame_file.dump_frame_export(path, data, settings, {
                "layer": layer.name, "frame": request["frame"], "passes": passes,
                "use_pass_hybrid": bool(layer.morpho.use_pass_hybrid),
                **tile_inputs})
            exported.append({"layer": layer.name, "file": path, "export_seconds": self.timings.get("export", 0.0),
                             "passes": passes})
            self.status(f"Exported | Export {session.format_seconds(self.timings.get('export', 0.0))}")

    return ExportSession


def merge_session_class(request):
    """A RenderSession that writes the tiles' passes into Blender's result instead of rendering."""
    import numpy as np
    from morpho.core_loader import load_core
    from morpho.engine import result as result_writer
    from morpho.engine import session
    from morpho.export import frame_file
    from morpho.export.passes import cryptomatte_metadata, render_passes
    from morpho.export.scene_data import ExportError

    class MergeSession(session.RenderSession):
        def _render(self):
            engine, layer = self.engine, self.depsgraph.view_layer
            width, height = request["width"], request["height"]
            if (engine.resolution_x, engine.resolution_y) != (width, height):
                raise ExportError(f"Blender renders {engine.resolution_x}x{engine.resolution_y} pixels, the "
                                  f"tiles hold {width}x{height}")
            registered = list(render_passes(layer, self.depsgraph.scene))
            images, cryptomatte, bottom_up = {}, {}, None
            for tile in request["tiles"]:
                path = tile["files"].get(layer.name)
                if path is None:
                    raise ExportError(f"tile {tile['name']} rendered no view layer '{layer.name}'")
                part = frame_file.read_plain(path, "tile")
                x0, y0, x1, y1 = part["region"]          # rows from the top, as the core counts
                bottom_up = part["rows_bottom_up"]
                rows = slice(height - y1, height - y0) if bottom_up else slice(y0, y1)
                for name, pixels in part["passes"].items():
                    if name not in images:
                        images[name] = np.zeros((height, width, pixels.shape[2]), np.float32)
                    images[name][rows, x0:x1] = pixels
                cryptomatte = cryptomatte or part["cryptomatte"]   # the scene's names: the same in every tile
            passes = {name: images[name] for name, _, _ in registered if name in images}
            missing = [name for name, _, _ in registered if name not in passes]
            if missing:
                self.report.warning(f"the tiles hold no passes {', '.join(missing)}")
            result_writer.add_passes(engine, layer.name, registered)
            bad = result_writer.write_passes(engine, passes, layer.name, not bottom_up)
            result_writer.add_metadata(engine, cryptomatte_metadata(layer.name, cryptomatte,
                                                                    load_core().cryptomatte_metadata_prefix))
            if bad:
                self.report.warning(f"{bad} non-finite pixel values were written as 0")
            self.status(f"Merged {len(request['tiles'])} tiles")

    return MergeSession


def use_session(session_class):
    from morpho.engine import render_engine

    render_engine.RenderSession = session_class   # MorphoRenderEngine.render makes one per view layer


def main():
    with open(sys.argv[sys.argv.index("--") + 1]) as handle:
        request = json.load(handle)
    mode = request.get("mode", "frame")
    scene = set_up_scene(request)
    spectral = spectral_outputs(scene, request)
    if spectral:
        scene.morpho.spectral_exr = request["spectral_template"]
    outputs = {"image": bpy.path.abspath(scene.render.frame_path(frame=request["frame"])),
               "spectral": [{"written": written, "final": final, "layer": layer, "suffix": suffix}
                            for written, final, layer, suffix in spectral]}
    if mode == "export":
        import morpho

        scene.render.use_compositing = False   # nothing is rendered: nothing to composite
        scene.render.use_sequencer = False
        os.makedirs(request["export_dir"], exist_ok=True)
        exported = []
        use_session(export_session_class(request, exported))
        scene.frame_set(request["frame"])
        bpy.ops.render.render(write_still=False)
        if not exported:
            fail(NO_EXPORT, "the export wrote nothing (see the errors above)")
        fields, dynamic = stamp.stamp_fields(scene, request["frame"], bpy.data.filepath)
        outputs = dict(outputs, image=None, layers=exported,
                       addon=os.path.dirname(os.path.abspath(morpho.__file__)),
                       merge={"blockers": python_merge_blockers(scene), "stamp": fields, "stamp_dynamic": dynamic,
                              "extension": os.path.splitext(bpy.path.abspath(scene.render.frame_path(
                                  frame=request["frame"])))[1]})
    elif mode == "merge":
        use_session(merge_session_class(request))
    with open(request["outputs"], "w") as handle:
        json.dump(outputs, handle)
    print(f"{MARKER}: task set up: {mode} of frame {request['frame']}, {request['cpus']} threads", flush=True)


main()
