"""Inside Blender: how Blender reads multilayer EXRs. For each file, prints (as JSON after
"READ-BACK") the image's type, the passes its compositor Image node offers, and the Cryptomatte layer the
Cryptomatte node (source Image) finds in its metadata.

Usage: blender -b --factory-startup --python read_back.py -- A.exr [B.exr ...]
"""
import json
import sys

import bpy


def read(path):
    image = bpy.data.images.load(str(path))
    scene = bpy.context.scene
    scene.use_nodes = True
    tree = scene.node_tree
    node = tree.nodes.new("CompositorNodeImage")
    node.image = image
    crypto = tree.nodes.new("CompositorNodeCryptomatteV2")
    crypto.source = "IMAGE"
    crypto.image = image
    return {"type": image.type, "outputs": [socket.name for socket in node.outputs if socket.enabled],
            "cryptomatte_layer": crypto.layer_name}


def main():
    paths = sys.argv[sys.argv.index("--") + 1:]
    print("READ-BACK " + json.dumps([read(path) for path in paths]), flush=True)


main()
