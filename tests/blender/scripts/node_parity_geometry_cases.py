"""Inside Blender: node parity cases of the shading point's inputs (Texture Coordinate, Geometry,
attributes, Layer Weight, Fresnel, Normal Map, Bump) and the tile meshes they are shown on."""

import bmesh

import kit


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
