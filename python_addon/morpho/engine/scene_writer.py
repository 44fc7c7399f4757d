"""Plain scene edits (export/caches/edits.py) -> a morpho_core.Scene, kept in step across
edits: the writer maps the exporter's keys to the core's ids. No bpy: the core module is passed
in, so tests drive it with the module built in build/python.

Every scene goes through here: the final render builds a whole scene in one SceneEdits
(builder.py), the viewport applies the edits of each depsgraph update to the scene its render
session draws. Order matters: meshes and materials before the instances using them, instances
removed before their meshes.
"""

from .builder import add_emitter, add_material


class CoreSceneWriter:
    def __init__(self, core, warn=None):
        self.core = core
        self.scene = core.Scene()
        self.warn = warn
        self.mesh_ids = {}       # mesh key -> core mesh id
        self.material_ids = {}   # material key -> core material id
        self.instance_ids = {}   # instance key -> core instance id
        self.light_keys = []     # light keys in the core's light order
        self.left_out_lights = set()  # keys of lights the core rejected (reported, not rendered)

    def _add_mesh(self, key, mesh):
        args = (mesh.name, mesh.vertices, mesh.triangles)
        kwargs = dict(corner_normals=mesh.corner_normals, corner_uvs=mesh.corner_uvs,
                      material_indices=mesh.material_indices, attributes=mesh.attributes or None,
                      texture_space=mesh.texture_space, motion_vertices=mesh.motion_vertices)
        if key in self.mesh_ids:
            self.scene.replace_mesh(self.mesh_ids[key], *args, **kwargs)
        else:
            self.mesh_ids[key] = self.scene.add_mesh(*args, **kwargs)

    def _material(self, key, desc):
        if key in self.material_ids:
            add_material(self.core, desc, self.warn, lambda d: self.scene.replace_material(self.material_ids[key], d))
        else:
            self.material_ids[key] = add_material(self.core, desc, self.warn, self.scene.add_material)

    def _with_motion(self, instance, add):
        """add(motion); motion keys the core rejects (NaN or 1e30 from a driver) leave the object
        still, with a warning, as the final render does."""
        try:
            return add(instance.motion)
        except ValueError as error:
            if instance.motion is None or self.warn is None:
                raise
            self.warn(f"Object '{instance.name}': {error}; it is rendered without motion blur")
            return add(None)

    def _instance(self, key, instance):
        slots = [-1 if material is None else self.material_ids[material] for material in instance.material_keys]
        args = (self.mesh_ids[instance.mesh_key], instance.matrix)
        kwargs = dict(materials=slots, object_id=instance.object_id, name=instance.name,
                      terminator_offset=instance.terminator_offset, asset_name=instance.asset_name,
                      motion_pass=instance.motion_pass)
        if key in self.instance_ids:
            core_id = self.instance_ids[key]
            self._with_motion(instance, lambda motion: self.scene.update_instance(core_id, *args, motion=motion, **kwargs))
        else:
            self.instance_ids[key] = self._with_motion(
                instance, lambda motion: self.scene.add_instance(*args, motion=motion, **kwargs))

    def _move(self, key, instance):
        core_id = self.instance_ids[key]
        self._with_motion(instance, lambda motion: self.scene.set_instance_transform(
            core_id, instance.matrix, motion=motion, motion_pass=instance.motion_pass))

    def _light(self, key, desc):
        what = f"Light '{desc['name']}'" if "name" in desc else f"light {len(self.light_keys) + 1}"
        if key in self.light_keys:
            index = self.light_keys.index(key)
            if not add_emitter(lambda d: self.scene.replace_light(index, d), desc, what, self.warn):
                self._remove_light(key)  # the edit made it one the core rejects: left out now
                self.left_out_lights.add(key)
        else:
            self.left_out_lights.discard(key)
            if add_emitter(self.scene.add_light, desc, what, self.warn):
                self.light_keys.append(key)
            else:
                self.left_out_lights.add(key)

    def _remove_light(self, key):
        index = self.light_keys.index(key)
        self.scene.remove_light(index)
        del self.light_keys[index]

    def _camera(self, camera):
        try:
            self.scene.set_camera(camera)
        except ValueError as error:
            if self.warn is None or camera.get("motion") is None:
                raise
            # Rejected camera motion keys: the camera keeps its frame's matrix, without motion blur.
            self.scene.set_camera({k: v for k, v in camera.items() if k != "motion"})
            self.warn(f"The camera's motion blur is left out: {error}")

    def apply(self, edits):
        for key, mesh in edits.meshes.items():
            self._add_mesh(key, mesh)
        for key, desc in edits.materials.items():
            self._material(key, desc)
        for key in edits.removed_instances:
            self.scene.remove_instance(self.instance_ids.pop(key))
        for key, instance in edits.instances.items():
            self._instance(key, instance)
        for key, instance in edits.moved_instances.items():
            self._move(key, instance)
        for key in edits.removed_meshes:
            self.scene.remove_mesh(self.mesh_ids.pop(key))
        for key in edits.removed_lights:
            if key in self.left_out_lights:
                self.left_out_lights.discard(key)
            else:
                self._remove_light(key)
        for key, desc in edits.lights.items():
            self._light(key, desc)
        if edits.world is not None:
            add_emitter(self.scene.set_world, edits.world, "the world", self.warn)
        if edits.camera is not None:
            self._camera(edits.camera)
        return self.scene
