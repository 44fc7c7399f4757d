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


class _SceneExporter:
    def __init__(self, base_dir=None):
        self.data = SceneData()
        self.warnings = Warnings()
        self.base_dir = base_dir   # folder of the .blend file, for '//' paths
        self._mesh_keys = {}       # geometry identity -> key in data.meshes, or None when empty

    def graph(self, tree):
        return blender_nodes.graph_from_node_tree(tree, self.base_dir)

    def material_key(self, material):
        if material is None:
            return None
        key = material.name_full
        if key not in self.data.materials:
            if material.use_nodes and material.node_tree is not None:
                graph = self.graph(material.node_tree)
                desc, warnings = materials.material_from_graph(key, graph)
                self.warnings.extend(warnings)
            else:
                desc = materials.material_from_viewport_color(key, material.diffuse_color)
            # The Cryptomatte ID hashes the name Blender shows (name_full adds a library's name).
            self.data.materials[key] = dict(desc, name=material.name, pass_index=int(material.pass_index))
        return key

    def _mesh_key(self, obj, num_slots, attributes):
        # The evaluated mesh is shared by linked duplicates and instances, and is the object's
        # own when it has modifiers. The slot count is part of the identity because material
        # indices are clamped to it; the attributes its materials read too.
        identity = (obj.data.as_pointer(), num_slots, attributes)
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
                               for name in self.data.materials[key].get("program", {}).get("attributes", ()))
        mesh_key = self._mesh_key(obj, len(slots), attributes)
        if mesh_key is None:
            return
        self.data.instances.append(InstanceData(
            mesh_key=mesh_key,
            matrix=_matrix(instance.matrix_world),
            material_keys=material_keys,
            object_id=int(obj.pass_index),
            name=obj.name,
            asset_name=_asset_name(obj),
            terminator_offset=_terminator_offset(obj),
        ))

    def add_light(self, instance, obj):
        light = obj.data
        graph = self.graph(light.node_tree) if light.use_nodes and light.node_tree is not None else None
        tint, spectrum, warnings = lights.light_tint(light.name, graph, _morpho_settings(light), self.base_dir)
        self.warnings.extend(warnings)
        desc = lights.light_desc(light, _matrix(instance.matrix_world), tint, spectrum)
        desc["name"] = obj.name
        # Object > Visibility > Ray Visibility > Camera: off by default for a light in Blender 3.4,
        # so Cycles does not show the lamp itself to the camera (only in reflections).
        desc["visible_camera"] = bool(getattr(obj, "visible_camera", False))
        self.data.lights.append(desc)

    def add_world(self, scene_world):
        if scene_world is None:
            self.data.world = world.black_world()
        elif scene_world.use_nodes and scene_world.node_tree is not None:
            graph = self.graph(scene_world.node_tree)
            self.data.world, warnings = world.world_from_graph(scene_world.name, graph,
                                                               _morpho_settings(scene_world))
            self.warnings.extend(warnings)
        else:
            self.data.world, warnings = world.world_from_color(
                scene_world.color, _morpho_settings(scene_world), scene_world.name, self.base_dir)
            self.warnings.extend(warnings)

    def add_camera(self, depsgraph, camera_object, render):
        if camera_object is None:
            raise ExportError("the scene has no camera: add one and set it as the Scene's Camera "
                              "(Properties > Scene > Camera)")
        cam = camera_object.evaluated_get(depsgraph)
        data = cam.data if cam.type == "CAMERA" else None
        self.data.camera = camera.camera_desc(cam.name, _matrix(cam.matrix_world), data, render)
        self.warnings.extend(camera.camera_warnings(cam.name, data, render))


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
    for count, instance in enumerate(depsgraph.object_instances):
        if should_stop is not None and count % _CANCEL_CHECK_INTERVAL == 0 and should_stop():
            raise ExportCancelled()
        obj = instance.object
        if not instance.is_instance and not instance.show_self:
            continue
        if obj.type == "MESH":
            exporter.add_geometry(instance, obj)
        elif obj.type == "LIGHT":
            exporter.add_light(instance, obj)
        elif obj.type in _NOT_RENDERED:
            exporter.warnings.add(f"Morpho does not render {_NOT_RENDERED[obj.type]} yet: "
                                  f"'{obj.name}' is skipped")
    exporter.add_world(scene.world)
    exporter.data.settings = settings.render_settings(scene.morpho, scene.render, frame=scene.frame_current,
                                                      base_dir=exporter.base_dir, layer=layer)
    pass_keys, pass_warnings = passes.pass_settings(depsgraph.view_layer, scene.world)
    exporter.data.settings.update(pass_keys)
    exporter.warnings.extend(pass_warnings)
    exporter.data.warnings = exporter.warnings.messages
    return exporter.data
