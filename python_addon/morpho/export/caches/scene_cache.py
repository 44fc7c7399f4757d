"""The viewport's persistent exporter: tags what depsgraph.updates names, then syncs only that
(Cycles' BlenderSync in two phases; BlendLuxCore's export/caches).

    cache = SceneCache(base_dir)
    edits = cache.sync(depsgraph)                  # the first sync: everything
    edits = cache.sync(depsgraph, depsgraph.updates)  # later: what changed

A walk over the visible instances (matrices, slots; no mesh export) happens for every update
except one that only touches materials or the world; meshes are exported again only for
objects whose geometry was updated; materials are compiled again only when updated.
"""

from ..depsgraph import rendered_instances, world_desc
from ..scene_data import Warnings
from .edits import SceneEdits, same
from .light_cache import LightCache
from .material_cache import MaterialCache
from .object_cache import ObjectCache

def _kind(datablock):
    """MATERIAL, WORLD, NODETREE, IMAGE, TEXTURE, SCENE, OBJECT or OTHER (Blender 3.4's ID has
    no id_type attribute)."""
    import bpy

    types = bpy.types
    for kind, cls in (("MATERIAL", types.Material), ("WORLD", types.World), ("NODETREE", types.NodeTree),
                      ("IMAGE", types.Image), ("TEXTURE", types.Texture), ("SCENE", types.Scene),
                      ("OBJECT", types.Object)):
        if isinstance(datablock, cls):
            return kind
    return "OTHER"


class Tags:
    """What a batch of depsgraph updates touched (phase one)."""

    def __init__(self, updates=None):
        self.walk = updates is None           # the first sync walks everything
        self.world = updates is None
        self.all_materials = False
        self.geometry_objects = set()         # names of objects with updated geometry
        self.materials = []                   # updated Material datablocks
        for update in updates or ():
            datablock = update.id
            kind = _kind(datablock)
            if kind == "MATERIAL":
                self.materials.append(datablock)
            elif kind == "WORLD":
                self.world = True
            elif kind == "NODETREE" and getattr(datablock, "is_embedded_data", False):
                pass  # a material's or world's own tree: its owner is in the updates too
            elif kind in ("NODETREE", "IMAGE", "TEXTURE"):
                # A node group or image may be used by any material, light or the world.
                self.all_materials = self.world = self.walk = True
            else:
                self.walk = True
                if kind == "SCENE":
                    self.world = True  # the scene's world may have been swapped
                elif kind == "OBJECT" and update.is_updated_geometry:
                    self.geometry_objects.add(datablock.name)


class SceneCache:
    def __init__(self, base_dir=None):
        self.base_dir = base_dir
        self.objects = ObjectCache()
        self.materials = MaterialCache(base_dir)
        self.lights = LightCache(base_dir)
        self._world = None
        self._reported = set()
        self.syncs = 0
        self.walks = 0

    def sync(self, depsgraph, updates=None):
        """SceneEdits from the last sync to this depsgraph; updates: depsgraph.updates, or None
        for a first, full sync."""
        tags = Tags(updates)
        edits = SceneEdits()
        warnings = Warnings()
        self.materials.begin((m.name_full for m in tags.materials), tags.all_materials)
        if tags.walk:
            self.walks += 1
            self.objects.begin(tags.geometry_objects)
            key = lambda material: self.materials.key(material, edits, warnings)  # noqa: E731
            for instance, obj in rendered_instances(depsgraph, warnings):
                if obj.type == "MESH":
                    self.objects.visit(instance, obj, key, edits, self.materials.attributes, warnings.add)
                else:
                    self.lights.visit(instance, obj, edits, warnings)
            self.objects.end(edits)
            self.lights.end(edits)
        self.materials.refresh(tags.materials, edits, warnings)
        if tags.world:
            world, messages = world_desc(depsgraph.scene.world, self.base_dir)
            warnings.extend(messages)
            if self._world is None or not same(world, self._world):
                edits.world = world
            self._world = world
        edits.warnings = [w for w in warnings.messages if w not in self._reported]
        self._reported.update(edits.warnings)
        self.syncs += 1
        return edits
