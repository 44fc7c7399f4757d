"""The evaluated depsgraph -> SceneData: every visible mesh object and instance (Geometry Nodes,
collection instances, particles) with its world matrix, each mesh exported once, its materials,
the lights, the world and the camera.

Meshes are shared the way Cycles shares them: by evaluated mesh datablock, so linked duplicates
and instances of one mesh reuse it, while objects with their own modifiers get their own.
"""

import os

import numpy as np

from . import blender_nodes, camera, lights, materials, meshes, passes, settings, world
from .blender_props import plain_from_rna
from .scene_data import ExportError, InstanceData, SceneData, Warnings

# Curves, surfaces, text and metaballs need no conversion here: the depsgraph yields their
# evaluated geometry as a MESH instance (parented to them), which is what Cycles renders too.
_NOT_RENDERED = {"CURVES": "hair curves", "POINTCLOUD": "point clouds", "VOLUME": "volumes",
                 "GPENCIL": "grease pencil"}
# How often (in instances) the walk checks for a cancelled render.
_CANCEL_CHECK_INTERVAL = 256


class ExportCancelled(Exception):
    """The user cancelled the render while the scene was being exported."""


def _matrix(matrix):
    return np.array(matrix, dtype=np.float64)


def _terminator_offset(obj):
    """Object > Shading > Shadow Terminator > Geometry Offset: in Blender 3.4 a Cycles setting
    (obj.cycles); 0.1, its default, where Cycles is disabled."""
    cycles = getattr(obj, "cycles", None)
    return float(getattr(cycles, "shadow_terminator_geometry_offset", 0.1))


def _asset_name(obj):
    """Cryptomatte Asset: the top-most parent's name (the object's own without a parent), as
    Cycles sets it (blender/object.cpp)."""
    while obj.parent is not None:
        obj = obj.parent
    return obj.name


def _morpho_settings(datablock):
    """The plain Morpho settings of a light or world (light.morpho, world.morpho), or None."""
    settings_group = getattr(datablock, "morpho", None)
    return None if settings_group is None else plain_from_rna(settings_group)


def _graph(tree, base_dir):
    return blender_nodes.graph_from_node_tree(tree, base_dir)


def material_desc(material, base_dir=None):
    """A bpy Material -> (material dict, warnings); the key is material.name_full."""
    key = material.name_full
    if material.use_nodes and material.node_tree is not None:
        desc, warnings = materials.material_from_graph(key, _graph(material.node_tree, base_dir))
    else:
        desc, warnings = materials.material_from_viewport_color(key, material.diffuse_color), []
    # The Cryptomatte ID hashes the name Blender shows (name_full adds a library's name).
    return dict(desc, name=material.name, pass_index=int(material.pass_index)), warnings


def material_attributes(desc):
    """The mesh attributes a material dict's shader program reads (UV maps, colours, tangents)."""
    return desc.get("program", {}).get("attributes", ())


def light_desc(instance, obj, base_dir=None):
    """A light object instance -> (light dict, warnings)."""
    light = obj.data
    graph = _graph(light.node_tree, base_dir) if light.use_nodes and light.node_tree is not None else None
    tint, spectrum, warnings = lights.light_tint(light.name, graph, _morpho_settings(light), base_dir)
    desc = lights.light_desc(light, _matrix(instance.matrix_world), tint, spectrum)
    desc["name"] = obj.name
    # Object > Visibility > Ray Visibility > Camera: off by default for a light in Blender 3.4,
    # so Cycles does not show the lamp itself to the camera (only in reflections).
    desc["visible_camera"] = bool(getattr(obj, "visible_camera", False))
    return desc, warnings


def world_desc(scene_world, base_dir=None):
    """The scene's World (or None) -> (world dict, warnings)."""
    if scene_world is None:
        return world.black_world(), []
    if scene_world.use_nodes and scene_world.node_tree is not None:
        return world.world_from_graph(scene_world.name, _graph(scene_world.node_tree, base_dir),
                                      _morpho_settings(scene_world))
    return world.world_from_color(scene_world.color, _morpho_settings(scene_world), scene_world.name, base_dir)


def mesh_identity(obj, num_slots, attributes=frozenset()):
    """What makes two instances share a mesh: the evaluated mesh datablock, shared by linked
    duplicates and instances, the object's own when it has modifiers; the slot count, because
    material indices are clamped to it; and the attributes its materials read (a frozenset)."""
    return (obj.data.as_pointer(), num_slots, attributes)


def instance_data(instance, obj, mesh_key, material_keys):
    return InstanceData(mesh_key=mesh_key, matrix=_matrix(instance.matrix_world), material_keys=material_keys,
                        object_id=int(obj.pass_index), name=obj.name, asset_name=_asset_name(obj),
                        terminator_offset=_terminator_offset(obj))


def rendered_instances(depsgraph, warnings, should_stop=None):
    """(instance, object) for every visible mesh and light instance; other object types that
    Morpho does not render are reported in `warnings` (a Warnings)."""
    for count, instance in enumerate(depsgraph.object_instances):
        if should_stop is not None and count % _CANCEL_CHECK_INTERVAL == 0 and should_stop():
            raise ExportCancelled()
        obj = instance.object
        if not instance.is_instance and not instance.show_self:
            continue
        if obj.type in ("MESH", "LIGHT"):
            yield instance, obj
        elif obj.type in _NOT_RENDERED:
            warnings.add(f"Morpho does not render {_NOT_RENDERED[obj.type]} yet: '{obj.name}' is skipped")


def camera_data(depsgraph, camera_object, render):
    """The scene camera -> (camera dict, warnings); ExportError without a camera."""
    if camera_object is None:
        raise ExportError("the scene has no camera: add one and set it as the Scene's Camera "
                          "(Properties > Scene > Camera)")
    cam = camera_object.evaluated_get(depsgraph)
    data = cam.data if cam.type == "CAMERA" else None
    return (camera.camera_desc(cam.name, _matrix(cam.matrix_world), data, render),
            camera.camera_warnings(cam.name, data, render))


class _SceneExporter:
    def __init__(self, base_dir=None):
        self.data = SceneData()
        self.warnings = Warnings()
        self.base_dir = base_dir   # folder of the .blend file, for '//' paths
        self._mesh_keys = {}       # geometry identity -> key in data.meshes, or None when empty

    def material_key(self, material):
        if material is None:
            return None
        key = material.name_full
        if key not in self.data.materials:
            desc, warnings = material_desc(material, self.base_dir)
            self.warnings.extend(warnings)
            self.data.materials[key] = desc
        return key

    def _mesh_key(self, obj, num_slots, attributes):
        identity = mesh_identity(obj, num_slots, attributes)
        if identity in self._mesh_keys:
            return self._mesh_keys[identity]
        key = f"{obj.data.name}#{len(self._mesh_keys)}"
        mesh = meshes.mesh_data(obj.data.name, obj.data, num_slots, attributes, self.warnings.add)
        if mesh is None:
            key = None
        else:
            self.data.meshes[key] = mesh
        self._mesh_keys[identity] = key
        return key

    def add_geometry(self, instance, obj):
        slots = [slot.material for slot in obj.material_slots]
        material_keys = [self.material_key(m) for m in slots]
        # Mesh attributes the materials' shader programs read (UV maps, colours, tangents).
        attributes = frozenset(name for key in material_keys if key is not None
                               for name in material_attributes(self.data.materials[key]))
        mesh_key = self._mesh_key(obj, len(slots), attributes)
        if mesh_key is None:
            return
        self.data.instances.append(instance_data(instance, obj, mesh_key, material_keys))

    def add_light(self, instance, obj):
        desc, warnings = light_desc(instance, obj, self.base_dir)
        self.warnings.extend(warnings)
        self.data.lights.append(desc)

    def add_world(self, scene_world):
        self.data.world, warnings = world_desc(scene_world, self.base_dir)
        self.warnings.extend(warnings)

    def add_camera(self, depsgraph, camera_object, render):
        self.data.camera, warnings = camera_data(depsgraph, camera_object, render)
        self.warnings.extend(warnings)


def export_scene(depsgraph, camera_object, should_stop=None, blend_path="", layer=""):
    """SceneData for an evaluated (render) depsgraph.

    camera_object: the camera to render from (RenderEngine.camera_override or scene.camera).
    should_stop: optional callable; when it returns True the export raises ExportCancelled.
    blend_path: bpy.data.filepath ('' for an unsaved file), for '//' paths.
    layer: the view layer's name for per-layer output files ('' when one layer renders).
    """
    exporter = _SceneExporter(os.path.dirname(blend_path) if blend_path else None)
    scene = depsgraph.scene
    exporter.add_camera(depsgraph, camera_object, scene.render)
    for instance, obj in rendered_instances(depsgraph, exporter.warnings, should_stop):
        if obj.type == "MESH":
            exporter.add_geometry(instance, obj)
        else:
            exporter.add_light(instance, obj)
    exporter.add_world(scene.world)
    exporter.data.settings = settings.render_settings(scene.morpho, scene.render, frame=scene.frame_current,
                                                      base_dir=exporter.base_dir, layer=layer)
    pass_keys, pass_warnings = passes.pass_settings(depsgraph.view_layer, scene.world)
    exporter.data.settings.update(pass_keys)
    exporter.warnings.extend(pass_warnings)
    exporter.data.warnings = exporter.warnings.messages
    return exporter.data
