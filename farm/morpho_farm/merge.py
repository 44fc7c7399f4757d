"""Pastes the tiles' spectral EXRs of a split frame into the frame's spectral EXR with
OpenImageIO's oiiotool (Debian openimageio-tools), every band at once. (The image with its
passes is written by Blender from the tiles' passes: task.py run_merge.)

The core writes a tile's spectral EXR with the tile's pixels as its data window and the frame
as its display window (already in place). `--add` then joins the rectangles: OIIO adds images
over the union of their data windows, each zero outside its own, and the tiles do not overlap,
so every output value is one tile's value plus zeros: exact, bit for bit. The first tile's
header (the spectral layout attributes) is kept; the output is 32-bit float with ZIP
compression (lossless).

The additions form a balanced tree over the tiles in row order (halves are bands of the frame):
each level adds about one frame's worth of pixels, log2(tiles) levels in all. Adding each tile
to a growing whole frame instead costs one whole frame per tile (16 tiles of a 4K frame: 15
frames of additions; docs/FARM.md "Measured costs").
"""

import os
import shutil
import subprocess


class MergeError(RuntimeError):
    pass


def assemble_command(destination, pieces, width, height, threads=1):
    """`pieces`: [(tile rectangle, tile file whose data window places it in the frame)],
    covering the frame exactly once. `threads`: the CPUs the task was given (oiiotool takes all
    by default)."""
    def added(part):
        if len(part) == 1:
            return [part[0][1]]
        half = len(part) // 2
        return added(part[:half]) + added(part[half:]) + ["--add"]

    ordered = sorted(pieces, key=lambda piece: (piece[0]["y0"], piece[0]["x0"]))
    return (["oiiotool", "--threads", str(threads)] + added(ordered)
            + ["--fullsize", f"{width}x{height}+0+0", "-d", "float", "--compression", "zip", "-o", destination])


def check_cover(pieces, width, height):
    """The tiles cover the frame exactly once (else adding them would double or lose pixels)."""
    area = sum((rect["x1"] - rect["x0"]) * (rect["y1"] - rect["y0"]) for rect, _ in pieces)
    rects = sorted((rect["x0"], rect["y0"], rect["x1"], rect["y1"]) for rect, _ in pieces)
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
    missing = [path for _, path in pieces if not os.path.isfile(path)]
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
