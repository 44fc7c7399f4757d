"""Morpho's own panels in Properties > Render."""

import bpy


class MorphoRenderPanel:
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"MORPHO"}
    # (data path from the context, property, label or None for the property's own name)
    properties = ()

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        col = layout.column()
        for owner, name, label in self.properties:
            data = context.path_resolve(owner)
            if label is None:
                col.prop(data, name)
            else:
                col.prop(data, name, text=label)


class RENDER_PT_morpho_sampling(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Sampling"
    # As Cycles' Sampling panel: the final render's samples and the Rendered viewport's.
    properties = (("scene.morpho", "samples", "Render"), ("scene.morpho", "preview_samples", "Viewport"),
                  ("scene.morpho", "seed", None), ("scene.morpho", "use_animated_seed", None))


class RENDER_PT_morpho_light_paths(MorphoRenderPanel, bpy.types.Panel):
    """Cycles' Light Paths panel (cycles/ui.py, CYCLES_RENDER_PT_light_paths and its sub-panels
    Max Bounces and Clamping), plus the integrator: Path Tracing (Cycles' meaning of every
    setting) or the paper's Whitted tracer, whose only setting is Max Depth."""
    bl_label = "Light Paths"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        morpho = context.scene.morpho
        col = layout.column()
        col.prop(morpho, "integrator")
        if morpho.integrator == "WHITTED":
            col.prop(morpho, "max_depth")


class MorphoLightPathsChild(MorphoRenderPanel):
    """A sub-panel of Light Paths; greyed out under the Whitted tracer, which ignores it."""
    bl_parent_id = "RENDER_PT_morpho_light_paths"
    # Columns of (property, label), as Cycles groups them (align=True within a group).
    groups = ()

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        morpho = context.scene.morpho
        layout.active = morpho.integrator == "PATH"
        for group in self.groups:
            col = layout.column(align=True)
            for name, label in group:
                col.prop(morpho, name, text=label)


class RENDER_PT_morpho_light_paths_max_bounces(MorphoLightPathsChild, bpy.types.Panel):
    bl_label = "Max Bounces"
    groups = ((("max_bounces", "Total"),),
              (("diffuse_bounces", "Diffuse"), ("glossy_bounces", "Glossy"),
               ("transmission_bounces", "Transmission")),
              (("transparent_max_bounces", "Transparent"),))


class RENDER_PT_morpho_light_paths_clamping(MorphoLightPathsChild, bpy.types.Panel):
    bl_label = "Clamping"
    groups = ((("sample_clamp_direct", "Direct Light"), ("sample_clamp_indirect", "Indirect Light")),)


class RENDER_PT_morpho_film(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Film"
    # Blender's own setting: alpha = coverage, the world is not drawn behind objects.
    properties = (("scene.render", "film_transparent", "Transparent"),
                  ("scene.morpho", "filter_width", None))


class RENDER_PT_morpho_performance(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Performance"
    bl_options = {"DEFAULT_CLOSED"}
    properties = (("scene.morpho", "threads", None), ("scene.morpho", "texture_memory_mb", None))


class RENDER_PT_morpho_performance_viewport(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Viewport"
    bl_parent_id = "RENDER_PT_morpho_performance"
    properties = (("scene.morpho", "preview_pixel_size", None), ("scene.morpho", "preview_start_resolution", None))


def _classes():
    from .passes_panels import classes as passes
    from .spectral_panels import classes as spectral

    return (RENDER_PT_morpho_sampling, RENDER_PT_morpho_light_paths,
            RENDER_PT_morpho_light_paths_max_bounces, RENDER_PT_morpho_light_paths_clamping,
            RENDER_PT_morpho_film, RENDER_PT_morpho_performance, RENDER_PT_morpho_performance_viewport) + spectral + passes


def register():
    for cls in _classes():
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes()):
        bpy.utils.unregister_class(cls)
