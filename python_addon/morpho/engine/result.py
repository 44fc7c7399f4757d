"""The core's passes -> Blender's render result.

The core returns rows in Blender's order (row 0 = bottom, render setting "rows_bottom_up"), so
the passes are written as they come. Only when a spectral EXR is written does the add-on ask
for top-first rows and swap them here: the core writes its EXR from the same buffers, and with
bottom-up rows the file would be upside down (reported to the core). Rows are swapped in place:
a fresh frame-sized buffer costs page faults inside Blender, about 1.5 s for an 8K frame on the
test machine (shared/TOOLCHAIN.md).

Passes: Combined (RGBA), the view layer's data and Cryptomatte passes as Cycles names them
(export/passes.py) and, with the view layer's Hybrid Passes, the hybrid colour's parts (Dong et
al. 2006): Combined = RGB part + spectral part (as RGB), and the spectral mask.
"""

import numpy as np

from ..export.passes import HYBRID_PASSES  # noqa: F401 (re-exported for the writer's callers)
from .layer_passes import hybrid_passes, layer_passes  # noqa: F401 (re-exported: numpy-free for the farm's tiles)

# Rows swapped per step; the temporary block is small next to any frame.
_BLOCK_ROWS = 64


def flip_rows_in_place(image):
    """Reverses the row order of `image` (H, W, C) without a frame-sized temporary."""
    height = image.shape[0]
    half = height // 2
    temporary = np.empty((min(_BLOCK_ROWS, max(half, 1)),) + image.shape[1:], dtype=image.dtype)
    for start in range(0, half, _BLOCK_ROWS):
        stop = min(start + _BLOCK_ROWS, half)
        upper = image[start:stop]
        lower = image[height - stop:height - start][::-1]
        swap = temporary[:stop - start]
        swap[...] = upper
        upper[...] = lower
        lower[...] = swap


def zero_non_finite(image):
    """Replaces NaN/Inf by 0 in place; returns how many there were. The core never writes
    them, so the usual path is one float64 sum (no frame-sized temporary)."""
    if np.isfinite(np.add.reduce(image, axis=None, dtype=np.float64)):
        return 0
    finite = np.isfinite(image)
    bad = int(finite.size - np.count_nonzero(finite))
    image[~finite] = 0.0
    return bad


def blender_rows(image, flip=False):
    """An (H, W, C) pass as Blender's (H*W, C) float32 rows with non-finite values replaced by
    0: returns (rows, number replaced). `flip` reverses top-first rows into Blender's order.
    Works in place when the array is writable and contiguous, else on a copy."""
    height, width, channels = image.shape
    if image.dtype != np.float32 or not image.flags.writeable or not image.flags.c_contiguous:
        image = np.ascontiguousarray(image, dtype=np.float32).copy()
    if flip:
        flip_rows_in_place(image)
    bad = zero_non_finite(image)
    return image.reshape(height * width, channels), bad


def render_region(render, width, height):
    """Blender's Render Region in pixels, (x0, y0, x1, y1) counted from the bottom-left, or
    None for the whole frame. Truncated like Blender's own disprect (RE_InitState)."""
    if not render.use_border:
        return None
    return (int(render.border_min_x * width), int(render.border_min_y * height),
            int(render.border_max_x * width), int(render.border_max_y * height))


def add_passes(engine, layer, passes):
    """Declares the passes, (name, channel ids, type) as export.passes.render_passes lists them,
    before begin_result (the Combined pass always exists)."""
    for name, channel_ids, _ in passes:
        if name != "Combined":
            engine.add_pass(name, len(channel_ids), channel_ids, layer=layer)


def add_metadata(engine, fields):
    """Adds {field: value} to the render result's metadata (Blender writes it into the EXR
    header and the Cryptomatte node reads its manifests from it), as Cycles does through the
    engine's full result."""
    if not fields:
        return
    result = engine.get_result()
    for field, value in fields.items():
        result.stamp_data_add_field(field, value)


def write_passes(engine, passes, layer="", top_first=False):
    """Writes {pass name: (H, W, C) image} into view layer `layer`'s result (Blender calls
    render() once per view layer); returns the number of non-finite values replaced by 0. The
    images are reordered in place when top_first. With a Render Region, Blender's result is the
    region's size, as the core's images are."""
    height, width = passes["Combined"].shape[:2]
    result = engine.begin_result(0, 0, width, height, layer=layer)
    bad = 0
    try:
        target = result.layers[0].passes
        for name, image in passes.items():
            rows, replaced = blender_rows(image, top_first)
            bad += replaced
            target[name].rect.foreach_set(rows)
    finally:
        engine.end_result(result)
    return bad
