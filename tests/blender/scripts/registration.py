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
    "RENDER_PT_morpho_light_paths": "scene", "RENDER_PT_morpho_performance": "scene",
    "RENDER_PT_morpho_spectral": "scene", "DATA_PT_morpho_light_spectrum": "light",
    "WORLD_PT_morpho_spectrum": "world", "VIEWLAYER_PT_morpho_passes": "scene",
    "DATA_PT_camera_dof": "camera", "DATA_PT_camera_dof_aperture": "camera",
    "RENDER_PT_morpho_motion_blur": "scene", "RENDER_PT_morpho_motion_blur_curve": "scene",
    "OBJECT_PT_morpho_motion_blur": "object", "DATA_PT_morpho_panorama": "panorama",
}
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
