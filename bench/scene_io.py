"""Exported scenes on disk: the add-on's plain SceneData (export/scene_data.py) in one .npz file,
so benchmarks can rebuild exactly the core Scene a Blender render builds, without Blender.

    data, meta = load_scene_data("build/bench/fig1.npz")
    scene = build_core_scene(morpho_core, data)     # the add-on's own builder

The file holds every mesh array as it is (dtype and shape kept) and one JSON document for the
rest (materials, lights, world, camera, settings, instances); numpy arrays inside those dicts
(light and camera matrices) are tagged so they come back as arrays of the same dtype.
No bpy here: bench/scene_dump.py calls `save_scene_data` inside Blender.
"""
import json
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
try:
    import morpho  # noqa: F401  inside Blender: the enabled add-on (with its compiled core)
except ImportError:
    sys.path.insert(0, str(ROOT / "python_addon"))  # plain Python: the add-on's sources

from morpho.engine.builder import build_scene  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData, SceneData  # noqa: E402

FORMAT_VERSION = 1
_MESH_ARRAYS = ("vertices", "triangles", "corner_normals", "corner_uvs", "material_indices", "texture_space")
_ARRAY_TAG = "__ndarray__"


_COMPLEX_TAG = "__complex__"   # a complex number (a film layer's refractive index n + ik)


def _encode(value):
    if isinstance(value, np.ndarray):
        return {_ARRAY_TAG: _encode(value.tolist()), "dtype": str(value.dtype)}
    if isinstance(value, np.generic):
        return _encode(value.item())
    if isinstance(value, complex):
        return {_COMPLEX_TAG: [value.real, value.imag]}
    if isinstance(value, dict):
        return {str(k): _encode(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_encode(v) for v in value]
    return value


def _decode(value):
    if isinstance(value, dict):
        if _ARRAY_TAG in value:
            return np.array(_decode(value[_ARRAY_TAG]), dtype=value["dtype"])
        if _COMPLEX_TAG in value:
            return complex(*value[_COMPLEX_TAG])
        return {k: _decode(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_decode(v) for v in value]
    return value


def save_scene_data(path, data, meta=None):
    """Writes `data` (a SceneData) and `meta` (a JSON-able dict: where it came from, export
    time, ...) to `path` (.npz)."""
    arrays = {}
    meshes = []
    for index, (key, mesh) in enumerate(data.meshes.items()):
        present = []
        for name in _MESH_ARRAYS:
            array = getattr(mesh, name)
            if array is not None:
                arrays[f"mesh{index}.{name}"] = np.ascontiguousarray(array)
                present.append(name)
        names = sorted(mesh.attributes)
        for number, name in enumerate(names):
            arrays[f"mesh{index}.attribute{number}"] = np.ascontiguousarray(mesh.attributes[name])
        meshes.append({"key": key, "name": mesh.name, "arrays": present, "attributes": names})
    instances = [{"mesh_key": i.mesh_key, "material_keys": list(i.material_keys),
                  "object_id": int(i.object_id), "name": i.name} for i in data.instances]
    arrays["instance_matrices"] = np.array([i.matrix for i in data.instances], np.float64).reshape(-1, 4, 4)
    document = {"version": FORMAT_VERSION, "meshes": meshes, "instances": instances,
                "materials": data.materials, "lights": data.lights, "world": data.world,
                "camera": data.camera, "settings": data.settings, "warnings": list(data.warnings),
                "meta": meta or {}}
    arrays["document"] = np.array(json.dumps(_encode(document)))
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:  # an open file keeps numpy from appending ".npz"
        np.savez(f, **arrays)


def load_scene_data(path):
    """(SceneData, meta) of a file written by save_scene_data."""
    with np.load(path, allow_pickle=False) as archive:
        document = _decode(json.loads(str(archive["document"])))
        if document.get("version") != FORMAT_VERSION:
            raise ValueError(f"{path}: scene dump format {document.get('version')} is not "
                             f"{FORMAT_VERSION}; dump the scene again (bench/scene_dump.py)")
        data = SceneData()
        for index, mesh in enumerate(document["meshes"]):
            fields = {name: archive[f"mesh{index}.{name}"] for name in mesh["arrays"]}
            fields["attributes"] = {name: archive[f"mesh{index}.attribute{number}"]
                                    for number, name in enumerate(mesh.get("attributes", []))}
            data.meshes[mesh["key"]] = MeshData(name=mesh["name"], **fields)
        matrices = archive["instance_matrices"]
        for matrix, instance in zip(matrices, document["instances"]):
            data.instances.append(InstanceData(matrix=np.array(matrix), **instance))
    data.materials = document["materials"]
    data.lights = document["lights"]
    data.world = document["world"]
    data.camera = document["camera"]
    data.settings = document["settings"]
    data.warnings = document["warnings"]
    return data, document["meta"]


def build_core_scene(core, data):
    """The core Scene of `data`, built by the add-on's builder (engine/builder.py)."""
    return build_scene(core, data)


def with_resolution(data, width, height):
    """`data` rendering at width x height pixels (100 %); the camera dict is copied, the rest shared."""
    camera = dict(data.camera, resolution_x=int(width), resolution_y=int(height), resolution_percentage=100)
    return SceneData(meshes=data.meshes, instances=data.instances, materials=data.materials,
                     lights=data.lights, world=data.world, camera=camera, settings=data.settings,
                     warnings=data.warnings)


def resolution(data):
    """(width, height) in pixels the camera renders, resolution percentage applied (as Blender)."""
    camera = data.camera
    percentage = camera.get("resolution_percentage", 100)
    return (int(camera["resolution_x"] * percentage / 100), int(camera["resolution_y"] * percentage / 100))
