"""The plain-data form of a scene: what export/ produces and engine/builder.py hands to the core.

The arrays are numpy arrays (a farm tile reads them as memoryviews instead: export/frame_file.py);
numpy is named in the annotations only, so that a tile importing this module does not import it."""

from __future__ import annotations

TYPE_CHECKING = False       # typing.TYPE_CHECKING without importing typing (a tile's import time)
if TYPE_CHECKING:
    from typing import Optional

    import numpy as np


class field:
    """A record field whose default is made per instance (dataclasses.field(default_factory=))."""

    __slots__ = ("default_factory",)

    def __init__(self, default_factory):
        self.default_factory = default_factory


_REQUIRED = object()


def record(cls):
    """What dataclasses.dataclass makes of `cls` (an __init__ taking the annotated fields in
    their order, with their defaults; __repr__; __eq__ between records of one class; unhashable),
    without importing dataclasses: its import (inspect, ast, dis, tokenize) was ~0.015 CPU s of
    every farm tile's ~0.2 (docs/FARM.md). The fields' names are `cls.__record_fields__`."""
    names = tuple(cls.__dict__.get("__annotations__", {}))
    params, body, env = [], [], {"_NEW": _REQUIRED}
    for name in names:
        default = cls.__dict__.get(name, _REQUIRED)
        if isinstance(default, field):
            env[f"_make_{name}"] = default.default_factory
            params.append(f"{name}=_NEW")
            body.append(f" self.{name} = _make_{name}() if {name} is _NEW else {name}")
            delattr(cls, name)
            continue
        if default is _REQUIRED and any("=" in param for param in params):
            raise TypeError(f"{cls.__name__}: the field {name!r} without a default follows one with a default")
        env[f"_default_{name}"] = default
        params.append(name if default is _REQUIRED else f"{name}=_default_{name}")
        body.append(f" self.{name} = {name}")
    namespace = {}
    exec(f"def __init__(self, {', '.join(params)}):\n" + ("\n".join(body) or " pass"), env, namespace)
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"

    def __repr__(self):
        return f"{type(self).__qualname__}(" + ", ".join(f"{n}={getattr(self, n)!r}" for n in names) + ")"

    def __eq__(self, other):
        if other.__class__ is not self.__class__:
            return NotImplemented
        return tuple(getattr(self, n) for n in names) == tuple(getattr(other, n) for n in names)

    cls.__init__, cls.__repr__, cls.__eq__, cls.__hash__ = init, __repr__, __eq__, None
    cls.__record_fields__ = names
    return cls


def record_fields(value):
    """The field names of a record (a class made by `record`), or None for anything else."""
    return getattr(type(value), "__record_fields__", None)


class ExportError(ValueError):
    """The scene cannot be rendered as it is; the message tells the user what to change."""


@record
class MeshData:
    """One triangle mesh, arrays as morpho_core.Scene.add_mesh takes them."""

    name: str
    vertices: np.ndarray                     # float32 (V, 3), object space
    triangles: np.ndarray                    # uint32 (T, 3)
    corner_normals: Optional[np.ndarray] = None    # float32 (T*3, 3); None: flat shading
    corner_uvs: Optional[np.ndarray] = None        # float32 (T*3, 2)
    material_indices: Optional[np.ndarray] = None  # uint32 (T,); None: slot 0 everywhere
    attributes: dict = field(default_factory=dict)  # name -> float32 (T*3, C) for shader programs
    texture_space: Optional[np.ndarray] = None       # float32 (2, 3): location, size (Generated)
    motion_vertices: Optional[np.ndarray] = None   # float32 (steps, V, 3) over the shutter; None: no deformation

    @property
    def num_triangles(self):
        return len(self.triangles)


@record
class InstanceData:
    """A placement of a mesh: world-from-object matrix and the material of each slot."""

    mesh_key: str
    matrix: np.ndarray                       # float64 (4, 4), row-major world-from-object
    material_keys: list                      # per slot: a key of SceneData.materials, or None
    object_id: int = 0                       # Blender's pass_index (object-index pass)
    name: str = ""                           # the object's name: warnings, Cryptomatte Object
    asset_name: str = ""                     # top-most parent's name: Cryptomatte Asset ("" = name)
    terminator_offset: float = 0.1           # Blender's Shadow Terminator Geometry Offset
    motion: Optional[np.ndarray] = None      # float64 (keys, 4, 4) over the shutter; None: static
    motion_pass: Optional[np.ndarray] = None  # float64 (2, 4, 4) at the previous and next frame (Vector)


@record
class SceneData:
    meshes: dict = field(default_factory=dict)      # key -> MeshData, each mesh once
    instances: list = field(default_factory=list)   # InstanceData
    materials: dict = field(default_factory=dict)   # key -> material dict (ARCHITECTURE.md)
    lights: list = field(default_factory=list)      # light dicts
    world: dict = field(default_factory=lambda: {"color": [0.0, 0.0, 0.0], "strength": 0.0})
    camera: Optional[dict] = None
    settings: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)

    @property
    def num_triangles(self):
        """Triangles in the scene as rendered (instances counted)."""
        return sum(self.meshes[i.mesh_key].num_triangles for i in self.instances)


class Warnings:
    """Collects user-facing warnings, each text once, in the order they first appeared."""

    def __init__(self):
        self._seen = set()
        self.messages = []

    def add(self, message):
        if message not in self._seen:
            self._seen.add(message)
            self.messages.append(message)

    def extend(self, messages):
        for message in messages:
            self.add(message)
