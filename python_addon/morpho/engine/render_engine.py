"""Morpho's bpy.types.RenderEngine: a thin shell, the work lives in session.py."""

import bpy

from ..export.passes import render_passes
from .session import RenderSession


class MorphoRenderEngine(bpy.types.RenderEngine):
    bl_idname = "MORPHO"
    bl_label = "Morpho"
    bl_use_preview = False            # material previews need a preview scene renderer (later)
    bl_use_postprocess = True         # compositor and sequencer run after Morpho
    bl_use_shading_nodes_custom = False  # materials use Blender's standard shader nodes
    bl_use_eevee_viewport = True      # Material Preview viewport shading through EEVEE

    def render(self, depsgraph):
        RenderSession(self, depsgraph, echo=not bpy.app.background, blend_path=bpy.data.filepath).run()

    def update_render_passes(self, scene=None, renderlayer=None):
        """The passes the compositor and multilayer EXR see, as Cycles registers them
        (export/passes.py)."""
        for name, channel_ids, kind in render_passes(renderlayer, scene):
            self.register_pass(scene, renderlayer, name, len(channel_ids), channel_ids, kind)


def register():
    bpy.utils.register_class(MorphoRenderEngine)


def unregister():
    bpy.utils.unregister_class(MorphoRenderEngine)
