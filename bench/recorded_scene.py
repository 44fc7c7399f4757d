"""SceneData from a function that builds a morpho_core.Scene by hand (tests/python/render_scenes.py),
so the benchmarks can run on the core test scenes with the same code as on exported .blend files.

    data = recorded_scene_data(render_scenes, render_scenes.gold_bug_scene, 64, 64)

The builder function is run against a recording stand-in for the core module; every call it
makes (add_mesh, add_instance, add_material, ...) becomes the plain data the add-on's builder
replays (engine/builder.py), in the same order.
"""
import numpy as np

import scene_io  # noqa: F401  (puts the add-on's sources on sys.path)
from morpho.export.scene_data import InstanceData, MeshData, SceneData


class _RecordingScene:
    def __init__(self):
        self.data = SceneData()

    def add_mesh(self, name, vertices, triangles, corner_normals=None, corner_uvs=None, material_indices=None):
        key = f"{name}#{len(self.data.meshes)}"
        self.data.meshes[key] = MeshData(name, vertices, triangles, corner_normals, corner_uvs, material_indices)
        return key

    def add_material(self, desc):
        key = f"{desc.get('name', 'Material')}#{len(self.data.materials)}"
        self.data.materials[key] = desc
        return key

    def add_instance(self, mesh, matrix, materials=(), object_id=0, name=""):
        keys = [None if m == -1 else m for m in materials]
        self.data.instances.append(InstanceData(mesh, np.asarray(matrix, np.float64), keys, object_id, name))

    def add_light(self, desc):
        self.data.lights.append(desc)

    def set_world(self, desc):
        self.data.world = desc

    def set_camera(self, desc):
        self.data.camera = desc


class _RecordingCore:
    def __init__(self):
        self.scenes = []

    def Scene(self):  # noqa: N802 (the core's class name)
        scene = _RecordingScene()
        self.scenes.append(scene)
        return scene


def recorded_scene_data(module, builder, *args, **kwargs):
    """SceneData of `builder(*args, **kwargs)`, a function of `module` that makes one
    `module.morpho_core.Scene()` and fills it."""
    real = module.morpho_core
    recorder = _RecordingCore()
    module.morpho_core = recorder
    try:
        builder(*args, **kwargs)
    finally:
        module.morpho_core = real
    if len(recorder.scenes) != 1:
        raise ValueError(f"{builder.__name__} made {len(recorder.scenes)} scenes, expected 1")
    data = recorder.scenes[0].data
    data.settings = {"samples": 16, "max_depth": 4, "threads": 0, "seed": 0}
    return data
