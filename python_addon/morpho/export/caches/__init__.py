"""Persistent exporters for the viewport (BlendLuxCore's export/caches, Cycles' two-phase sync):
one SceneCache per viewport remembers what it exported, takes the depsgraph's updates, and
returns only what changed as a SceneEdits (plain data) for engine/scene_writer.py to apply.

edits.py: SceneEdits and the comparison of plain descriptions; object_cache.py: meshes and
their instances; material_cache.py: materials; light_cache.py: lights; scene_cache.py: the
whole scene (world and render settings too), tagging from depsgraph.updates then syncing.
"""
