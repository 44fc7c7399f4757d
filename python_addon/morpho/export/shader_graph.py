"""A shader node tree as plain data, and the walk that turns it into lists of elements.

export/blender_nodes.py reads a bpy node tree into this form (reroutes and muted nodes already
resolved, only nodes reachable from the output); everything here is pure Python:

    graph = {
        "output": "Material Output",   # name of the active output node, or None
        "nodes": {
            "Principled BSDF": {
                "type": "BSDF_PRINCIPLED",          # bpy Node.type
                "kind": "Principled BSDF",          # bpy Node.bl_label, for messages
                "inputs": {                         # by socket identifier
                    "Base Color": {"name": "Base Color", "value": (0.8, 0.8, 0.8, 1.0),
                                   "link": {"node": "RGB", "socket": "Color"}},  # link optional
                },
                "outputs": {"BSDF": None},          # default values of outputs (RGB, Value nodes)
                "properties": {"distribution": "GGX"},
            },
        },
    }

Inputs linked to texture, colour, vector or input nodes are compiled into the material's shader
program (export/shader_compiler.py) and reach the core as per-hit inputs; inputs linked to
something Morpho cannot evaluate fall back to the socket's own value, with one warning.
"""

import math

from .scene_data import Warnings
from .shader_compiler import FLOAT, VECTOR, Linked, NodeCompiler, constant_values

# Blender's scene-linear luminance (Rec.709 primaries), used where Cycles converts a colour into
# a float socket (linear_rgb_to_gray).
LUMINANCE_REC709 = (0.2126, 0.7152, 0.0722)

# Nodes whose output is a constant that can be read directly ("CONSTANT": an unlinked node group
# socket, export/blender_nodes.py).
CONSTANT_NODES = {"RGB", "VALUE", "CONSTANT"}
# Morpho's Spectrum node (nodes/spectrum.py): only the inputs that take spectra read it.
SPECTRUM_NODE = "MorphoNodeSpectrum"
SPECTRUM_INPUTS = ("the Color of Diffuse, Glossy, Glass and Emission BSDFs, of a light's Emission, "
                   "of the world's Background, and Morpho Material's Reflectance")

# Guards against a (malformed) cyclic graph; real trees are far shallower.
MAX_SHADER_DEPTH = 64


class Factor:
    """A shader's weight on the way down through Mix and Add Shader: a constant scale times,
    optionally, a program slot (a linked Mix factor)."""

    __slots__ = ("scale", "slot")

    def __init__(self, scale=1.0, slot=None):
        self.scale = float(scale)
        self.slot = slot

    def is_zero(self):
        return self.scale <= 0.0

    def __mul__(self, s):
        return Factor(self.scale * float(s), self.slot)

    __rmul__ = __mul__

    def __repr__(self):
        return f"Factor({self.scale}, {self.slot})"


def apply_factor(element, factor, key="weight", always=False):
    """Stores a Factor on an element: its scale under `key` (when it is not 1, or always), its
    slot as the element's per-hit weight input."""
    if always or factor.scale != 1.0:
        element[key] = factor.scale
    if factor.slot is not None:
        element.setdefault("inputs", {})["weight"] = factor.slot
    return element


def bind(element, key, value):
    """An element field that may come from the program: a Linked value's slot goes into the
    element's inputs (the core evaluates it per hit) and a neutral constant is stored."""
    if isinstance(value, Linked):
        element.setdefault("inputs", {})[key] = value.slot
        return [1.0, 1.0, 1.0] if value.kind == VECTOR else 0.5
    return value


def _components(value):
    if isinstance(value, (int, float)):
        return [float(value)]
    return [float(v) for v in value]


class ShaderGraph:
    """Reads constant values and follows shader links in a plain graph, collecting warnings.

    `owner` names the datablock in messages, e.g. "Material 'Shell'".
    """

    def __init__(self, graph, owner):
        self.nodes = graph.get("nodes", {})
        self.output = graph.get("output")
        self.base_dir = graph.get("base_dir")  # folder of the .blend, for '//' paths
        self.owner = owner
        self.warnings = Warnings()
        for text in graph.get("warnings", ()):
            self.warn(text)
        self._graph = graph
        self._compiler = None
        self.normal_slot = None

    @property
    def compiler(self):
        if self._compiler is None:
            self._compiler = NodeCompiler(self._graph, warn=self.warn)
        return self._compiler

    def program(self):
        """The shader program the material's linked inputs were compiled into, or None."""
        if self._compiler is None:
            return None
        self._compiler.finish()
        return self._compiler.builder.program()

    def _program_input(self, node, input_id, kind):
        """(True, Linked or own value) for an input linked to nodes the compiler handles,
        (False, None) for unlinked inputs and those linked to constants or Spectrum nodes (the
        constant readers below handle those)."""
        if not self.is_program_input(node, input_id):
            return False, None
        socket = self.nodes[node]["inputs"][input_id]
        linked = self.compiler.linked_input(node, input_id, socket)
        if linked is None:
            values = constant_values(socket.get("value"), kind)
            return True, (values if kind == VECTOR else values[0])
        return True, self.compiler.convert(linked, kind)

    def is_program_input(self, node, input_id):
        """True when the input is linked to a node the compiler evaluates (not a constant, not a
        Spectrum node, not one Morpho cannot evaluate: those keep the constant readers' paths)."""
        link = self.link(node, input_id)
        source = None if link is None else self.nodes.get(link["node"])
        return (source is not None and source["type"] not in CONSTANT_NODES
                and source["type"] in self.compiler.table)

    def own_value(self, node, input_id):
        """An input's own (unlinked) value as a float."""
        return constant_values(self.nodes[node]["inputs"][input_id].get("value"), FLOAT)[0]

    def own_color(self, node, input_id):
        return constant_values(self.nodes[node]["inputs"][input_id].get("value"), VECTOR)

    def color_input(self, node, input_id):
        """An RGB input: [r, g, b], or Linked when a texture or other node drives it."""
        handled, value = self._program_input(node, input_id, VECTOR)
        return value if handled else self.color(node, input_id)

    def value_input(self, node, input_id):
        """A float input: a number, or Linked."""
        handled, value = self._program_input(node, input_id, FLOAT)
        return value if handled else self.value(node, input_id)

    def normal_input(self, node, input_id="Normal"):
        """A linked Normal input (Normal Map, Bump) becomes the material's per-hit shading
        normal: the first one is used, with a warning if other shaders link different ones."""
        if self.link(node, input_id) is None:
            return
        handled, value = self._program_input(node, input_id, VECTOR)
        if not handled or not isinstance(value, Linked):
            return
        if self.normal_slot is None:
            self.normal_slot = value.slot
        elif self.normal_slot != value.slot:
            self.warn(f"input 'Normal' of node {self.describe(node)}: Morpho uses one shading normal per "
                      "material; the first linked Normal is used")

    def times(self, factor, value):
        """A Factor times a float or Linked value."""
        if not isinstance(value, Linked):
            return factor * value
        if factor.slot is None:
            return Factor(factor.scale, value.slot)
        builder = self.compiler.builder
        product = builder.allocate([0.0])
        self.compiler.emit("math", 2, 0, factor.slot, value.slot, builder.constant([0.0]), product)  # MULTIPLY
        return Factor(factor.scale, product)

    def mix_factors(self, node):
        """(1 - Fac, Fac) of a Mix Shader as Factors, Fac clamped to [0, 1] as Cycles does."""
        return self.complement_factors(node, "Fac")

    def scaled(self, factor, other):
        """A Factor times a Factor (either may have a per-hit slot)."""
        if other.slot is None:
            return factor * other.scale
        return self.times(factor, Linked(other.slot, FLOAT)) * other.scale

    def complement_factors(self, node, input_id):
        """(1 - v, v) of a float input as Factors, v clamped to [0, 1] (Mix Shader's Fac,
        Principled's Alpha)."""
        handled, fac = self._program_input(node, input_id, FLOAT)
        if not handled:
            fac = self.value(node, input_id)
        if not isinstance(fac, Linked):
            fac = min(max(fac, 0.0), 1.0)
            return Factor(1.0 - fac), Factor(fac)
        builder, compiler = self.compiler.builder, self.compiler
        clamped, rest = builder.allocate([0.0]), builder.allocate([0.0])
        zero, one = builder.constant([0.0]), builder.constant([1.0])
        compiler.emit("math", 0, 1, fac.slot, zero, zero, clamped)   # ADD with Clamp: saturate(Fac)
        compiler.emit("math", 1, 0, one, clamped, zero, rest)        # SUBTRACT: 1 - Fac
        return Factor(1.0, rest), Factor(1.0, clamped)

    def warn(self, text):
        self.warnings.add(f"{self.owner}: {text}")

    def describe(self, node):
        kind = self.nodes[node].get("kind") or self.nodes[node]["type"]
        return f"'{node}'" if kind == node else f"'{node}' ({kind})"

    def node_type(self, node):
        return self.nodes[node]["type"]

    def prop(self, node, key, default=None):
        return self.nodes[node].get("properties", {}).get(key, default)

    def link(self, node, input_id):
        socket = self.nodes[node]["inputs"].get(input_id)
        return None if socket is None else socket.get("link")

    def _constant(self, node, input_id):
        """Value of an input: its own, or that of a constant node linked to it."""
        socket = self.nodes[node]["inputs"][input_id]
        link = socket.get("link")
        if link is None:
            return socket.get("value")
        source = self.nodes.get(link["node"])
        if source is not None and source["type"] in CONSTANT_NODES:
            return source.get("outputs", {}).get(link["socket"])
        what = self.describe(link["node"]) if source is not None else f"'{link['node']}'"
        if source is not None and source["type"] == SPECTRUM_NODE:
            self.warn(f"input '{socket['name']}' of node {self.describe(node)} is linked to the "
                      f"Spectrum node {what}; Morpho takes spectra on {SPECTRUM_INPUTS} only; "
                      "using the input's own value")
            return socket.get("value")
        if source is not None and source.get("output_types", {}).get(link["socket"]) == "SHADER":
            self.warn(f"input '{socket['name']}' of node {self.describe(node)} is linked to the shader output "
                      f"of {what}; a shader is not a value: using the input's own value")
            return socket.get("value")
        self.warn(
            f"input '{socket['name']}' of node {self.describe(node)} is linked to {what}, "
            "which Morpho does not evaluate yet; using the input's own value"
        )
        return socket.get("value")

    def _finite(self, node, input_id, values):
        if all(math.isfinite(v) for v in values):
            return values
        name = self.nodes[node]["inputs"][input_id]["name"]
        self.warn(f"input '{name}' of node {self.describe(node)} is not a finite number; using 0")
        return [v if math.isfinite(v) else 0.0 for v in values]

    def color(self, node, input_id):
        """An RGB input as [r, g, b] (alpha dropped; a float becomes grey)."""
        values = _components(self._constant(node, input_id))
        rgb = values[:3] if len(values) >= 3 else [values[0]] * 3
        return self._finite(node, input_id, rgb)

    def value(self, node, input_id):
        """A float input (a colour becomes its luminance, as Cycles converts it)."""
        values = _components(self._constant(node, input_id))
        if len(values) >= 3:
            values = [sum(w * c for w, c in zip(LUMINANCE_REC709, values[:3]))]
        return self._finite(node, input_id, values[:1])[0]

    def warn_if_linked(self, node, input_id, consequence):
        """For inputs Morpho ignores when linked (normal maps, tangents)."""
        link = self.link(node, input_id)
        if link is not None:
            name = self.nodes[node]["inputs"][input_id]["name"]
            self.warn(f"input '{name}' of node {self.describe(node)} is linked; {consequence}")

    def shader_elements(self, link, factor, converters, depth=0):
        """Elements of the shader at the end of `link`, scaled by `factor`.

        converters maps a node type to fn(graph, node, factor, depth) -> list of elements.
        """
        if not isinstance(factor, Factor):
            factor = Factor(factor)
        if link is None or factor.is_zero():
            return []
        node = link["node"]
        if node not in self.nodes:
            return []
        if depth > MAX_SHADER_DEPTH:
            self.warn("the shader graph is nested too deeply (a cycle?); the rest is ignored")
            return []
        convert = converters.get(self.node_type(node))
        if convert is None:
            self.warn(f"shader node {self.describe(node)} is not supported yet; it contributes nothing")
            return []
        return convert(self, node, factor, depth + 1)

    def surface_link(self, input_id="Surface"):
        """The link into the output node's Surface input; None (with a warning) if there is none."""
        if self.output is None or self.output not in self.nodes:
            self.warn("the node tree has no active output node; it renders black")
            return None
        link = self.link(self.output, input_id)
        if link is None:
            self.warn(f"nothing is connected to the output's '{input_id}' input; it renders black")
        return link


def _product(graph, a, b):
    """The product of two Factors (a program multiply when both have slots)."""
    if b.slot is None:
        return a * b.scale
    return graph.times(a * b.scale, Linked(b.slot, FLOAT))


def mix_converter(graph, node, factor, depth, converters):
    """Mix Shader: (1 - Fac) * first + Fac * second, Fac clamped to [0, 1] as Cycles does; a
    linked Fac makes both sides' weights per hit."""
    first, second = graph.mix_factors(node)
    return graph.shader_elements(
        graph.link(node, "Shader"), _product(graph, factor, first), converters, depth
    ) + graph.shader_elements(graph.link(node, "Shader_001"), _product(graph, factor, second), converters, depth)


def add_converter(graph, node, factor, depth, converters):
    """Add Shader: the sum of both inputs."""
    return graph.shader_elements(
        graph.link(node, "Shader"), factor, converters, depth
    ) + graph.shader_elements(graph.link(node, "Shader_001"), factor, converters, depth)


def with_mix_and_add(converters):
    """Completes a converter table with Mix and Add Shader nodes that recurse through it."""
    table = dict(converters)
    table["MIX_SHADER"] = lambda g, n, f, d: mix_converter(g, n, f, d, table)
    table["ADD_SHADER"] = lambda g, n, f, d: add_converter(g, n, f, d, table)
    return table
