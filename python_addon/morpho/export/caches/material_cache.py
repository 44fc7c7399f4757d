"""Materials across syncs: each compiled once, again only when the depsgraph updated it (or a
node group or image it may use), and reported as changed only when its description changed."""

from ..depsgraph import material_attributes, material_desc
from .edits import same


class MaterialCache:
    def __init__(self, base_dir=None):
        self.base_dir = base_dir
        self._descs = {}   # key (name_full) -> material dict
        self._dirty = set()
        self._all_dirty = False
        self._compiled = set()

    def begin(self, dirty_names=(), all_dirty=False):
        self._dirty = set(dirty_names)
        self._all_dirty = all_dirty
        self._compiled = set()

    def _compile(self, material, edits, warnings):
        key = material.name_full
        self._compiled.add(key)
        desc, messages = material_desc(material, self.base_dir)
        warnings.extend(messages)
        if key not in self._descs or not same(desc, self._descs[key]):
            edits.materials[key] = desc
        self._descs[key] = desc

    def key(self, material, edits, warnings):
        """The key of a slot's material (None for an empty slot), compiled when needed."""
        if material is None:
            return None
        key = material.name_full
        if key not in self._compiled and (key not in self._descs or key in self._dirty or self._all_dirty):
            self._compile(material, edits, warnings)
        return key

    def attributes(self, key):
        """The mesh attributes the material's shader program reads (after key() compiled it)."""
        desc = self._descs.get(key)
        return () if desc is None else material_attributes(desc)

    def refresh(self, materials, edits, warnings):
        """Recompiles updated materials this cache knows, without a walk over the objects
        (a material is exported when an instance first uses it)."""
        for material in materials:
            if material.name_full in self._descs and material.name_full not in self._compiled:
                self._compile(material, edits, warnings)
