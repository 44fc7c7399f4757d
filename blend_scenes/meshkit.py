"""Procedural surfaces as numpy arrays: ring grids with pole fans, superellipsoids, swept tubes,
and a builder that collects them into one polygon soup per material. No bpy here, so the
geometry (and its triangle count) is the same inside and outside Blender.

Conventions: a surface is a grid P[i, j] of rings i (along the surface's length) and columns j
(around, or across); quads join neighbouring rings. A pole closes one end of the grid with a fan
of triangles, so no quad ever collapses into a degenerate triangle.

Texture coordinates are per vertex (every surface has its own vertices): a piece added with `uvs`
carries them, one without gets (0, 0); `Polygons.uvs()` is None while no piece has any.
"""

import numpy as np


class Polygons:
    """Vertices plus quads and triangles, each polygon with a material slot."""

    def __init__(self):
        self._vertices = []
        self._quads = []
        self._triangles = []
        self._quad_slots = []
        self._triangle_slots = []
        self._uvs = []          # one (V, 2) array or None per piece
        self._count = 0

    def add(self, vertices, quads=(), triangles=(), slot=0, uvs=None):
        """Adds a piece; `quads` (Q, 4) and `triangles` (T, 3) index into `vertices`; `uvs`
        (V, 2) are its vertices' texture coordinates."""
        vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        quads = np.asarray(quads, dtype=np.int64).reshape(-1, 4)
        triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        if not np.isfinite(vertices).all():
            raise ValueError("a generated surface has non-finite vertices")
        if uvs is not None:
            uvs = np.asarray(uvs, dtype=np.float64).reshape(-1, 2)
            if len(uvs) != len(vertices) or not np.isfinite(uvs).all():
                raise ValueError("a generated surface needs one finite (u, v) per vertex")
        self._uvs.append(uvs)
        self._vertices.append(vertices)
        self._quads.append(quads + self._count)
        self._triangles.append(triangles + self._count)
        self._quad_slots.append(np.full(len(quads), slot, dtype=np.int64))
        self._triangle_slots.append(np.full(len(triangles), slot, dtype=np.int64))
        self._count += len(vertices)

    def extend(self, other, slot=None):
        """Appends all of `other`, optionally moving it to one material slot."""
        vertices, quads, triangles, quad_slots, triangle_slots = other.arrays()
        self._uvs.append(other.uvs())
        self._vertices.append(vertices)
        self._quads.append(quads + self._count)
        self._triangles.append(triangles + self._count)
        self._quad_slots.append(quad_slots if slot is None else np.full(len(quads), slot))
        self._triangle_slots.append(triangle_slots if slot is None
                                    else np.full(len(triangles), slot))
        self._count += len(vertices)

    def arrays(self):
        """(vertices (V, 3), quads (Q, 4), triangles (T, 3), quad slots (Q,), triangle slots
        (T,))."""
        cat = np.concatenate
        return (cat(self._vertices) if self._vertices else np.zeros((0, 3)),
                cat(self._quads) if self._quads else np.zeros((0, 4), np.int64),
                cat(self._triangles) if self._triangles else np.zeros((0, 3), np.int64),
                cat(self._quad_slots) if self._quad_slots else np.zeros(0, np.int64),
                cat(self._triangle_slots) if self._triangle_slots else np.zeros(0, np.int64))

    def uvs(self):
        """(V, 2) texture coordinates of every vertex, (0, 0) where a piece has none; None when
        no piece has any."""
        if all(uv is None for uv in self._uvs):
            return None
        return np.concatenate([np.zeros((len(v), 2)) if uv is None else uv
                               for v, uv in zip(self._vertices, self._uvs)])

    def transformed(self, matrix):
        """A copy with every vertex moved by a 4x4 affine matrix."""
        copy = Polygons()
        vertices, quads, triangles, quad_slots, triangle_slots = self.arrays()
        copy._uvs = [self.uvs()]
        copy._vertices = [apply(matrix, vertices)]
        copy._quads, copy._triangles = [quads], [triangles]
        copy._quad_slots, copy._triangle_slots = [quad_slots], [triangle_slots]
        copy._count = len(vertices)
        return copy

    @property
    def triangle_count(self):
        return 2 * sum(len(q) for q in self._quads) + sum(len(t) for t in self._triangles)


def apply(matrix, points):
    matrix = np.asarray(matrix, dtype=np.float64)
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def grid_faces(rings, columns, wrap):
    """Quads of a rings x columns grid (row-major vertex ids); `wrap` joins the last column to
    the first."""
    spans = columns if wrap else columns - 1
    i, j = np.meshgrid(np.arange(rings - 1), np.arange(spans), indexing="ij")
    a = i * columns + j
    b = i * columns + (j + 1) % columns
    return np.stack([a, b, b + columns, a + columns], axis=-1).reshape(-1, 4)


def fan(centre, ring_start, columns, wrap, reverse):
    j = np.arange(columns if wrap else columns - 1)
    a, b = ring_start + j, ring_start + (j + 1) % columns
    centre = np.full_like(j, centre)
    return np.stack([centre, b, a] if reverse else [centre, a, b], axis=-1)


def add_surface(polygons, grid, wrap=True, start_pole=None, end_pole=None, slot=0, uvs=None):
    """Adds a ring grid (R, C, 3); the optional poles (3,) close its first / last ring with fans.
    `uvs` = (grid uvs (R, C, 2), start pole uv, end pole uv) gives the texture coordinates
    (the poles' only when they are there)."""
    rings, columns = grid.shape[:2]
    vertices = [grid.reshape(-1, 3)]
    coordinates = None if uvs is None else [np.reshape(uvs[0], (-1, 2))]
    triangles = []
    for k, (pole, ring, reverse) in enumerate(((start_pole, 0, True), (end_pole, rings - 1, False))):
        if pole is None:
            continue
        triangles.append(fan(sum(len(v) for v in vertices), ring * columns, columns, wrap, reverse))
        vertices.append(np.reshape(pole, (1, 3)))
        if coordinates is not None:
            coordinates.append(np.reshape(uvs[1 + k], (1, 2)))
    polygons.add(np.concatenate(vertices), grid_faces(rings, columns, wrap),
                 np.concatenate(triangles) if triangles else (), slot,
                 None if coordinates is None else np.concatenate(coordinates))


def signed_power(x, e):
    return np.sign(x) * np.abs(x) ** e


def rotation_to(direction, roll=0.0):
    """3x3 rotation taking local +Y onto `direction`, local +Z as close to world +Z as possible,
    then rolled about the direction by `roll` radians."""
    y = np.asarray(direction, dtype=np.float64)
    y = y / np.linalg.norm(y)
    up = np.array([0.0, 0.0, 1.0]) if abs(y[2]) < 0.95 else np.array([1.0, 0.0, 0.0])
    x = np.cross(y, up)
    x /= np.linalg.norm(x)
    z = np.cross(x, y)
    c, s = np.cos(roll), np.sin(roll)
    x, z = c * x + s * z, -s * x + c * z
    return np.stack([x, y, z], axis=1)


def matrix_from(rotation=np.eye(3), translation=(0.0, 0.0, 0.0), scale=1.0):
    m = np.eye(4)
    m[:3, :3] = np.asarray(rotation) * scale
    m[:3, 3] = translation
    return m


def euler_matrix(x=0.0, y=0.0, z=0.0):
    """Blender's XYZ Euler rotation as a 3x3 matrix (R = Rz Ry Rx)."""
    cx, sx, cy, sy, cz, sz = np.cos(x), np.sin(x), np.cos(y), np.sin(y), np.cos(z), np.sin(z)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def superellipsoid(polygons, radii, rings=16, segments=24, e_length=1.0, e_round=1.0,
                   matrix=np.eye(4), deform=None, slot=0):
    """A closed superellipsoid with its poles on local +-Y: radii (a, b, c) along x, y, z;
    e_length < 1 squares it along its length, e_round < 1 squares its cross-section.
    `deform(points, t)` may bend the local points (t in [-1, 1] along Y) before `matrix`.
    Triangles: 2 * segments * (rings - 1)."""
    a, b, c = radii
    theta = np.linspace(0.0, np.pi, rings + 1)[1:-1]
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    t = signed_power(np.cos(theta), e_length)
    r = signed_power(np.sin(theta), e_length)
    th, ph = np.meshgrid(t, phi, indexing="ij")
    rr = np.broadcast_to(r[:, None], th.shape)
    points = np.stack([a * rr * signed_power(np.cos(ph), e_round), -b * th,
                       c * rr * signed_power(np.sin(ph), e_round)], axis=-1)
    poles = np.array([[0.0, -b, 0.0], [0.0, b, 0.0]])
    if deform is not None:
        points = deform(points, -th)
        poles = deform(poles[:, None, :], np.array([[-1.0], [1.0]]))[:, 0]
    points = apply(matrix, points.reshape(-1, 3)).reshape(points.shape)
    poles = apply(matrix, poles)
    # Rings run from the -Y pole to the +Y pole; columns go around counter-clockwise seen from
    # +Y, so the fans and quads face outwards.
    add_surface(polygons, points[:, ::-1], True, poles[0], poles[1], slot)


def parallel_frames(path):
    """Tangents and a parallel-transported normal/binormal along a polyline (N, 3)."""
    tangents = np.gradient(path, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    start = np.cross(tangents[0], [0.0, 0.0, 1.0])
    if np.linalg.norm(start) < 1e-6:
        start = np.cross(tangents[0], [1.0, 0.0, 0.0])
    normals = [start / np.linalg.norm(start)]
    for tangent in tangents[1:]:
        n = normals[-1] - tangent * np.dot(normals[-1], tangent)
        normals.append(n / np.linalg.norm(n))
    normals = np.array(normals)
    return tangents, normals, np.cross(tangents, normals)


def tube(polygons, path, radii, sides=12, cap_start=True, cap_end=True, flatten=1.0, slot=0):
    """A tube swept along `path` (N, 3) with one radius per point; `flatten` scales the radius
    along the binormal (an oval section). Rounded caps: each closed end gets a pole a little
    beyond it. Triangles: 2 * sides * (N - 1) + sides per cap."""
    path = np.asarray(path, dtype=np.float64)
    radii = np.broadcast_to(np.asarray(radii, dtype=np.float64), (len(path),))
    tangents, normals, binormals = parallel_frames(path)
    angle = np.linspace(0.0, 2.0 * np.pi, sides, endpoint=False)
    offsets = (np.cos(angle)[None, :, None] * normals[:, None, :]
               + flatten * np.sin(angle)[None, :, None] * binormals[:, None, :])
    grid = path[:, None, :] + radii[:, None, None] * offsets
    start = path[0] - tangents[0] * radii[0] * 0.6 if cap_start else None
    end = path[-1] + tangents[-1] * radii[-1] * 0.6 if cap_end else None
    add_surface(polygons, grid, True, start, end, slot)


def catmull_rom(points, samples):
    """A smooth curve through control points (K, 3), `samples` points, uniform Catmull-Rom."""
    p = np.asarray(points, dtype=np.float64)
    p = np.concatenate([2 * p[:1] - p[1:2], p, 2 * p[-1:] - p[-2:-1]])
    segments = len(p) - 3
    t = np.linspace(0.0, segments, samples)
    k = np.minimum(t.astype(int), segments - 1)
    u = (t - k)[:, None]
    p0, p1, p2, p3 = p[k], p[k + 1], p[k + 2], p[k + 3]
    return 0.5 * ((2 * p1) + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u ** 2
                  + (-p0 + 3 * p1 - 3 * p2 + p3) * u ** 3)


def quad(polygons, corners, slot=0):
    """One planar quad (4, 3), counter-clockwise seen from the side its normal points to."""
    polygons.add(np.asarray(corners, dtype=np.float64), [[0, 1, 2, 3]], (), slot)


# The six faces of a unit cube [0, 1]^3 as corner indices (bit 0: x, bit 1: y, bit 2: z), each
# counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
_CUBE_FACES = {"-x": (0, 4, 6, 2), "+x": (1, 3, 7, 5), "-y": (0, 1, 5, 4),
               "+y": (2, 6, 7, 3), "-z": (0, 2, 3, 1), "+z": (4, 5, 7, 6)}


def cuboid(polygons, lo, hi, matrix=np.eye(4), faces=tuple(_CUBE_FACES), inward=False, slot=0):
    """An axis-aligned box [lo, hi] moved by `matrix`, with only the named faces ("-x", ...,
    "+z"); `inward` turns the faces' normals to the inside (a room seen from within)."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    corners = np.array([[(hi if (k >> axis) & 1 else lo)[axis] for axis in range(3)] for k in range(8)])
    corners = apply(matrix, corners)
    for face in faces:
        ids = _CUBE_FACES[face]
        quad(polygons, corners[list(ids[::-1] if inward else ids)], slot)


def wall_with_opening(polygons, origin, u, v, size, opening, slot=0):
    """A rectangular wall origin + s*u + t*v (s, t in [0, size]) with a rectangular hole
    opening = (s0, t0, s1, t1), as four quads around it; normal u x v."""
    origin, u, v = (np.asarray(a, dtype=np.float64) for a in (origin, u, v))
    (w, h), (s0, t0, s1, t1) = size, opening

    def rect(a0, b0, a1, b1):
        quad(polygons, [origin + a0 * u + b0 * v, origin + a1 * u + b0 * v,
                        origin + a1 * u + b1 * v, origin + a0 * u + b1 * v], slot)

    rect(0.0, 0.0, w, t0)          # below the opening
    rect(0.0, t1, w, h)            # above
    rect(0.0, t0, s0, t1)          # left of it
    rect(s1, t0, w, t1)            # right of it
