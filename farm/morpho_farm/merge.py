"""Pastes the tiles of a split frame into one EXR with OpenImageIO's oiiotool (Debian
openimageio-tools), every channel at once: Combined, every pass of a multilayer EXR, or every
band of a spectral EXR.

A tile comes as one of two files: Blender's image of the tile alone (Render Region with Crop on:
its pixels only, at 0,0: placed here with --origin), or the core's spectral EXR, which holds the
tile's pixels in its data window and the frame as its display window (already in place).
`--add` then joins the rectangles: OIIO
adds images over the union of their data windows, each zero outside its own, and the tiles do
not overlap, so every output value is one tile's value plus zeros: exact, bit for bit. The first
tile's header (Blender's channel names and multilayer tags, the spectral layout attributes) is
kept; the output is 32-bit float with ZIP compression (lossless).

The additions form a balanced tree over the tiles in row order (halves are bands of the frame):
each level adds about one frame's worth of pixels, log2(tiles) levels in all. Adding each tile
to a growing whole frame instead costs one whole frame per tile (16 tiles of a 4K frame: 15
frames of additions, most of the merge's CPU time; docs/FARM.md "Measured costs").
"""

import os
import shutil
import subprocess


class MergeError(RuntimeError):
    pass


def assemble_command(destination, pieces, width, height, threads=1):
    """`pieces`: [(tile rectangle, tile file, whether the file's data window already places it
    in the frame)], covering the frame exactly once. `threads`: the CPUs the task was given
    (oiiotool takes all by default)."""
    def placed(rect, path, in_place):
        return [path] if in_place else [path, "--origin", f"+{rect['x0']}+{rect['y0']}"]

    def added(part):
        if len(part) == 1:
            return placed(*part[0])
        half = len(part) // 2
        return added(part[:half]) + added(part[half:]) + ["--add"]

    ordered = sorted(pieces, key=lambda piece: (piece[0]["y0"], piece[0]["x0"]))
    return (["oiiotool", "--threads", str(threads)] + added(ordered)
            + ["--fullsize", f"{width}x{height}+0+0", "-d", "float", "--compression", "zip", "-o", destination])


def check_cover(pieces, width, height):
    """The tiles cover the frame exactly once (else adding them would double or lose pixels)."""
    area = sum((rect["x1"] - rect["x0"]) * (rect["y1"] - rect["y0"]) for rect, _, _ in pieces)
    rects = sorted((rect["x0"], rect["y0"], rect["x1"], rect["y1"]) for rect, _, _ in pieces)
    for i, a in enumerate(rects):
        for b in rects[i + 1:]:
            if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                raise MergeError(f"tiles {a} and {b} overlap")
    if area != width * height:
        raise MergeError(f"the tiles cover {area} pixels of a {width}x{height} frame")


def assemble(destination, pieces, width, height, log=None):
    if shutil.which("oiiotool") is None:
        raise MergeError("oiiotool not found on this node: install OpenImageIO's tools "
                         "(Debian: openimageio-tools)")
    check_cover(pieces, width, height)
    missing = [path for _, path, _ in pieces if not os.path.isfile(path)]
    if missing:
        raise MergeError(f"tile file {missing[0]} is missing")
    directory = os.path.dirname(destination)
    os.makedirs(directory, exist_ok=True)
    partial = os.path.join(directory, f".{os.path.basename(destination)}.partial.exr")
    command = assemble_command(partial, pieces, width, height, int(os.environ.get("SLURM_CPUS_PER_TASK", "1")))
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if log is not None:
        log.write(" ".join(command) + "\n" + result.stdout)
        log.flush()
    if result.returncode != 0 or not os.path.isfile(partial):
        if os.path.exists(partial):
            os.remove(partial)
        raise MergeError(f"oiiotool failed ({result.returncode}): {result.stdout.strip()[-500:]}")
    os.replace(partial, destination)
