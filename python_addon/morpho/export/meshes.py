"""An evaluated Blender mesh (modifiers applied) -> MeshData, through foreach_get into numpy.

uint32 for indices and float32 for coordinates: foreach_get copies straight into buffers of the
property's own type, which is several times faster than converting (shared/TOOLCHAIN.md).
Normals follow what Cycles renders: none for flat-shaded meshes (the core uses the geometric
normal), vertex normals for smooth faces (Blender's formula, summed here in a fixed order:
_vertex_normals), Blender's split (corner) normals when the mesh has custom normals or Auto Smooth.

Shader programs name the mesh attributes they read (export/node_ops.py); only those are
exported, per triangle corner, float32 (T*3, C): UV maps and colour attributes by name, "$uv"
and "$color" for the render ones, "$tangent:<UV map>" for MikkTSpace tangents with their
bitangent sign (Blender's calc_tangents, as Cycles uses), and other mesh attributes by name.
"""

import numpy as np

from .scene_data import MeshData

DEFAULT_UV = "$uv"
DEFAULT_COLOR = "$color"
TANGENT_PREFIX = "$tangent:"
_COMPONENTS = {"FLOAT": 1, "INT": 1, "BOOLEAN": 1, "INT8": 1, "FLOAT2": 2, "FLOAT_VECTOR": 3,
               "FLOAT_COLOR": 4, "BYTE_COLOR": 4}


def _get(collection, attribute, dtype, count, width=1):
    array = np.empty(count * width, dtype=dtype)
    if count:
        collection.foreach_get(attribute, array)
    return array if width == 1 else array.reshape(count, width)


def _get_padded_vertices(mesh):
    """(V, 3) float32 vertex positions as a view into V + 1 rows: Embree reads 4 bytes past the
    last vertex, and with this tail the core shares the buffer instead of copying it."""
    count = len(mesh.vertices)
    storage = np.zeros((count + 1) * 3, dtype=np.float32)
    if count:
        mesh.vertices.foreach_get("co", storage[: count * 3])
    return storage.reshape(count + 1, 3)[:count]


def _vertex_normals(mesh, vertices):
    """(V, 3) float32 smooth-shading vertex normals, Blender 3.4's (mesh_normals.cc,
    mesh_calc_normals_poly_and_vertex): each polygon's normal weighted by its angle at the vertex,
    summed, normalised; a vertex whose sum is zero gets its normalised position.

    Computed here instead of read from mesh.vertex_normals because Blender sums with atomic adds
    across threads: on a mesh of ~10^4 polygons two evaluations of the same file differ by an ulp
    in ~1 % of the values, so a re-render, or a farm frame split into tiles against the whole frame,
    would not reproduce the picture bit for bit. Here the sum runs in loop order (float64), the
    same on every run. Within 1e-6 of Blender's on the export tests' meshes; on Fig. 1's gold bug
    (sub-millimetre edges half a unit from the origin) within 4.1e-5 at most, a difference whose
    cause in Blender's float32 arithmetic is not pinned down. About 2 us per polygon."""
    num_vertices = len(vertices)
    corner_vertices = _get(mesh.loops, "vertex_index", np.int32, len(mesh.loops))
    starts = _get(mesh.polygons, "loop_start", np.int32, len(mesh.polygons))
    totals = _get(mesh.polygons, "loop_total", np.int32, len(mesh.polygons))
    # Each loop's previous and next loop in its polygon.
    loop_starts = np.repeat(starts, totals)
    loop_totals = np.repeat(totals, totals)
    offsets = np.arange(len(corner_vertices), dtype=np.int32) - loop_starts
    here = vertices[corner_vertices]
    previous = vertices[corner_vertices[loop_starts + (offsets - 1) % loop_totals]]
    following = vertices[corner_vertices[loop_starts + (offsets + 1) % loop_totals]]
    # The polygon normals Blender accumulates: Newell's method on the absolute coordinates in
    # float32 (add_newell_cross_v3_v3v3). With mesh.polygons' normals instead the gold bug's vertex
    # normals are up to 7.9e-5 from Blender's, with these 4.1e-5.
    d = previous - here
    e = previous + here
    newell = np.stack([d[:, 1] * e[:, 2], d[:, 2] * e[:, 0], d[:, 0] * e[:, 1]], axis=1)
    polygon_normals = np.add.reduceat(newell, starts, axis=0) if len(starts) else newell[:0]
    lengths = np.sqrt(np.einsum("ij,ij->i", polygon_normals, polygon_normals))
    flat = lengths > np.float32(1e-35)
    polygon_normals[flat] *= (np.float32(1.0) / lengths[flat])[:, None]
    polygon_normals[~flat] = (0.0, 0.0, 1.0)
    # The corner's angle in float32 with Blender's operations (normalize_v3, saacos).
    def unit(edges):
        squared = np.einsum("ij,ij->i", edges, edges)
        with np.errstate(divide="ignore"):
            scale = np.where(squared > np.float32(1e-35), np.float32(1.0) / np.sqrt(squared), np.float32(0.0))
        return edges * scale[:, None]
    to_previous = unit(previous - here)
    to_next = unit(following - here)
    angles = np.arccos(np.clip(np.einsum("ij,ij->i", to_previous, to_next), np.float32(-1.0), np.float32(1.0)))
    weighted = (np.repeat(polygon_normals, totals, axis=0) * angles[:, None]).astype(np.float64)
    sums = np.stack([np.bincount(corner_vertices, weighted[:, k], minlength=num_vertices) for k in range(3)], axis=1)
    lengths = np.linalg.norm(sums, axis=1, keepdims=True)
    zero = lengths[:, 0] == 0.0
    if zero.any():  # Blender: the vertex's normalised position
        sums[zero] = vertices[zero]
        lengths[zero] = np.linalg.norm(sums[zero], axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        normals = np.where(lengths > 0.0, sums / lengths, 0.0)
    return normals.astype(np.float32)


def _corner_normals(mesh, triangles, loops, vertices):
    """float32 (T*3, 3) corner normals, or None when every face is flat."""
    num_triangles = len(triangles)
    if mesh.has_custom_normals or mesh.use_auto_smooth:
        mesh.calc_normals_split()
        loop_normals = _get(mesh.loops, "normal", np.float32, len(mesh.loops), 3)
        return np.take(loop_normals, loops, axis=0)
    # Per-polygon flags are half as many as per-triangle ones: read those first.
    smooth_polygons = _get(mesh.polygons, "use_smooth", bool, len(mesh.polygons))
    if not smooth_polygons.any():
        return None
    normals = np.take(_vertex_normals(mesh, vertices), triangles.reshape(-1), axis=0)
    if not smooth_polygons.all():
        flat = ~_get(mesh.loop_triangles, "use_smooth", bool, num_triangles)
        face_normals = _get(mesh.loop_triangles, "normal", np.float32, num_triangles, 3)
        normals.reshape(num_triangles, 3, 3)[flat] = face_normals[flat][:, None, :]
    return normals


def _corner_uvs(mesh, loops):
    """float32 (T*3, 2) from the UV map used for rendering, or None without UV maps."""
    layer = next((uv for uv in mesh.uv_layers if uv.active_render), None)
    if layer is None:
        return None
    loop_uvs = _get(layer.data, "uv", np.float32, len(mesh.loops), 2)
    return np.take(loop_uvs, loops, axis=0)


def _per_corner(values, domain, mesh, triangles, loops):
    """Per-domain values (N, C) -> per corner (T*3, C)."""
    if domain == "CORNER":
        return np.take(values, loops, axis=0)
    if domain == "POINT":
        return np.take(values, triangles.reshape(-1), axis=0)
    polygons = _get(mesh.loop_triangles, "polygon_index", np.uint32, len(mesh.loop_triangles))
    return np.repeat(np.take(values, polygons, axis=0), 3, axis=0)


def _color_attribute(mesh, attribute, triangles, loops):
    values = _get(attribute.data, "color", np.float32, len(attribute.data), 4)  # scene linear
    return _per_corner(values, attribute.domain, mesh, triangles, loops)


def _tangents(mesh, uv_name, loops, warn):
    layer = mesh.uv_layers.get(uv_name) if uv_name else next((uv for uv in mesh.uv_layers if uv.active_render), None)
    if layer is None:
        warn(f"has no UV map '{uv_name}' for tangents; normal maps render flat")
        return None
    try:
        mesh.calc_tangents(uvmap=layer.name)
    except RuntimeError as error:
        warn(f"cannot compute tangents ({error}); normal maps render flat")
        return None
    count = len(mesh.loops)
    tangent = _get(mesh.loops, "tangent", np.float32, count, 3)
    sign = _get(mesh.loops, "bitangent_sign", np.float32, count)
    return np.ascontiguousarray(np.take(np.column_stack([tangent, sign]), loops, axis=0))


def _attribute(mesh, name, triangles, loops, warn):
    """One named attribute per corner, or None (with a warning) when the mesh lacks it."""
    if name == DEFAULT_UV:
        return None  # corner_uvs
    if name.startswith(TANGENT_PREFIX):
        return _tangents(mesh, name[len(TANGENT_PREFIX):], loops, warn)
    if name == DEFAULT_COLOR:
        index = mesh.color_attributes.render_color_index
        if index < 0 or index >= len(mesh.color_attributes):
            return None
        return _color_attribute(mesh, mesh.color_attributes[index], triangles, loops)
    layer = mesh.uv_layers.get(name)
    if layer is not None:
        return np.take(_get(layer.data, "uv", np.float32, len(mesh.loops), 2), loops, axis=0)
    attribute = mesh.attributes.get(name)
    if attribute is None or attribute.data_type not in _COMPONENTS or attribute.domain == "EDGE":
        if attribute is not None:
            warn(f"attribute '{name}' ({attribute.data_type}, {attribute.domain}) is not supported")
        return None
    if attribute.data_type in ("FLOAT_COLOR", "BYTE_COLOR"):
        return _color_attribute(mesh, attribute, triangles, loops)
    components = _COMPONENTS[attribute.data_type]
    key = "vector" if components == 3 else "value"
    raw_type = np.float32 if attribute.data_type.startswith("FLOAT") else (
        bool if attribute.data_type == "BOOLEAN" else np.int32)
    values = _get(attribute.data, key, raw_type, len(attribute.data), components).astype(np.float32)
    return _per_corner(values.reshape(len(attribute.data), components), attribute.domain, mesh, triangles, loops)


def _attributes(mesh, names, triangles, loops, warn):
    out = {}
    for name in sorted(names):
        values = _attribute(mesh, name, triangles, loops, warn)
        if values is not None:
            out[name] = np.ascontiguousarray(values, dtype=np.float32).reshape(len(triangles) * 3, -1)
    return out


def _texture_space(mesh):
    """Blender's texture space [location, size] for Generated coordinates."""
    location = getattr(mesh, "texspace_location", None)
    size = getattr(mesh, "texspace_size", None)
    if location is None or size is None:
        return None
    return np.array([list(location), list(size)], dtype=np.float32)


def mesh_data(name, mesh, num_slots, attributes=(), warn=None):
    """MeshData for a bpy Mesh, or None when it has no faces.

    Material indices are clamped to the object's slots, as Blender and Cycles do; they are
    omitted when every triangle uses slot 0.
    """
    mesh.calc_loop_triangles()
    num_triangles = len(mesh.loop_triangles)
    if num_triangles == 0:
        return None
    vertices = _get_padded_vertices(mesh)
    triangles = _get(mesh.loop_triangles, "vertices", np.uint32, num_triangles, 3)
    # Corner -> loop indices, needed only to read per-loop data (UVs, split normals, attributes).
    needs_loops = bool(mesh.uv_layers) or mesh.has_custom_normals or mesh.use_auto_smooth or bool(attributes)
    loops = _get(mesh.loop_triangles, "loops", np.uint32, num_triangles * 3) if needs_loops else None

    material_indices = None
    if num_slots > 1:
        material_indices = _get(mesh.loop_triangles, "material_index", np.uint32, num_triangles)
        np.minimum(material_indices, num_slots - 1, out=material_indices)
        if not material_indices.any():
            material_indices = None

    return MeshData(
        name=name,
        vertices=vertices,
        triangles=triangles,
        corner_normals=_corner_normals(mesh, triangles, loops, vertices),
        corner_uvs=_corner_uvs(mesh, loops),
        material_indices=material_indices,
        attributes=_attributes(mesh, attributes, triangles, loops,
                               lambda text: (warn or (lambda _: None))(f"Mesh '{name}': {text}")),
        texture_space=_texture_space(mesh),
    )
