"""View Layer > Passes when Morpho renders: Blender's own pass switches (shared with Cycles and
EEVEE), laid out as Cycles lays them out, plus Morpho's hybrid passes. Declarative."""

import bpy

from ..export.passes import light_passes_written
from .spectral_panels import MorphoPanel


class _PassesPanel(MorphoPanel):
    bl_context = "view_layer"

    def column(self):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        return layout.column(heading="Include", align=True)


class VIEWLAYER_PT_morpho_passes(_PassesPanel, bpy.types.Panel):
    bl_label = "Passes"

    def draw(self, context):
        pass


class VIEWLAYER_PT_morpho_passes_data(_PassesPanel, bpy.types.Panel):
    bl_label = "Data"
    bl_parent_id = "VIEWLAYER_PT_morpho_passes"

    def draw(self, context):
        view_layer = context.view_layer
        col = self.column()
        for prop in ("use_pass_combined", "use_pass_z", "use_pass_mist", "use_pass_position",
                     "use_pass_normal", "use_pass_vector", "use_pass_uv"):
            col.prop(view_layer, prop)
        col = self.layout.column(heading="Indexes", align=True)
        col.prop(view_layer, "use_pass_object_index")
        col.prop(view_layer, "use_pass_material_index")


class VIEWLAYER_PT_morpho_passes_light(_PassesPanel, bpy.types.Panel):
    bl_label = "Light"
    bl_parent_id = "VIEWLAYER_PT_morpho_passes"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        view_layer = context.view_layer
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        written = light_passes_written(context.scene)
        if not written:
            layout.label(text="Written by the Path Tracing integrator", icon="INFO")
        for heading, kind in (("Diffuse", "diffuse"), ("Glossy", "glossy"), ("Transmission", "transmission")):
            col = layout.column(heading=heading, align=True)
            col.active = written
            for part, label in (("direct", "Direct"), ("indirect", "Indirect"), ("color", "Color")):
                col.prop(view_layer, f"use_pass_{kind}_{part}", text=label)
        # Cycles 3.4's Other column, without Shadow Catcher (Morpho has no shadow catchers).
        col = layout.column(heading="Other", align=True)
        col.active = written
        col.prop(view_layer, "use_pass_emit", text="Emission")
        col.prop(view_layer, "use_pass_environment")
        col.prop(view_layer, "use_pass_ambient_occlusion", text="Ambient Occlusion")


class VIEWLAYER_PT_morpho_passes_cryptomatte(_PassesPanel, bpy.types.Panel):
    bl_label = "Cryptomatte"
    bl_parent_id = "VIEWLAYER_PT_morpho_passes"

    def draw(self, context):
        view_layer = context.view_layer
        col = self.column()
        col.prop(view_layer, "use_pass_cryptomatte_object", text="Object")
        col.prop(view_layer, "use_pass_cryptomatte_material", text="Material")
        col.prop(view_layer, "use_pass_cryptomatte_asset", text="Asset")
        col = self.layout.column()
        col.active = any(getattr(view_layer, f"use_pass_cryptomatte_{k}") for k in ("object", "material", "asset"))
        col.prop(view_layer, "pass_cryptomatte_depth", text="Levels")


class VIEWLAYER_PT_morpho_passes_hybrid(_PassesPanel, bpy.types.Panel):
    bl_label = "Morpho"
    bl_parent_id = "VIEWLAYER_PT_morpho_passes"

    def draw(self, context):
        self.column().prop(context.view_layer.morpho, "use_pass_hybrid")


classes = (VIEWLAYER_PT_morpho_passes, VIEWLAYER_PT_morpho_passes_data, VIEWLAYER_PT_morpho_passes_light,
           VIEWLAYER_PT_morpho_passes_cryptomatte, VIEWLAYER_PT_morpho_passes_hybrid)
