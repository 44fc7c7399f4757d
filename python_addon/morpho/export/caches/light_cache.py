"""Lights across syncs, keyed like instances: a light whose description changed is replaced,
others are left alone (light descriptions are small, so each sync compares them all)."""

from ..depsgraph import light_desc
from .edits import same
from .object_cache import instance_key


class LightCache:
    def __init__(self, base_dir=None):
        self.base_dir = base_dir
        self._descs = {}
        self._seen = {}

    def visit(self, instance, obj, edits, warnings):
        key = instance_key(instance, obj)
        desc, messages = light_desc(instance, obj, self.base_dir)
        warnings.extend(messages)
        self._seen[key] = desc
        old = self._descs.get(key)
        if old is None or not same(old, desc):
            edits.lights[key] = desc

    def end(self, edits):
        edits.removed_lights.extend(key for key in self._descs if key not in self._seen)
        self._descs, self._seen = self._seen, {}
