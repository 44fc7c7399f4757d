"""Morpho's own panels in Properties > Render, and the motion blur and panoramic camera settings
Morpho reads from Cycles' properties (object.cycles, camera.data.cycles, scene.cycles)."""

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
    # Persistent Data: the frame and pass buffers stay allocated for the next render (faster
    # re-renders); off, they are freed after each render (engine/session.py).
    properties = (("scene.morpho", "threads", None), ("scene.morpho", "texture_memory_mb", None),
                  ("scene.render", "use_persistent_data", "Persistent Data"))


class RENDER_PT_morpho_performance_viewport(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Viewport"
    bl_parent_id = "RENDER_PT_morpho_performance"
    properties = (("scene.morpho", "preview_pixel_size", None), ("scene.morpho", "preview_start_resolution", None))


class RENDER_PT_morpho_motion_blur(MorphoRenderPanel, bpy.types.Panel):
    """Blender's motion blur settings with Cycles' shutter position, as Cycles draws them."""
    bl_label = "Motion Blur"
    bl_options = {"DEFAULT_CLOSED"}

    def draw_header(self, context):
        self.layout.prop(context.scene.render, "use_motion_blur", text="")

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        scene = context.scene
        layout.active = scene.render.use_motion_blur
        col = layout.column()
        cycles = getattr(scene, "cycles", None)
        if cycles is not None:  # Cycles' property; Cycles is bundled with Blender
            col.prop(cycles, "motion_blur_position", text="Position")
        col.prop(scene.render, "motion_blur_shutter")


class RENDER_PT_morpho_motion_blur_curve(MorphoRenderPanel, bpy.types.Panel):
    bl_label = "Shutter Curve"
    bl_parent_id = "RENDER_PT_morpho_motion_blur"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        layout.active = context.scene.render.use_motion_blur
        layout.template_curve_mapping(context.scene.render, "motion_blur_shutter_curve")


class OBJECT_PT_morpho_motion_blur(bpy.types.Panel):
    """An object's motion steps and deformation blur (Cycles' object settings, which Morpho reads)."""
    bl_label = "Motion Blur"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"
    bl_options = {"DEFAULT_CLOSED"}
    COMPAT_ENGINES = {"MORPHO"}

    @classmethod
    def poll(cls, context):
        obj = context.object
        return (context.engine in cls.COMPAT_ENGINES and obj is not None and hasattr(obj, "cycles")
                and (obj.type in {"MESH", "CURVE", "SURFACE", "FONT", "META", "CAMERA"}
                     or (obj.instance_type == "COLLECTION" and obj.instance_collection is not None)))

    def draw_header(self, context):
        self.layout.active = context.scene.render.use_motion_blur
        self.layout.prop(context.object.cycles, "use_motion_blur", text="")

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        obj = context.object
        layout.active = context.scene.render.use_motion_blur and obj.cycles.use_motion_blur
        col = layout.column()
        col.prop(obj.cycles, "motion_steps", text="Steps")
        if obj.type != "CAMERA":
            col.prop(obj.cycles, "use_deform_motion", text="Deformation")


class DATA_PT_morpho_panorama(bpy.types.Panel):
    """Cycles' panoramic camera settings (camera.data.cycles) in the Lens panel, for Morpho."""
    bl_label = "Panoramic"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"
    bl_parent_id = "DATA_PT_lens"
    COMPAT_ENGINES = {"MORPHO"}

    @classmethod
    def poll(cls, context):
        cam = context.camera
        return context.engine in cls.COMPAT_ENGINES and cam is not None and cam.type == "PANO"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        ccam = getattr(context.camera, "cycles", None)
        if ccam is None:
            layout.label(text="Panoramic settings need the Cycles add-on enabled", icon="ERROR")
            return
        col = layout.column()
        col.prop(ccam, "panorama_type")
        kind = ccam.panorama_type
        if kind == "FISHEYE_EQUIDISTANT":
            col.prop(ccam, "fisheye_fov")
        elif kind == "FISHEYE_EQUISOLID":
            col.prop(ccam, "fisheye_lens", text="Lens")
            col.prop(ccam, "fisheye_fov")
        elif kind == "EQUIRECTANGULAR":
            sub = col.column(align=True)
            sub.prop(ccam, "latitude_min", text="Latitude Min")
            sub.prop(ccam, "latitude_max", text="Max")
            sub = col.column(align=True)
            sub.prop(ccam, "longitude_min", text="Longitude Min")
            sub.prop(ccam, "longitude_max", text="Max")
        elif kind == "FISHEYE_LENS_POLYNOMIAL":
            col.prop(ccam, "fisheye_fov")
            for k in range(5):
                col.prop(ccam, f"fisheye_polynomial_k{k}", text=f"K{k}")


def _classes():
    from .passes_panels import classes as passes
    from .spectral_panels import classes as spectral

    return (RENDER_PT_morpho_sampling, RENDER_PT_morpho_light_paths,
            RENDER_PT_morpho_light_paths_max_bounces, RENDER_PT_morpho_light_paths_clamping,
            RENDER_PT_morpho_film, RENDER_PT_morpho_motion_blur, RENDER_PT_morpho_motion_blur_curve,
            RENDER_PT_morpho_performance, RENDER_PT_morpho_performance_viewport, OBJECT_PT_morpho_motion_blur,
            DATA_PT_morpho_panorama) + spectral + passes


def register():
    for cls in _classes():
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes()):
        bpy.utils.unregister_class(cls)
