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
                  ("scene.morpho", "seed", None))


class RENDER_PT_morpho_light_paths(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Light Paths"
    # The Blender-side Light Paths panel (Cycles' layout) is issue 10's add-on part; until then a list.
    properties = (("scene.morpho", "integrator", None), ("scene.morpho", "max_bounces", None),
                  ("scene.morpho", "diffuse_bounces", None), ("scene.morpho", "glossy_bounces", None),
                  ("scene.morpho", "transmission_bounces", None), ("scene.morpho", "transparent_max_bounces", None),
                  ("scene.morpho", "sample_clamp_direct", None), ("scene.morpho", "sample_clamp_indirect", None),
                  ("scene.morpho", "max_depth", None))


class RENDER_PT_morpho_film(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Film"
    # Blender's own setting: alpha = coverage, the world is not drawn behind objects.
    properties = (("scene.render", "film_transparent", "Transparent"),)


class RENDER_PT_morpho_performance(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Performance"
    bl_options = {"DEFAULT_CLOSED"}
    properties = (("scene.morpho", "threads", None),)


class RENDER_PT_morpho_performance_viewport(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Viewport"
    bl_parent_id = "RENDER_PT_morpho_performance"
    properties = (("scene.morpho", "preview_pixel_size", None), ("scene.morpho", "preview_start_resolution", None))


def _classes():
    from .spectral_panels import classes as spectral

    return (RENDER_PT_morpho_sampling, RENDER_PT_morpho_light_paths, RENDER_PT_morpho_film,
            RENDER_PT_morpho_performance, RENDER_PT_morpho_performance_viewport) + spectral


def register():
    for cls in _classes():
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes()):
        bpy.utils.unregister_class(cls)
