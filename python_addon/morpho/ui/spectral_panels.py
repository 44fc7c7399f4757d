"""Morpho's panels for its spectral settings: Render > Spectral, Light > Morpho Spectrum,
World > Morpho Spectrum (View Layer > Passes: ui/passes_panels.py)."""

import bpy

from ..nodes.spectrum_ui import draw_spectrum


class MorphoPanel:
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    COMPAT_ENGINES = {"MORPHO"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES


class RENDER_PT_morpho_spectral(MorphoPanel, bpy.types.Panel):
    bl_label = "Spectral"
    bl_context = "render"

    def draw(self, context):
        morpho = context.scene.morpho
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        col = layout.column()
        col.prop(morpho, "mode")
        col.prop(morpho, "representation")
        if morpho.representation in ("sampled", "hero", "auto"):
            col.prop(morpho, "spectral_samples")
        if morpho.representation in ("composite", "auto"):
            col.prop(morpho, "fourier_terms")
            col.prop(morpho, "max_spikes")
        sub = col.column(align=True)
        sub.prop(morpho, "lambda_min_nm", text="Wavelengths Min")
        sub.prop(morpho, "lambda_max_nm", text="Max")
        col.prop(morpho, "upsampling")
        col.prop(morpho, "spectral_exr")
        sub = col.column()
        sub.active = bool(morpho.spectral_exr.strip())
        sub.prop(morpho, "spectral_exr_content", text="Content")


class _EmitterPanel(MorphoPanel):
    bl_label = "Morpho Spectrum"

    def draw_emitter(self, settings):
        layout = self.layout
        layout.prop(settings, "color_source", expand=True)
        if settings.color_source == "SPECTRUM":
            draw_spectrum(layout, settings.spectrum)


class DATA_PT_morpho_light_spectrum(_EmitterPanel, bpy.types.Panel):
    bl_context = "data"

    @classmethod
    def poll(cls, context):
        return context.light is not None and super().poll(context)

    def draw(self, context):
        self.draw_emitter(context.light.morpho)


class WORLD_PT_morpho_spectrum(_EmitterPanel, bpy.types.Panel):
    bl_context = "world"

    @classmethod
    def poll(cls, context):
        return context.world is not None and super().poll(context)

    def draw(self, context):
        self.draw_emitter(context.world.morpho)


classes = (RENDER_PT_morpho_spectral, DATA_PT_morpho_light_spectrum, WORLD_PT_morpho_spectrum)
