"""Blender's texture, colour, vector and input nodes -> operations of the core's shader VM.

One small compile function per node type (bpy Node.type), in a table: each reads its
properties, asks the compiler for its inputs' slots and emits its operation(s) with output
slots (core/shading/op_*.cpp defines every operation and its argument order). Modes are passed
as indices into the lists below, which mirror the core's (morpho_core.shader_ops() lists them;
tests/python/test_shader_compiler.py checks they agree).
"""

from .shader_compiler import FLOAT, VECTOR, WIDTH, Linked, slot_kind

# The first parameter's modes of each operation, in the core's order (Blender's identifiers).
OP_MODES = {
    "math": ("ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT",
             "INVERSE_SQRT", "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN",
             "SIGN", "COMPARE", "SMOOTH_MIN", "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT",
             "MODULO", "WRAP", "SNAP", "PINGPONG", "SINE", "COSINE", "TANGENT", "ARCSINE", "ARCCOSINE",
             "ARCTANGENT", "ARCTAN2", "SINH", "COSH", "TANH", "RADIANS", "DEGREES"),
    "vector_math": ("ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "CROSS_PRODUCT", "PROJECT",
                    "REFLECT", "REFRACT", "FACEFORWARD", "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE",
                    "NORMALIZE", "ABSOLUTE", "MINIMUM", "MAXIMUM", "FLOOR", "CEIL", "FRACTION", "MODULO",
                    "WRAP", "SNAP", "SINE", "COSINE", "TANGENT"),
    "clamp": ("MINMAX", "RANGE"),
    "map_range": ("LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP"),
    "map_range_vector": ("LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP"),
    "mapping": ("POINT", "TEXTURE", "VECTOR", "NORMAL"),
    "mix_color": ("MIX", "DARKEN", "MULTIPLY", "BURN", "LIGHTEN", "SCREEN", "DODGE", "ADD", "OVERLAY",
                  "SOFT_LIGHT", "LINEAR_LIGHT", "DIFFERENCE", "SUBTRACT", "DIVIDE", "HUE", "SATURATION",
                  "COLOR", "VALUE"),
    "separate_color": ("RGB", "HSV", "HSL"),
    "combine_color": ("RGB", "HSV", "HSL"),
    "voronoi_texture": ("F1", "F2", "SMOOTH_F1", "DISTANCE_TO_EDGE", "N_SPHERE_RADIUS"),
    "gradient_texture": ("LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL", "QUADRATIC_SPHERE",
                         "RADIAL"),
    "texture_coordinate": ("GENERATED", "NORMAL", "OBJECT", "CAMERA", "WINDOW", "REFLECTION"),
    "geometry": ("POSITION", "NORMAL", "TANGENT", "TRUE_NORMAL", "INCOMING", "PARAMETRIC"),
    "layer_weight": ("FRESNEL", "FACING"),
    "tangent_radial": ("X", "Y", "Z"),
    "normal_map": ("TANGENT", "OBJECT", "WORLD", "BLENDER_OBJECT", "BLENDER_WORLD"),
    "image_texture": ("Linear", "Closest", "Cubic", "Smart"),
    "environment_texture": ("Linear", "Closest", "Cubic", "Smart"),
}
# Other enumerations, as the operations read them (numbers fixed in core/shading/op_*.cpp).
VORONOI_METRICS = ("EUCLIDEAN", "MANHATTAN", "CHEBYCHEV", "MINKOWSKI")
IMAGE_EXTENSIONS = ("REPEAT", "EXTEND", "CLIP")
IMAGE_PROJECTIONS = ("FLAT", "BOX", "SPHERE", "TUBE")
ENVIRONMENT_PROJECTIONS = ("EQUIRECTANGULAR", "MIRROR_BALL")
DIMENSIONS = {"1D": 1, "2D": 2, "3D": 3, "4D": 4}

# Cycles' RAMP_TABLE_SIZE: ramps and curves are baked into 257 entries at i / 256.
RAMP_TABLE_ENTRIES = 257

DEFAULT_UV = "$uv"
DEFAULT_COLOR = "$color"


def tangent_attribute(uv_map):
    return f"$tangent:{uv_map}"


class NodeContext:
    """What one node's compile function sees: its properties, input slots, output slots."""

    def __init__(self, compiler, name):
        self.compiler = compiler
        self.name = name
        self.node = compiler.nodes[name]
        self.outputs = {}

    @property
    def builder(self):
        return self.compiler.builder

    def prop(self, key, default=None):
        return self.node.get("properties", {}).get(key, default)

    def warn(self, text):
        self.compiler.warn(f"node {self.compiler.describe(self.name)}: {text}")

    def f(self, input_id):
        return self.compiler.input(self.name, input_id, FLOAT).slot

    def v(self, input_id):
        return self.compiler.input(self.name, input_id, VECTOR).slot

    def linked(self, input_id):
        socket = self.node["inputs"].get(input_id)
        return socket is not None and socket.get("link") is not None

    def used(self, output_id):
        return self.compiler.output_used(self.name, output_id)

    def out(self, output_id):
        """A slot for an output when something reads it, else -1 (the operation's scratch)."""
        if not self.used(output_id):
            return -1
        socket_type = self.compiler.output_type(self.name, output_id)
        kind = slot_kind(socket_type)
        slot = self.builder.allocate([0.0] * WIDTH[kind])
        self.outputs[output_id] = Linked(slot, kind, socket_type)
        return slot

    def alias(self, output_id, slot, kind=VECTOR):
        if self.used(output_id) and slot >= 0:
            self.outputs[output_id] = Linked(slot, kind, self.compiler.output_type(self.name, output_id))

    def constant_output(self, output_id, values):
        kind = slot_kind(self.compiler.output_type(self.name, output_id))
        self.outputs[output_id] = Linked(self.builder.constant(values), kind,
                                         self.compiler.output_type(self.name, output_id))

    def emit(self, op, *args):
        self.compiler.emit(op, *args)

    def mode(self, op, name, default=0):
        modes = OP_MODES[op]
        if name in modes:
            return modes.index(name)
        self.warn(f"mode '{name}' is not supported; using '{modes[default]}'")
        return default

    def choice(self, options, name, what, default=0):
        if name in options:
            return options.index(name)
        self.warn(f"{what} '{name}' is not supported; using '{options[default]}'")
        return default

    def at_offsets(self, input_id, kind):
        """The input compiled at the point and displaced by dP.dx and dP.dy (finite differences
        for Bump and texture footprints); three times the same slot inside such a copy."""
        compiler = self.compiler
        here = compiler.input(self.name, input_id, kind).slot
        if compiler.offset != 0:
            return here, here, here
        dx = compiler.at_offset(1, lambda: compiler.input(self.name, input_id, kind).slot)
        dy = compiler.at_offset(2, lambda: compiler.input(self.name, input_id, kind).slot)
        return here, dx, dy


def implicit_link(compiler, node, input_id):
    """The value an unlinked input takes in Cycles when it is not its own (SocketType's
    LINK_TEXTURE_GENERATED, LINK_TEXTURE_UV, LINK_POSITION, LINK_NORMAL), or None."""
    node_type = compiler.nodes[node]["type"]
    if input_id in ("Normal", "Clearcoat Normal"):
        return _geometry_output(compiler, "NORMAL")
    if input_id != "Vector":
        return None
    if node_type == "TEX_IMAGE":
        return _uv(compiler, DEFAULT_UV)
    if node_type == "TEX_ENVIRONMENT":
        return _geometry_output(compiler, "POSITION")
    if node_type.startswith("TEX_"):
        return _texture_coordinate(compiler, "GENERATED")
    return None


def _new_vector(compiler):
    return compiler.builder.allocate([0.0, 0.0, 0.0])


def _geometry_output(compiler, mode):
    slot = _new_vector(compiler)
    compiler.emit("geometry", OP_MODES["geometry"].index(mode), slot)
    return Linked(slot, VECTOR)


geometry_output = _geometry_output


def radial_tangent(compiler, axis="Z"):
    """A radial Tangent node's output (Cycles' svm_node_tangent): around the Generated
    coordinates' X, Y or Z axis; Z is the default tangent of Cycles' BSDFs."""
    slot = _new_vector(compiler)
    compiler.emit("tangent_radial", OP_MODES["tangent_radial"].index(axis), slot)
    return Linked(slot, VECTOR)


def _texture_coordinate(compiler, mode):
    slot = _new_vector(compiler)
    compiler.emit("texture_coordinate", OP_MODES["texture_coordinate"].index(mode), slot)
    return Linked(slot, VECTOR)


def _uv(compiler, name):
    return Linked(uv_slot(compiler, name), VECTOR)


def uv_slot(compiler, name):
    """The slot of UV map `name` at the compiler's evaluation offset, computed once per program:
    every UV Map node, Texture Coordinate's UV and implicit UV (an image's unlinked Vector) of the
    same map reads the slot of the first (the same values: one interpolation per offset; the
    textured room's floor, a colour and a normal map on one UV map, ran 16 instructions per hit
    instead of 10)."""
    cache = compiler.uv_slots
    key = (name, compiler.offset)
    if key not in cache:
        slot = _new_vector(compiler)
        compiler.emit("uv_map", compiler.builder.attribute(name), slot)
        cache[key] = slot
    return cache[key]


def _constant_node(output_id):
    def compile_node(c):
        value = c.node.get("outputs", {}).get(output_id)
        kind = slot_kind(c.compiler.output_type(c.name, output_id))
        from .shader_compiler import constant_values
        c.constant_output(output_id, constant_values(value, kind))
    return compile_node


def _math(c):
    c.emit("math", c.mode("math", c.prop("operation", "ADD")), int(bool(c.prop("use_clamp", False))),
           c.f("Value"), c.f("Value_001"), c.f("Value_002"), c.out("Value"))


def _vector_math(c):
    c.emit("vector_math", c.mode("vector_math", c.prop("operation", "ADD")), c.v("Vector"), c.v("Vector_001"),
           c.v("Vector_002"), c.f("Scale"), c.out("Value"), c.out("Vector"))


def _mix_rgb(c):
    # The legacy MixRGB clamps its factor always (Cycles' svm_mix_clamped_factor), the result
    # with Clamp.
    c.emit("mix_color", c.mode("mix_color", c.prop("blend_type", "MIX")), 1, int(bool(c.prop("use_clamp", False))),
           c.f("Fac"), c.v("Color1"), c.v("Color2"), c.out("Color"))


def _mix(c):
    """Blender 3.4's Mix node: float, vector (uniform or per-component factor) or colour."""
    clamp_factor = int(bool(c.prop("clamp_factor", True)))
    data_type = c.prop("data_type", "FLOAT")
    if data_type == "FLOAT":
        c.emit("mix_float", clamp_factor, c.f("Factor_Float"), c.f("A_Float"), c.f("B_Float"), c.out("Result_Float"))
    elif data_type == "VECTOR":
        if c.prop("factor_mode", "UNIFORM") == "NON_UNIFORM":
            c.emit("mix_vector_non_uniform", clamp_factor, c.v("Factor_Vector"), c.v("A_Vector"), c.v("B_Vector"),
                   c.out("Result_Vector"))
        else:
            c.emit("mix_vector", clamp_factor, c.f("Factor_Float"), c.v("A_Vector"), c.v("B_Vector"),
                   c.out("Result_Vector"))
    else:
        c.emit("mix_color", c.mode("mix_color", c.prop("blend_type", "MIX")), clamp_factor,
               int(bool(c.prop("clamp_result", False))), c.f("Factor_Float"), c.v("A_Color"), c.v("B_Color"),
               c.out("Result_Color"))


def _map_range(c):
    kind = c.mode("map_range", c.prop("interpolation_type", "LINEAR"))
    clamp = int(bool(c.prop("clamp", True)))
    if c.prop("data_type", "FLOAT") == "FLOAT_VECTOR":
        c.emit("map_range_vector", kind, clamp, c.v("Vector"), c.v("From_Min_FLOAT3"), c.v("From_Max_FLOAT3"),
               c.v("To_Min_FLOAT3"), c.v("To_Max_FLOAT3"), c.v("Steps_FLOAT3"), c.out("Vector"))
    else:
        c.emit("map_range", kind, clamp, c.f("Value"), c.f("From Min"), c.f("From Max"), c.f("To Min"),
               c.f("To Max"), c.f("Steps"), c.out("Result"))


def _clamp(c):
    c.emit("clamp", c.mode("clamp", c.prop("clamp_type", "MINMAX")), c.f("Value"), c.f("Min"), c.f("Max"),
           c.out("Result"))


def _invert(c):
    c.emit("invert", c.f("Fac"), c.v("Color"), c.out("Color"))


def _hue_saturation(c):
    c.emit("hue_saturation", c.f("Hue"), c.f("Saturation"), c.f("Value"), c.f("Fac"), c.v("Color"), c.out("Color"))


def _bright_contrast(c):
    c.emit("bright_contrast", c.v("Color"), c.f("Bright"), c.f("Contrast"), c.out("Color"))


def _gamma(c):
    c.emit("gamma", c.v("Color"), c.f("Gamma"), c.out("Color"))


def _rgb_to_bw(c):
    c.emit("float_from_color", c.v("Color"), c.out("Val"))


def _separate(mode, input_id, outputs):
    def compile_node(c):
        c.emit("separate_color", mode, c.v(input_id), *(c.out(o) for o in outputs))
    return compile_node


def _combine(mode, inputs, output_id):
    def compile_node(c):
        c.emit("combine_color", mode, *(c.f(i) for i in inputs), c.out(output_id))
    return compile_node


def _separate_color(c):
    mode = c.mode("separate_color", c.prop("mode", "RGB"))
    c.emit("separate_color", mode, c.v("Color"), c.out("Red"), c.out("Green"), c.out("Blue"))


def _combine_color(c):
    mode = c.mode("combine_color", c.prop("mode", "RGB"))
    c.emit("combine_color", mode, c.f("Red"), c.f("Green"), c.f("Blue"), c.out("Color"))


def _separate_xyz(c):
    c.emit("separate_xyz", c.v("Vector"), c.out("X"), c.out("Y"), c.out("Z"))


def _combine_xyz(c):
    c.emit("combine_xyz", c.f("X"), c.f("Y"), c.f("Z"), c.out("Vector"))


def _mapping(c):
    c.emit("mapping", c.mode("mapping", c.prop("vector_type", "POINT")), c.v("Vector"), c.v("Location"),
           c.v("Rotation"), c.v("Scale"), c.out("Vector"))


def _blackbody(c):
    c.emit("blackbody", c.f("Temperature"), c.out("Color"))


def _wavelength(c):
    c.emit("wavelength", c.f("Wavelength"), c.out("Color"))


def bake_color_ramp(ramp):
    """The 257-entry RGBA table of a Color Ramp: Blender's own (ColorRamp.evaluate, read in
    Blender) or, for plain graphs without it, baked here for Linear, Ease and Constant."""
    if ramp.get("table") is not None:
        return [float(v) for v in ramp["table"]]
    stops = sorted(ramp.get("elements", []), key=lambda e: e[0])
    interpolation = ramp.get("interpolation", "LINEAR")
    table = []
    for i in range(RAMP_TABLE_ENTRIES):
        table += _ramp_at(stops, i / (RAMP_TABLE_ENTRIES - 1), interpolation)
    return table


def _ramp_at(stops, x, interpolation):
    if not stops:
        return [0.0, 0.0, 0.0, 1.0]
    if x <= stops[0][0]:
        return list(stops[0][1])
    if x >= stops[-1][0]:
        return list(stops[-1][1])
    for (p0, c0), (p1, c1) in zip(stops, stops[1:]):
        if p0 <= x <= p1:
            if interpolation == "CONSTANT":
                return list(c0 if x < p1 else c1)
            t = 0.0 if p1 == p0 else (x - p0) / (p1 - p0)
            if interpolation == "EASE":
                t = t * t * (3.0 - 2.0 * t)
            return [a + (b - a) * t for a, b in zip(c0, c1)]
    return list(stops[-1][1])


def _color_ramp(c):
    ramp = c.prop("color_ramp") or {}
    if ramp.get("table") is None and ramp.get("interpolation", "LINEAR") not in ("LINEAR", "EASE", "CONSTANT"):
        c.warn(f"interpolation '{ramp.get('interpolation')}' is baked as Linear outside Blender")
    offset, count = c.builder.table(bake_color_ramp(ramp))
    interpolate = int(ramp.get("interpolation", "LINEAR") != "CONSTANT")
    c.emit("color_ramp", interpolate, c.f("Fac"), offset, count, c.out("Color"), c.out("Alpha"))


def _curve_table(c, width):
    curve = c.prop("mapping") or {}
    table = curve.get("table")
    if table is None:
        c.warn("its curve was not read from Blender; rendered as the identity")
        table = [i / (RAMP_TABLE_ENTRIES - 1) for i in range(RAMP_TABLE_ENTRIES) for _ in range(width)]
    data = [float(curve.get("min_x", 0.0)), float(curve.get("max_x", 1.0)), *table]
    offset, count = c.builder.table(data)
    return int(bool(curve.get("extrapolate", False))), offset, count


def _rgb_curves(input_id, output_id):
    def compile_node(c):
        extrapolate, offset, count = _curve_table(c, 3)
        c.emit("rgb_curves", extrapolate, c.f("Fac"), c.v(input_id), offset, count, c.out(output_id))
    return compile_node


def _float_curve(c):
    extrapolate, offset, count = _curve_table(c, 1)
    c.emit("float_curve", extrapolate, c.f("Factor"), c.f("Value"), offset, count, c.out("Value"))


def _texture_coordinate_node(c):
    for output_id, mode in (("Generated", "GENERATED"), ("Normal", "NORMAL"), ("Camera", "CAMERA"),
                            ("Window", "WINDOW"), ("Reflection", "REFLECTION")):
        if c.used(output_id):
            c.emit("texture_coordinate", c.mode("texture_coordinate", mode), c.out(output_id))
    if c.used("UV"):
        c.alias("UV", uv_slot(c.compiler, DEFAULT_UV))
    if c.used("Object"):
        matrix = c.prop("object_matrix")
        if matrix is not None:
            offset, count = c.builder.table(matrix)
            c.emit("object_coordinate", offset, count, c.out("Object"))
        else:
            c.emit("texture_coordinate", c.mode("texture_coordinate", "OBJECT"), c.out("Object"))
    if c.prop("from_instancer"):
        c.warn("'From Instancer' is not supported; the object's own coordinates are used")


def _uv_map(c):
    if c.prop("from_instancer"):
        c.warn("'From Instancer' is not supported; the object's own UV map is used")
    if c.used("UV"):
        c.alias("UV", uv_slot(c.compiler, c.prop("uv_map") or DEFAULT_UV))


def _color_attribute(c):
    c.emit("color_attribute", c.builder.attribute(c.prop("layer_name") or DEFAULT_COLOR), c.out("Color"),
           c.out("Alpha"))


def _attribute(c):
    if c.prop("attribute_type", "GEOMETRY") != "GEOMETRY":
        c.warn(f"'{c.prop('attribute_type')}' attributes are not supported; it reads as 0")
    color = c.out("Color")
    vector = color if color >= 0 else c.out("Vector")
    c.alias("Vector", vector)
    c.emit("attribute", c.builder.attribute(c.prop("attribute_name", "")), vector, c.out("Fac"), c.out("Alpha"))


_GEOMETRY_OUTPUTS = (("Position", "POSITION"), ("Normal", "NORMAL"), ("Tangent", "TANGENT"),
                     ("True Normal", "TRUE_NORMAL"), ("Incoming", "INCOMING"), ("Parametric", "PARAMETRIC"))


def _geometry(c):
    for output_id, mode in _GEOMETRY_OUTPUTS:
        if c.used(output_id):
            c.emit("geometry", c.mode("geometry", mode), c.out(output_id))
    if c.used("Backfacing"):
        c.emit("backfacing", c.out("Backfacing"))
    for output_id in ("Pointiness", "Random Per Island"):
        if c.used(output_id):
            c.warn(f"output '{output_id}' is not supported; it reads as 0")
            c.constant_output(output_id, [0.0])


def _layer_weight(c):
    for output_id, mode in (("Fresnel", "FRESNEL"), ("Facing", "FACING")):
        if c.used(output_id):
            c.emit("layer_weight", c.mode("layer_weight", mode), c.f("Blend"), c.v("Normal"), c.out(output_id))


def _fresnel(c):
    c.emit("fresnel", c.f("IOR"), c.v("Normal"), c.out("Fac"))


def _normal_map(c):
    tangents = c.builder.attribute(tangent_attribute(c.prop("uv_map") or ""))
    c.emit("normal_map", c.mode("normal_map", c.prop("space", "TANGENT")), tangents, c.v("Color"), c.f("Strength"),
           c.out("Normal"))


def _tangent(c):
    """Tangent node: Radial (axis X, Y or Z) or UV Map."""
    if c.prop("direction_type", "RADIAL") == "UV_MAP":
        c.emit("tangent_uv", c.builder.attribute(tangent_attribute(c.prop("uv_map") or "")), c.out("Tangent"))
    else:
        c.emit("tangent_radial", c.mode("tangent_radial", c.prop("axis", "Z")), c.out("Tangent"))


def _bump(c):
    height, height_dx, height_dy = c.at_offsets("Height", FLOAT)
    c.emit("bump", int(bool(c.prop("invert", False))), 0, height, height_dx, height_dy, c.f("Strength"),
           c.f("Distance"), c.v("Normal"), c.out("Normal"))


def _image_desc(c, what):
    image = c.prop("image")
    if image is None:
        return {"name": f"{what} of node '{c.name}'", "path": ""}, ("none", c.name)
    key = (image.get("path") or image.get("name"), image.get("colorspace"), image.get("alpha"),
           tuple(image.get("tiles") or ()))
    return image, key


def _image_texture(c):
    desc, key = _image_desc(c, "the missing image")
    image = c.builder.image(desc, key)
    co, co_dx, co_dy = c.at_offsets("Vector", VECTOR)
    interpolation = c.mode("image_texture", c.prop("interpolation", "Linear"))
    extension = c.choice(IMAGE_EXTENSIONS, c.prop("extension", "REPEAT"), "extension")
    projection = c.choice(IMAGE_PROJECTIONS, c.prop("projection", "FLAT"), "projection")
    blend = c.builder.constant([float(c.prop("projection_blend", 0.0))])
    c.emit("image_texture", image, interpolation, extension, projection, int(c.used("Alpha")), blend, co, co_dx,
           co_dy, c.out("Color"), c.out("Alpha"))


def _environment_texture(c):
    desc, key = _image_desc(c, "the missing image")
    image = c.builder.image(desc, key)
    direction, direction_dx, direction_dy = c.at_offsets("Vector", VECTOR)
    interpolation = c.mode("environment_texture", c.prop("interpolation", "Linear"))
    projection = c.choice(ENVIRONMENT_PROJECTIONS, c.prop("projection", "EQUIRECTANGULAR"), "projection")
    c.emit("environment_texture", image, interpolation, projection, int(c.used("Alpha")), direction, direction_dx,
           direction_dy, c.out("Color"), c.out("Alpha"))


def _dimensions(c, key):
    name = c.prop(key, "3D")
    if name not in DIMENSIONS:
        c.warn(f"dimensions '{name}' are not supported; using 3D")
    return DIMENSIONS.get(name, 3)


def _noise_texture(c):
    c.emit("noise_texture", _dimensions(c, "noise_dimensions"), c.v("Vector"), c.f("W"), c.f("Scale"), c.f("Detail"),
           c.f("Roughness"), c.f("Distortion"), c.out("Fac"), c.out("Color"))


def _voronoi_texture(c):
    c.emit("voronoi_texture", c.mode("voronoi_texture", c.prop("feature", "F1")),
           _dimensions(c, "voronoi_dimensions"),
           c.choice(VORONOI_METRICS, c.prop("distance", "EUCLIDEAN"), "distance metric"),
           c.v("Vector"), c.f("W"), c.f("Scale"), c.f("Smoothness"), c.f("Exponent"), c.f("Randomness"),
           c.out("Distance"), c.out("Color"), c.out("Position"), c.out("W"), c.out("Radius"))


def _checker_texture(c):
    c.emit("checker_texture", c.v("Vector"), c.v("Color1"), c.v("Color2"), c.f("Scale"), c.out("Color"), c.out("Fac"))


def _gradient_texture(c):
    c.emit("gradient_texture", c.mode("gradient_texture", c.prop("gradient_type", "LINEAR")), c.v("Vector"),
           c.out("Fac"), c.out("Color"))


NODE_COMPILERS = {
    "CONSTANT": _constant_node("Value"),  # an unlinked node group socket (export/blender_nodes.py)
    "VALUE": _constant_node("Value"),
    "RGB": _constant_node("Color"),
    "MATH": _math,
    "VECT_MATH": _vector_math,
    "MIX_RGB": _mix_rgb,
    "MIX": _mix,
    "MAP_RANGE": _map_range,
    "CLAMP": _clamp,
    "INVERT": _invert,
    "HUE_SAT": _hue_saturation,
    "BRIGHTCONTRAST": _bright_contrast,
    "GAMMA": _gamma,
    "RGBTOBW": _rgb_to_bw,
    "CURVE_RGB": _rgb_curves("Color", "Color"),
    "CURVE_VEC": _rgb_curves("Vector", "Vector"),
    "CURVE_FLOAT": _float_curve,
    "VALTORGB": _color_ramp,
    "SEPRGB": _separate(0, "Image", ("R", "G", "B")),
    "COMBRGB": _combine(0, ("R", "G", "B"), "Image"),
    "SEPHSV": _separate(1, "Color", ("H", "S", "V")),
    "COMBHSV": _combine(1, ("H", "S", "V"), "Color"),
    "SEPARATE_COLOR": _separate_color,
    "COMBINE_COLOR": _combine_color,
    "SEPXYZ": _separate_xyz,
    "COMBXYZ": _combine_xyz,
    "MAPPING": _mapping,
    "BLACKBODY": _blackbody,
    "WAVELENGTH": _wavelength,
    "TEX_COORD": _texture_coordinate_node,
    "UVMAP": _uv_map,
    "VERTEX_COLOR": _color_attribute,
    "ATTRIBUTE": _attribute,
    "NEW_GEOMETRY": _geometry,
    "LAYER_WEIGHT": _layer_weight,
    "FRESNEL": _fresnel,
    "NORMAL_MAP": _normal_map,
    "BUMP": _bump,
    "TANGENT": _tangent,
    "TEX_IMAGE": _image_texture,
    "TEX_ENVIRONMENT": _environment_texture,
    "TEX_NOISE": _noise_texture,
    "TEX_VORONOI": _voronoi_texture,
    "TEX_CHECKER": _checker_texture,
    "TEX_GRADIENT": _gradient_texture,
}
