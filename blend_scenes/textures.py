"""Procedural texture images for the textured scenes, as numpy arrays (no bpy here): a leaf
(colour + alpha, and a tangent-space normal map) and a petal (colour + alpha), in the blade
texture space of plants.blade_uvs: U across the blade (0 left margin, 0.5 midrib, 1 right
margin), V from the base (0) to the tip (1). Rows from the bottom (row 0 is V ~ 0), as Blender
stores pixels. Colours are linear; the PNG writer encodes them as sRGB.

The blade's mesh outline is at U = 0 and 1; the alpha cuts into it what a low-polygon leaf
card gets from its texture: the serrated margin (saw teeth leaning to the tip), insect bites at
the edge and holes through the blade, a notched petal tip. Alpha is anti-aliased over one pixel,
so a renderer's per-hit transparency (Principled Alpha) sees the coverage.

Deterministic: the mottling and the holes come from fixed seeds.
"""

import numpy as np

LEAF_SIZE = (512, 1024)     # width (U, across) x height (V, along)
PETAL_SIZE = (256, 512)
VEIN_PAIRS = 9              # secondary veins per side, at V = k / (VEIN_PAIRS + 1)


def _grid(size):
    """(x, V, pixel size in x, pixel size in V): x = 2 U - 1 across (-1 .. 1), V along."""
    width, height = size
    v, u = np.meshgrid((np.arange(height) + 0.5) / height, (np.arange(width) + 0.5) / width,
                       indexing="ij")
    return 2.0 * u - 1.0, v, 2.0 / width, 1.0 / height


def value_noise(size, cells, seed, octaves=4):
    """Smooth fractal noise in [-1, 1] over an image of `size`, `cells` lattice cells across
    the first octave, each octave twice as fine and half as strong (bicubic-smoothed value
    noise, periodic)."""
    width, height = size
    rng = np.random.default_rng(seed)
    total = np.zeros((height, width))
    amplitude, norm = 1.0, 0.0
    for octave in range(octaves):
        n = cells * 2 ** octave
        m = max(1, int(round(n * height / width)))
        lattice = rng.uniform(-1.0, 1.0, (m, n))
        y = (np.arange(height) + 0.5) / height * m
        x = (np.arange(width) + 0.5) / width * n
        yi, xi = np.floor(y).astype(int), np.floor(x).astype(int)
        fy, fx = y - yi, x - xi
        sy, sx = fy * fy * (3 - 2 * fy), fx * fx * (3 - 2 * fx)     # smoothstep weights
        a = lattice[yi % m][:, xi % n]
        b = lattice[yi % m][:, (xi + 1) % n]
        c = lattice[(yi + 1) % m][:, xi % n]
        d = lattice[(yi + 1) % m][:, (xi + 1) % n]
        top = a + (b - a) * sx[None]
        bottom = c + (d - c) * sx[None]
        total += amplitude * (top + (bottom - top) * sy[:, None])
        norm += amplitude
        amplitude *= 0.5
    return total / norm


def _coverage(signed_distance, pixel):
    """Anti-aliased coverage of the region where `signed_distance` > 0 (in the units of
    `pixel`, one pixel wide)."""
    return np.clip(signed_distance / pixel + 0.5, 0.0, 1.0)


# Holes and bites of the leaf, as (x, V, radius in x, radius in V): kept off the middle of the
# blade where the insect of the figures sits (V 0.3 - 0.62, around the midrib).
LEAF_HOLES = ((0.52, 0.2, 0.11, 0.026), (-0.45, 0.72, 0.08, 0.02), (0.35, 0.81, 0.06, 0.014))
LEAF_BITES = ((1.02, 0.68, 0.3, 0.06), (-1.0, 0.14, 0.22, 0.04))


def leaf_shape(size=LEAF_SIZE):
    """(alpha, inside distance) of the leaf image: the serrated margin, bites and holes."""
    x, v, px, _ = _grid(size)
    teeth = 26
    phase = (v * teeth) % 1.0
    # Saw teeth leaning towards the tip: the margin recedes slowly along a tooth and springs
    # back at its end; smaller towards the base and the tip.
    depth = 0.09 * np.clip(np.sin(np.pi * v) * 1.6, 0.0, 1.0)
    margin = 0.97 - depth * phase ** 1.4
    distance = margin - np.abs(x)
    for cx, cv, rx, rv in LEAF_BITES + LEAF_HOLES:
        ellipse = np.sqrt(((x - cx) / rx) ** 2 + ((v - cv) / rv) ** 2)
        distance = np.minimum(distance, (ellipse - 1.0) * rx)
    return _coverage(distance, px), distance


def _veins(x, v, px, pv):
    """(midrib, secondary veins) strengths in [0, 1]: anti-aliased lines of about 2 pixels."""
    midrib = np.exp(-0.5 * (x / (0.035 * (1.2 - 0.7 * v))) ** 2)
    # Secondary veins run along rows of the blade grid (plants.leaf_local shears the grid's
    # rows along them): lines of constant V, curving a little towards the tip at the margin.
    phase = (v - 0.04 * np.abs(x) ** 2) * (VEIN_PAIRS + 1)
    offset = np.abs(phase - np.round(phase)) / (VEIN_PAIRS + 1)
    width = np.maximum(0.0035 * (1.0 - 0.6 * np.abs(x)), 1.2 * pv)
    secondary = np.exp(-0.5 * (offset / width) ** 2)
    secondary *= np.clip((np.abs(x) - 0.02) / 0.05, 0.0, 1.0)          # they leave the midrib
    secondary *= np.clip((0.93 - np.abs(x)) / 0.15, 0.0, 1.0)          # and fade at the margin
    secondary *= (np.round(phase) >= 1) & (np.round(phase) <= VEIN_PAIRS)
    return midrib, secondary


def leaf_albedo(colour=(0.06, 0.17, 0.03), size=LEAF_SIZE):
    """(height, width, 4) float32 linear RGBA: the leaf's colour (lighter midrib and veins,
    mottled, yellowing towards the tip and the margin, browned rims around the bites and
    holes) and its alpha."""
    x, v, px, pv = _grid(size)
    alpha, distance = leaf_shape(size)
    midrib, secondary = _veins(x, v, px, pv)
    base = np.asarray(colour, dtype=np.float64)
    mottle = 1.0 + 0.22 * value_noise(size, 6, 5) + 0.08 * value_noise(size, 40, 6, 2)
    rgb = base * mottle[..., None]
    yellow = np.array([0.20, 0.24, 0.03])
    rgb += (yellow - base) * (0.35 * midrib + 0.22 * secondary)[..., None]
    chlorosis = np.clip((np.abs(x) - 0.7) / 0.3, 0.0, 1.0) * 0.25 + np.clip((v - 0.85) / 0.15, 0.0, 1.0) * 0.3
    rgb += (yellow * 0.8 - rgb) * chlorosis[..., None]
    brown = np.array([0.11, 0.06, 0.015])
    rim = np.exp(-np.maximum(distance, 0.0) / 0.025) * (distance > -0.01)
    rgb += (brown - rgb) * (0.8 * rim)[..., None]
    return np.concatenate([np.clip(rgb, 0.0, 1.0), alpha[..., None]], axis=-1).astype(np.float32)


def leaf_normal_map(size=LEAF_SIZE, blade=(1.4, 3.0), strength=1.0):
    """(height, width, 3) float32 tangent-space normal map (Blender's: R = +U, G = +V, B = out,
    each (n + 1) / 2, Non-Color) of the leaf's relief: the raised midrib and secondary veins and
    a fine grain. `blade` = (width, length) in scene units, for the slopes."""
    x, v, px, pv = _grid(size)
    midrib, secondary = _veins(x, v, px, pv)
    # Heights in scene units (the beetle is about 1 long).
    height = 0.006 * midrib + 0.0025 * secondary + 0.0004 * value_noise(size, 64, 9, 2)
    dh_dv, dh_dx = np.gradient(height, pv, px)
    width, length = blade
    du = dh_dx * 2.0 / width          # x spans the blade's width (2 units of x)
    dv = dh_dv / length
    normal = np.stack([-strength * du, -strength * dv, np.ones_like(du)], axis=-1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    return (0.5 * normal + 0.5).astype(np.float32)


def petal_albedo(colour=(0.75, 0.12, 0.3), size=PETAL_SIZE):
    """(height, width, 4) float32 linear RGBA: a petal darker along its radiating veins, pale
    at the base, with a notched tip cut out by the alpha."""
    x, v, px, pv = _grid(size)
    base = np.asarray(colour, dtype=np.float64)
    # Veins fan out from the base: lines of constant x (the blade widens along V).
    fan = np.abs(((x + 1.0) * 7.0) % 1.0 - 0.5)
    veins = np.exp(-0.5 * (fan / 0.09) ** 2) * np.clip(v / 0.2, 0.0, 1.0)
    rgb = base * (1.0 - 0.3 * veins)[..., None] * (1.0 + 0.12 * value_noise(size, 4, 21))[..., None]
    pale = np.array([0.85, 0.75, 0.55])
    rgb += (pale - rgb) * np.clip(1.0 - v / 0.18, 0.0, 1.0)[..., None] ** 2
    # The notch: a V cut into the tip, and the rounded lobes beside it.
    notch = (1.0 - v) - 0.12 * (1.0 - np.abs(x) / 0.3)
    distance = np.minimum(0.98 - np.abs(x), np.where(np.abs(x) < 0.3, notch * 2.0, 1.0))
    alpha = _coverage(distance, px)
    return np.concatenate([np.clip(rgb, 0.0, 1.0), alpha[..., None]], axis=-1).astype(np.float32)
