"""Inside Blender: node parity cases of the value and colour nodes (Math, Vector Math, Mix, Map
Range, Clamp, colour adjustments, Color Ramp, curves, separate/combine, Mapping, Blackbody,
Wavelength, constants, node groups); each builder takes a node_parity_tree.Tree and returns the
socket shown as Emission."""

import bpy


def math_case(operation):
    def build(t):
        x, y, _ = t.xyz()
        return t.math(operation, t.ramp(x, 6.0, -3.0), t.ramp(y, 4.0, -1.8), 0.35)
    return build


def vector_math_case(operation):
    def build(t):
        x, y, _ = t.xyz()
        a = t.vec(t.ramp(x, 4.03, -2.01), t.ramp(y, 3.07, -1.013), 0.713)
        b = t.vec(t.ramp(y, 2.11, -0.537), 0.613, t.ramp(x, -3.03, 1.417))
        c = t.vec(0.517, t.ramp(x, 1.03, 0.213), -0.317)
        node = t.node("ShaderNodeVectorMath", {0: a, 1: b, 2: c, 3: 1.3}, operation=operation)
        value_ops = {"DOT_PRODUCT", "DISTANCE", "LENGTH"}
        return node.outputs["Value" if operation in value_ops else "Vector"]
    return build


def mix_case(blend, clamp=False, legacy=True):
    def build(t):
        x, y, _ = t.xyz()
        a = t.color(t.ramp(x, 0.9, 0.05), 0.4, t.ramp(y, 0.7, 0.2))
        b = t.color(t.ramp(y, 1.2, 0.0), t.ramp(x, -0.8, 0.9), 0.55)
        fac = t.ramp(x, 1.4, -0.2)
        if legacy:
            return t.node("ShaderNodeMixRGB", {"Fac": fac, "Color1": a, "Color2": b}, blend_type=blend,
                          use_clamp=clamp).outputs[0]
        node = t.node("ShaderNodeMix", data_type="RGBA", blend_type=blend, clamp_factor=True, clamp_result=clamp)
        t.links.new(fac, t.socket(node, "Factor_Float"))
        t.links.new(a, t.socket(node, "A_Color"))
        t.links.new(b, t.socket(node, "B_Color"))
        return t.socket(node, "Result_Color", True)
    return build


def mix_float_vector(data_type, factor_mode="UNIFORM"):
    def build(t):
        x, y, _ = t.xyz()
        node = t.node("ShaderNodeMix", data_type=data_type, factor_mode=factor_mode, clamp_factor=False)
        if data_type == "FLOAT":
            t.links.new(t.ramp(x, 1.2, -0.1), t.socket(node, "Factor_Float"))
            t.links.new(t.ramp(y, 2.0, 0.1), t.socket(node, "A_Float"))
            t.socket(node, "B_Float").default_value = 0.3
            return t.socket(node, "Result_Float", True)
        factor = t.socket(node, "Factor_Vector" if factor_mode == "NON_UNIFORM" else "Factor_Float")
        t.links.new(t.vec(x, y, 0.5) if factor_mode == "NON_UNIFORM" else x, factor)
        t.links.new(t.vec(y, 0.2, x), t.socket(node, "A_Vector"))
        t.socket(node, "B_Vector").default_value = (0.9, 0.1, 0.6)
        return t.socket(node, "Result_Vector", True)
    return build


def map_range_case(interpolation, vector=False, clamp=True):
    def build(t):
        x, y, _ = t.xyz()
        if vector:
            node = t.node("ShaderNodeMapRange", data_type="FLOAT_VECTOR", interpolation_type=interpolation, clamp=clamp)
            t.links.new(t.vec(x, y, t.math("MULTIPLY", x, y)), node.inputs["Vector"])
            t.socket(node, "From_Min_FLOAT3").default_value = (0.1, 0.2, 0.0)
            t.socket(node, "From_Max_FLOAT3").default_value = (0.8, 0.7, 0.5)
            t.socket(node, "To_Min_FLOAT3").default_value = (0.2, 1.0, 0.0)
            t.socket(node, "To_Max_FLOAT3").default_value = (1.0, 0.1, 2.0)
            t.socket(node, "Steps_FLOAT3").default_value = (4.0, 3.0, 5.0)
            return node.outputs["Vector"]
        node = t.node("ShaderNodeMapRange", {"Value": t.ramp(x, 1.4, -0.2), "From Min": 0.1, "From Max": 0.9,
                                             "To Min": 0.2, "To Max": 1.3, "Steps": 5.0},
                      interpolation_type=interpolation, clamp=clamp)
        return node.outputs["Result"]
    return build


def clamp_case(clamp_type, low=0.8, high=0.25):
    def build(t):
        x, _, _ = t.xyz()
        return t.node("ShaderNodeClamp", {"Value": t.ramp(x, 1.6, -0.3), "Min": low, "Max": high},
                      clamp_type=clamp_type).outputs[0]
    return build


def color_node(kind, **inputs):
    def build(t):
        node = t.node(kind)
        x, y, _ = t.xyz()
        values = {"x": x, "y": y}
        for key, value in inputs.items():
            if value == "color":
                t.links.new(t.colorful(), node.inputs[key])
            elif isinstance(value, str):
                t.links.new(values[value], node.inputs[key])
            else:
                node.inputs[key].default_value = value
        return node.outputs[0]
    return build


def hsv_case(t):
    x, y, _ = t.xyz()
    return t.node("ShaderNodeHueSaturation", {"Hue": t.ramp(x, 0.8, 0.1), "Saturation": t.ramp(y, 1.5, 0.2),
                                             "Value": 1.2, "Fac": 0.9, "Color": t.colorful()}).outputs[0]


def ramp_case(interpolation, color_mode="RGB"):
    def build(t):
        x, _, _ = t.xyz()
        node = t.node("ShaderNodeValToRGB", {"Fac": t.ramp(x, 1.2, -0.1)})
        ramp = node.color_ramp
        ramp.interpolation = interpolation
        ramp.color_mode = color_mode
        ramp.elements[0].position, ramp.elements[0].color = 0.15, (0.9, 0.1, 0.2, 1.0)
        ramp.elements[1].position, ramp.elements[1].color = 0.85, (0.1, 0.3, 1.0, 0.4)
        middle = ramp.elements.new(0.45)
        middle.color = (0.2, 0.95, 0.3, 0.8)
        return node.outputs["Color"]
    return build


def ramp_alpha(t):
    x, _, _ = t.xyz()
    node = t.node("ShaderNodeValToRGB", {"Fac": x})
    node.color_ramp.elements[1].color = (1.0, 1.0, 1.0, 0.25)
    return node.outputs["Alpha"]


def curves_case(kind):
    def build(t):
        x, y, _ = t.xyz()
        if kind == "ShaderNodeFloatCurve":
            node = t.node(kind, {"Value": t.ramp(x, 1.3, -0.15), "Factor": 0.9})
        elif kind == "ShaderNodeVectorCurve":
            node = t.node(kind, {"Vector": t.signed_vector(), "Fac": 1.0})
        else:
            node = t.node(kind, {"Color": t.colorful(), "Fac": 0.85})
        mapping = node.mapping
        for index, curve in enumerate(mapping.curves):
            curve.points.new(0.35, 0.55 + 0.1 * index)
            curve.points[0].location = (0.0, 0.1 * index)
        mapping.update()
        return node.outputs[0]
    return build


def separate_case(kind, output, mode=None):
    def build(t):
        node = t.node(kind)
        if mode:
            node.mode = mode
        t.links.new(t.colorful(), node.inputs[0])
        return node.outputs[output]
    return build


def combine_case(kind, mode=None):
    def build(t):
        node = t.node(kind)
        if mode:
            node.mode = mode
        x, y, _ = t.xyz()
        t.links.new(t.ramp(x, 0.9, 0.05), node.inputs[0])
        t.links.new(t.ramp(y, 0.8, 0.1), node.inputs[1])
        node.inputs[2].default_value = 0.7
        return node.outputs[0]
    return build


def mapping_case(vector_type):
    def build(t):
        node = t.node("ShaderNodeMapping", {"Vector": t.signed_vector(), "Location": (0.3, -0.2, 0.1),
                                           "Rotation": (0.4, -0.3, 0.9), "Scale": (1.5, 0.7, 1.2)},
                      vector_type=vector_type)
        return t.absolute(node.outputs[0])
    return build


def blackbody_case(t):
    x, _, _ = t.xyz()
    return t.node("ShaderNodeBlackbody", {"Temperature": t.ramp(x, 11000.0, 600.0)}).outputs[0]


def wavelength_case(t):
    x, _, _ = t.xyz()
    return t.node("ShaderNodeWavelength", {"Wavelength": t.ramp(x, 430.0, 370.0)}).outputs[0]


def value_case(t):
    node = t.node("ShaderNodeValue")
    node.outputs[0].default_value = 0.37
    return node.outputs[0]


def rgb_case(t):
    node = t.node("ShaderNodeRGB")
    node.outputs[0].default_value = (0.2, 0.55, 0.9, 1.0)
    return node.outputs[0]


def group_case(t):
    """A node group (with a nested group and an unlinked group socket), a reroute and a muted node."""
    inner = bpy.data.node_groups.get("ParityInner") or _inner_group()
    outer = bpy.data.node_groups.new("ParityOuter", "ShaderNodeTree")
    outer.inputs.new("NodeSocketFloat", "X")
    outer.inputs.new("NodeSocketFloat", "Unlinked").default_value = 0.25
    outer.outputs.new("NodeSocketColor", "Color")
    gin, gout = outer.nodes.new("NodeGroupInput"), outer.nodes.new("NodeGroupOutput")
    nested = outer.nodes.new("ShaderNodeGroup")
    nested.node_tree = inner
    outer.links.new(gin.outputs["X"], nested.inputs[0])
    add = outer.nodes.new("ShaderNodeMath")
    add.operation = "ADD"
    outer.links.new(nested.outputs[0], add.inputs[0])
    outer.links.new(gin.outputs["Unlinked"], add.inputs[1])
    muted = outer.nodes.new("ShaderNodeInvert")
    muted.mute = True
    outer.links.new(add.outputs[0], muted.inputs["Color"])
    reroute = outer.nodes.new("NodeReroute")
    outer.links.new(muted.outputs[0], reroute.inputs[0])
    outer.links.new(reroute.outputs[0], gout.inputs["Color"])
    x, _, _ = t.xyz()
    node = t.node("ShaderNodeGroup")
    node.node_tree = outer
    t.links.new(x, node.inputs["X"])
    return node.outputs["Color"]


def _inner_group():
    inner = bpy.data.node_groups.new("ParityInner", "ShaderNodeTree")
    inner.inputs.new("NodeSocketFloat", "In")
    inner.outputs.new("NodeSocketFloat", "Out")
    gin, gout = inner.nodes.new("NodeGroupInput"), inner.nodes.new("NodeGroupOutput")
    square = inner.nodes.new("ShaderNodeMath")
    square.operation = "POWER"
    square.inputs[1].default_value = 2.0
    inner.links.new(gin.outputs[0], square.inputs[0])
    inner.links.new(square.outputs[0], gout.inputs[0])
    return inner


MATH_OPS = ("ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT",
            "INVERSE_SQRT", "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN", "SIGN",
            "COMPARE", "SMOOTH_MIN", "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT", "MODULO", "WRAP",
            "SNAP", "PINGPONG", "SINE", "COSINE", "TANGENT", "ARCSINE", "ARCCOSINE", "ARCTANGENT", "ARCTAN2",
            "SINH", "COSH", "TANH", "RADIANS", "DEGREES")
VECTOR_OPS = ("ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "CROSS_PRODUCT", "PROJECT", "REFLECT",
              "REFRACT", "FACEFORWARD", "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE", "NORMALIZE", "ABSOLUTE",
              "MINIMUM", "MAXIMUM", "FLOOR", "CEIL", "FRACTION", "MODULO", "WRAP", "SNAP", "SINE", "COSINE",
              "TANGENT")
BLEND_MODES = ("MIX", "DARKEN", "MULTIPLY", "BURN", "LIGHTEN", "SCREEN", "DODGE", "ADD", "OVERLAY", "SOFT_LIGHT",
               "LINEAR_LIGHT", "DIFFERENCE", "SUBTRACT", "DIVIDE", "HUE", "SATURATION", "COLOR", "VALUE")
