"""Inside Blender: node parity with Cycles. Every case is a small node tree feeding an Emission
shader on its own tile (a unit plane, or a smooth dome where normals matter), all tiles in one
scene seen from above by an orthographic camera, so each pixel is the node's value there. The
scene renders once with Cycles (16 samples inside a 0.01 px box: the pixel centre) and once with
Morpho (pixel centres), both as float EXR with the Standard view transform.

Coordinates that drive a case are snapped to pixel centres (floor(x * 24) + 0.5) / 24, so both
renderers evaluate the node at the same point whatever their sub-pixel sampling: Cycles' samples
stray up to a few hundredths of a pixel from the centre. Cases that read the shading point
themselves (coordinates, geometry, normals, attributes) are smooth at the pixel scale.

Writes <out>/cycles.npy, <out>/morpho.npy (row 0 = top) and results.json: the tile of every
case in pixels, the render errors and Morpho's warnings.

Usage: blender -b --factory-startup --python node_parity_cases.py -- <out_dir> [case ...]
"""

import math
import os
import sys

import bmesh
import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402

TILE_PIXELS = 24
COLUMNS = 16
CYCLES_SAMPLES = 64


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


def texcoord_case(output, negate=False):
    def build(t):
        vector = t.node("ShaderNodeTexCoord").outputs[output]
        if negate:
            vector = t.node("ShaderNodeVectorMath", {0: vector}, operation="SCALE").outputs[0]
            vector.node.inputs["Scale"].default_value = -1.0
        return vector
    return build


def geometry_case(output, negate=False):
    def build(t):
        socket = t.node("ShaderNodeNewGeometry").outputs[output]
        if negate:
            socket = t.node("ShaderNodeVectorMath", {0: socket, 3: -1.0}, operation="SCALE").outputs[0]
        return socket
    return build


def noise_case(dimensions, detail=2.0, distortion=0.0, roughness=0.5, output="Fac", scale=3.0, default_vector=False):
    def build(t):
        x, _, _ = t.xyz()
        inputs = {"Scale": scale, "Detail": detail, "Roughness": roughness, "Distortion": distortion,
                  "W": t.ramp(x, 2.0, 0.3)}
        if not default_vector:
            inputs["Vector"] = t.generated()
        node = t.node("ShaderNodeTexNoise", inputs, noise_dimensions=dimensions)
        return node.outputs[output]
    return build


def voronoi_case(feature, dimensions="3D", metric="EUCLIDEAN", output=None):
    def build(t):
        x, _, _ = t.xyz()
        node = t.node("ShaderNodeTexVoronoi", {"Vector": t.generated(), "Scale": 4.0, "W": t.ramp(x, 1.5, 0.2),
                                              "Randomness": 0.9, "Smoothness": 0.6, "Exponent": 1.5},
                      feature=feature, voronoi_dimensions=dimensions, distance=metric)
        return node.outputs[output or ("Radius" if feature == "N_SPHERE_RADIUS" else "Distance")]
    return build


def checker_case(t):
    return t.node("ShaderNodeTexChecker", {"Vector": t.generated(), "Scale": 3.3, "Color1": (0.9, 0.2, 0.1, 1.0),
                                          "Color2": (0.1, 0.3, 0.8, 1.0)}).outputs["Color"]


def gradient_case(gradient_type):
    def build(t):
        vector = t.signed_vector() if gradient_type in ("RADIAL", "SPHERICAL", "QUADRATIC_SPHERE") else t.generated()
        node = t.node("ShaderNodeTexGradient", gradient_type=gradient_type)
        scaled = t.node("ShaderNodeVectorMath", {0: vector, 3: 0.5}, operation="SCALE").outputs[0]
        t.links.new(scaled if gradient_type in ("RADIAL", "SPHERICAL", "QUADRATIC_SPHERE") else vector,
                    node.inputs["Vector"])
        return node.outputs["Fac"]
    return build


def image_case(image, interpolation="Linear", extension="REPEAT", output="Color", tiled=False):
    def build(t):
        vector = t.uv()
        if tiled:
            vector = t.node("ShaderNodeMapping", {"Vector": vector, "Scale": (2.2, 1.7, 1.0),
                                                 "Location": (-0.6, -0.35, 0.0)}).outputs[0]
        node = t.image(image, vector, interpolation=interpolation, extension=extension)
        return node.outputs[output]
    return build


def environment_case(t):
    x, y, _ = t.xyz()
    # Away from the poles, where the equirectangular map shrinks the image (Morpho filters there,
    # Cycles point-samples).
    direction = t.vec(t.ramp(x, 2.0, 0.3), t.ramp(y, 1.6, -0.8), 0.35)
    node = t.node("ShaderNodeTexEnvironment", {"Vector": direction})
    node.image = t.images["sky"]
    return node.outputs["Color"]


def attribute_case(kind, name, output):
    def build(t):
        if kind == "ATTRIBUTE":
            node = t.node("ShaderNodeAttribute", attribute_name=name)
        elif kind == "UVMAP":
            node = t.node("ShaderNodeUVMap", uv_map=name)
        else:
            node = t.node("ShaderNodeVertexColor", layer_name=name)
        return node.outputs[output]
    return build


def layer_weight_case(output, blend):
    def build(t):
        return t.node("ShaderNodeLayerWeight", {"Blend": blend}).outputs[output]
    return build


def fresnel_case(t):
    return t.node("ShaderNodeFresnel", {"IOR": 1.6}).outputs[0]


def normal_map_case(space):
    def build(t):
        x, y, _ = t.xyz()
        color = t.color(t.ramp(x, 0.5, 0.25), t.ramp(y, 0.4, 0.35), 0.85)
        node = t.node("ShaderNodeNormalMap", {"Color": color, "Strength": 0.8}, space=space)
        if space == "TANGENT":
            node.uv_map = "UVMap"
        return t.absolute(node.outputs[0])
    return build


def bump_case(invert):
    def build(t):
        x, y, _ = t.xyz(snap=False)  # Bump differentiates its height: no pixel snapping
        height = t.math("SINE", t.ramp(x, 4.0, 0.0))
        height = t.math("MULTIPLY_ADD", height, t.ramp(y, 0.8, 0.1), 0.2)
        node = t.node("ShaderNodeBump", {"Height": height, "Strength": 0.7, "Distance": 0.15}, invert=invert)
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

# name -> (mesh: "flat", "dome", "steep", "tilted" or "flipped", builder)
CASES = {"value": ("flat", value_case), "rgb": ("flat", rgb_case), "group_reroute_mute": ("flat", group_case)}
CASES.update({f"math_{op.lower()}": ("flat", math_case(op)) for op in MATH_OPS})
CASES["math_clamped"] = ("flat", lambda t: t.math("MULTIPLY", t.xyz()[0], 1.7, clamp=True))
CASES.update({f"vector_math_{op.lower()}": ("flat", vector_math_case(op)) for op in VECTOR_OPS})
CASES.update({f"mix_{mode.lower()}": ("flat", mix_case(mode)) for mode in BLEND_MODES})
CASES.update({f"mix_clamped_{mode.lower()}": ("flat", mix_case(mode, clamp=True)) for mode in ("ADD", "DODGE", "LINEAR_LIGHT")})
CASES.update({f"mix_node_{mode.lower()}": ("flat", mix_case(mode, clamp=True, legacy=False)) for mode in ("MIX", "BURN", "SOFT_LIGHT")})
CASES.update({
    "mix_float": ("flat", mix_float_vector("FLOAT")),
    "mix_vector": ("flat", mix_float_vector("VECTOR")),
    "mix_vector_non_uniform": ("flat", mix_float_vector("VECTOR", "NON_UNIFORM")),
})
CASES.update({f"map_range_{i.lower()}": ("flat", map_range_case(i)) for i in ("LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP")})
CASES.update({f"map_range_vector_{i.lower()}": ("flat", map_range_case(i, vector=True)) for i in ("LINEAR", "STEPPED", "SMOOTHERSTEP")})
CASES["map_range_unclamped"] = ("flat", map_range_case("LINEAR", clamp=False))
CASES.update({f"clamp_{c.lower()}": ("flat", clamp_case(c)) for c in ("MINMAX", "RANGE")})
CASES["clamp_minmax_ordered"] = ("flat", clamp_case("MINMAX", 0.25, 0.8))
CASES.update({
    "invert": ("flat", color_node("ShaderNodeInvert", Fac=0.8, Color="color")),
    "hue_saturation": ("flat", hsv_case),
    "bright_contrast": ("flat", color_node("ShaderNodeBrightContrast", Color="color", Bright=0.1, Contrast="x")),
    "gamma": ("flat", color_node("ShaderNodeGamma", Color="color", Gamma="y")),
    "rgb_to_bw": ("flat", color_node("ShaderNodeRGBToBW", Color="color")),
    "blackbody": ("flat", blackbody_case),
    "wavelength": ("flat", wavelength_case),
    "separate_rgb_g": ("flat", separate_case("ShaderNodeSeparateRGB", "G")),
    "separate_xyz_x": ("flat", lambda t: t.node("ShaderNodeSeparateXYZ", {"Vector": t.signed_vector()}).outputs["X"]),
    "separate_hsv_h": ("flat", separate_case("ShaderNodeSeparateHSV", "H")),
    "separate_hsv_s": ("flat", separate_case("ShaderNodeSeparateHSV", "S")),
    "separate_color_hsl_l": ("flat", separate_case("ShaderNodeSeparateColor", "Blue", "HSL")),
    "combine_rgb": ("flat", combine_case("ShaderNodeCombineRGB")),
    "combine_xyz": ("flat", combine_case("ShaderNodeCombineXYZ")),
    "combine_hsv": ("flat", combine_case("ShaderNodeCombineHSV")),
    "combine_color_hsl": ("flat", combine_case("ShaderNodeCombineColor", "HSL")),
    "color_ramp_alpha": ("flat", ramp_alpha),
    "rgb_curves": ("flat", curves_case("ShaderNodeRGBCurve")),
    "vector_curves": ("flat", curves_case("ShaderNodeVectorCurve")),
    "float_curve": ("flat", curves_case("ShaderNodeFloatCurve")),
})
CASES.update({f"color_ramp_{i.lower()}": ("flat", ramp_case(i)) for i in ("LINEAR", "EASE", "CONSTANT", "B_SPLINE", "CARDINAL")})
CASES["color_ramp_hsv"] = ("flat", ramp_case("LINEAR", "HSV"))
CASES.update({f"mapping_{v.lower()}": ("flat", mapping_case(v)) for v in ("POINT", "TEXTURE", "VECTOR", "NORMAL")})
CASES.update({f"texcoord_{o.lower()}": ("dome", texcoord_case(o)) for o in ("Generated", "UV", "Object", "Normal", "Camera", "Window", "Reflection")})
CASES.update({f"texcoord_{o.lower()}_negative": ("dome", texcoord_case(o, True)) for o in ("Object", "Normal", "Reflection")})
CASES.update({
    "uv_map_named": ("flat", attribute_case("UVMAP", "Rotated", "UV")),
    "color_attribute": ("flat", attribute_case("VERTEX_COLOR", "Col", "Color")),
    "color_attribute_alpha": ("flat", attribute_case("VERTEX_COLOR", "Col", "Alpha")),
    "attribute_color": ("flat", attribute_case("ATTRIBUTE", "Col", "Color")),
    "attribute_fac": ("flat", attribute_case("ATTRIBUTE", "Weight", "Fac")),
    "attribute_uv": ("flat", attribute_case("ATTRIBUTE", "Rotated", "Vector")),
})
CASES.update({f"geometry_{o.lower().replace(' ', '_')}": ("dome", geometry_case(o)) for o in ("Position", "Normal", "Incoming")})
CASES.update({
    # Per-triangle values (the true normal) on one plane: on the dome they jump at every edge.
    "geometry_true_normal": ("tilted", geometry_case("True Normal")),
    "geometry_backfacing": ("tilted", geometry_case("Backfacing")),
    "geometry_backfacing_flipped": ("flipped", geometry_case("Backfacing")),
    "geometry_normal_flipped": ("flipped", geometry_case("Normal")),
    "fresnel_flipped": ("flipped", lambda t: t.node("ShaderNodeFresnel", {"IOR": 1.6}).outputs[0]),
})
CASES.update({f"geometry_{o.lower().replace(' ', '_')}_negative": ("dome", geometry_case(o, True)) for o in ("Position", "Normal")})
CASES.update({
    # Fresnel barely changes below 40 degrees: a steep dome (up to 67 degrees).
    "layer_weight_fresnel": ("steep", layer_weight_case("Fresnel", 0.3)),
    "layer_weight_facing": ("dome", layer_weight_case("Facing", 0.7)),
    "fresnel": ("steep", fresnel_case),
    "normal_map_tangent": ("dome", normal_map_case("TANGENT")),
    "normal_map_object": ("dome", normal_map_case("OBJECT")),
    "normal_map_world": ("dome", normal_map_case("WORLD")),
    "bump": ("flat", bump_case(False)),
    "bump_invert_dome": ("dome", bump_case(True)),
})
CASES.update({
    "noise_1d": ("flat", noise_case("1D")),
    "noise_2d": ("flat", noise_case("2D", detail=3.5)),
    "noise_3d": ("flat", noise_case("3D")),
    "noise_3d_color": ("flat", noise_case("3D", output="Color", detail=1.0)),
    "noise_3d_distorted": ("flat", noise_case("3D", detail=1.5, distortion=1.2, roughness=0.7)),
    "noise_4d": ("flat", noise_case("4D", detail=0.0)),
    "noise_4d_color": ("flat", noise_case("4D", detail=1.0, output="Color", distortion=0.4)),
    "noise_default_vector": ("flat", noise_case("3D", detail=0.0, scale=1.5, default_vector=True)),
    # Unsnapped UV on an image that is linear in x and y: smooth at the pixel scale.
    "image_default_vector": ("flat", lambda t: t.image("smooth", extension="EXTEND").outputs["Color"]),
})
CASES.update({f"voronoi_{f.lower()}": ("flat", voronoi_case(f)) for f in ("F1", "F2", "SMOOTH_F1", "DISTANCE_TO_EDGE", "N_SPHERE_RADIUS")})
CASES.update({
    "voronoi_f1_color": ("flat", voronoi_case("F1", output="Color")),
    "voronoi_f1_position": ("flat", voronoi_case("F1", output="Position")),
    "voronoi_2d_manhattan": ("flat", voronoi_case("F1", "2D", "MANHATTAN")),
    "voronoi_1d_w": ("flat", voronoi_case("F1", "1D", output="W")),
    "voronoi_4d_chebychev": ("flat", voronoi_case("F1", "4D", "CHEBYCHEV")),
    "voronoi_3d_minkowski_f2": ("flat", voronoi_case("F2", "3D", "MINKOWSKI")),
    "checker": ("flat", checker_case),
})
CASES.update({f"gradient_{g.lower()}": ("flat", gradient_case(g)) for g in ("LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL", "QUADRATIC_SPHERE", "RADIAL")})
CASES.update({
    "image_linear": ("flat", image_case("png")),
    "image_closest": ("flat", image_case("png", "Closest")),
    "image_cubic": ("flat", image_case("png", "Cubic")),
    "image_alpha": ("flat", image_case("png", output="Alpha")),
    "image_repeat": ("flat", image_case("png", tiled=True)),
    "image_extend": ("flat", image_case("png", extension="EXTEND", tiled=True)),
    "image_clip": ("flat", image_case("png", extension="CLIP", tiled=True)),
    "image_exr_non_color": ("flat", image_case("exr")),
    "image_packed": ("flat", image_case("packed")),
    "image_grey": ("flat", image_case("grey")),
    "image_missing": ("flat", image_case("missing")),
    "environment_equirect": ("flat", environment_case),
})


def flat_mesh():
    mesh = kit.plane_mesh("ParityFlat", 1.0)
    _add_attributes(mesh)
    mesh.materials.append(None)
    return mesh


def dome_mesh(height=0.2, name="ParityDome"):
    """A smooth cap (z from 0 to `height`) over the unit square: normals vary across the tile."""
    def build(bm):
        # 61 segments: adjacent triangles differ little, and no edge crosses a pixel centre.
        bmesh.ops.create_grid(bm, x_segments=61, y_segments=61, size=0.5, calc_uvs=True)
        for v in bm.verts:
            v.co.z = height * (1.0 - 2.0 * (v.co.x ** 2 + v.co.y ** 2))
        # Triangles, so both renderers interpolate over the same ones (a curved quad can split
        # either way).
        bmesh.ops.triangulate(bm, faces=bm.faces[:])
        for f in bm.faces:
            f.smooth = True
    mesh = kit.mesh_from_bmesh(name, build)
    _add_attributes(mesh)
    mesh.materials.append(None)
    return mesh


def tilted_mesh(flip=False):
    """The unit square as one tilted plane (z = 0.3 x + 0.2 y): a constant true normal; flipped,
    it faces away from the camera (backfacing)."""
    def build(bm):
        bmesh.ops.create_grid(bm, x_segments=1, y_segments=1, size=0.5, calc_uvs=True)
        for v in bm.verts:
            v.co.z = 0.3 * v.co.x + 0.2 * v.co.y
        if flip:
            bmesh.ops.reverse_faces(bm, faces=bm.faces[:])
    mesh = kit.mesh_from_bmesh("ParityFlipped" if flip else "ParityTilted", build)
    _add_attributes(mesh)
    mesh.materials.append(None)
    return mesh


def _add_attributes(mesh):
    """A second UV map (rotated), a corner colour attribute and a float point attribute."""
    rotated = mesh.uv_layers.new(name="Rotated")
    base = mesh.uv_layers["UVMap"]
    for target, source in zip(rotated.data, base.data):
        u, v = source.uv
        target.uv = (0.2 + 0.7 * v, 0.9 - 0.6 * u)
    colors = mesh.color_attributes.new("Col", "FLOAT_COLOR", "CORNER")
    for loop, item in zip(mesh.loops, colors.data):
        co = mesh.vertices[loop.vertex_index].co
        item.color = (0.5 + co.x, 0.3 + 0.5 * co.y, 0.8 - co.x * co.y, 0.4 + 0.5 * co.x)
    weight = mesh.attributes.new("Weight", "FLOAT", "POINT")
    for vertex, item in zip(mesh.vertices, weight.data):
        item.value = 0.6 + 0.8 * vertex.co.x * vertex.co.y + 0.3 * vertex.co.y


def make_images(out_dir):
    """Small test images: an 8-bit sRGB PNG with alpha (file), a float EXR (Non-Color, file), a
    packed image, a grey one, a missing file and a 16 x 8 HDR sky."""
    images = {}
    rng = np.random.default_rng(7)
    def saved(name, width, height, pixels, filename, fmt, colorspace, float_buffer=False):
        image = bpy.data.images.new(name, width, height, alpha=True, float_buffer=float_buffer)
        image.pixels.foreach_set(pixels.astype(np.float32).ravel())
        image.filepath_raw = os.path.join(out_dir, filename)
        image.file_format = fmt
        image.save()
        image.colorspace_settings.name = colorspace
        return image
    rgba = rng.uniform(0.0, 1.0, (6, 6, 4))
    rgba[..., 3] = rng.uniform(0.2, 1.0, (6, 6))
    images["png"] = saved("ParityPng", 6, 6, rgba, "parity.png", "PNG", "sRGB")
    hdr = rng.uniform(0.0, 3.0, (6, 6, 4))
    hdr[..., 3] = 1.0
    images["exr"] = saved("ParityExr", 6, 6, hdr, "parity.exr", "OPEN_EXR", "Non-Color", float_buffer=True)
    sky = np.ones((8, 16, 4))
    sky[..., :3] = rng.uniform(0.1, 4.0, (8, 16, 3))
    images["sky"] = saved("ParitySky", 16, 8, sky, "sky.exr", "OPEN_EXR", "Linear", float_buffer=True)
    packed = bpy.data.images.new("ParityPacked", 5, 4, alpha=True)
    packed_pixels = rng.uniform(0.0, 1.0, (4, 5, 4))
    packed_pixels[..., 3] = 1.0
    packed.pixels.foreach_set(packed_pixels.astype(np.float32).ravel())
    packed.pack()
    images["packed"] = packed
    grey = rng.uniform(0.0, 1.0, (6, 6, 4))
    grey[..., :3] = grey[..., :1]
    grey[..., 3] = 1.0
    images["grey"] = saved("ParityGrey", 6, 6, grey, "grey.png", "PNG", "Non-Color")
    grey_image = images["grey"]
    grey_image.file_format = "PNG"
    ys, xs = np.mgrid[0:6, 0:6] / 5.0
    smooth = np.stack([0.1 + 0.8 * xs, 0.2 + 0.6 * ys, 0.9 - 0.5 * xs, np.ones_like(xs)], axis=-1)
    images["smooth"] = saved("ParitySmooth", 6, 6, smooth, "smooth.exr", "OPEN_EXR", "Linear", float_buffer=True)
    missing = bpy.data.images.new("ParityMissing", 4, 4)
    missing.source = "FILE"
    missing.filepath_raw = os.path.join(out_dir, "does_not_exist.png")
    images["missing"] = missing
    return images


def build_scene(names, out_dir):
    scene = kit.reset_startup_scene()
    images = make_images(out_dir)
    meshes = {"flat": flat_mesh(), "dome": dome_mesh(), "steep": dome_mesh(0.6, "ParitySteepDome"),
              "tilted": tilted_mesh(), "flipped": tilted_mesh(True)}
    tiles = {}
    for index, name in enumerate(names):
        mesh_kind, build = CASES[name]
        material = bpy.data.materials.new(f"case_{name}")
        material.use_nodes = True
        material.node_tree.nodes.clear()
        tree = Tree(material, images)
        output = tree.node("ShaderNodeOutputMaterial")
        emission = tree.node("ShaderNodeEmission", {"Strength": 1.0})
        tree.links.new(build(tree), emission.inputs["Color"])
        tree.links.new(emission.outputs[0], output.inputs["Surface"])
        column, row = index % COLUMNS, index // COLUMNS
        obj = bpy.data.objects.new(f"tile_{name}", meshes[mesh_kind])
        obj.location = (column + 0.5, -(row + 0.5), 0.0)
        scene.collection.objects.link(obj)
        # Each tile its own material on a shared mesh: an object-linked slot.
        obj.material_slots[0].link = "OBJECT"
        obj.material_slots[0].material = material
        tiles[name] = [column * TILE_PIXELS, row * TILE_PIXELS, TILE_PIXELS, TILE_PIXELS]
    columns = min(COLUMNS, len(names))
    rows = (len(names) + COLUMNS - 1) // COLUMNS
    scene.render.resolution_x, scene.render.resolution_y = columns * TILE_PIXELS, rows * TILE_PIXELS
    camera = kit.add_camera(scene, (columns / 2.0, -rows / 2.0, 5.0), (columns / 2.0, -rows / 2.0, 0.0),
                            type="ORTHO", ortho_scale=float(max(columns, rows)))
    camera.rotation_euler = (0.0, 0.0, 0.0)
    return scene, tiles


def render(scene, engine, path):
    if engine == "cycles":
        kit.configure_cycles(scene, samples=CYCLES_SAMPLES, max_bounces=0)
        scene.cycles.pixel_filter_type = "GAUSSIAN"  # a Box filter is always 1 px wide in Cycles
        scene.cycles.filter_width = 0.01
        scene.cycles.use_denoising = False
    else:
        scene.render.engine = "MORPHO"
        scene.morpho.samples = 1
        scene.morpho.filter_width = 0.0
        scene.morpho.max_depth = 0
    print(f"@@render {engine}", flush=True)
    return kit.render_exr(scene, path)


def world_scene(images):
    """A world node tree seen directly by a perspective camera: Environment Texture (equirect,
    Blender's direction convention) mixed with a Gradient of the direction's z, strength 1.5."""
    scene = kit.new_scene("ParityWorld", 96, 64)
    kit.add_camera(scene, (0.0, 0.0, 0.0), (1.0, 0.6, 0.25), name="WorldCamera", lens=18.0)
    world = bpy.data.worlds.new("ParityWorld")
    world.use_nodes = True
    tree = world.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputWorld")
    background = tree.nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = 1.5
    environment = tree.nodes.new("ShaderNodeTexEnvironment")
    environment.image = images["sky"]
    coordinates = tree.nodes.new("ShaderNodeTexCoord")
    gradient = tree.nodes.new("ShaderNodeTexGradient")
    gradient.gradient_type = "QUADRATIC_SPHERE"
    mix = tree.nodes.new("ShaderNodeMixRGB")
    mix.blend_type = "MULTIPLY"
    mix.inputs["Color2"].default_value = (0.2, 0.5, 1.0, 1.0)
    tree.links.new(coordinates.outputs["Generated"], gradient.inputs["Vector"])
    tree.links.new(environment.outputs["Color"], mix.inputs["Color1"])
    tree.links.new(gradient.outputs["Fac"], mix.inputs["Fac"])
    tree.links.new(mix.outputs["Color"], background.inputs["Color"])
    tree.links.new(background.outputs[0], output.inputs["Surface"])
    scene.world = world
    return scene


def render_both(scene, out_dir, prefix):
    errors = {}
    for engine in ("cycles", "morpho"):
        path = os.path.join(out_dir, f"{prefix}{engine}.exr")
        error = render(scene, engine, path)
        if error:
            errors[engine] = error
        else:
            np.save(os.path.join(out_dir, f"{prefix}{engine}.npy"), kit.load_pixels(path))
    return errors


def main():
    args = kit.script_args()
    out_dir, requested = args[0], args[1:]
    kit.enable_morpho()
    names = [n for n in CASES if not requested or n in requested]
    scene, tiles = build_scene(names, out_dir)
    errors = render_both(scene, out_dir, "")
    world_errors = render_both(world_scene({"sky": bpy.data.images["ParitySky"]}), out_dir, "world_")
    kit.write_json(os.path.join(out_dir, "results.json"), {"tiles": tiles, "errors": errors,
                                                           "world_errors": world_errors})


main()
