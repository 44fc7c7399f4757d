"""export/blender_nodes.py on stand-ins for bpy's node trees (no Blender): node groups expanded
(nested, unlinked sockets as constants), reroutes followed, muted nodes passed through, links of
hidden sockets dropped, cyclic and empty groups left out with a warning naming them. The graphs
are then compiled and run in the core, so the values are checked end to end."""
import pathlib
import sys

import numpy as np
import pytest

import morpho_core

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import materials  # noqa: E402
from morpho.export.blender_nodes import graph_from_node_tree  # noqa: E402


class Socket:
    def __init__(self, identifier, kind="VALUE", value=0.0, enabled=True):
        self.identifier = self.name = identifier
        self.type = kind
        self.default_value = value
        self.enabled = enabled


class Node:
    def __init__(self, name, node_type, inputs=(), outputs=(), **props):
        self.name = name
        self.type = node_type
        self.bl_idname = node_type
        self.bl_label = node_type.title()
        self.inputs = list(inputs)
        self.outputs = list(outputs)
        self.mute = False
        self.internal_links = []
        self.is_active_output = True
        for key, value in props.items():
            setattr(self, key, value)

    def input(self, identifier):
        return next(s for s in self.inputs if s.identifier == identifier)

    def output(self, identifier):
        return next(s for s in self.outputs if s.identifier == identifier)


class Link:
    def __init__(self, from_node, from_socket, to_node, to_socket):
        self.from_node, self.from_socket, self.to_node, self.to_socket = from_node, from_socket, to_node, to_socket
        self.is_muted = False
        self.is_valid = True


class Tree:
    def __init__(self, name, nodes, links):
        self.name, self.nodes = name, nodes
        self.links = [Link(a, a.output(sa), b, b.input(sb)) for a, sa, b, sb in links]

    def get_output_node(self, _target):
        return next((n for n in self.nodes if n.type == "OUTPUT_MATERIAL"), None)


def math_node(name, operation, a=0.0, b=0.0):
    return Node(name, "MATH", [Socket("Value", value=a), Socket("Value_001", value=b), Socket("Value_002")],
                [Socket("Value")], operation=operation, use_clamp=False)


def value_node(name, value):
    return Node(name, "VALUE", [], [Socket("Value", value=value)])


def material_tree(source, socket, extra_nodes, extra_links):
    emission = Node("Emission", "EMISSION", [Socket("Color", "RGBA", (1, 1, 1, 1)), Socket("Strength", value=1.0)],
                    [Socket("Emission", "SHADER", None)])
    output = Node("Material Output", "OUTPUT_MATERIAL", [Socket("Surface", "SHADER", None)], [])
    nodes = extra_nodes + [emission, output]
    links = extra_links + [(source, socket, emission, "Color"), (emission, "Emission", output, "Surface")]
    return Tree("Material", nodes, links)


def emitted(tree):
    """(colour the emission gets at one point, warnings) of a tree, through the core."""
    graph = graph_from_node_tree(tree)
    desc, warnings = materials.material_from_graph("Test", graph)
    element = desc["elements"][0]
    if "inputs" not in element:
        return element["color"], warnings
    p = np.float32([[0.1, 0.2, 0.3]])
    n = np.float32([[0, 0, 1]])
    return list(morpho_core.run_shader_program(desc["program"], [(element["inputs"]["color"], 3)], p, n, n)[0]), warnings


def square_group(name="Square"):
    """A group squaring its input; a second output left unlinked (value 0.7)."""
    gin = Node("Group Input", "GROUP_INPUT", [], [Socket("Input_0")])
    gout = Node("Group Output", "GROUP_OUTPUT", [Socket("Output_0"), Socket("Output_1", value=0.7)], [])
    power = math_node("Power", "POWER", b=2.0)
    return Tree(name, [gin, gout, power], [(gin, "Input_0", power, "Value"), (power, "Value", gout, "Output_0")])


def group_node(name, tree, input_value=0.0):
    return Node(name, "GROUP", [Socket("Input_0", value=input_value)], [Socket("Output_0"), Socket("Output_1")],
                node_tree=tree)


def test_reroutes_and_muted_nodes_are_followed():
    value = value_node("Value", 0.4)
    reroute = Node("Reroute", "REROUTE", [Socket("Input", "RGBA")], [Socket("Output", "RGBA")])
    muted = math_node("Muted", "SINE")
    muted.mute = True
    muted.internal_links = [Link(muted, muted.input("Value"), muted, muted.output("Value"))]
    double = math_node("Double", "MULTIPLY", b=2.0)
    tree = material_tree(double, "Value", [value, reroute, muted, double],
                         [(value, "Value", reroute, "Input"), (reroute, "Output", muted, "Value"),
                          (muted, "Value", double, "Value")])
    color, warnings = emitted(tree)
    assert warnings == [] and color == pytest.approx([0.8] * 3)
    assert "Reroute" not in graph_from_node_tree(tree)["nodes"]


def test_node_groups_are_expanded_with_their_defaults():
    outer_value = value_node("Value", 0.5)
    group = group_node("Group", square_group())
    add = math_node("Add", "ADD")
    tree = material_tree(add, "Value", [outer_value, group, add],
                         [(outer_value, "Value", group, "Input_0"), (group, "Output_0", add, "Value"),
                          (group, "Output_1", add, "Value_001")])
    graph = graph_from_node_tree(tree)
    assert "Group/Power" in graph["nodes"]
    color, warnings = emitted(tree)
    assert warnings == [] and color == pytest.approx([0.25 + 0.7] * 3)


def test_nested_groups_and_unlinked_group_inputs():
    inner = group_node("Inner", square_group(), input_value=0.0)
    gin = Node("Group Input", "GROUP_INPUT", [], [Socket("Input_0")])
    gout = Node("Group Output", "GROUP_OUTPUT", [Socket("Output_0"), Socket("Output_1")], [])
    outer_tree = Tree("Outer", [gin, gout, inner], [(gin, "Input_0", inner, "Input_0"), (inner, "Output_0", gout, "Output_0")])
    outer = group_node("Outer", outer_tree, input_value=0.3)  # unlinked: its own 0.3 enters
    tree = material_tree(outer, "Output_0", [outer], [])
    assert "Outer/Inner/Power" in graph_from_node_tree(tree)["nodes"]
    color, _ = emitted(tree)
    assert color == pytest.approx([0.09] * 3)


def test_cyclic_and_empty_groups_warn_naming_the_group_node():
    looping = Tree("Loop", [], [])
    inside = group_node("Again", looping)
    gout = Node("Group Output", "GROUP_OUTPUT", [Socket("Output_0")], [])
    looping.nodes += [inside, gout]
    looping.links = [Link(inside, inside.output("Output_0"), gout, gout.input("Output_0"))]
    cyclic = group_node("Cyclic", looping)
    tree = material_tree(cyclic, "Output_0", [cyclic], [])
    color, warnings = emitted(tree)
    assert any("'Cyclic/Again'" in w and "cycle" in w for w in warnings), warnings
    assert color == pytest.approx([1.0] * 3)  # the emission's own colour
    empty = group_node("Empty", None)
    color, warnings = emitted(material_tree(empty, "Output_0", [empty], []))
    assert any("'Empty'" in w and "no node group" in w for w in warnings), warnings


def test_links_of_hidden_sockets_are_dropped_as_cycles_does():
    value = value_node("Value", 0.4)
    hidden = Socket("Value", value=0.2)
    value.outputs = [hidden]
    hidden.enabled = False
    tree = material_tree(value, "Value", [value], [])
    color, _ = emitted(tree)
    assert color == pytest.approx([1.0] * 3)
