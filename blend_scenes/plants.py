"""Procedural plants from numpy surfaces: stems swept along smooth curves, leaves with an ovate
to lanceolate outline, a folded midrib, cupping, droop, twist and a quilted surface between
pinnate veins, and flowers of cupped petals around a disc. Each plant is a `Plant`: its
polygons per material slot plus a `perch`, the point on one leaf where the insect sits.

Plant space: up +Z, the stem base at the origin; units are the beetle's (about 1.0 long).
Deterministic: every random choice comes from the plant's seed.

Blades (leaves, petals, sepals) carry texture coordinates (`blade_uvs`): U across the blade
from its left margin (0) over the midrib (0.5) to its right one (1), V along it from the base
(0) to the tip (1), so one image of a leaf maps onto every leaf whatever its size and bend.
"""

from dataclasses import dataclass, field

import numpy as np

import meshkit as mk

STEM, LEAF, PETAL, DISC, VEIN = 0, 1, 2, 3, 4     # material slots
SLOT_NAMES = ("stem", "leaf", "petal", "disc", "vein")



@dataclass
class Perch:
    """Where the insect sits: a point on a leaf's upper surface, its normal, and the leaf's
    direction there (the insect faces along it)."""
    point: np.ndarray
    normal: np.ndarray
    forward: np.ndarray


@dataclass
class Plant:
    polygons: mk.Polygons = field(default_factory=mk.Polygons)
    perch: Perch = None
    colours: dict = field(default_factory=dict)   # slot -> linear RGB, overriding the defaults


@dataclass
class LeafShape:
    length: float = 2.5
    width: float = 0.8           # half-width at the widest
    base_power: float = 0.75     # < 1: widest nearer the base (ovate); > 1: towards the tip
    fold: float = 0.12           # V-fold along the midrib (rise per unit half-width)
    cup: float = 0.15            # upward curl of the halves
    droop: float = 0.6           # radians the tip bends down
    twist: float = 0.0           # radians the blade twists from base to tip
    veins: int = 9               # secondary veins per side
    vein_depth: float = 0.03     # quilting between the veins, in units
    midrib: float = 0.02         # radius of the raised midrib at the base (0: none)
    vein_slant: float = 0.9      # how far towards the tip the veins run per unit of |x|
    teeth: float = 0.0           # relative amplitude of the margin's teeth
    wave: float = 0.02           # a slow wave of the margin
    rows: int = 48               # grid rows along the blade
    columns: int = 14            # grid columns across it (even: one column on the midrib)


def leaf_local(shape):
    """(grid (rows - 1, columns + 1, 3), tip point): the blade in leaf space, base at the origin,
    along +Y, upper side +Z. The base and tip are poles of the grid."""
    rows, columns = shape.rows, shape.columns
    u = np.linspace(0.0, 1.0, rows + 1)[1:-1]
    v = np.linspace(-1.0, 1.0, columns + 1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    half_width = shape.width * np.sin(np.pi * uu ** shape.base_power) ** 0.85
    margin = (1.0 + shape.teeth * np.abs(np.sin(uu * np.pi * 22.0)) * np.abs(vv) ** 4
              + shape.wave * np.sin(uu * 13.0 + 1.3 * np.sign(vv)) * np.abs(vv) ** 2)
    x = vv * half_width * margin
    ax = np.abs(x)
    # Secondary veins leave the midrib slanted towards the tip (pinnate venation). The grid's
    # rows are sheared to run along them (less towards the tip, where the rows meet at its
    # pole), so that the quilting below follows the rows instead of zigzagging across them.
    y = uu * shape.length + shape.vein_slant * (1.0 - uu) * ax
    z = shape.fold * ax + shape.cup * ax ** 2 / max(shape.width, 1e-6)
    # Quilting: the surface bulges between the veins and sinks along them.
    phase = uu * (shape.veins + 1)
    fade = np.sin(np.pi * uu) * (1.0 - np.abs(vv) ** 3)
    beside_midrib = np.clip(np.abs(vv) * columns / 2.0, 0.0, 1.0)   # 0 on the midrib column
    z += shape.vein_depth * (0.5 - 0.5 * np.cos(2.0 * np.pi * phase)) * fade * beside_midrib
    z -= 0.5 * shape.vein_depth * (1.0 - beside_midrib) * fade
    # Twist about the midrib, growing towards the tip.
    angle = shape.twist * uu
    x, z = x * np.cos(angle) - z * np.sin(angle), x * np.sin(angle) + z * np.cos(angle)
    # Droop: the midrib bends down along an arc; (y, z) are arc length and height over it.
    steps = np.linspace(0.0, 1.0, 200) * shape.length
    slope = shape.droop * (steps / shape.length) ** 1.5
    arc_y = np.concatenate([[0.0], np.cumsum(np.cos(slope[1:]) * np.diff(steps))])
    arc_z = np.concatenate([[0.0], np.cumsum(-np.sin(slope[1:]) * np.diff(steps))])

    def bend(s, height):
        angle = shape.droop * (s / shape.length) ** 1.5
        return (np.interp(s, steps, arc_y) + height * np.sin(angle),
                np.interp(s, steps, arc_z) + height * np.cos(angle))
    by, bz = bend(y, z)
    grid = np.stack([x, by, bz], axis=-1)
    ty, tz = bend(np.array(shape.length), np.array(0.0))
    return grid, np.array([0.0, float(ty), float(tz)])


def blade_uvs(shape):
    """Texture coordinates of leaf_local's grid and poles: (grid (rows - 1, columns + 1, 2),
    base (2,), tip (2,)); U = (v + 1) / 2 across, V = u along (the grid's own parameters)."""
    u = np.linspace(0.0, 1.0, shape.rows + 1)[1:-1]
    v = np.linspace(-1.0, 1.0, shape.columns + 1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    return np.stack([0.5 * (vv + 1.0), uu], axis=-1), np.array([0.5, 0.0]), np.array([0.5, 1.0])


def add_blade(polygons, shape, grid, tip, matrix, slot):
    """Adds leaf_local's `grid` and `tip` (of `shape`) placed by `matrix`, with blade_uvs;
    returns the placed grid."""
    placed = mk.apply(matrix, grid.reshape(-1, 3)).reshape(grid.shape)
    mk.add_surface(polygons, placed, False, matrix[:3, 3], mk.apply(matrix, tip[None])[0],
                   slot, blade_uvs(shape))
    return placed


def add_leaf(polygons, shape, matrix, slot=LEAF):
    """Adds a leaf placed by `matrix` (leaf space -> plant space), with its raised midrib;
    returns its placed grid."""
    grid, tip = leaf_local(shape)
    placed = add_blade(polygons, shape, grid, tip, matrix, slot)
    if shape.midrib > 0.0:
        rows, columns = placed.shape[:2]
        middle = placed[: int(rows * 0.9): 2, columns // 2]
        lift = np.cross(placed[: int(rows * 0.9): 2, columns // 2 + 1] - middle,
                        np.gradient(middle, axis=0))
        lift /= np.linalg.norm(lift, axis=1, keepdims=True)
        radii = shape.midrib * np.linspace(1.0, 0.2, len(middle))
        path = np.concatenate([[matrix[:3, 3]], middle + lift * radii[:, None] * 0.35])
        mk.tube(polygons, path, np.concatenate([[radii[0]], radii]), 6, False, True,
                flatten=0.6, slot=VEIN)
    return placed


def perch_on(grid, along=0.45, across=0.5):
    """A Perch on a placed leaf grid at fraction `along` of its rows and `across` of its
    columns (0.5 = the midrib)."""
    rows, columns = grid.shape[:2]
    i, j = int(round(along * (rows - 1))), int(round(across * (columns - 1)))
    i, j = min(max(i, 1), rows - 2), min(max(j, 1), columns - 2)
    forward = grid[i + 1, j] - grid[i - 1, j]
    sideways = grid[i, j - 1] - grid[i, j + 1]
    normal = np.cross(forward, sideways)
    normal /= np.linalg.norm(normal)
    if normal[2] < 0.0:
        normal = -normal
    forward -= normal * np.dot(forward, normal)
    return Perch(grid[i, j].copy(), normal, forward / np.linalg.norm(forward))


def stem(polygons, control_points, radius_base, radius_tip, sides=12, samples=48, slot=STEM):
    """A stem through `control_points`, tapering from base to tip; returns its sampled path."""
    path = mk.catmull_rom(control_points, samples)
    t = np.linspace(0.0, 1.0, samples)
    mk.tube(polygons, path, radius_base + (radius_tip - radius_base) * t, sides, True, True,
            slot=slot)
    return path


def leaf_matrix(base, direction, elevation, roll=0.0):
    """Leaf space -> plant space: the leaf base at `base`, pointing along the horizontal
    `direction` raised by `elevation` radians, rolled about its length by `roll`."""
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    forward = np.cos(elevation) * d + np.sin(elevation) * np.array([0.0, 0.0, 1.0])
    return mk.matrix_from(mk.rotation_to(forward, roll), base)


def leaf_on_stem(polygons, path, at, azimuth, shape, elevation, petiole, roll=0.0):
    """A leaf on a petiole leaving the stem `path` at fraction `at`, towards `azimuth`."""
    k = int(round(at * (len(path) - 1)))
    node = path[k]
    direction = np.array([np.cos(azimuth), np.sin(azimuth), 0.0])
    rise = np.array([0.0, 0.0, 1.0])
    petiole_end = node + direction * petiole + rise * petiole * 0.45
    sag = node + direction * petiole * 0.5 + rise * petiole * 0.32
    mk.tube(polygons, mk.catmull_rom([node, sag, petiole_end], 8), np.linspace(0.035, 0.025, 8),
            8, False, False, slot=STEM)
    return add_leaf(polygons, shape, leaf_matrix(petiole_end, direction, elevation, roll))


def _cupped_petal(length, width, cup, curl, rows=12, columns=6):
    """An obovate petal (widest near the tip, rounded) in petal space along +Y, cupped:
    (shape, grid, tip)."""
    shape = LeafShape(length=length, width=width, base_power=1.8, fold=0.05, cup=cup,
                      droop=-curl, veins=5, vein_depth=0.006, vein_slant=0.3, wave=0.04,
                      midrib=0.0, rows=rows, columns=columns)
    return (shape, *leaf_local(shape))


def flower(polygons, centre, axis, rng, petals=8, radius=0.55, colour_slot=PETAL):
    """Two whorls of cupped petals around a domed disc, facing `axis`."""
    axis = np.asarray(axis, dtype=np.float64)
    axis /= np.linalg.norm(axis)
    frame = mk.rotation_to(axis)                # local +Y = the flower's axis
    disc = mk.matrix_from(frame, centre)
    mk.superellipsoid(polygons, (0.29 * radius, 0.09, 0.29 * radius), 12, 24, 0.8, 1.0, disc,
                      slot=DISC)
    for whorl, (offset, tilt, size) in enumerate(((0.0, 0.32, 1.0), (np.pi / petals, 0.5, 0.85))):
        for k in range(petals):
            angle = 2.0 * np.pi * k / petals + offset + rng.uniform(-0.08, 0.08)
            shape, grid, tip = _cupped_petal(radius * size * rng.uniform(0.92, 1.06),
                                             0.2 * size, 0.5, 0.5 + rng.uniform(-0.1, 0.15))
            # Petal space -> flower space: the petal points out radially, raised by `tilt`
            # towards the flower's axis (+Y of the frame).
            out = np.array([np.cos(angle), 0.0, np.sin(angle)])
            direction = np.cos(tilt) * out + np.sin(tilt) * np.array([0.0, 1.0, 0.0])
            normal = np.cross(direction, np.cross(np.array([0.0, 1.0, 0.0]), direction))
            side = np.cross(direction, normal)
            local = np.stack([side, direction, normal], axis=1)
            matrix = disc @ mk.matrix_from(local, 0.05 * out - [0.0, 0.015 * whorl, 0.0])
            add_blade(polygons, shape, grid, tip, matrix, colour_slot)
    for k in range(5):   # sepals under the petals
        angle = 2.0 * np.pi * (k + 0.5) / 5
        sepal = LeafShape(length=0.3, width=0.07, droop=0.4, veins=2, vein_depth=0.0, midrib=0.0,
                          rows=8, columns=6)
        grid, tip = leaf_local(sepal)
        out = np.array([np.cos(angle), 0.0, np.sin(angle)])
        direction = np.cos(-0.4) * out + np.sin(-0.4) * np.array([0.0, 1.0, 0.0])
        normal = np.cross(direction, np.cross(np.array([0.0, 1.0, 0.0]), direction))
        local = np.stack([np.cross(direction, normal), direction, normal], axis=1)
        matrix = disc @ mk.matrix_from(local, -0.04 * np.array([0.0, 1.0, 0.0]))
        add_blade(polygons, sepal, grid, tip, matrix, STEM)
