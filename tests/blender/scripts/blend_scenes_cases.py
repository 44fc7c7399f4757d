"""Inside Blender: opens every .blend that blend_scenes/build_all.py wrote, counts its evaluated
triangles per collection, lists its materials and lights, renders it with Morpho (as the UI
does) and writes <out>/<scene>.npy (row 0 = top) and <out>/results.json. For the figures it
also writes the insect's projected bounding box and the core's spectral mask
(<out>/<scene>_spectral_mask.npy, rendered from the add-on's export).

Usage: blender -b --factory-startup --python blend_scenes_cases.py -- <out_dir> <scenes_dir>
       [test card resolution percentage]
"""

import os
import pathlib
import sys

import bpy
import numpy as np
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402

RENDERED_TYPES = {"MESH", "FONT", "CURVE"}


def evaluated_triangles(objects):
    """Triangles of the evaluated meshes, counted from their polygons (n - 2 per n-gon), not the
    way the scene scripts count them (loop triangles)."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    total = 0
    for obj in objects:
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        sizes = np.empty(len(mesh.polygons), dtype=np.int64)
        mesh.polygons.foreach_get("loop_total", sizes)
        total += int((sizes - 2).sum())
        evaluated.to_mesh_clear()
    return total


def triangle_counts(scene):
    counts = {block.name.lower(): evaluated_triangles(
        [o for o in block.all_objects if o.type in RENDERED_TYPES and not o.hide_render])
        for block in scene.collection.children}
    counts["total"] = evaluated_triangles(
        [o for o in scene.objects if o.type in RENDERED_TYPES and not o.hide_render])
    return counts


def spectrum_of(block):
    """The CIE illuminant a light or world is given in Morpho's spectrum settings, if any."""
    settings = block.morpho
    if settings.color_source == "SPECTRUM" and settings.spectrum.source == "ILLUMINANT":
        return settings.spectrum.illuminant
    return None


def projected_box(scene, obj):
    """(x0, y0, x1, y1) of the object's vertices in the camera frame, 0..1 from the top left,
    and whether all of them are in front of the camera."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    points = [world_to_camera_view(scene, scene.camera, obj.matrix_world @ Vector(v))
              for v in co.reshape(-1, 3)[::5]]
    xs, ys, zs = zip(*points)
    return [min(xs), 1.0 - max(ys), max(xs), 1.0 - min(ys)], min(zs) > 0.0


def patch_pixels(scene):
    """Pixel (row, column) of each ColorChecker patch's centre."""
    render = scene.render
    width = render.resolution_x * render.resolution_percentage // 100
    height = render.resolution_y * render.resolution_percentage // 100
    pixels = {}
    for obj in scene.objects:
        if obj.name.startswith("CC") and len(obj.name) == 4:
            centre = sum((obj.matrix_world @ v.co for v in obj.data.vertices), Vector()) / 4
            p = world_to_camera_view(scene, scene.camera, centre)
            pixels[obj.name] = [int((1.0 - p.y) * height), int(p.x * width)]
    return pixels


def spectral_mask(scene):
    """The core's spectral_mask pass (fraction of samples with spectral work), rendered from
    the add-on's own export, as Morpho renders the scene."""
    from morpho.core_loader import load_core
    from morpho.engine.builder import build_scene
    from morpho.export.depsgraph import export_scene
    data = export_scene(bpy.context.evaluated_depsgraph_get(), scene.camera)
    settings = dict(data.settings, rows_bottom_up=False)        # row 0 = top, as the image
    output = build_scene(load_core(), data).render(settings)
    return output.get("spectral_mask"), output.get("stats", {}).get("spectral_share")


def material_facts(material):
    tree = material.node_tree
    links = [(link.from_node.bl_idname, link.from_socket.name, link.to_node.bl_idname, link.to_socket.name)
             for link in tree.links] if tree else []
    return {"users": material.users, "fake_user": material.use_fake_user, "links": links,
            "film_preset": material.get("morpho_film_preset"),
            "reflectance": material.get("morpho_reflectance"),
            "node_types": sorted({n.bl_idname for n in material.node_tree.nodes})
            if material.node_tree else []}


def image_facts(image):
    """What the textured scenes' images are: file-backed (relative to the .blend), float or 8-bit."""
    return {"filepath": image.filepath, "source": image.source, "packed": image.packed_file is not None,
            "exists": os.path.isfile(bpy.path.abspath(image.filepath)) if image.filepath else False,
            "is_float": image.is_float, "colorspace": image.colorspace_settings.name,
            "size": list(image.size), "users": image.users}


def world_facts(world):
    tree = world.node_tree if world is not None and world.use_nodes else None
    environments = [n for n in tree.nodes if n.bl_idname == "ShaderNodeTexEnvironment"] if tree else []
    return {"node_types": sorted({n.bl_idname for n in tree.nodes}) if tree else [],
            "environment_images": [n.image.name for n in environments if n.image is not None]}


def check_scene(path, out, card_percentage):
    bpy.ops.wm.open_mainfile(filepath=str(path))
    scene = bpy.context.scene
    name = path.stem
    result = {"engine": scene.render.engine, "figure": scene.get("morpho_figure"),
              "resolution": [scene.render.resolution_x, scene.render.resolution_y],
              "percentage": scene.render.resolution_percentage, "samples": scene.morpho.samples,
              "triangles": triangle_counts(scene),
              "insect_objects": [o.name for o in scene.objects if o.pass_index == 1],
              "materials": {m.name: material_facts(m) for m in bpy.data.materials},
              "lights": [{"type": o.data.type, "spectrum": spectrum_of(o.data)}
                         for o in scene.objects if o.type == "LIGHT"],
              "world_spectrum": spectrum_of(scene.world) if scene.world else None,
              "world": world_facts(scene.world), "textured": bool(scene.get("morpho_textured", False)),
              "images": {i.name: image_facts(i) for i in bpy.data.images if i.type == "IMAGE"},
              "uv_maps": {o.name: [layer.name for layer in o.data.uv_layers] for o in scene.objects
                          if o.type == "MESH" and o.name.startswith("Plant")}}
    if name.startswith("test_card"):
        # Large enough patches to average (5 x 5 pixels each), with less noise.
        scene.render.resolution_percentage = card_percentage
        scene.morpho.samples = 8
        result["percentage"] = card_percentage
        result["patch_pixels"] = patch_pixels(scene)
        result["film_presets"] = list(scene.get("morpho_film_presets", []))
    if name.startswith("test_card"):
        # The patches are compared with colorimetry under the lamp: direct light only, which for
        # the path integrator is Cycles' max bounces 0.
        scene.morpho.max_bounces = 0
    elif name.startswith("fig"):
        # The paper's figures as the paper renders them (Table 1): with the Whitted tracer the
        # renders with and without the insect differ only where the insect and its shadow are;
        # path-traced light reaches the whole frame from it (and at 2 samples, noise).
        scene.morpho.integrator = "WHITTED"
    insect = bpy.data.objects.get("Gold bug")
    if insect is not None:
        result["insect_box"], result["insect_in_front"] = projected_box(scene, insect)
    exr = str(out / f"{name}.exr")
    result["error"] = kit.render_exr(scene, exr)
    if result["error"] is None:
        np.save(out / f"{name}.npy", kit.load_pixels(exr))
    result["light_paths"] = {"integrator": scene.morpho.integrator, "max_bounces": scene.morpho.max_bounces}
    if name.startswith("fig"):
        mask, share = spectral_mask(scene)
        result["spectral_share"] = share
        if mask is not None:
            np.save(out / f"{name}_spectral_mask.npy", np.asarray(mask))
    return result


def main():
    args = kit.script_args()
    out, scenes = pathlib.Path(args[0]), pathlib.Path(args[1])
    card_percentage = int(args[2]) if len(args) > 2 else 25
    kit.enable_morpho()
    results = {}
    for path in sorted(scenes.glob("*.blend")):
        print(f"@@case {path.stem}", flush=True)
        results[path.stem] = check_scene(path, out, card_percentage)
        print(f"@@end {path.stem}", flush=True)
    kit.write_json(out / "results.json", results)


main()
