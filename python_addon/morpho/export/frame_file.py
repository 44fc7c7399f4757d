"""A frame's export as a file: plain data (dicts, lists, numbers, strings) and numpy arrays in
one uncompressed .npz, no pickle. No bpy.

The farm exports a split frame's scene once, in Blender, and renders each tile from this file
with plain Python and morpho_core (farm/morpho_farm/tile_render.py, docs/FARM.md): a tile then
pays neither Blender's start nor the export. The file holds exactly the values the export made
(float64 numbers through JSON's shortest round-trip repr, arrays byte for byte), so a tile
rendered from it traces the same scene as the whole frame rendered in Blender.

Layout: the array "__plain__" holds the UTF-8 JSON of the tree; each array of the tree is
stored as its own member and referenced as {"__array__": "a<n>"}. Tuples, dicts with
non-string keys and the export's dataclasses (MeshData, InstanceData, SceneData) are tagged so
they come back as they were. Reading checks the format, the version and every reference, and
loads with allow_pickle=False: a file from an other version or a damaged one is refused with
a message, never half-read.
"""

import dataclasses
import json
import os
import zipfile

import numpy as np

from .scene_data import InstanceData, MeshData, SceneData

FORMAT = "morpho-frame-export"
VERSION = 1
_CLASSES = {cls.__name__: cls for cls in (MeshData, InstanceData, SceneData)}


class FrameFileError(ValueError):
    """The file is not a frame export this code can read; the message says why."""


def _encode(value, arrays, where):
    if isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise FrameFileError(f"{where}: an object array cannot be stored")
        key = f"a{len(arrays)}"
        arrays[key] = value
        return {"__array__": key}
    if isinstance(value, np.generic):
        return _encode(value.item(), arrays, where)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if dataclasses.is_dataclass(value) and type(value).__name__ in _CLASSES:
        fields = {f.name: _encode(getattr(value, f.name), arrays, f"{where}.{f.name}")
                  for f in dataclasses.fields(value)}
        return {"__class__": type(value).__name__, "fields": fields}
    if isinstance(value, tuple):
        return {"__tuple__": [_encode(v, arrays, f"{where}[{i}]") for i, v in enumerate(value)]}
    if isinstance(value, list):
        return [_encode(v, arrays, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, dict):
        if all(isinstance(key, str) and not key.startswith("__") for key in value):
            return {key: _encode(v, arrays, f"{where}.{key}") for key, v in value.items()}
        return {"__items__": [[_encode(k, arrays, f"{where} key"), _encode(v, arrays, f"{where}[{k!r}]")]
                              for k, v in value.items()]}
    raise FrameFileError(f"{where}: a {type(value).__name__} cannot be stored in a frame export")


def _decode(value, arrays):
    if isinstance(value, list):
        return [_decode(v, arrays) for v in value]
    if not isinstance(value, dict):
        return value
    if "__array__" in value:
        key = value["__array__"]
        if key not in arrays:
            raise FrameFileError(f"the array {key} it refers to is missing")
        return arrays[key]
    if "__tuple__" in value:
        return tuple(_decode(v, arrays) for v in value["__tuple__"])
    if "__items__" in value:
        return {_decode_key(k, arrays): _decode(v, arrays) for k, v in value["__items__"]}
    if "__class__" in value:
        cls = _CLASSES.get(value["__class__"])
        if cls is None:
            raise FrameFileError(f"unknown record type {value['__class__']!r}")
        return cls(**{key: _decode(v, arrays) for key, v in value["fields"].items()})
    return {key: _decode(v, arrays) for key, v in value.items()}


def _decode_key(key, arrays):
    key = _decode(key, arrays)
    return tuple(key) if isinstance(key, list) else key


def write_plain(path, tree, kind):
    """Writes `tree` (plain data and arrays) to `path` (.npz) as a file of `kind`, through a
    temporary name and a rename: a reader never sees half a file."""
    arrays = {}
    plain = {"format": FORMAT, "version": VERSION, "kind": kind, "tree": _encode(tree, arrays, kind)}
    text = json.dumps(plain, allow_nan=True).encode("utf-8")
    arrays["__plain__"] = np.frombuffer(text, dtype=np.uint8)
    partial = f"{path}.partial.npz"
    np.savez(partial, **arrays)
    os.replace(partial, path)


def read_plain(path, kind):
    """The tree write_plain wrote; FrameFileError when the file is not one of `kind` in this
    version, or is damaged."""
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {key: archive[key] for key in archive.files}
    except FileNotFoundError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise FrameFileError(f"{path} is not a readable frame export ({error})") from error
    if "__plain__" not in arrays:
        raise FrameFileError(f"{path} is not a Morpho frame export (no __plain__ member)")
    try:
        plain = json.loads(arrays.pop("__plain__").tobytes().decode("utf-8"))
    except ValueError as error:
        raise FrameFileError(f"{path}: its plain data is damaged ({error})") from error
    if plain.get("format") != FORMAT or plain.get("kind") != kind:
        raise FrameFileError(f"{path} is a {plain.get('format')}/{plain.get('kind')} file, not a {FORMAT}/{kind}")
    if plain.get("version") != VERSION:
        raise FrameFileError(f"{path} is version {plain.get('version')} of the frame export; this Morpho reads "
                             f"version {VERSION} (export and render with the same Morpho)")
    try:
        return _decode(plain["tree"], arrays)
    except FrameFileError as error:
        raise FrameFileError(f"{path}: {error}") from None
    except (TypeError, KeyError) as error:
        raise FrameFileError(f"{path}: its plain data is damaged ({error})") from error


def _check_scene(data):
    if not isinstance(data, SceneData):
        raise FrameFileError("it holds no scene")
    for key, mesh in data.meshes.items():
        if not isinstance(mesh, MeshData):
            raise FrameFileError(f"mesh {key!r} is not a mesh record")
        for name, columns in (("vertices", 3), ("triangles", 3)):
            array = getattr(mesh, name)
            if not isinstance(array, np.ndarray) or array.ndim != 2 or array.shape[1] != columns:
                raise FrameFileError(f"mesh {mesh.name!r}: {name} is not an (N, {columns}) array")
    for instance in data.instances:
        if not isinstance(instance, InstanceData) or instance.mesh_key not in data.meshes:
            raise FrameFileError(f"instance {getattr(instance, 'name', '?')!r} refers to no exported mesh")


def dump_frame_export(path, data, settings, info=None):
    """A view layer's export of one frame: the SceneData export_scene made, the render settings
    as the core takes them (engine/session.py settings_for_core) and `info` (plain data the
    reader needs: the layer's passes, ...)."""
    write_plain(path, {"scene": data, "settings": settings, "info": info or {}}, "frame")


def load_frame_export(path):
    """(SceneData, settings, info) of a file dump_frame_export wrote, checked."""
    tree = read_plain(path, "frame")
    if not isinstance(tree, dict) or not {"scene", "settings", "info"} <= set(tree):
        raise FrameFileError(f"{path}: not a frame export (scene, settings and info expected)")
    try:
        _check_scene(tree["scene"])
    except FrameFileError as error:
        raise FrameFileError(f"{path}: {error}") from None
    if not isinstance(tree["settings"], dict):
        raise FrameFileError(f"{path}: its render settings are not a dict")
    return tree["scene"], tree["settings"], tree["info"]
