"""A frame's export as a file: plain data (dicts, lists, numbers, strings) and numpy arrays in
one file, no pickle. No bpy.

The farm exports a split frame's scene once, in Blender, and renders each tile from this file
with plain Python and morpho_core (farm/morpho_farm/tile_render.py, docs/FARM.md): a tile then
pays neither Blender's start nor the export. The file holds exactly the values the export made
(float64 numbers through JSON's shortest round-trip repr, arrays byte for byte), so a tile
rendered from it traces the same scene as the whole frame rendered in Blender. The tiles' own
passes go through the same format to the merge.

Layout (version 2): MAGIC, the length of the header (uint64, little-endian), the header (UTF-8
JSON: format, version, kind, the tree, and per array its dtype, shape and offset), then each
array's bytes, C order, at an offset aligned to ALIGN. In the tree each array is referenced as
{"__array__": "a<n>"}; tuples, dicts with non-string keys and the export's records
(MeshData, InstanceData, SceneData) are tagged so they come back as they were. A reader maps
the file and takes the arrays where they lie (copy-on-write: nothing is read or copied that is
not used; version 1, an .npz, read and CRC-checked every member). Reading checks the magic, the
format, the version and every reference, dtype and extent: a file from another version or a
damaged (cut) one is refused with a message, never half-read. Array bytes carry no checksum (as
an EXR's pixels).

Without numpy: a farm tile reads its export with arrays="memoryview" (read-only memoryviews of
the mapped file, cast to the arrays' shapes: morpho_core reads them through the buffer protocol)
and writes its tile from the core's memoryviews, so the tile's process never imports numpy
(0.15-0.2 CPU s per process, docs/FARM.md). This module imports numpy only when it reads numpy
arrays or meets one (which exists only once numpy is imported).
"""

import mmap
import os
import struct
import sys

from . import plain_json     # json's own C scanner and encoder, without json's imports (a tile's cost)
from .scene_data import InstanceData, MeshData, SceneData, record_fields

FORMAT = "morpho-frame-export"
VERSION = 2
MAGIC = b"MORPHO-FRAMEFILE"
ALIGN = 64
_CLASSES = {cls.__name__: cls for cls in (MeshData, InstanceData, SceneData)}


class FrameFileError(ValueError):
    """The file is not a frame export this code can read; the message says why."""


# numpy's dtype strings of the memoryview formats a file holds (little-endian, as x86-64 and
# every numpy array the export writes), and back.
_DTYPE_OF_FORMAT = {"f": "<f4", "d": "<f8", "e": "<f2", "b": "|i1", "B": "|u1", "h": "<i2", "H": "<u2",
                    "i": "<i4", "I": "<u4", "q": "<i8", "Q": "<u8", "?": "|b1"}
_FORMAT_OF_DTYPE = {dtype: fmt for fmt, dtype in _DTYPE_OF_FORMAT.items()}
_FORMAT_OF_DTYPE.update({"<i8": "q", "<u8": "Q"})


def _numpy():
    """numpy if this process has imported it (an ndarray exists only then), else None."""
    return sys.modules.get("numpy")


def _memoryview_dtype(view, where):
    fmt = view.format.lstrip("@=<")
    if fmt in ("l", "L"):
        fmt = "q" if fmt == "l" else "Q"
    if fmt not in _DTYPE_OF_FORMAT or not view.c_contiguous:
        raise FrameFileError(f"{where}: a memoryview of format {view.format!r} cannot be stored"
                             + ("" if view.c_contiguous else " (not C-contiguous)"))
    return _DTYPE_OF_FORMAT[fmt]


def _encode(value, arrays, where):
    np = _numpy()
    if np is not None and isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise FrameFileError(f"{where}: an object array cannot be stored")
        if value.dtype.fields is not None or value.dtype.subdtype is not None:
            raise FrameFileError(f"{where}: a structured array cannot be stored")
        key = f"a{len(arrays)}"
        arrays[key] = value
        return {"__array__": key}
    if isinstance(value, memoryview):    # a numpy-free tile's passes (the core's memoryviews)
        _memoryview_dtype(value, where)
        key = f"a{len(arrays)}"
        arrays[key] = value
        return {"__array__": key}
    if np is not None and isinstance(value, np.generic):
        return _encode(value.item(), arrays, where)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if record_fields(value) is not None and _CLASSES.get(type(value).__name__) is type(value):
        fields = {name: _encode(getattr(value, name), arrays, f"{where}.{name}") for name in record_fields(value)}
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


def write_container(path, plain, arrays):
    """Writes the header `plain` (JSON-able) and `arrays` ({key: ndarray}) to `path` in the
    layout above, through a temporary name and a rename: a reader never sees half a file."""
    table, offset = {}, 0
    for key, array in list(arrays.items()):
        if isinstance(array, memoryview):
            dtype = _memoryview_dtype(array, key)
        else:
            if not array.flags.c_contiguous:
                array = arrays[key] = array.copy(order="C")
            dtype = array.dtype.str
        table[key] = {"dtype": dtype, "shape": list(array.shape), "offset": offset}
        offset += -(-array.nbytes // ALIGN) * ALIGN
    text = plain_json.dumps(dict(plain, arrays=table)).encode("utf-8")
    start = -(-(len(MAGIC) + 8 + len(text)) // ALIGN) * ALIGN      # where the arrays begin
    partial = f"{path}.partial"
    with open(partial, "wb") as handle:
        handle.write(MAGIC + struct.pack("<Q", len(text)) + text)
        for key, array in arrays.items():
            handle.seek(start + table[key]["offset"])
            if isinstance(array, memoryview):
                handle.write(array.cast("B") if array.nbytes else b"")   # its memory as it is: no copy
            else:
                array.tofile(handle)      # its memory as it is: no copy
        handle.truncate(start + offset)
    os.replace(partial, path)


def _map_copy_on_write(fileno):
    """The whole file mapped copy-on-write (mmap's ACCESS_COPY), its pages mapped at once
    (MAP_POPULATE, Linux): a reader uses every array, and on a virtual machine a page fault per
    4 KiB costs microseconds (a merge's 16 tiles of a 4K frame: 32,000 of them). The pages are
    the process's own copies from the start: populating a writable private mapping breaks its
    copy-on-write at once (the kernel writes every page), which numpy's writable arrays need."""
    populate = getattr(mmap, "MAP_POPULATE", 0)
    if not populate:
        return mmap.mmap(fileno, 0, access=mmap.ACCESS_COPY)
    return mmap.mmap(fileno, 0, flags=mmap.MAP_PRIVATE | populate, prot=mmap.PROT_READ | mmap.PROT_WRITE)


def _map_read_only(fileno):
    """The whole file mapped read-only, its pages mapped at once (MAP_POPULATE, Linux): the page
    cache's own pages, no copy. For read-only memoryviews: populating a writable private mapping
    copies every page (an 8.3 MB tile of a 4K frame: 0.015 against 0.002 CPU s on this VM,
    docs/FARM.md session 10)."""
    populate = getattr(mmap, "MAP_POPULATE", 0)
    if not populate:
        return mmap.mmap(fileno, 0, access=mmap.ACCESS_READ)
    return mmap.mmap(fileno, 0, flags=mmap.MAP_PRIVATE | populate, prot=mmap.PROT_READ)


def read_container(path, arrays="numpy"):
    """(header, {key: array}) of a file write_container wrote; the arrays map the file. With
    arrays="numpy" they are ndarrays (copy-on-write: writable, the file unchanged); with
    arrays="memoryview" read-only memoryviews of the arrays' formats and shapes (numpy is not
    imported). FrameFileError when it is not such a file or is cut short."""
    as_numpy = arrays == "numpy"
    if not as_numpy and arrays != "memoryview":
        raise ValueError(f"arrays: expected 'numpy' or 'memoryview', got {arrays!r}")
    with open(path, "rb") as handle:
        head = handle.read(len(MAGIC) + 8)
        if len(head) < len(MAGIC) + 8 or not head.startswith(MAGIC):
            version1 = head.startswith(b"PK")
            raise FrameFileError(f"{path} is not a readable frame export (" + (
                "an .npz: version 1 of the frame export; export and render with the same Morpho" if version1
                else "no Morpho frame file header") + ")")
        (length,) = struct.unpack("<Q", head[len(MAGIC):])
        size = os.fstat(handle.fileno()).st_size
        if len(MAGIC) + 8 + length > size:
            raise FrameFileError(f"{path} is not a readable frame export (cut short: its header needs "
                                 f"{len(MAGIC) + 8 + length} bytes, the file has {size})")
        try:
            plain = plain_json.loads(handle.read(length).decode("utf-8"))
        except ValueError as error:
            raise FrameFileError(f"{path}: its plain data is damaged ({error})") from error
        start = -(-(len(MAGIC) + 8 + length) // ALIGN) * ALIGN
        mapped = (_map_copy_on_write if as_numpy else _map_read_only)(handle.fileno())
    if as_numpy:
        import numpy as np
    whole = None if as_numpy else memoryview(mapped).toreadonly()   # PROT_READ: a write would fault
    found = {}
    try:
        for key, entry in plain.pop("arrays").items():
            shape = tuple(int(n) for n in entry["shape"])
            if as_numpy:
                dtype = np.dtype(entry["dtype"])
                itemsize, bad = dtype.itemsize, dtype.hasobject
            else:
                fmt = _FORMAT_OF_DTYPE.get(entry["dtype"])
                if fmt is None:
                    raise FrameFileError(f"{path}: array {key} has the dtype {entry['dtype']!r}, which a memoryview "
                                         "cannot hold")
                itemsize, bad = struct.calcsize(fmt), False
            count = 1
            for n in shape:
                count *= n
            at = start + int(entry["offset"])
            if bad or min(shape, default=0) < 0 or at < start or at + count * itemsize > size:
                raise FrameFileError(f"{path} is not a readable frame export (array {key} lies outside the file: "
                                     "cut short or damaged)")
            if as_numpy:
                found[key] = (np.frombuffer(mapped, dtype, count, at) if count else np.empty(0, dtype)).reshape(shape)
            elif count:
                found[key] = whole[at:at + count * itemsize].cast(fmt, shape)
            elif len(shape) == 1:
                found[key] = memoryview(b"").cast(fmt)
            else:                            # a memoryview has no shape with a 0 in it: numpy's
                import numpy as np
                found[key] = np.empty(shape, entry["dtype"])
    except (AttributeError, KeyError, TypeError, ValueError) as error:
        if isinstance(error, FrameFileError):
            raise
        raise FrameFileError(f"{path}: its plain data is damaged ({error!r})") from error
    return plain, found


def write_plain(path, tree, kind):
    """Writes `tree` (plain data and arrays) to `path` as a file of `kind` (write_container)."""
    arrays = {}
    plain = {"format": FORMAT, "version": VERSION, "kind": kind, "tree": _encode(tree, arrays, kind)}
    write_container(path, plain, arrays)


def read_plain(path, kind, arrays="numpy"):
    """The tree write_plain wrote (its arrays as read_container reads them); FrameFileError when
    the file is not one of `kind` in this version, or is damaged."""
    plain, arrays = read_container(path, arrays)
    if not isinstance(plain, dict) or plain.get("format") != FORMAT or plain.get("kind") != kind:
        kinds = (plain.get("format"), plain.get("kind")) if isinstance(plain, dict) else (None, None)
        raise FrameFileError(f"{path} is a {kinds[0]}/{kinds[1]} file, not a {FORMAT}/{kind}")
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
            if getattr(array, "ndim", None) != 2 or array.shape[1] != columns:
                raise FrameFileError(f"mesh {mesh.name!r}: {name} is not an (N, {columns}) array")
    for instance in data.instances:
        if not isinstance(instance, InstanceData) or instance.mesh_key not in data.meshes:
            raise FrameFileError(f"instance {getattr(instance, 'name', '?')!r} refers to no exported mesh")


def dump_frame_export(path, data, settings, info=None):
    """A view layer's export of one frame: the SceneData export_scene made, the render settings
    as the core takes them (engine/session.py settings_for_core) and `info` (plain data the
    reader needs: the layer's passes, ...)."""
    write_plain(path, {"scene": data, "settings": settings, "info": info or {}}, "frame")


def load_frame_export(path, arrays="numpy"):
    """(SceneData, settings, info) of a file dump_frame_export wrote, checked; `arrays` as
    read_container takes it."""
    tree = read_plain(path, "frame", arrays)
    if not isinstance(tree, dict) or not {"scene", "settings", "info"} <= set(tree):
        raise FrameFileError(f"{path}: not a frame export (scene, settings and info expected)")
    try:
        _check_scene(tree["scene"])
    except FrameFileError as error:
        raise FrameFileError(f"{path}: {error}") from None
    if not isinstance(tree["settings"], dict):
        raise FrameFileError(f"{path}: its render settings are not a dict")
    return tree["scene"], tree["settings"], tree["info"]
