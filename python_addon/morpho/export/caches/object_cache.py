"""Meshes and their instances across syncs (BlendLuxCore's object_cache, Cycles' id maps).

A mesh is keyed by its geometry identity (export/depsgraph.py: mesh_identity) and exported
again only when an object using it had its geometry updated, or is new; an instance is keyed by
its object (or instancer and persistent id) and reported as moved when only its matrix changed,
so a transform edit costs neither a mesh export nor a mesh BVH.
"""

from ..depsgraph import instance_data, mesh_identity
from ..meshes import mesh_data
from .edits import same


def instance_key(instance, obj):
    """Stable across syncs: the object's name, or for an instance its instancer, persistent id
    and instanced object."""
    if not instance.is_instance:
        return (obj.name,)
    parent = instance.parent
    return (parent.name if parent is not None else "", tuple(instance.persistent_id), obj.name)


def _changed_besides_matrix(old, new):
    return (old.mesh_key != new.mesh_key or old.material_keys != new.material_keys or old.object_id != new.object_id
            or old.name != new.name or old.asset_name != new.asset_name
            or old.terminator_offset != new.terminator_offset)


class ObjectCache:
    def __init__(self):
        self._mesh_keys = {}    # geometry identity -> mesh key, or None for a mesh without faces
        self._identities = {}   # mesh key -> the identities in _mesh_keys that lead to it
        self._mesh_users = {}   # mesh key -> object names that used it in the last sync
        self._instances = {}    # instance key -> InstanceData of the last sync
        self._objects = set()   # object names of the last sync
        self._sole_keys = {}    # object name -> the mesh key it alone used in the last sync
        self._counter = 0
        self._begin_sync()

    def _begin_sync(self, dirty_objects=()):
        self._dirty = set(dirty_objects)
        self._seen_instances = {}
        self._seen_users = {}
        self._seen_identities = set()
        self._exported = set()
        self._seen_objects = set()
        self._reused = set()

    def begin(self, dirty_objects):
        """Starts a sync; dirty_objects: names of objects whose geometry the depsgraph updated."""
        self._begin_sync(dirty_objects)

    def _mesh_key(self, obj, identity, num_slots, attributes, edits, warn):
        name = obj.name
        fresh = name in self._dirty or name not in self._objects
        if identity in self._mesh_keys and (identity in self._exported or not fresh):
            return self._mesh_keys[identity]
        mesh = mesh_data(obj.data.name, obj.data, num_slots, attributes, warn)
        self._exported.add(identity)
        key = self._mesh_keys.get(identity)
        if mesh is None:
            self._set_mesh_key(identity, None)
            return None
        if key is None:
            key = self._reusable_key(name, fresh)
        if key is None:
            key = f"{obj.data.name}#{self._counter}"
            self._counter += 1
        edits.meshes[key] = mesh
        self._set_mesh_key(identity, key)
        return key

    def _set_mesh_key(self, identity, key):
        old = self._mesh_keys.get(identity)
        if old is not None:
            self._identities[old].discard(identity)
        self._mesh_keys[identity] = key
        if key is not None:
            self._identities.setdefault(key, set()).add(identity)

    def _reusable_key(self, name, fresh):
        """The key of the mesh this object alone used, when its geometry was updated and now has a
        new identity: an object with modifiers gets a newly allocated evaluated mesh at each
        evaluation (its address alternates), and the plain mesh's can move too. Replacing the
        mesh under its old key is one mesh BVH rebuild; a new key would also update the instance
        and remove the old mesh."""
        key = self._sole_keys.get(name)
        if not fresh or name not in self._objects or key is None or key in self._reused:
            return None
        self._reused.add(key)
        # Its old identity must not lead to this key any more (the address may be reused). The
        # reverse index keeps this O(1) per reuse: a frame change that re-evaluates N modified
        # objects would otherwise rebuild the whole map N times.
        for identity in self._identities.pop(key, ()):
            del self._mesh_keys[identity]
        return key

    def visit(self, instance, obj, material_key, edits, material_attributes=lambda key: (), warn=None):
        """One visible mesh instance; material_key(material) -> the material's key,
        material_attributes(key) -> the mesh attributes its shader program reads."""
        self._seen_objects.add(obj.name)
        slots = [slot.material for slot in obj.material_slots]
        material_keys = [material_key(m) for m in slots]
        attributes = frozenset(name for key in material_keys if key is not None for name in material_attributes(key))
        identity = mesh_identity(obj, len(slots), attributes)
        self._seen_identities.add(identity)
        mesh_key = self._mesh_key(obj, identity, len(slots), attributes, edits, warn)
        if mesh_key is None:
            return
        self._seen_users.setdefault(mesh_key, set()).add(obj.name)
        key = instance_key(instance, obj)
        while key in self._seen_instances:  # the same key twice in one walk: keep both
            key = key + ("#",)
        data = instance_data(instance, obj, mesh_key, material_keys)
        self._seen_instances[key] = data
        old = self._instances.get(key)
        if old is None or _changed_besides_matrix(old, data):
            edits.instances[key] = data
        elif (not same(old.matrix, data.matrix) or not same(old.motion, data.motion)
              or not same(old.motion_pass, data.motion_pass)):
            edits.moved_instances[key] = data

    def end(self, edits):
        """Ends a sync: what was not seen is removed (instances first, then unused meshes)."""
        edits.removed_instances.extend(key for key in self._instances if key not in self._seen_instances)
        edits.removed_meshes.extend(key for key in self._mesh_users if key not in self._seen_users)
        # Forget identities not seen: their evaluated data may be freed and its address reused.
        self._mesh_keys = {identity: key for identity, key in self._mesh_keys.items()
                           if identity in self._seen_identities and (key is None or key in self._seen_users)}
        self._identities = {}
        for identity, key in self._mesh_keys.items():
            if key is not None:
                self._identities.setdefault(key, set()).add(identity)
        self._instances = self._seen_instances
        self._mesh_users = self._seen_users
        self._objects = self._seen_objects
        self._sole_keys = {next(iter(users)): key for key, users in self._seen_users.items() if len(users) == 1}
        self._begin_sync()
