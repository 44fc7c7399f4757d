"""Inside Blender: enables and disables the add-on and records what it registered, which panels
show for Morpho (their poll() with a context whose engine is MORPHO), and what is left after
unregistering. Writes <out>/results.json."""

import os
import sys
from types import SimpleNamespace

import addon_utils
import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402

# Built-in panels an artist needs with Morpho, with the context data their poll() looks at.
REQUIRED_PANELS = {
    "DATA_PT_EEVEE_light": "light", "DATA_PT_spot": "spot", "DATA_PT_context_light": "light",
    "DATA_PT_context_camera": "camera", "DATA_PT_lens": "camera", "DATA_PT_camera": "camera",
    "EEVEE_MATERIAL_PT_context_material": "material", "EEVEE_MATERIAL_PT_surface": "material",
    "WORLD_PT_context_world": "world", "EEVEE_WORLD_PT_surface": "world",
    "DATA_PT_normals": "mesh", "DATA_PT_uv_texture": "mesh", "OBJECT_PT_visibility": "object",
    "RENDER_PT_format": "scene", "RENDER_PT_output": "scene", "RENDER_PT_frame_range": "scene",
    "RENDER_PT_color_management": "scene", "RENDER_PT_post_processing": "scene",
    "RENDER_PT_morpho_sampling": "scene", "RENDER_PT_morpho_film": "scene",
    "RENDER_PT_morpho_light_paths": "scene", "RENDER_PT_morpho_light_paths_max_bounces": "scene",
    "RENDER_PT_morpho_light_paths_clamping": "scene", "RENDER_PT_morpho_performance": "scene",
    "RENDER_PT_morpho_spectral": "scene", "DATA_PT_morpho_light_spectrum": "light",
    "WORLD_PT_morpho_spectrum": "world", "VIEWLAYER_PT_morpho_passes": "scene",
    "DATA_PT_camera_dof": "camera", "DATA_PT_camera_dof_aperture": "camera",
    "RENDER_PT_morpho_motion_blur": "scene", "RENDER_PT_morpho_motion_blur_curve": "scene",
    "OBJECT_PT_morpho_motion_blur": "object", "DATA_PT_morpho_panorama": "panorama",
    "VIEWLAYER_PT_morpho_passes_data": "scene", "VIEWLAYER_PT_morpho_passes_light": "scene",
    "VIEWLAYER_PT_morpho_passes_cryptomatte": "scene", "VIEWLAYER_PT_morpho_passes_hybrid": "scene",
}
# Morpho's own panels whose draw() is run against a recording layout: every property they show
# must exist on the data they show it from (a typo would only surface in the UI).
DRAWN_PANELS = ("RENDER_PT_morpho_sampling", "RENDER_PT_morpho_film", "RENDER_PT_morpho_spectral",
                "VIEWLAYER_PT_morpho_passes_data", "VIEWLAYER_PT_morpho_passes_light",
                "VIEWLAYER_PT_morpho_passes_cryptomatte", "VIEWLAYER_PT_morpho_passes_hybrid")


# Panels for features Morpho does not have: they must stay hidden.
HIDDEN_PANELS = {"RENDER_PT_eevee_motion_blur": "scene", "RENDER_PT_eevee_sampling": "scene",
                 "RENDER_PT_freestyle": "scene", "DATA_PT_light": "light"}


def fake_context(kind, engine):
    scene = bpy.context.scene
    cube = scene.objects["Cube"]
    spot = bpy.data.lights.new("Spot", "SPOT")
    panorama = bpy.data.cameras.get("Panorama") or bpy.data.cameras.new("Panorama")
    panorama.type = "PANO"
    data = {"light": bpy.data.lights["Light"], "spot": spot, "camera": bpy.data.cameras["Camera"],
            "panorama": panorama,
            "material": bpy.data.materials["Material"], "world": scene.world, "mesh": cube.data,
            "object": cube, "scene": scene}[kind]
    context = SimpleNamespace(engine=engine, scene=scene, object=cube, mesh=cube.data,
                              light=None, camera=None, material=data if kind == "material" else
                              cube.active_material, world=scene.world, space_data=None)
    if kind in ("light", "spot"):
        context.light = data
    if kind in ("camera", "panorama"):
        context.camera = data
    return context


def panel_visibility(panels):
    shown = {}
    for name, kind in panels.items():
        panel = getattr(bpy.types, name, None)
        if panel is None:
            shown[name] = "missing"
            continue
        shown[name] = bool(panel.poll(fake_context(kind, "MORPHO"))) if hasattr(panel, "poll") \
            else "MORPHO" in getattr(panel, "COMPAT_ENGINES", ())
    return shown


class RecordingLayout:
    """Stands in for a panel's UILayout: records every prop() as (property, label) and whether the
    layout was greyed out (active = False), so a panel's draw() can be compared without a UI."""

    def __init__(self, log=None):
        self.log = [] if log is None else log
        self.active = True
        self.use_property_split = self.use_property_decorate = False

    def column(self, **_):
        return RecordingLayout(self.log)

    row = box = column

    def prop(self, data, name, text=None, **_):
        getattr(data, name)                       # the property must exist
        label = text if text is not None else data.bl_rna.properties[name].name
        self.log.append([name, label])

    def label(self, **_):
        pass


def drawn(panel_name, context):
    """(props drawn as [property, label], active) of a registered panel's draw()."""
    panel = getattr(bpy.types, panel_name)
    fake = SimpleNamespace(layout=RecordingLayout(), groups=getattr(panel, "groups", ()))
    panel.draw(fake, context)
    return {"props": fake.layout.log, "active": fake.layout.active,
            "parent": getattr(panel, "bl_parent_id", ""), "options": sorted(getattr(panel, "bl_options", ()))}


def drawn_panel_problems():
    """Runs each of DRAWN_PANELS' draw() on the recorder: the properties that do not exist."""
    problems = []
    context = SimpleNamespace(engine="MORPHO", scene=bpy.context.scene, view_layer=bpy.context.view_layer,
                              path_resolve=bpy.context.path_resolve)
    for name in DRAWN_PANELS:
        panel = getattr(bpy.types, name)
        layout = RecordingLayout()
        fake = SimpleNamespace(layout=layout, properties=getattr(panel, "properties", ()), groups=getattr(panel, "groups", ()),
                               column=lambda layout=layout: layout.column())
        try:
            panel.draw(fake, context)
        except (AttributeError, KeyError) as error:
            problems.append(f"{name}: {error}")
    return problems


def light_paths_panels():
    """Morpho's Light Paths panels under each integrator, and Cycles' own, drawn the same way."""
    scene = bpy.context.scene
    context = SimpleNamespace(engine="MORPHO", scene=scene)
    panels = ("RENDER_PT_morpho_light_paths", "RENDER_PT_morpho_light_paths_max_bounces",
              "RENDER_PT_morpho_light_paths_clamping")
    out = {}
    for integrator in ("PATH", "WHITTED"):
        scene.morpho.integrator = integrator
        out[integrator] = {name: drawn(name, context) for name in panels}
    scene.morpho.integrator = "PATH"
    cycles = {}
    for name in ("CYCLES_RENDER_PT_light_paths", "CYCLES_RENDER_PT_light_paths_max_bounces",
                 "CYCLES_RENDER_PT_light_paths_clamping"):
        if hasattr(bpy.types, name):
            cycles[name] = drawn(name, SimpleNamespace(engine="CYCLES", scene=scene))
    out["CYCLES"] = cycles
    out["shown_for_cycles"] = {name: bool(getattr(bpy.types, name).poll(fake_context("scene", "CYCLES")))
                               for name in panels}
    out["defaults"] = {name: getattr(scene.morpho, name) for name in (
        "integrator", "max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
        "transparent_max_bounces", "sample_clamp_direct", "sample_clamp_indirect")}
    out["cycles_defaults"] = {name: getattr(scene.cycles, name) for name in out["defaults"] if name != "integrator"}
    return out


def registered_node_types():
    nodes = [name for name in ("MorphoNodeSpectrum", "MorphoNodeThinFilm", "MorphoNodeConductor",
                               "MorphoNodeMaterial") if bpy.types.Node.bl_rna_get_subclass_py(name)]
    return nodes + [name for name in ("MorphoSocketSpectrum",) if bpy.types.NodeSocket.bl_rna_get_subclass_py(name)]


def compat_count():
    return sum("MORPHO" in getattr(p, "COMPAT_ENGINES", ())
               for p in bpy.types.Panel.__subclasses__() if p.is_registered)


def main():
    out_dir = kit.script_args()[0]
    kit.enable_morpho()
    results = {
        "engines": sorted(kit.registered_engines()),
        "settings": {k: getattr(bpy.context.scene.morpho, k) for k in ("samples", "max_depth", "threads")},
        "spectral_settings": {k: getattr(bpy.context.scene.morpho, k) for k in (
            "mode", "representation", "spectral_samples", "lambda_min_nm", "lambda_max_nm", "upsampling")},
        "node_types": registered_node_types(),
        "required": panel_visibility(REQUIRED_PANELS),
        "hidden": panel_visibility(HIDDEN_PANELS),
        "compat_count": compat_count(),
        "drawn_panel_problems": drawn_panel_problems(),
        "light_paths": light_paths_panels(),
    }
    addon_utils.disable("morpho", default_set=True)
    results["after_disable"] = {
        "engines": sorted(kit.registered_engines()),
        "compat_count": compat_count(),
        "scene_property": hasattr(bpy.context.scene, "morpho"),
        "other_properties": [hasattr(bpy.data.lights["Light"], "morpho"), hasattr(bpy.context.scene.world, "morpho"),
                             hasattr(bpy.context.view_layer, "morpho")],
        "node_types": registered_node_types(),
    }
    kit.enable_morpho()   # and again: registration must survive a disable/enable cycle
    results["re_enabled"] = sorted(kit.registered_engines())
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
