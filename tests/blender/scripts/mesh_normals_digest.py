"""Exports every mesh of the open .blend through the add-on's mesh export and writes a digest of
each mesh's corner normals (bytes) as JSON to argv[-1]: tests compare two Blender runs."""

import hashlib
import json
import sys

import bpy

from morpho.export.meshes import mesh_data

depsgraph = bpy.context.evaluated_depsgraph_get()
digests = {}
for obj in bpy.context.scene.objects:
    if obj.type != "MESH":
        continue
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    data = mesh_data(obj.name, mesh, len(obj.material_slots))
    normals = None if data is None else data.corner_normals
    digests[obj.name] = None if normals is None else hashlib.sha256(normals.tobytes()).hexdigest()
    evaluated.to_mesh_clear()
with open(sys.argv[-1], "w") as f:
    json.dump(digests, f, indent=1, sort_keys=True)
