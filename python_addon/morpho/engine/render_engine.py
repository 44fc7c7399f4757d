"""Morpho's bpy.types.RenderEngine: a thin shell. Final renders and material previews go
through session.py, the Rendered viewport through viewport.py."""

import traceback

import bpy

from . import viewport
from ..export.passes import render_passes
from .session import RenderSession


class MorphoRenderEngine(bpy.types.RenderEngine):
    bl_idname = "MORPHO"
    bl_label = "Morpho"
    bl_use_preview = True             # material, world and light previews render with Morpho
    bl_use_postprocess = True         # compositor and sequencer run after Morpho
    bl_use_shading_nodes_custom = False  # materials use Blender's standard shader nodes
    bl_use_eevee_viewport = True      # Material Preview viewport shading through EEVEE

    def __init__(self):
        self.viewport = None          # viewport.ViewportSession while this engine draws a 3D view
        self.viewport_error = None

    def __del__(self):
        # Blender frees a viewport engine when the view leaves Rendered, the engine changes, the
        # view closes or a file loads: the render thread must stop with it.
        if getattr(self, "viewport", None) is not None:
            self.viewport.stop()
            self.viewport = None

    def render(self, depsgraph):
        # Previews (is_preview) run in Blender's preview job thread and stop on test_break.
        RenderSession(self, depsgraph, echo=not bpy.app.background and not self.is_preview,
                      blend_path=bpy.data.filepath, preview=self.is_preview).run()

    def view_update(self, context, depsgraph):
        try:
            if self.viewport is None:
                self.viewport_error = None
                self.viewport = viewport.ViewportSession(bpy.data.filepath)
            self.viewport.update(depsgraph)
        except Exception as error:  # never into Blender's draw loop; start afresh at the next update
            traceback.print_exc()
            self.viewport_error = f"Morpho: {error}"
            if self.viewport is not None:
                self.viewport.stop()
                self.viewport = None

    def view_draw(self, context, depsgraph):
        try:
            if self.viewport is None:
                self.update_stats("", self.viewport_error or "Morpho: waiting for the scene")
                return
            self.viewport.draw(self, context, depsgraph)
            viewport.ensure_polling()
        except Exception as error:
            traceback.print_exc()
            self.viewport_error = f"Morpho: {error}"
            self.viewport.stop()
            self.viewport = None
            self.update_stats("", self.viewport_error)

    def update_render_passes(self, scene=None, renderlayer=None):
        """The passes the compositor and multilayer EXR see, as Cycles registers them
        (export/passes.py)."""
        for name, channel_ids, kind in render_passes(renderlayer, scene):
            self.register_pass(scene, renderlayer, name, len(channel_ids), channel_ids, kind)


def register():
    bpy.utils.register_class(MorphoRenderEngine)
    viewport.register()


def unregister():
    viewport.unregister()
    bpy.utils.unregister_class(MorphoRenderEngine)
