"""Inside Blender: reads an EXR with Blender's own reader (a compositor Image node) and writes the
passes it found through a multilayer File Output node, so a test can compare what Blender read
with what oiiotool reads. Writes <out>/results.json with the Image node's outputs.

Usage: blender -b --factory-startup --python read_exr_in_blender.py -- <out_dir> <file.exr> <width>
       <height> <pass> ...   (width, height: the file's, so the compositor maps it 1:1)
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402


def main():
    args = kit.script_args()
    out_dir, path, width, height, wanted = args[0], args[1], int(args[2]), int(args[3]), args[4:]
    image = bpy.data.images.load(path)
    scene = kit.new_scene("reader", width, height, engine="BLENDER_WORKBENCH")
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    node = tree.nodes.new("CompositorNodeImage")
    node.image = image
    outputs = [socket.name for socket in node.outputs]
    composite = tree.nodes.new("CompositorNodeComposite")
    tree.links.new(node.outputs[0], composite.inputs["Image"])
    writer = tree.nodes.new("CompositorNodeOutputFile")
    writer.base_path = os.path.join(out_dir, "read_")
    writer.format.file_format = "OPEN_EXR_MULTILAYER"
    writer.format.color_depth = "32"
    writer.file_slots.clear()
    for name in wanted:
        if name in outputs:
            writer.file_slots.new(name)
            tree.links.new(node.outputs[name], writer.inputs[name])
    kit.write_json(os.path.join(out_dir, "results.json"), {"outputs": outputs, "type": image.type})
    if wanted:
        bpy.ops.render.render(write_still=False, scene=scene.name)


main()
