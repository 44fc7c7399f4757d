"""The evaluated depsgraph -> SceneData: every visible mesh object and instance (Geometry Nodes,
collection instances, particles) with its world matrix, each mesh exported once, its materials,
the lights, the world and the camera.

Meshes are shared the way Cycles shares them: by evaluated mesh datablock, so linked duplicates
and instances of one mesh reuse it, while objects with their own modifiers get their own.
"""

import os

import numpy as np

from . import blender_nodes, camera, lights, materials, meshes, motion, passes, settings, world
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
    """The scene camera -> (camera dict, warnings); ExportError without a camera. The final render
    and the viewport's camera view both export it here: projection (panoramic included), depth of
    field with its focus object; motion keys are the final render's (export_scene)."""
    if camera_object is None:
        raise ExportError("the scene has no camera: add one and set it as the Scene's Camera "
                          "(Properties > Scene > Camera)")
    cam = camera_object.evaluated_get(depsgraph)
    data = cam.data if cam.type == "CAMERA" else None
    matrix = _matrix(cam.matrix_world)
    desc = camera.camera_desc(cam.name, matrix, data, render)
    warnings = []
    if data is not None and data.type == "PANO":
        desc["type"] = "PANO"
        params, pano_warnings = camera.panorama_params(cam.name, data)
        desc.update(params)
        warnings.extend(pano_warnings)
    dof, dof_warnings = camera.depth_of_field(cam.name, data, matrix, *_focus_target(data, depsgraph))
    desc.update(dof)
    warnings.extend(dof_warnings)
    warnings.extend(camera.camera_warnings(cam.name, data, render))
    return desc, warnings


def _instance_key(instance):
    """Identity of an object instance across frames: the object, and for instances (Geometry
    Nodes, collections, particles) the instancer and the persistent id, as Cycles' ObjectKey."""
    obj = instance.object.original
    if instance.is_instance and instance.parent is not None:
        return (instance.parent.original.name_full, obj.name_full, tuple(instance.persistent_id))
    return (obj.name_full,)


def _cycles_object(obj):
    cycles = getattr(obj, "cycles", None)
    return (bool(getattr(cycles, "use_motion_blur", True)), int(getattr(cycles, "motion_steps", 1)),
            bool(getattr(cycles, "use_deform_motion", True)))


def _motion_keys(instance):
    """(keys, deform) of an instance: Cycles' object_motion_steps and object_use_deform_motion
    (both the object's and its instancer's Motion Blur settings)."""
    use, steps, deform = _cycles_object(instance.object)
    parent = None
    if instance.is_instance and instance.parent is not None:
        parent_use, parent_steps, parent_deform = _cycles_object(instance.parent)
        parent = (parent_use, parent_steps)
        deform = deform and parent_deform
    return motion.motion_keys(use, steps, parent), deform


class _MotionPlan:
    """What the shutter times must record: object matrices per instance key, deformed vertices
    per mesh key, the camera's matrix."""

    def __init__(self, frame, subframe, shutter, position, for_vector_pass=False):
        self.frame, self.subframe = frame, subframe
        self.shutter, self.position = shutter, position
        # Cycles' MOTION_PASS (the Vector pass with motion blur off): a 2-frame "shutter" around
        # the current frame, 3 keys for every object and the camera (frames -1, 0, +1), no
        # deformation; the keys go to the Vector pass only, nothing blurs.
        self.for_vector_pass = for_vector_pass
        self.instances = {}   # instance key -> (index in data.instances, relative times)
        self.meshes = {}      # mesh key -> (relative times, object name)
        self.camera_times = [0.0]
        self.matrices = {}    # (instance key, time) -> matrix
        self.vertices = {}    # (mesh key, time) -> (V, 3) float32
        self.topology = {}    # mesh key -> message, when the vertex count changes
        self.camera_matrices = {}

    def times(self):
        every = set(self.camera_times)
        for _, times in self.instances.values():
            every.update(times)
        for times, _ in self.meshes.values():
            every.update(times)
        every.discard(0.0)
        return sorted(every)

    def frame_of(self, relative_time):
        return motion.frame_at(self.frame, self.subframe, self.shutter, self.position, relative_time)


class _SceneExporter:
    def __init__(self, base_dir=None):
        self.data = SceneData()
        self.warnings = Warnings()
        self.base_dir = base_dir   # folder of the .blend file, for '//' paths
        self._mesh_keys = {}       # geometry identity -> key in data.meshes, or None when empty
        self.plan = None           # _MotionPlan when motion blur is on
        self.scene = None          # the original scene, for is_deform_modified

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
        if self.plan is not None:
            keys, deform = (3, False) if self.plan.for_vector_pass else _motion_keys(instance)
            if keys:
                times = motion.relative_times(keys)
                self.plan.instances[_instance_key(instance)] = (len(self.data.instances), times)
                if deform and mesh_key not in self.plan.meshes and \
                        obj.original.is_deform_modified(self.scene, "RENDER"):
                    self.plan.meshes[mesh_key] = (times, obj.name)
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
        if self.plan is not None:
            cam = camera_object.evaluated_get(depsgraph)
            use, steps, _ = _cycles_object(cam)
            self.plan.camera_times = motion.relative_times(3 if self.plan.for_vector_pass else motion.motion_keys(use, steps))

    def record_motion_time(self, depsgraph, camera_object, relative_time, should_stop):
        """At one shutter time (Blender already moved there): the matrices and deformed vertices
        the plan asks for."""
        plan = self.plan
        if relative_time in plan.camera_times:
            cam = camera_object.evaluated_get(depsgraph)
            plan.camera_matrices[relative_time] = camera.matrix_without_scale(_matrix(cam.matrix_world))
        wanted_meshes = {key for key, (times, _) in plan.meshes.items()
                         if relative_time in times and key not in plan.topology}
        for count, instance in enumerate(depsgraph.object_instances):
            if should_stop is not None and count % _CANCEL_CHECK_INTERVAL == 0 and should_stop():
                raise ExportCancelled()
            if instance.object.type != "MESH" or (not instance.is_instance and not instance.show_self):
                continue
            key = _instance_key(instance)
            entry = plan.instances.get(key)
            if entry is None:
                continue
            index, times = entry
            if relative_time in times:
                plan.matrices[(key, relative_time)] = _matrix(instance.matrix_world)
            mesh_key = self.data.instances[index].mesh_key
            if mesh_key in wanted_meshes:
                wanted_meshes.discard(mesh_key)
                self._record_vertices(mesh_key, instance.object.data, relative_time)

    def _record_vertices(self, mesh_key, mesh, relative_time):
        plan = self.plan
        center = self.data.meshes[mesh_key].vertices
        count = len(mesh.vertices)
        if count != len(center):
            plan.topology[mesh_key] = motion.topology_warning(plan.meshes[mesh_key][1], len(center), count)
            return
        co = np.empty(count * 3, dtype=np.float32)
        mesh.vertices.foreach_get("co", co)
        plan.vertices[(mesh_key, relative_time)] = co.reshape(count, 3)

    def finish_motion(self):
        """Motion keys and deformation steps from what the shutter times recorded."""
        plan = self.plan
        for key, (index, times) in plan.instances.items():
            instance = self.data.instances[index]
            if all((key, t) in plan.matrices for t in times if t != 0.0):
                keys = motion.stacked_keys(instance.matrix, {t: plan.matrices[(key, t)] for t in times if t != 0.0},
                                           times)
                if plan.for_vector_pass:
                    instance.motion_pass = None if keys is None else keys[[0, -1]]
                else:
                    instance.motion = keys
        for mesh_key, (times, _) in plan.meshes.items():
            if mesh_key in plan.topology:
                self.warnings.add(plan.topology[mesh_key])
                continue
            if all((mesh_key, t) in plan.vertices for t in times if t != 0.0):
                mesh = self.data.meshes[mesh_key]
                mesh.motion_vertices = motion.stacked_vertices(
                    mesh.vertices, {t: plan.vertices[(mesh_key, t)] for t in times if t != 0.0}, times)
        if len(plan.camera_times) > 1 and all(t in plan.camera_matrices for t in plan.camera_times if t != 0.0):
            keys = motion.stacked_keys(self.data.camera["matrix"], plan.camera_matrices, plan.camera_times)
            if keys is not None:
                self.data.camera["motion_pass" if plan.for_vector_pass else "motion"] = \
                    keys[[0, -1]] if plan.for_vector_pass else keys


def _focus_target(camera_data, depsgraph):
    """(world matrix, name) of the camera's focus object (or its focus bone), or (None, None)."""
    dof = getattr(camera_data, "dof", None)
    target = getattr(dof, "focus_object", None) if dof is not None and dof.use_dof else None
    if target is None:
        return None, None
    target = target.evaluated_get(depsgraph)
    matrix = _matrix(target.matrix_world)
    bone = getattr(dof, "focus_subtarget", "")
    if bone and target.pose is not None and bone in target.pose.bones:
        matrix = matrix @ _matrix(target.pose.bones[bone].matrix)
    return matrix, target.name


def _walk(exporter, depsgraph, should_stop):
    for instance, obj in rendered_instances(depsgraph, exporter.warnings, should_stop):
        if obj.type == "MESH":
            exporter.add_geometry(instance, obj)
        else:
            exporter.add_light(instance, obj)


def motion_blur_settings(scene):
    """(on, shutter frames, position, shutter curve samples or None, messages) of a scene."""
    render = scene.render
    cycles = getattr(scene, "cycles", None)
    position = str(getattr(cycles, "motion_blur_position", "CENTER"))
    rolling = str(getattr(cycles, "rolling_shutter_type", "NONE"))
    shutter = float(render.motion_blur_shutter)
    on, messages = motion.shutter_problems(bool(render.use_motion_blur), shutter, position, rolling)
    curve = None
    if on:
        mapping = render.motion_blur_shutter_curve
        mapping.initialize()
        curve = motion.shutter_curve_samples(lambda x: mapping.evaluate(mapping.curves[0], x))
        if curve is None:
            messages.append("the Motion Blur shutter curve is zero everywhere: using a flat curve")
    if position not in motion.POSITIONS:
        position = "CENTER"
    return on, shutter, position, curve, messages


def export_scene(depsgraph, camera_object, should_stop=None, blend_path="", layer="", frame_set=None):
    """SceneData for an evaluated (render) depsgraph.

    camera_object: the camera to render from (RenderEngine.camera_override or scene.camera).
    should_stop: optional callable; when it returns True the export raises ExportCancelled.
    blend_path: bpy.data.filepath ('' for an unsaved file), for '//' paths.
    layer: the view layer's name for per-layer output files ('' when one layer renders).
    frame_set: RenderEngine.frame_set (frame, subframe), to evaluate the scene at the shutter's
    times for motion blur as Cycles does; without it motion blur is off (with a warning). The
    frame is always restored.
    """
    exporter = _SceneExporter(os.path.dirname(blend_path) if blend_path else None)
    scene = depsgraph.scene
    frame, subframe = int(scene.frame_current), float(scene.frame_subframe)
    blur, shutter, position, curve, messages = motion_blur_settings(scene)
    exporter.warnings.extend(messages)
    if blur and frame_set is None:
        exporter.warnings.add("Motion Blur needs the render engine to move through the shutter; "
                              "rendering without it")
        blur = False
    exporter.scene = scene
    # The Vector pass with motion blur off: frames -1 and +1 as Cycles' motion pass reads them
    # (with motion blur on Cycles 3.4.1 writes a Vector pass of zeros, and so does Morpho).
    vector_pass = not blur and frame_set is not None and bool(getattr(depsgraph.view_layer, "use_pass_vector", False))
    if blur:
        exporter.plan = _MotionPlan(frame, subframe, shutter, position)
    elif vector_pass:
        exporter.plan = _MotionPlan(frame, subframe, 2.0, "CENTER", for_vector_pass=True)
    moving = blur or vector_pass
    try:
        if blur and position != "CENTER":
            frame_set(*exporter.plan.frame_of(0.0))  # the shutter's middle, as Cycles syncs it
        exporter.add_camera(depsgraph, camera_object, scene.render)
        _walk(exporter, depsgraph, should_stop)
        exporter.add_world(scene.world)
        if moving:
            for relative_time in exporter.plan.times():
                frame_set(*exporter.plan.frame_of(relative_time))
                exporter.record_motion_time(depsgraph, camera_object, relative_time, should_stop)
    finally:
        if moving:
            frame_set(frame, subframe)
    if moving:
        exporter.finish_motion()
        if curve is not None:
            exporter.data.camera["shutter_curve"] = curve
    exporter.data.settings = settings.render_settings(scene.morpho, scene.render, frame=frame,
                                                      base_dir=exporter.base_dir, layer=layer)
    exporter.data.settings["world_map_resolution"] = settings.world_map_resolution(scene.world)
    pass_keys, pass_warnings = passes.pass_settings(depsgraph.view_layer, scene.world, scene)
    exporter.data.settings.update(pass_keys)
    exporter.warnings.extend(pass_warnings)
    exporter.data.warnings = exporter.warnings.messages
    return exporter.data
