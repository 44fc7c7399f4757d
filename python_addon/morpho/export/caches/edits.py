"""What a sync changed, as plain data (dicts and numpy arrays) keyed by the caches' own keys."""

from __future__ import annotations

import sys

from ..scene_data import field, record   # not dataclasses: its import is a farm tile's cost (scene_data.py)

TYPE_CHECKING = False       # typing.TYPE_CHECKING without importing typing (a farm tile imports this)
if TYPE_CHECKING:
    from typing import Optional


def same(a, b):
    """Whether two plain descriptions (dicts, lists, numbers, strings, numpy arrays) are equal."""
    np = sys.modules.get("numpy")        # an ndarray exists only once numpy is imported (a farm tile does not)
    if np is not None and (isinstance(a, np.ndarray) or isinstance(b, np.ndarray)):
        return np.shape(a) == np.shape(b) and bool(np.array_equal(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b


@record
class SceneEdits:
    meshes: dict = field(default_factory=dict)            # key -> MeshData, added or replaced
    removed_meshes: list = field(default_factory=list)    # keys
    materials: dict = field(default_factory=dict)         # key -> material dict, added or replaced
    instances: dict = field(default_factory=dict)         # key -> InstanceData, added or changed
    moved_instances: dict = field(default_factory=dict)   # key -> InstanceData: only matrix / motion keys changed
    removed_instances: list = field(default_factory=list)
    lights: dict = field(default_factory=dict)            # key -> light dict, added or replaced
    removed_lights: list = field(default_factory=list)
    world: Optional[dict] = None                          # the new world, or None: unchanged
    camera: Optional[dict] = None                         # the new camera, or None: unchanged
    warnings: list = field(default_factory=list)          # new user-facing messages

    def scene_changed(self):
        """Anything the render's shading or geometry depends on (not the camera)."""
        return bool(self.meshes or self.removed_meshes or self.materials or self.instances
                    or self.moved_instances or self.removed_instances or self.lights
                    or self.removed_lights or self.world is not None)

    def __bool__(self):
        return self.scene_changed() or self.camera is not None

    def summary(self):
        """Counts per kind of edit, for traces and tests."""
        counts = {name: len(getattr(self, name)) for name in (
            "meshes", "removed_meshes", "materials", "instances", "moved_instances", "removed_instances",
            "lights", "removed_lights")}
        counts.update(world=self.world is not None, camera=self.camera is not None)
        return counts
