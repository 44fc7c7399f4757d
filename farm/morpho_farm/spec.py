"""What a farm job renders, as plain data: frame lists and the tiles of a split frame (each
rendered as a core Render Region of exactly its pixels). No Slurm, no Blender."""

import re

_RANGE = re.compile(r"^\s*(-?\d+)\s*(?:-\s*(-?\d+))?\s*$")


class SpecError(ValueError):
    """A bad command-line value, with a message for the user."""


def parse_frames(text):
    """'1-250', '7' or a comma list of both ('1-3,10,20-22'): the frames in order, each once."""
    frames = []
    for part in str(text).split(","):
        match = _RANGE.match(part)
        if not match:
            raise SpecError(f"--frames: cannot read '{part.strip()}' (write A-B, N or a comma list of them)")
        first = int(match.group(1))
        last = int(match.group(2)) if match.group(2) is not None else first
        if last < first:
            raise SpecError(f"--frames: the range {first}-{last} is empty (the end is before the start)")
        frames.extend(frame for frame in range(first, last + 1) if frame not in frames)
    return frames


def frame_ranges(frames):
    """[1, 2, 3, 7] -> '1-3,7': how frame lists are printed."""
    parts, frames = [], sorted(frames)
    start = previous = None
    for frame in frames + [None]:
        if start is not None and frame == previous + 1:
            previous = frame
            continue
        if start is not None:
            parts.append(str(start) if start == previous else f"{start}-{previous}")
        start = previous = frame
    return ",".join(parts)


def parse_tiles(text):
    """'CxR' -> (columns, rows)."""
    match = re.match(r"^\s*(\d+)\s*[xX*]\s*(\d+)\s*$", str(text))
    if not match or int(match.group(1)) < 1 or int(match.group(2)) < 1:
        raise SpecError(f"--tiles: cannot read '{text}' (write CxR, e.g. 4x4 for 16 tiles)")
    return int(match.group(1)), int(match.group(2))


def tile_rects(width, height, columns, rows):
    """The tiles of a width x height frame, left to right, top to bottom: dicts with column,
    row and the pixel rectangle x0 <= x < x1, y0 <= y < y1 (y counted from the top, as image
    files store rows). Tile edges are at floor(i * width / columns): sizes differ by at most
    one pixel and the tiles cover the frame exactly once."""
    if columns > width or rows > height:
        raise SpecError(f"--tiles {columns}x{rows}: the frame has only {width}x{height} pixels")
    xs = [i * width // columns for i in range(columns + 1)]
    ys = [j * height // rows for j in range(rows + 1)]
    return [{"column": i, "row": j, "x0": xs[i], "y0": ys[j], "x1": xs[i + 1], "y1": ys[j + 1]}
            for j in range(rows) for i in range(columns)]


def tile_name(frame, tile=None):
    """Task names, also the names of their logs and files: frame_0007, frame_0007_tile_1x0."""
    name = f"frame_{frame:04d}" if frame >= 0 else f"frame_m{-frame:04d}"
    return name if tile is None else f"{name}_tile_{tile['column']}x{tile['row']}"
