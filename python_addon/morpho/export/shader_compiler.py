"""Plain shader graphs (export/shader_graph.py's form) -> flat shader programs for the core.

Cycles' SVM is the model (intern/cycles/kernel/svm): the compiler walks back from the inputs a
material or world needs, emits one operation per node reached (export/node_ops.py knows each
node type), and gives every output one stack slot that all its consumers share. Nodes nobody
reaches are never compiled (dead nodes cost nothing); unlinked inputs become constant slots;
the core folds every operation whose inputs are constant when it loads the program, with the
very code that would run per hit (core/shading/program.cpp), so a Math node fed by Value nodes
costs nothing at render time.

The program, as the core reads it (docs/ARCHITECTURE.md, "Shader programs"):

    {"ops": ["math", ...],              # operation names used by the code
     "code": int32 [op, argc, args...], # one instruction per node (plus conversions)
     "stack": float32 [...],            # initial slot values
     "constants": float32 [...],        # tables (Color Ramp, curves, object matrices)
     "attributes": ["$uv", ...],        # mesh attributes read
     "images": [image dicts]}           # images read (export/images.py)
"""

import math

import numpy as np

from .scene_data import Warnings

FLOAT, VECTOR, COLOR, SHADER = "VALUE", "VECTOR", "RGBA", "SHADER"
NUMERIC = {"VALUE", "INT", "BOOLEAN"}
WIDTH = {FLOAT: 1, VECTOR: 3}
# Guards against runaway recursion in a malformed graph.
MAX_NODE_DEPTH = 256


def slot_kind(socket_type):
    """FLOAT or VECTOR: how many slots a socket's value takes (colours are 3, as in Cycles)."""
    return FLOAT if socket_type in NUMERIC else VECTOR


class Linked:
    """A value that comes from the program: its slot, kind (FLOAT or VECTOR) and socket type
    (RGBA or VECTOR for vectors: a colour becomes a float by its luminance, a vector by its
    average, as in Cycles)."""

    def __init__(self, slot, kind, socket_type=None):
        self.slot = slot
        self.kind = kind
        self.socket_type = socket_type or kind

    def __repr__(self):
        return f"Linked({self.slot}, {self.kind})"


class ProgramBuilder:
    """Accumulates the program: slots, instructions, tables, attributes and images."""

    def __init__(self):
        self.ops = []
        self._op_index = {}
        self.code = []
        self.stack = []
        self.constants = []
        self.attributes = []
        self.images = []
        self._image_keys = {}
        self._constant_slots = {}

    def allocate(self, values):
        slot = len(self.stack)
        self.stack.extend(float(v) for v in values)
        return slot

    def constant(self, values):
        """A slot holding constant values, shared with other uses of the same values."""
        key = tuple(float(v) for v in values)
        if key not in self._constant_slots:
            self._constant_slots[key] = self.allocate(key)
        return self._constant_slots[key]

    def emit(self, op, *args):
        if op not in self._op_index:
            self._op_index[op] = len(self.ops)
            self.ops.append(op)
        self.code += [self._op_index[op], len(args), *(int(a) for a in args)]

    def table(self, values):
        """(offset, count) of read-only values in the constants."""
        offset = len(self.constants)
        self.constants.extend(float(v) for v in values)
        return offset, len(values)

    def attribute(self, name):
        if name not in self.attributes:
            self.attributes.append(name)
        return self.attributes.index(name)

    def image(self, desc, key):
        if key not in self._image_keys:
            self._image_keys[key] = len(self.images)
            self.images.append(desc)
        return self._image_keys[key]

    @property
    def empty(self):
        return not self.code

    def program(self):
        return {
            "ops": list(self.ops),
            "code": np.asarray(self.code, dtype=np.int32),
            "stack": np.asarray(self.stack, dtype=np.float32),
            "constants": np.asarray(self.constants, dtype=np.float32),
            "attributes": list(self.attributes),
            "images": list(self.images),
        }


def _components(value):
    if value is None:
        return [0.0]
    if isinstance(value, (int, float, bool)):
        return [float(value)]
    return [float(v) for v in value]


def _finite(values):
    return [v if math.isfinite(v) else 0.0 for v in values]


def constant_values(value, kind):
    """A socket's own value as FLOAT (1 value; a colour's luminance as Cycles converts) or
    VECTOR (3 values; a float repeated)."""
    values = _finite(_components(value))
    if kind == FLOAT:
        if len(values) >= 3:
            return [0.2126729 * values[0] + 0.7151522 * values[1] + 0.0721750 * values[2]]
        return values[:1]
    return values[:3] if len(values) >= 3 else [values[0]] * 3


class NodeCompiler:
    """Compiles node outputs of one plain graph into a ProgramBuilder, once per node (and per
    evaluation offset: a Bump's Height and an image's Vector are compiled three times, at the
    point and displaced by dP.dx and dP.dy, as Cycles does for bump)."""

    def __init__(self, graph, builder=None, warn=None, node_table=None):
        from .node_ops import NODE_COMPILERS, implicit_link
        self.nodes = graph.get("nodes", {})
        self.builder = builder or ProgramBuilder()
        self.warnings = Warnings() if warn is None else None
        self._warn = warn or self.warnings.add
        self.table = NODE_COMPILERS if node_table is None else node_table
        self.implicit_link = implicit_link
        self.offset = 0           # the offset the instructions being compiled evaluate at
        self._runtime_offset = 0  # the offset the program is at after the last instruction
        self._compiled = {}       # (node, offset) -> {output id: Linked}
        self.uv_slots = {}        # (UV map name, offset) -> slot (node_ops.uv_slot)
        self._visiting = []
        self._used_outputs = self._linked_outputs()

    def warn(self, text):
        self._warn(text)

    def describe(self, node):
        kind = self.nodes[node].get("kind") or self.nodes[node]["type"]
        return f"'{node}'" if kind == node else f"'{node}' ({kind})"

    def _linked_outputs(self):
        used = set()
        for node in self.nodes.values():
            for socket in node.get("inputs", {}).values():
                link = socket.get("link")
                if link is not None:
                    used.add((link["node"], link["socket"]))
        return used

    def output_used(self, node, output_id):
        return (node, output_id) in self._used_outputs

    def emit(self, op, *args):
        if self._runtime_offset != self.offset:
            self.builder.emit("set_offset", self.offset)
            self._runtime_offset = self.offset
        self.builder.emit(op, *args)

    def finish(self):
        """Returns the program to offset 0 (the bindings read values computed at the point)."""
        if self._runtime_offset != 0:
            self.builder.emit("set_offset", 0)
            self._runtime_offset = 0

    def at_offset(self, offset, compile_fn):
        saved = self.offset
        self.offset = offset
        try:
            return compile_fn()
        finally:
            self.offset = saved

    def output_type(self, node, output_id):
        return self.nodes[node].get("output_types", {}).get(output_id, FLOAT)

    def node_outputs(self, node):
        """{output id: Linked} of a node, compiling it on first use; None when Morpho cannot
        evaluate it (the caller falls back to its input's own value)."""
        key = (node, self.offset)
        if key in self._compiled:
            return self._compiled[key]
        if node in self._visiting:
            chain = " -> ".join(f"'{n}'" for n in self._visiting[self._visiting.index(node):] + [node])
            self.warn(f"the node links form a cycle ({chain}); the input that closes it uses its own value")
            return None
        if len(self._visiting) > MAX_NODE_DEPTH:
            self.warn(f"node {self.describe(node)}: the node tree is nested too deeply; it is ignored")
            return None
        compile_node = self.table.get(self.nodes[node]["type"])
        if compile_node is None:
            return None
        from .node_ops import NodeContext
        self._visiting.append(node)
        try:
            context = NodeContext(self, node)
            compile_node(context)
            outputs = context.outputs
        finally:
            self._visiting.pop()
        self._compiled[key] = outputs
        return outputs

    def convert(self, value, kind):
        """A Linked of another kind through Cycles' implicit conversions."""
        if value.kind == kind:
            return value
        slot = self.builder.allocate([0.0] * WIDTH[kind])
        if kind == FLOAT:
            op = "float_from_color" if value.socket_type == COLOR else "float_from_vector"
            self.emit(op, value.slot, slot)
        else:
            self.emit("vector_from_float", value.slot, slot)
        return Linked(slot, kind)

    def input(self, node, input_id, kind, implicit=True):
        """Linked of a node's input as `kind` (FLOAT or VECTOR): its link compiled, an implicit
        default link (texture coordinates, normals), or its own value as a constant slot."""
        socket = self.nodes[node]["inputs"].get(input_id)
        if socket is not None and socket.get("link") is not None:
            linked = self.linked_input(node, input_id, socket)
            if linked is not None:
                return self.convert(linked, kind)
        if implicit and (socket is None or socket.get("link") is None):
            default = self.implicit_link(self, node, input_id)
            if default is not None:
                return self.convert(default, kind)
        value = None if socket is None else socket.get("value")
        return Linked(self.builder.constant(constant_values(value, kind)), kind)

    def linked_input(self, node, input_id, socket):
        """The Linked a link provides, or None (with a warning) when it cannot be evaluated."""
        link = socket["link"]
        source = self.nodes.get(link["node"])
        name = socket.get("name", input_id)
        where = f"input '{name}' of node {self.describe(node)}"
        if source is None:
            return None
        source_type = self.output_type(link["node"], link["socket"])
        if source_type == SHADER:
            self.warn(f"{where} is linked to the shader output of {self.describe(link['node'])}; "
                      "a shader is not a value: using the input's own value")
            return None
        outputs = self.node_outputs(link["node"])
        if outputs is None:
            if link["node"] not in self._visiting:
                self.warn(f"{where} is linked to {self.describe(link['node'])}, which Morpho does not "
                          "evaluate yet; using the input's own value")
            return None
        value = outputs.get(link["socket"])
        if value is None:
            self.warn(f"{where} is linked to output '{link['socket']}' of {self.describe(link['node'])}, "
                      "which Morpho does not evaluate yet; using the input's own value")
        return value

    def is_constant_input(self, node, input_id):
        """True when the input is unlinked (or linked to Value/RGB nodes only through nothing
        else): callers keep today's constant paths for such inputs."""
        socket = self.nodes[node]["inputs"].get(input_id)
        return socket is None or socket.get("link") is None
