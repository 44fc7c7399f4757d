"""A bpy shader node tree -> the plain graph of export/shader_graph.py.

Only nodes reachable from the active output are read. Node groups are expanded in place (inner
nodes are named "<group node>/<inner node>"), reroutes are followed, muted nodes pass through
their internal links (as Blender evaluates them), muted or invalid links, and links from or to
sockets the node hides for its mode, are dropped. An
unlinked Group Output or Group Input socket becomes a constant node holding its value, as Cycles
inlines it. Cyclic or empty node groups are left out with a warning naming the group node.

Morpho's own nodes (nodes/) have Node.type 'CUSTOM': their type in the graph is their bl_idname
and their properties are all their registered properties, as plain data (blender_props.py).
Blender's nodes carry the properties their compilers read (export/node_ops.py), Color Ramps and
curves baked with Blender's own evaluation, images as plain dicts (export/images.py).
"""

from . import images
from .blender_props import plain_from_rna

# Node properties the converters and node compilers read, where the node has them.
_COMMON_PROPERTIES = ("distribution", "subsurface_method")
_PROPERTIES = {
    "MATH": ("operation", "use_clamp"),
    "VECT_MATH": ("operation",),
    "MIX_RGB": ("blend_type", "use_clamp"),
    "MIX": ("data_type", "blend_type", "clamp_factor", "clamp_result", "factor_mode"),
    "MAP_RANGE": ("data_type", "interpolation_type", "clamp"),
    "CLAMP": ("clamp_type",),
    "SEPARATE_COLOR": ("mode",),
    "COMBINE_COLOR": ("mode",),
    "MAPPING": ("vector_type",),
    "TEX_COORD": ("from_instancer",),
    "UVMAP": ("uv_map", "from_instancer"),
    "VERTEX_COLOR": ("layer_name",),
    "ATTRIBUTE": ("attribute_type", "attribute_name"),
    "NORMAL_MAP": ("space", "uv_map"),
    "BUMP": ("invert",),
    "TANGENT": ("direction_type", "axis", "uv_map"),
    "TEX_IMAGE": ("interpolation", "projection", "projection_blend", "extension"),
    "TEX_ENVIRONMENT": ("interpolation", "projection"),
    "TEX_NOISE": ("noise_dimensions",),
    "TEX_VORONOI": ("voronoi_dimensions", "feature", "distance"),
    "TEX_GRADIENT": ("gradient_type",),
}

# Socket types whose default_value is a number or a short tuple we copy.
_VALUE_TYPES = {"VALUE", "INT", "BOOLEAN", "RGBA", "VECTOR"}
# Cycles' RAMP_TABLE_SIZE (intern/cycles/kernel/types.h): tables of 256 + 1 entries.
_RAMP_SIZE = 256


def _value(socket):
    if socket.type not in _VALUE_TYPES or not hasattr(socket, "default_value"):
        return None
    value = socket.default_value
    return float(value) if isinstance(value, (int, float, bool)) else tuple(float(v) for v in value)


def _color_ramp(ramp):
    """Cycles' colorramp_to_array: ColorRamp.evaluate at i / 256, plus the stops."""
    table = []
    for i in range(_RAMP_SIZE + 1):
        table += [float(v) for v in ramp.evaluate(i / _RAMP_SIZE)]
    return {"interpolation": ramp.interpolation, "color_mode": ramp.color_mode, "table": table,
            "elements": [(float(e.position), tuple(float(c) for c in e.color)) for e in ramp.elements]}


def _curve_mapping(mapping, curves, rgb):
    """Cycles' curvemapping_color_to_array / curvemapping_float_to_array: the curves evaluated at
    256 + 1 points over the range of their control points; RGB Curves apply the combined curve
    (curves[3]) first."""
    mapping.initialize()
    maps = [mapping.curves[i] for i in range(curves)]
    min_x = min(float(m.points[0].location[0]) for m in maps)
    max_x = max(float(m.points[len(m.points) - 1].location[0]) for m in maps)
    table = []
    for i in range(_RAMP_SIZE + 1):
        t = min_x + i / _RAMP_SIZE * (max_x - min_x)
        if curves == 1:
            table.append(float(mapping.evaluate(maps[0], t)))
            continue
        x = mapping.evaluate(mapping.curves[3], t) if rgb else t
        table += [float(mapping.evaluate(maps[c], x)) for c in range(3)]
    return {"table": table, "min_x": min_x, "max_x": max_x, "extrapolate": mapping.extend == "EXTRAPOLATED"}


def _special_properties(node, base_dir):
    if node.type == "VALTORGB":
        return {"color_ramp": _color_ramp(node.color_ramp)}
    if node.type == "CURVE_RGB":
        return {"mapping": _curve_mapping(node.mapping, 4, True)}
    if node.type == "CURVE_VEC":
        return {"mapping": _curve_mapping(node.mapping, 3, False)}
    if node.type == "CURVE_FLOAT":
        return {"mapping": _curve_mapping(node.mapping, 1, False)}
    if node.type in ("TEX_IMAGE", "TEX_ENVIRONMENT"):
        return {"image": images.image_desc(node.image, base_dir) if node.image is not None else None}
    if node.type == "TEX_COORD" and node.object is not None:
        inverse = node.object.matrix_world.inverted()
        return {"object_matrix": [float(inverse[r][c]) for r in range(3) for c in range(4)]}
    return {}


class _Level:
    """One node tree on the way down into node groups."""

    def __init__(self, tree, prefix, group_node=None, parent=None):
        self.tree = tree
        self.prefix = prefix
        self.group_node = group_node
        self.parent = parent
        self.links = {}
        for link in tree.links:
            # Links from or to sockets a node hides for its mode are ignored, as Cycles does.
            if link.is_muted or not link.is_valid or not link.from_socket.enabled or not link.to_socket.enabled:
                continue
            self.links[(link.to_node.name, link.to_socket.identifier)] = (link.from_node, link.from_socket)

    def trees(self):
        level = self
        while level is not None:
            yield level.tree
            level = level.parent


class _Reader:
    def __init__(self, base_dir):
        self.base_dir = base_dir
        self.nodes = {}
        self.pending = []
        self.warnings = []

    def constant(self, level, where, socket):
        """A node holding a socket's own value, standing for an unlinked group socket."""
        name = f"{level.prefix}{where}:{socket.identifier}"
        if name not in self.nodes:
            self.nodes[name] = {"type": "CONSTANT", "kind": "Group socket", "inputs": {},
                                "outputs": {"Value": _value(socket)}, "output_types": {"Value": socket.type},
                                "properties": {}}
        return name, "Value"

    def source(self, level, node, socket, depth=0):
        """(flat node name, output identifier) that provides `socket` of `node` (an output
        socket), following reroutes, muted nodes and group boundaries; None when nothing does."""
        while depth < 256:
            depth += 1
            if node.type == "REROUTE":
                source = level.links.get((node.name, node.inputs[0].identifier))
            elif node.mute:
                through = next((l.from_socket for l in node.internal_links if l.to_socket == socket), None)
                source = None if through is None else level.links.get((node.name, through.identifier))
            elif node.type == "GROUP":
                return self.group_output(level, node, socket, depth)
            elif node.type == "GROUP_INPUT":
                return self.group_input(level, socket, depth)
            else:
                self.pending.append((level, node))
                return level.prefix + node.name, socket.identifier
            if source is None:
                return None
            node, socket = source
        return None

    def group_output(self, level, node, socket, depth):
        tree = node.node_tree
        if tree is None:
            self.warn(level, node, "has no node group; its outputs are left out")
            return None
        if any(t == tree for t in level.trees()):
            self.warn(level, node, f"uses node group '{tree.name}' inside itself (a cycle); it is left out")
            return None
        inner = _Level(tree, f"{level.prefix}{node.name}/", node, level)
        output = next((n for n in tree.nodes if n.type == "GROUP_OUTPUT" and n.is_active_output), None)
        output = output or next((n for n in tree.nodes if n.type == "GROUP_OUTPUT"), None)
        if output is None:
            self.warn(level, node, f"node group '{tree.name}' has no Group Output; its outputs are left out")
            return None
        target = next((s for s in output.inputs if s.identifier == socket.identifier), None)
        if target is None:
            return None
        source = inner.links.get((output.name, target.identifier))
        if source is None:
            return self.constant(inner, output.name, target)
        return self.source(inner, *source, depth)

    def group_input(self, level, socket, depth):
        group_node = level.group_node
        if group_node is None:
            return None
        parent = level.parent
        target = next((s for s in group_node.inputs if s.identifier == socket.identifier), None)
        if target is None:
            return None
        source = parent.links.get((group_node.name, target.identifier))
        if source is None:
            return self.constant(parent, group_node.name, target)
        return self.source(parent, *source, depth)

    def warn(self, level, node, text):
        self.warnings.append(f"node group '{level.prefix}{node.name}' {text}")

    def read_node(self, level, node):
        inputs = {}
        for socket in node.inputs:
            if not socket.enabled:
                continue
            entry = {"name": socket.name, "value": _value(socket), "type": socket.type}
            source = level.links.get((node.name, socket.identifier))
            if source is not None:
                resolved = self.source(level, *source)
                if resolved is not None:
                    entry["link"] = {"node": resolved[0], "socket": resolved[1]}
            inputs[socket.identifier] = entry
        custom = node.type == "CUSTOM"
        if custom:
            properties = plain_from_rna(node)
        else:
            keys = _COMMON_PROPERTIES + _PROPERTIES.get(node.type, ())
            properties = {key: getattr(node, key) for key in keys if hasattr(node, key)}
            properties.update(_special_properties(node, self.base_dir))
        return {
            "type": node.bl_idname if custom else node.type,
            "kind": node.bl_label,
            "inputs": inputs,
            "outputs": {s.identifier: _value(s) for s in node.outputs},
            "output_types": {s.identifier: s.type for s in node.outputs},
            "properties": properties,
        }


def graph_from_node_tree(tree, base_dir=None):
    """The plain graph of a material, world or light node tree, from its active output for
    Cycles (or for all engines): Morpho renders what Cycles renders. `base_dir`: the folder of
    the .blend file, for '//' paths in node settings."""
    output = tree.get_output_node("CYCLES") if tree is not None else None
    if output is None:
        return {"output": None, "nodes": {}, "base_dir": base_dir}
    reader = _Reader(base_dir)
    top = _Level(tree, "")
    reader.pending.append((top, output))
    while reader.pending:
        level, node = reader.pending.pop()
        name = level.prefix + node.name
        if name not in reader.nodes:
            reader.nodes[name] = reader.read_node(level, node)
    graph = {"output": output.name, "nodes": reader.nodes, "base_dir": base_dir}
    if reader.warnings:
        graph["warnings"] = reader.warnings
    return graph
