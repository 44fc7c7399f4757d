"""Inside Blender: the node-tree builder of the node parity cases (node_parity_cases.py). Every
method returns an output socket; coordinates that drive a case are snapped to pixel centres."""

import bpy

TILE_PIXELS = 24


class Tree:
    """Builds one case's node tree; every method returns an output socket."""

    def __init__(self, material, images):
        self.tree = material.node_tree
        self.nodes, self.links = self.tree.nodes, self.tree.links
        self.images = images

    def node(self, kind, inputs=None, **props):
        node = self.nodes.new(kind)
        for key, value in props.items():
            setattr(node, key, value)
        for key, value in (inputs or {}).items():
            socket = node.inputs[key]
            if isinstance(value, bpy.types.NodeSocket):
                self.links.new(value, socket)
            else:
                socket.default_value = value
        return node

    def snapped(self, vector):
        """x and y of a tile-space vector at the centre of the pixel they fall in."""
        x, y, z = self.xyz(vector, snap=False)
        def centre(c):
            return self.math("DIVIDE", self.math("ADD", self.math("FLOOR", self.math("MULTIPLY", c, TILE_PIXELS)), 0.5),
                             TILE_PIXELS)
        return self.vec(centre(x), centre(y), z)

    @staticmethod
    def socket(node, identifier, outputs=False):
        """A socket by identifier (names repeat: the Mix node has three 'A' inputs)."""
        return next(s for s in (node.outputs if outputs else node.inputs) if s.identifier == identifier)

    def generated(self, snap=True):
        vector = self.node("ShaderNodeTexCoord").outputs["Generated"]
        return self.snapped(vector) if snap else vector

    def uv(self, snap=True):
        vector = self.node("ShaderNodeTexCoord").outputs["UV"]
        return self.snapped(vector) if snap else vector

    def xyz(self, vector=None, snap=True):
        if vector is None:
            vector = self.generated(snap)
        sep = self.node("ShaderNodeSeparateXYZ", {"Vector": vector})
        return sep.outputs["X"], sep.outputs["Y"], sep.outputs["Z"]

    def math(self, operation, a, b=0.0, c=0.0, clamp=False):
        return self.node("ShaderNodeMath", {0: a, 1: b, 2: c}, operation=operation, use_clamp=clamp).outputs[0]

    def ramp(self, x, scale, offset):
        """x * scale + offset."""
        return self.math("MULTIPLY_ADD", x, scale, offset)

    def vec(self, x, y, z):
        return self.node("ShaderNodeCombineXYZ", {"X": x, "Y": y, "Z": z}).outputs[0]

    def color(self, x, y, z):
        return self.node("ShaderNodeCombineRGB", {"R": x, "G": y, "B": z}).outputs[0]

    def signed_vector(self):
        """A vector sweeping [-2, 2] x [-1.5, 1.5] x 0.4 over the tile."""
        x, y, _ = self.xyz()
        return self.vec(self.ramp(x, 4.0, -2.0), self.ramp(y, 3.0, -1.5), 0.4)

    def colorful(self):
        """A colour varying over the tile, components in about [0.05, 1.1]."""
        x, y, _ = self.xyz()
        return self.color(self.ramp(x, 1.0, 0.05), self.ramp(y, 0.9, 0.1), self.math("MULTIPLY", x, y, 0.0))

    def absolute(self, vector):
        return self.node("ShaderNodeVectorMath", {0: vector}, operation="ABSOLUTE").outputs[0]

    def image(self, name, vector=None, **props):
        node = self.node("ShaderNodeTexImage", **props)
        node.image = self.images[name]
        if vector is not None:
            self.links.new(vector, node.inputs["Vector"])
        return node
