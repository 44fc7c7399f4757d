"""Inside Blender: builds one scene per export case, runs Morpho's export on the RENDER depsgraph
(through a probe engine that calls export_scene and renders nothing) and writes what it got:
<out>/results.json (summary per case) and <out>/<case>.npz (the mesh arrays).

Usage: blender -b --factory-startup --python export_cases.py -- <out_dir>
"""

import math
import os
import sys

import bmesh
import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import export_probe  # noqa: E402
import kit  # noqa: E402


def scene_for(name):
    scene = kit.new_scene(name, 8, 6, engine=export_probe.ENGINE)
    kit.add_camera(scene, name=f"{name}Camera")
    return scene


def case_modifiers(scene):
    cube = kit.add_object(scene, "Subdivided", kit.cube_mesh("SubdividedMesh"))
    modifier = cube.modifiers.new("Subdivision", "SUBSURF")
    modifier.levels = 1          # the viewport would give 6 * 4 quads
    modifier.render_levels = 2   # the render gives 6 * 16 quads = 192 triangles


def case_sharing(scene):
    shared = kit.cube_mesh("SharedMesh")
    kit.add_object(scene, "A", shared, (0, 0, 0))
    kit.add_object(scene, "B", shared, (3, 0, 0))
    arrayed = kit.add_object(scene, "C", shared, (6, 0, 0))
    arrayed.modifiers.new("Array", "ARRAY").count = 2


def case_geometry_nodes(scene):
    source = kit.add_object(scene, "Source", kit.sphere_mesh("SourceMesh", 0.2, 8, 4), (0, 0, 5),
                            material=kit.diffuse_material("SourceGreen", (0.1, 0.8, 0.1)))
    source.hide_render = True
    carrier = kit.add_object(scene, "Carrier", kit.plane_mesh("CarrierMesh", 4.0))
    tree = bpy.data.node_groups.new("Scatter", "GeometryNodeTree")
    tree.inputs.new("NodeSocketGeometry", "Geometry")
    tree.outputs.new("NodeSocketGeometry", "Geometry")
    group_in, group_out = tree.nodes.new("NodeGroupInput"), tree.nodes.new("NodeGroupOutput")
    on_points = tree.nodes.new("GeometryNodeInstanceOnPoints")
    info = tree.nodes.new("GeometryNodeObjectInfo")
    info.inputs["Object"].default_value = source
    join = tree.nodes.new("GeometryNodeJoinGeometry")
    tree.links.new(group_in.outputs[0], on_points.inputs["Points"])
    tree.links.new(info.outputs["Geometry"], on_points.inputs["Instance"])
    tree.links.new(on_points.outputs[0], join.inputs[0])
    tree.links.new(group_in.outputs[0], join.inputs[0])
    tree.links.new(join.outputs[0], group_out.inputs[0])
    carrier.modifiers.new("Scatter", "NODES").node_group = tree


def case_collection_instances(scene):
    collection = bpy.data.collections.new("Props")
    prop = bpy.data.objects.new("Prop", kit.cube_mesh("PropMesh", 1.0))
    prop.location = (0, 0, 1)
    collection.objects.link(prop)
    for x in (10.0, 20.0):
        empty = kit.link(scene, bpy.data.objects.new(f"Instancer{x:.0f}", None))
        empty.instance_type = "COLLECTION"
        empty.instance_collection = collection
        empty.location = (x, 0, 0)


def case_visibility(scene):
    kit.add_object(scene, "Visible", kit.cube_mesh("VisibleMesh"))
    kit.add_object(scene, "HiddenInRender", kit.cube_mesh("HiddenMesh")).hide_render = True
    excluded = bpy.data.collections.new("Excluded")
    scene.collection.children.link(excluded)
    excluded.objects.link(bpy.data.objects.new("InExcluded", kit.cube_mesh("ExcludedMesh")))
    scene.view_layers[0].layer_collection.children["Excluded"].exclude = True


def case_normals(scene):
    kit.add_object(scene, "Flat", kit.cube_mesh("FlatMesh"))
    kit.add_object(scene, "Smooth", kit.sphere_mesh("SmoothMesh", 1.0, 16, 8), (3, 0, 0))
    mixed = kit.sphere_mesh("MixedMesh", 1.0, 16, 8)
    mixed.polygons[0].use_smooth = False
    kit.add_object(scene, "Mixed", mixed, (6, 0, 0))
    custom = kit.plane_mesh("CustomMesh")
    custom.use_auto_smooth = True
    tilted = (0.0, math.sin(0.3), math.cos(0.3))
    custom.normals_split_custom_set_from_vertices([tilted] * len(custom.vertices))
    kit.add_object(scene, "Custom", custom, (9, 0, 0))
    # Quads, triangles and an n-gon, unevenly sized, smooth: Blender's angle-weighted normals.
    ngons = kit.sphere_mesh("NgonMesh", 1.0, 12, 6)
    for index, vertex in enumerate(ngons.vertices):
        vertex.co = (vertex.co.x * 1.7, vertex.co.y * (0.6 + 0.05 * (index % 5)), vertex.co.z)
    cylinder = kit.mesh_from_bmesh("NgonCylinder", lambda bm: bmesh.ops.create_cone(
        bm, cap_ends=True, segments=9, radius1=1.0, radius2=0.5, depth=2.0))
    for polygon in cylinder.polygons:
        polygon.use_smooth = True
    kit.add_object(scene, "Ngons", ngons, (12, 0, 0))
    kit.add_object(scene, "Cylinder", cylinder, (15, 0, 0))


def case_slots_and_uvs(scene):
    mesh = kit.cube_mesh("SlottedMesh")
    for index, polygon in enumerate(mesh.polygons):
        polygon.material_index = index % 2
    mesh.polygons[5].material_index = 5   # beyond the slots: Blender uses the last slot
    obj = kit.add_object(scene, "Slotted", mesh)
    for name in ("SlotA", "SlotB"):
        obj.data.materials.append(kit.diffuse_material(name))


def case_materials(scene):
    principled = bpy.data.materials.new("DefaultPrincipled")
    principled.use_nodes = True
    kit.add_object(scene, "P", kit.cube_mesh("PMesh"), material=principled)
    plain = bpy.data.materials.new("NoNodes")
    plain.use_nodes = False
    plain.diffuse_color = (0.1, 0.2, 0.3, 1.0)
    kit.add_object(scene, "N", kit.cube_mesh("NMesh"), material=plain)
    textured = bpy.data.materials.new("Textured")
    textured.use_nodes = True
    tree = textured.node_tree
    texture = tree.nodes.new("ShaderNodeTexImage")
    tree.links.new(texture.outputs["Color"], tree.nodes["Principled BSDF"].inputs["Base Color"])
    kit.add_object(scene, "T", kit.cube_mesh("TMesh"), material=textured)
    kit.add_object(scene, "Bare", kit.cube_mesh("BareMesh"))


def case_lights(scene):
    kit.add_light(scene, "POINT", (1, 2, 3), name="Point", energy=123.0, shadow_soft_size=0.3,
                  color=(1.0, 0.5, 0.25))
    kit.add_light(scene, "SUN", (0, 0, 10), name="Sun", energy=4.0, angle=math.radians(2.0))
    kit.add_light(scene, "SPOT", (0, -3, 3), name="Spot", energy=500.0, spot_size=math.radians(40),
                  spot_blend=0.3, shadow_soft_size=0.1)
    for shape in ("SQUARE", "RECTANGLE", "DISK", "ELLIPSE"):
        kit.add_light(scene, "AREA", (2, 0, 4), name=f"Area{shape}", energy=80.0, shape=shape,
                      size=1.5, size_y=0.5)
    noded = kit.add_light(scene, "POINT", (5, 5, 5), name="Noded", energy=10.0)
    noded.data.use_nodes = True
    noded.data.node_tree.nodes["Emission"].inputs["Strength"].default_value = 2.0


def case_world(scene):
    kit.world_color(scene, (0.2, 0.3, 0.4), strength=2.0)


def case_world_without_nodes(scene):
    world = bpy.data.worlds.new("PlainWorld")
    world.use_nodes = False
    world.color = (0.05, 0.1, 0.15)
    scene.world = world


def case_camera(scene):
    camera = kit.add_camera(scene, (1, -5, 2), name="Ortho", type="ORTHO", ortho_scale=3.5,
                            sensor_fit="VERTICAL", shift_x=0.1, shift_y=-0.05, clip_start=0.2,
                            clip_end=30.0, lens=70.0, sensor_width=30.0, sensor_height=20.0)
    camera.scale = (2.0, 2.0, 2.0)
    scene.render.resolution_percentage = 50
    scene.render.pixel_aspect_y = 2.0


def case_text(scene):
    curve = bpy.data.curves.new("Label", "FONT")
    curve.body = "Hi"
    kit.link(scene, bpy.data.objects.new("Label", curve))


def case_bad_geometry(scene):
    mesh = bpy.data.meshes.new("BadMesh")
    mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0), (float("nan"), 0, 0), (2, 0, 0)],
                     [], [(0, 1, 2), (0, 1, 3), (0, 1, 4)])
    kit.add_object(scene, "Bad", mesh)
    kit.add_object(scene, "Empty", bpy.data.meshes.new("EmptyMesh"))


CASES = {name[len("case_"):]: function for name, function in globals().items()
         if name.startswith("case_")}


def summary(data, arrays_path):
    arrays = {}
    meshes = {}
    for index, (key, mesh) in enumerate(data.meshes.items()):
        meshes[key] = {"index": index, "name": mesh.name, "num_vertices": len(mesh.vertices),
                       "num_triangles": mesh.num_triangles}
        for field in ("vertices", "triangles", "corner_normals", "corner_uvs", "material_indices"):
            value = getattr(mesh, field)
            meshes[key][field] = None if value is None else [str(value.dtype), list(value.shape)]
            if value is not None:
                arrays[f"{index}_{field}"] = value
        original = bpy.data.meshes.get(mesh.name)
        if original is not None and len(original.vertices) == len(mesh.vertices):
            blender_normals = np.empty(3 * len(original.vertices), np.float32)
            original.vertex_normals.foreach_get("vector", blender_normals)
            arrays[f"{index}_blender_vertex_normals"] = blender_normals.reshape(-1, 3)
    np.savez(arrays_path, **arrays)
    return {
        "meshes": meshes,
        "instances": [{"mesh": i.mesh_key, "matrix": i.matrix, "materials": i.material_keys,
                       "object_id": i.object_id, "name": i.name} for i in data.instances],
        "materials": data.materials,
        "lights": data.lights,
        "world": data.world,
        "camera": data.camera,
        "settings": data.settings,
        "warnings": data.warnings,
    }


def sweep_value(props, identifier):
    """The values to try for one RNA property: every enum item, both booleans, a number's hard
    limits and default, a file path for strings."""
    prop = props.bl_rna.properties[identifier]
    if prop.type == "ENUM":
        return [item.identifier for item in prop.enum_items]
    if prop.type == "BOOLEAN":
        return [False, True]
    if prop.type in ("INT", "FLOAT") and not prop.is_array:
        return sorted({prop.hard_min, prop.default, prop.hard_max})
    if prop.type == "STRING":
        return ["", "//spectral_sweep_#"]
    return []


def settings_sweep(out_dir):
    """Every value of every scene.morpho (and view layer) property the UI allows, one at a time
    from the defaults, through the add-on's own settings path (export.settings, then the session's
    settings_for_core, which asks the core). Outcomes: "ok", or the message of an ExportError (the
    add-on's own check) or of the core's ValueError, with its class."""
    from morpho.core_loader import load_core
    from morpho.engine.session import settings_for_core
    from morpho.export import settings as export_settings
    from morpho.export.scene_data import ExportError

    core = load_core()
    scene = scene_for("settings_sweep")
    layer = scene.view_layers[0]
    targets = [("scene.morpho", scene.morpho), ("view_layer.morpho", layer.morpho)]
    outcomes = []
    for owner, props in targets:
        for prop in props.bl_rna.properties:
            if prop.identifier in ("rna_type", "name") or prop.is_readonly:
                continue
            for value in sweep_value(props, prop.identifier):
                before = getattr(props, prop.identifier)
                setattr(props, prop.identifier, value)
                try:
                    exported = export_settings.render_settings(scene.morpho, scene.render, frame=1, base_dir=out_dir)
                    settings_for_core(core, exported, layer.morpho.use_pass_hybrid, lambda text: None)
                    outcome = "ok"
                except ExportError as error:
                    outcome = f"ExportError: {error}"
                except ValueError as error:
                    outcome = f"ValueError: {error}"
                finally:
                    setattr(props, prop.identifier, before)
                outcomes.append({"property": f"{owner}.{prop.identifier}", "value": value, "outcome": outcome})
    return outcomes


def geometry_edit_syncs():
    """The viewport's incremental sync (SceneCache, as the Rendered viewport drives it from
    depsgraph updates) across geometry edits of a plain cube and of a cube with a Subdivision
    modifier, whose evaluated mesh is reallocated at each evaluation (its address alternates):
    per object and edit, which kinds of edit the sync made."""
    from morpho.export.caches.scene_cache import SceneCache

    scene = scene_for("geometry_edits")
    bpy.context.window.scene = scene
    kit.add_object(scene, "Plain", kit.cube_mesh("PlainMesh"), (-2, 0, 0))
    modified = kit.add_object(scene, "Modified", kit.cube_mesh("ModifiedMesh"), (2, 0, 0))
    modified.modifiers.new("Subdivision", "SUBSURF").levels = 1
    cache = SceneCache()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    cache.sync(depsgraph)
    syncs = []

    def on_update(_scene, graph):
        edits = cache.sync(graph, graph.updates)
        syncs.append({kind: len(getattr(edits, kind)) for kind in
                      ("meshes", "removed_meshes", "instances", "moved_instances", "removed_instances")})

    bpy.app.handlers.depsgraph_update_post.append(on_update)
    edits = []
    try:
        for name in ("Plain", "Modified"):
            for step in range(4):
                mesh = bpy.data.objects[name].data
                mesh.vertices[0].co.z -= 0.05
                mesh.update()
                mark = len(syncs)
                bpy.context.view_layer.update()
                edits.append({"object": name, "step": step, "syncs": syncs[mark:]})
    finally:
        bpy.app.handlers.depsgraph_update_post.remove(on_update)
    return edits


def main():
    out_dir = kit.script_args()[0]
    results = {"settings_sweep": settings_sweep(out_dir), "geometry_edits": geometry_edit_syncs()}
    for name, build in CASES.items():
        scene = scene_for(name)
        build(scene)
        captured, error = export_probe.export(scene, os.path.join(out_dir, f"{name}.exr"))
        if captured is None:
            results[name] = {"error": error}
        else:
            results[name] = summary(captured, os.path.join(out_dir, f"{name}.npz"))
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
