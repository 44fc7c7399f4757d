"""Blender data -> plain data (dicts + numpy arrays) in the form morpho_core.Scene takes
(docs/ARCHITECTURE.md).

Modules that read bpy objects: depsgraph.py (the walk over visible instances), meshes.py,
blender_nodes.py (node tree -> plain graph, node groups expanded), images.py (images -> plain
dicts), blender_props.py (property groups -> plain data).
Pure modules, tested without Blender: scene_data.py, shader_graph.py, materials.py,
shader_compiler.py and node_ops.py (node graphs -> shader programs), morpho_nodes.py (Morpho's
nodes), spectra.py (spectrum settings), world.py, lights.py, camera.py, settings.py.
"""
